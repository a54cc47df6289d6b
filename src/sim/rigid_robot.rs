//! Kinematic mode's robot: one Rapier rigid body of changing shape (method.md section 9.4).
//!
//! With every joint prescribed, the robot is at each instant one rigid body: its shape is
//! the forward kinematics of the prescribed joints. The body carries every robot collider,
//! their poses relative to the body rewritten from the project's kinematics after every
//! physics step, and the mass properties of the composite rigid body at that shape (mass,
//! centre of mass and inertia from the centroidal momentum matrix). Rapier then steps a
//! single body under gravity, the contacts and the load's welds; no multibody is involved.

use nalgebra::{Isometry3, Matrix3, Vector3};
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfRobot};

use crate::kinematics::{Data, LinkId, Model, link_pose};

use super::config::Actuation;
use super::description::Description;
use super::error::SimError;
use super::momentum::MomentumModel;
use super::robot::{robot_collider, to_iso, to_pose};

/// A robot collider: where it sits on its link, and which body of the kinematics moves it.
#[derive(Debug, Clone, Copy)]
struct Part {
    collider: ColliderHandle,
    link: LinkId,
    offset: Isometry3<f64>,
}

/// A weld of the load to a hand: the fixed joint and the load's pose in the hand's frame.
#[derive(Debug, Clone, Copy)]
struct Weld {
    joint: ImpulseJointHandle,
    hand: LinkId,
    grip: Isometry3<f64>,
}

/// The robot as one rigid body carrying all its colliders.
#[derive(Debug, Clone)]
pub(crate) struct RigidRobot {
    /// The body; its frame is the base link's frame.
    pub body: RigidBodyHandle,
    parts: Vec<Part>,
    welds: Vec<Weld>,
    /// The centre of mass in the body's frame given by the last [`RigidRobot::shape`], as
    /// Rapier stores it; Rapier's own sum over the colliders takes it at the next step.
    centre: Vector3<f64>,
}

/// The composite rigid body of the robot at its current shape (world axes): mass, centre of
/// mass and rotational inertia about it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CompositeInertia {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass, world.
    pub centre: Vector3<f64>,
    /// Rotational inertia about the centre of mass, world axes.
    pub inertia: Matrix3<f64>,
}

impl RigidRobot {
    /// Inserts the body at `base` and the colliders of `description` on it (the URDF
    /// collision shapes by rapier3d-urdf, the mesh hulls), each tagged with its kinematics
    /// body for the contact hook (`user_data = body + 1`; 0 is no robot collider).
    pub(crate) fn insert(
        description: &Description,
        momentum: &MomentumModel,
        base: &Isometry3<f64>,
        wheel_friction: f64,
        physics: &mut PhysicsWorld,
    ) -> Result<RigidRobot, SimError> {
        let body = physics.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(to_pose(base))
                .can_sleep(false),
        );
        let mut robot = RigidRobot {
            body,
            parts: Vec::new(),
            welds: Vec::new(),
            centre: Vector3::zeros(),
        };
        let options = UrdfLoaderOptions {
            create_colliders_from_collision_shapes: true,
            create_colliders_from_visual_shapes: false,
            collider_blueprint: robot_collider(
                ColliderBuilder::default(),
                wheel_friction,
                Actuation::Kinematic,
            ),
            squeeze_empty_fixed_links: false,
            ..UrdfLoaderOptions::default()
        };
        let urdf = UrdfRobot::from_robot(&description.robot, options, std::path::Path::new("."));
        for link in urdf.links {
            let name = &description.robot.links[link.urdf_link_index].name;
            let id = momentum.link(name)?;
            for c in link.colliders {
                let offset = to_iso(c.collider.position());
                robot.attach(&momentum.model, physics, c.collider, id, offset);
            }
        }
        for hull in &description.hulls {
            let collider = robot_collider(
                ColliderBuilder::new(hull.shape.clone()),
                wheel_friction,
                Actuation::Kinematic,
            )
            .build();
            let id = momentum.link(&hull.body)?;
            robot.attach(
                &momentum.model,
                physics,
                collider,
                id,
                Isometry3::identity(),
            );
        }
        Ok(robot)
    }

    /// Attaches `collider` to the body, at `offset` in the frame of the kinematics' `link`.
    pub(crate) fn attach(
        &mut self,
        model: &Model,
        physics: &mut PhysicsWorld,
        mut collider: Collider,
        link: LinkId,
        offset: Isometry3<f64>,
    ) -> ColliderHandle {
        collider.user_data = model.link(link).body as u128 + 1;
        let handle = physics.insert_collider(collider, Some(self.body));
        self.parts.push(Part {
            collider: handle,
            link,
            offset,
        });
        handle
    }

    /// Welds `load` to the hand link `hand` (kinematics) by a fixed joint that keeps their
    /// current relative pose; the joint's frame on the robot follows the hand.
    pub(crate) fn weld(
        &mut self,
        physics: &mut PhysicsWorld,
        data: &Data,
        hand: LinkId,
        load: RigidBodyHandle,
    ) {
        let load_pose = to_iso(physics.bodies[load].position());
        let grip = link_pose(data, hand).inverse() * load_pose;
        let base = to_iso(physics.bodies[self.body].position());
        let joint = FixedJointBuilder::new()
            .local_frame1(to_pose(&(base.inverse() * load_pose)))
            .local_frame2(Pose::IDENTITY)
            .contacts_enabled(false);
        let joint = physics.insert_impulse_joint(self.body, load, joint);
        self.welds.push(Weld { joint, hand, grip });
    }

    /// Gives the body the shape of the kinematics' last forward kinematics `data`, its base
    /// at `base`: every collider at `base^-1 T_link offset`, every weld's frame at
    /// `base^-1 T_hand grip`, and the mass properties of `composite` in the body's frame
    /// (centre `R^T (c - o)`, inertia `R^T I R`). Rapier sums the mass properties of a body
    /// whose colliders moved at the start of its next step (a 3 x 3 eigendecomposition per
    /// collider, 11 % of a run when done twice), so they are not summed here: until that
    /// step the body's twist uses the centre kept in `self`.
    pub(crate) fn shape(
        &mut self,
        physics: &mut PhysicsWorld,
        data: &Data,
        base: &Isometry3<f64>,
        composite: &CompositeInertia,
    ) {
        let to_body = base.inverse();
        for part in &self.parts {
            let pose = to_body * link_pose(data, part.link) * part.offset;
            if let Some(c) = physics.colliders.get_mut(part.collider) {
                c.set_position_wrt_parent(to_pose(&pose));
            }
        }
        for weld in &self.welds {
            let frame = to_body * link_pose(data, weld.hand) * weld.grip;
            if let Some(j) = physics.impulse_joints.get_mut(weld.joint, false) {
                j.data.set_local_frame1(to_pose(&frame));
            }
        }
        let r = base.rotation.to_rotation_matrix();
        let centre = r.inverse() * (composite.centre - base.translation.vector);
        let inertia = r.matrix().transpose() * composite.inertia * r.matrix();
        let f = |x: f64| x as Real;
        let mut columns: [Real; 9] = [0.0; 9];
        for (c, x) in columns.iter_mut().zip(inertia.iter()) {
            *c = f(*x);
        }
        let local = Vector::new(f(centre.x), f(centre.y), f(centre.z));
        let principal = MassProperties::with_inertia_matrix(
            local,
            f(composite.mass),
            Matrix::from_cols_array(&columns),
        );
        physics.bodies[self.body].set_additional_mass_properties(principal, false);
        self.centre = Vector3::new(local.x as f64, local.y as f64, local.z as f64);
    }

    /// The body's centre of mass from its origin (the base origin), world axes.
    fn centre_arm(&self, body: &RigidBody) -> Vector3<f64> {
        to_iso(body.position()).rotation * self.centre
    }

    /// Sets the body's twist: `v_origin` the base origin's velocity and `w` the angular
    /// velocity (world); Rapier's linear velocity is the centre of mass's,
    /// `v_origin + w x (c - o)`.
    pub(crate) fn set_twist(
        &self,
        physics: &mut PhysicsWorld,
        v_origin: &Vector3<f64>,
        w: &Vector3<f64>,
    ) {
        let body = &mut physics.bodies[self.body];
        let v = v_origin + w.cross(&self.centre_arm(body));
        let f = |x: f64| x as Real;
        body.set_linvel(Vector::new(f(v.x), f(v.y), f(v.z)), false);
        body.set_angvel(Vector::new(f(w.x), f(w.y), f(w.z)), false);
    }

    /// The base pose and twist (base origin's velocity, angular velocity, world).
    pub(crate) fn twist(
        &self,
        physics: &PhysicsWorld,
    ) -> (Isometry3<f64>, Vector3<f64>, Vector3<f64>) {
        let body = &physics.bodies[self.body];
        let (pose, arm) = (to_iso(body.position()), self.centre_arm(body));
        let (v, w) = (body.linvel(), body.angvel());
        let v = Vector3::new(v.x as f64, v.y as f64, v.z as f64);
        let w = Vector3::new(w.x as f64, w.y as f64, w.z as f64);
        (pose, v - w.cross(&arm), w)
    }
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use nalgebra::DVector;

    use super::*;
    use crate::robot::RobotDescription;
    use crate::sim::{SimConfig, World};

    /// After moving steps Rapier's colliders are where the kinematics puts their links,
    /// each names its kinematics body, and the body has the robot's mass and centre of mass.
    #[test]
    fn the_body_takes_the_shape_of_the_kinematics() {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots/centauro");
        let urdf = dir.join("centauro.urdf");
        let config = SimConfig::for_robot(&RobotDescription::beside(&urdf).unwrap());
        let mut world =
            World::from_posture(&urdf, &dir.join("postures.yaml"), "home", config).unwrap();
        let n = world.joint_names().len();
        let frozen = world.frozen_joints();
        let qdot = DVector::from_fn(n, |k, _| if frozen[k] { 0.0 } else { 0.2 });
        world.send_command(qdot.as_slice()).unwrap();
        for _ in 0..5 {
            world.step().unwrap();
        }
        let robot = world.robot.rigid_robot_mut().unwrap();
        let (model, data) = (&world.momentum.model, &world.momentum.data);
        assert!(robot.parts.len() > 30, "{} colliders", robot.parts.len());
        for part in &robot.parts {
            let c = &world.physics.colliders[part.collider];
            assert_eq!(c.user_data, model.link(part.link).body as u128 + 1);
            let expected = link_pose(data, part.link) * part.offset;
            // Rapier places the collider at `body * pos_wrt_parent` when the next step
            // starts, before its collision detection.
            let body = &world.physics.bodies[robot.body];
            let actual = to_iso(body.position()) * to_iso(c.position_wrt_parent().unwrap());
            let dp = (actual.translation.vector - expected.translation.vector).norm();
            let dr = (actual.rotation.inverse() * expected.rotation).angle();
            assert!(dp < 2e-6 && dr < 2e-6, "{dp} m, {dr} rad");
        }
        let body = &world.physics.bodies[robot.body];
        assert!((body.mass() as f64 - model.total_mass()).abs() < 1e-4 * model.total_mass());
        let com = body.center_of_mass();
        let com = nalgebra::Vector3::new(com.x as f64, com.y as f64, com.z as f64);
        assert!((com - data.com).norm() < 1e-5, "{com} vs {}", data.com);
    }
}
