//! The robot of motors mode cut into several multibodies ([`MultibodySplit`]): which joints
//! become impulse joints, inserting the links and joints, and reading a cut joint's
//! coordinate, rate and gap from the poses and velocities of the two bodies it joins.

use std::collections::HashMap;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use rapier3d_urdf::UrdfRobot;

use super::config::MultibodySplit;
use super::description::Description;
use super::error::SimError;
use super::robot::{to_iso, to_pose};

/// A joint of the robot as inserted into Rapier.
#[derive(Debug, Clone, Copy)]
pub(crate) enum InsertedJoint {
    /// A multibody joint (`None` if Rapier refused it).
    Multibody(Option<MultibodyJointHandle>),
    /// An impulse joint: a cut between two multibodies.
    Impulse(ImpulseJointHandle),
}

/// Per joint of `urdf.joints`, whether `split` cuts it: with [`MultibodySplit::Legs`] the
/// joints from the root link `description.root` towards a foot (`feet`, links of the
/// original URDF), the hips; none with [`MultibodySplit::Whole`].
pub(crate) fn cut_joints(
    urdf: &UrdfRobot,
    description: &Description,
    feet: &[String],
    split: MultibodySplit,
) -> Vec<bool> {
    let mut cut = vec![false; urdf.joints.len()];
    if split == MultibodySplit::Whole {
        return cut;
    }
    let name = |link: usize| {
        description.robot.links[urdf.links[link].urdf_link_index]
            .name
            .as_str()
    };
    // The joint leading to every link, by the link's index in `urdf.links`.
    let parent: HashMap<usize, usize> = urdf
        .joints
        .iter()
        .enumerate()
        .map(|(j, joint)| (joint.link2, j))
        .collect();
    for foot in feet {
        let Some((body, _)) = description.link_frames.get(foot) else {
            continue;
        };
        let mut link = (0..urdf.links.len()).find(|&l| name(l) == body);
        while let Some(j) = link.and_then(|l| parent.get(&l).copied()) {
            let link1 = urdf.joints[j].link1;
            if name(link1) == description.root {
                cut[j] = true;
                break;
            }
            link = Some(link1);
        }
    }
    cut
}

/// Inserts the bodies and colliders of `urdf`, then its joints: the `cut` ones as impulse
/// joints, the others as multibody joints (self-contacts disabled). Returns the body of every
/// link of `urdf.links` and every joint of `urdf.joints` as inserted.
pub(crate) fn insert_links(
    urdf: UrdfRobot,
    cut: &[bool],
    physics: &mut PhysicsWorld,
) -> (Vec<RigidBodyHandle>, Vec<InsertedJoint>) {
    let PhysicsWorld {
        bodies,
        colliders,
        impulse_joints,
        multibody_joints,
        ..
    } = physics;
    let links: Vec<RigidBodyHandle> = urdf
        .links
        .into_iter()
        .map(|link| {
            let body = bodies.insert(link.body);
            for co in link.colliders {
                colliders.insert_with_parent(co.collider, body, bodies);
            }
            body
        })
        .collect();
    let joints = urdf
        .joints
        .into_iter()
        .zip(cut)
        .map(|(joint, &cut)| {
            let (body1, body2) = (links[joint.link1], links[joint.link2]);
            if cut {
                return InsertedJoint::Impulse(impulse_joints.insert(
                    body1,
                    body2,
                    joint.joint,
                    false,
                ));
            }
            let handle = multibody_joints.insert(body1, body2, joint.joint, false);
            if let Some((multibody, _)) = handle.and_then(|h| multibody_joints.get_mut(h)) {
                multibody.set_self_contacts_enabled(false);
            }
            InsertedJoint::Multibody(handle)
        })
        .collect();
    (links, joints)
}

/// The pose of `body`: the multibody's (current after a step) if it is a multibody's root,
/// the rigid body's otherwise.
fn body_pose(physics: &PhysicsWorld, body: RigidBodyHandle) -> Isometry3<f64> {
    root_multibody(physics, body)
        .and_then(|m| m.link(0))
        .map_or_else(
            || to_iso(physics.bodies[body].position()),
            |link| to_iso(link.local_to_world()),
        )
}

/// The angular velocity of `body` (world axes): the multibody's generalized velocity if it
/// is a multibody's free root (the rigid body's lags one step), the rigid body's otherwise.
fn body_angular_velocity(physics: &PhysicsWorld, body: RigidBodyHandle) -> Vector3<f64> {
    if let Some(multibody) = root_multibody(physics, body) {
        let v = multibody.generalized_velocity();
        if v.len() >= 6 {
            return Vector3::new(v[3] as f64, v[4] as f64, v[5] as f64);
        }
    }
    let w = physics.bodies[body].angvel();
    Vector3::new(w.x as f64, w.y as f64, w.z as f64)
}

/// The multibody whose root is `body`, if any.
pub(crate) fn root_multibody(physics: &PhysicsWorld, body: RigidBodyHandle) -> Option<&Multibody> {
    let link = physics.multibody_joints.rigid_body_link(body)?;
    if link.id != 0 {
        return None;
    }
    physics.multibody_joints.get_multibody(link.multibody)
}

/// The world poses of the two frames of an impulse joint.
fn joint_frames(physics: &PhysicsWorld, joint: &ImpulseJoint) -> (Isometry3<f64>, Isometry3<f64>) {
    (
        body_pose(physics, joint.body1()) * to_iso(&joint.data.local_frame1),
        body_pose(physics, joint.body2()) * to_iso(&joint.data.local_frame2),
    )
}

/// A cut revolute joint's angle about its x axis (`AngX`) and its rate, from the relative
/// pose and angular velocity of its two bodies; `None` for an unknown joint.
pub(crate) fn cut_coordinate(
    physics: &PhysicsWorld,
    handle: ImpulseJointHandle,
) -> Option<(f64, f64)> {
    let joint = physics.impulse_joints.get(handle)?;
    let (frame1, frame2) = joint_frames(physics, joint);
    let angle = (frame1.inverse() * frame2).rotation.scaled_axis().x;
    let axis = frame1.rotation * Vector3::x();
    let w = body_angular_velocity(physics, joint.body2())
        - body_angular_velocity(physics, joint.body1());
    Some((angle, w.dot(&axis)))
}

/// The distance between the two frames' origins of a cut joint, m (0 for an unknown joint).
pub(crate) fn cut_gap(physics: &PhysicsWorld, handle: ImpulseJointHandle) -> f64 {
    physics.impulse_joints.get(handle).map_or(0.0, |joint| {
        let (frame1, frame2) = joint_frames(physics, joint);
        (frame1.translation.vector - frame2.translation.vector).norm()
    })
}

/// Puts the second body of the cut revolute joint `handle` where the joint at `angle` places
/// it from its first body's pose (with zero velocity).
pub(crate) fn place_cut_child(
    physics: &mut PhysicsWorld,
    handle: ImpulseJointHandle,
    angle: f64,
) -> Result<RigidBodyHandle, SimError> {
    let joint = physics
        .impulse_joints
        .get(handle)
        .ok_or_else(|| SimError::Robot("a cut joint is missing".to_string()))?;
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle);
    let pose = body_pose(physics, joint.body1())
        * to_iso(&joint.data.local_frame1)
        * Isometry3::from_parts(Default::default(), rotation)
        * to_iso(&joint.data.local_frame2).inverse();
    let child = joint.body2();
    physics.bodies[child].set_position(to_pose(&pose), true);
    Ok(child)
}
