//! The environment: the ground plane, static boxes (tables, shelves) and the carried load.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use crate::sides::Sides;

use super::config::{BoxProp, LoadConfig};
use super::robot::{LOAD_GROUP, ROBOT_GROUP, WORLD_GROUP, to_pose};

/// Half thickness of the ground slab, whose top face is the plane z = 0, m.
const GROUND_HALF_THICKNESS: Real = 0.5;
/// Half extent of the ground slab in x and y, m.
const GROUND_HALF_EXTENT: Real = 50.0;

fn world_groups() -> InteractionGroups {
    InteractionGroups::new(
        WORLD_GROUP,
        ROBOT_GROUP | LOAD_GROUP,
        InteractionTestMode::And,
    )
}

/// A box collider of full edge lengths `size` (m), centred on its body's origin.
fn box_collider(size: [f64; 3]) -> ColliderBuilder {
    ColliderBuilder::cuboid(
        (size[0] / 2.0) as Real,
        (size[1] / 2.0) as Real,
        (size[2] / 2.0) as Real,
    )
}

/// Inserts the ground: a fixed slab whose top face is z = 0, with the given friction.
pub(crate) fn insert_ground(physics: &mut PhysicsWorld, friction: f64) -> ColliderHandle {
    let body = physics.insert_body(RigidBodyBuilder::fixed().translation(Vector::new(
        0.0,
        0.0,
        -GROUND_HALF_THICKNESS,
    )));
    physics.insert_collider(
        ColliderBuilder::cuboid(
            GROUND_HALF_EXTENT,
            GROUND_HALF_EXTENT,
            GROUND_HALF_THICKNESS,
        )
        .friction(friction as Real)
        .collision_groups(world_groups()),
        Some(body),
    )
}

/// Inserts a static box prop (already validated).
pub(crate) fn insert_box(physics: &mut PhysicsWorld, prop: &BoxProp) -> RigidBodyHandle {
    let pose = Isometry3::from_parts(
        Translation3::new(prop.position[0], prop.position[1], prop.position[2]),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), prop.yaw),
    );
    let body = physics.insert_body(RigidBodyBuilder::fixed().pose(to_pose(&pose)));
    physics.insert_collider(
        box_collider(prop.size)
            .friction(prop.friction as Real)
            .collision_groups(world_groups()),
        Some(body),
    );
    body
}

/// Inserts the load (a uniform box, unable to sleep) at `pose`. The load does not collide
/// with the robot, only with the ground and props.
pub(crate) fn insert_load(
    physics: &mut PhysicsWorld,
    load: &LoadConfig,
    pose: &Isometry3<f64>,
) -> RigidBodyHandle {
    let load_pose = to_pose(pose);
    let body = physics.insert_body(RigidBodyBuilder::dynamic().pose(load_pose).can_sleep(false));
    physics.insert_collider(
        box_collider(load.size)
            .mass(load.mass as Real)
            .friction(load.friction as Real)
            .collision_groups(InteractionGroups::new(
                LOAD_GROUP,
                WORLD_GROUP,
                InteractionTestMode::And,
            )),
        Some(body),
    );
    body
}

/// Attaches the load `body` by fixed joints to the two hand bodies, each joint keeping the
/// current relative pose `hand^-1 * load`.
pub(crate) fn weld_to_bodies(
    physics: &mut PhysicsWorld,
    body: RigidBodyHandle,
    hands: Sides<RigidBodyHandle>,
) {
    let load_pose = *physics.bodies[body].position();
    // Left first: Rapier's solver visits joints in insertion order, and this order is the
    // one every stored C5 trace was made with.
    for hand in [hands.left, hands.right] {
        let hand_pose = *physics.bodies[hand].position();
        let joint = FixedJointBuilder::new()
            .local_frame1(hand_pose.inverse() * load_pose)
            .local_frame2(Pose::IDENTITY)
            .contacts_enabled(false);
        physics.insert_impulse_joint(hand, body, joint);
    }
}
