//! The robot as one Rapier multibody with a free-floating root, built by rapier3d-urdf from
//! the prepared description, and access to its joint coordinates in the kinematics' order.

use std::collections::HashMap;

use nalgebra::{DVector, Isometry3, Quaternion, Translation3, UnitQuaternion};
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfJointHandle, UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};

use super::config::{Actuation, MotorGains};
use super::description::{Description, JointKind};
use super::error::SimError;

/// Collision group of the robot's colliders.
pub(crate) const ROBOT_GROUP: Group = Group::GROUP_1;
/// Collision group of the load.
pub(crate) const LOAD_GROUP: Group = Group::GROUP_2;
/// Collision group of the ground and the props.
pub(crate) const WORLD_GROUP: Group = Group::GROUP_3;

/// The contact hooks of the robot's colliders: in kinematic mode their contacts get the
/// prescribed joint motion (`sim::contact_motion`).
fn contact_hooks(actuation: Actuation) -> ActiveHooks {
    match actuation {
        Actuation::Kinematic => ActiveHooks::MODIFY_SOLVER_CONTACTS,
        Actuation::Motors => ActiveHooks::empty(),
    }
}

/// `builder` made a collider of the robot: massless (the links' URDF inertias carry the
/// mass), with the friction `friction`, colliding with the ground and the props only, with
/// the contact hooks of the actuation mode.
pub(crate) fn robot_collider(
    builder: ColliderBuilder,
    friction: f64,
    actuation: Actuation,
) -> ColliderBuilder {
    builder
        .density(0.0)
        .friction(friction as Real)
        .collision_groups(InteractionGroups::new(
            ROBOT_GROUP,
            WORLD_GROUP,
            InteractionTestMode::And,
        ))
        .active_hooks(contact_hooks(actuation))
}

/// Converts a nalgebra pose to Rapier's f32 pose.
pub(crate) fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x as Real, t.y as Real, t.z as Real),
        Rotation::from_xyzw(q.i as Real, q.j as Real, q.k as Real, q.w as Real).normalize(),
    )
}

/// Converts Rapier's f32 pose to a nalgebra f64 pose.
pub(crate) fn to_iso(pose: &Pose) -> Isometry3<f64> {
    let t = pose.translation;
    let q = pose.rotation;
    Isometry3::from_parts(
        Translation3::new(t.x as f64, t.y as f64, t.z as f64),
        UnitQuaternion::from_quaternion(Quaternion::new(
            q.w as f64, q.x as f64, q.y as f64, q.z as f64,
        )),
    )
}

/// Where a joint of the kinematics' order lives in the multibody.
#[derive(Debug, Clone, Copy)]
pub(crate) struct JointSlot {
    /// The multibody joint (its child body's handle).
    pub handle: MultibodyJointHandle,
    /// Index of the coordinate in the joint's 6-vector (`AngX` = 3 or `LinX` = 0).
    pub coordinate: usize,
    /// The Rapier axis.
    pub axis: JointAxis,
}

/// Moves the free root of `multibody` by `shift` (world axes) in its coordinates; the
/// links follow at the next forward kinematics.
fn shift_root(multibody: &mut Multibody, shift: &nalgebra::Vector3<f64>) {
    if shift.iter().all(|s| *s == 0.0) || multibody.ndofs() < 6 {
        return;
    }
    let mut displacement: Vec<Real> = vec![0.0; multibody.ndofs()];
    for a in 0..3 {
        displacement[a] = shift[a] as Real;
    }
    multibody.apply_displacements(&displacement);
}

/// Makes the unfrozen actuated joints of the loaded `urdf` motor-driven joints of the
/// multibody, each motor holding `q0` within the joint's effort limit. Returns, per joint of
/// `urdf.joints`, the kinematics index of the joint (`None` for fixed and frozen joints).
fn actuate_joints(
    urdf: &mut UrdfRobot,
    description: &Description,
    q0: &[f64],
    gains: MotorGains,
) -> Vec<Option<usize>> {
    let index: HashMap<&str, usize> = description
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| (j.name.as_str(), k))
        .collect();
    let mut kin_index = Vec::with_capacity(urdf.joints.len());
    for joint in &mut urdf.joints {
        let name = &description.robot.joints[joint.urdf_joint_index].name;
        // Frozen joints are fixed joints of the prepared robot: no coordinate, no motor.
        let k = index
            .get(name.as_str())
            .copied()
            .filter(|&k| !description.joints[k].frozen);
        if let Some(k) = k {
            let info = &description.joints[k];
            let axis = match info.kind {
                JointKind::Revolute => JointAxis::AngX,
                JointKind::Prismatic => JointAxis::LinX,
            };
            let data = &mut joint.joint;
            data.set_motor(
                axis,
                q0[k] as Real,
                0.0,
                gains.stiffness as Real,
                gains.damping as Real,
            );
            data.set_motor_max_force(axis, info.effort as Real);
        }
        kin_index.push(k);
    }
    kin_index
}

/// The multibody slot of every joint in kinematics order (`None` for frozen joints), from
/// the inserted `joints` with their kinematics indices `kin_index` ([`actuate_joints`]).
fn joint_slots(
    description: &Description,
    joints: &[UrdfJointHandle<Option<MultibodyJointHandle>>],
    kin_index: Vec<Option<usize>>,
) -> Result<Vec<Option<JointSlot>>, SimError> {
    let mut slots = vec![None; description.joints.len()];
    for (joint, k) in joints.iter().zip(kin_index) {
        let Some(k) = k else { continue };
        let handle = joint.joint.ok_or_else(|| {
            SimError::Robot(format!(
                "joint `{}` could not be inserted into the multibody",
                description.joints[k].name
            ))
        })?;
        let (axis, coordinate) = match description.joints[k].kind {
            JointKind::Revolute => (JointAxis::AngX, 3),
            JointKind::Prismatic => (JointAxis::LinX, 0),
        };
        slots[k] = Some(JointSlot {
            handle,
            coordinate,
            axis,
        });
    }
    Ok(slots)
}

/// The inserted robot.
#[derive(Debug, Clone)]
pub(crate) struct RobotMultibody {
    /// The root body (the base link).
    pub root: RigidBodyHandle,
    /// Body of every link of the prepared description.
    pub bodies: HashMap<String, RigidBodyHandle>,
    /// Per joint in kinematics order: its multibody slot, `None` for frozen joints.
    pub slots: Vec<Option<JointSlot>>,
}

impl RobotMultibody {
    /// Inserts the prepared robot (motors mode) with its root at `base`, its joints at `q0`
    /// (kinematics order), every body unable to sleep, self-contacts disabled, every joint
    /// with a motor holding `q0` within its effort limit.
    pub(crate) fn insert(
        description: &Description,
        base: &Isometry3<f64>,
        q0: &[f64],
        gains: MotorGains,
        wheel_friction: f64,
        physics: &mut PhysicsWorld,
    ) -> Result<Self, SimError> {
        let options = UrdfLoaderOptions {
            create_colliders_from_collision_shapes: true,
            create_colliders_from_visual_shapes: false,
            apply_imported_mass_props: true,
            enable_joint_collisions: false,
            make_roots_fixed: false,
            shift: to_pose(base),
            collider_blueprint: robot_collider(
                ColliderBuilder::default(),
                wheel_friction,
                Actuation::Motors,
            ),
            rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
            squeeze_empty_fixed_links: false,
            ..UrdfLoaderOptions::default()
        };
        let mut urdf =
            UrdfRobot::from_robot(&description.robot, options, std::path::Path::new("."));
        let kin_index = actuate_joints(&mut urdf, description, q0, gains);
        let link_names: Vec<String> = urdf
            .links
            .iter()
            .map(|l| description.robot.links[l.urdf_link_index].name.clone())
            .collect();
        let handles = urdf.insert_using_multibody_joints(
            &mut physics.bodies,
            &mut physics.colliders,
            &mut physics.multibody_joints,
            UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
        );
        let bodies: HashMap<String, RigidBodyHandle> = link_names
            .into_iter()
            .zip(handles.links.iter().map(|l| l.body))
            .collect();
        let root = *bodies.get(&description.root).ok_or_else(|| {
            SimError::Robot(format!("root link `{}` has no body", description.root))
        })?;
        let slots = joint_slots(description, &handles.joints, kin_index)?;
        let robot = Self {
            root,
            bodies,
            slots,
        };
        robot.set_configuration(q0, physics)?;
        Ok(robot)
    }

    /// Puts the joints at `q` (kinematics order; frozen entries ignored) and the bodies where
    /// the multibody's forward kinematics places them, the root at its body's pose.
    fn set_configuration(&self, q: &[f64], physics: &mut PhysicsWorld) -> Result<(), SimError> {
        let Some(first) = self.slots.iter().flatten().next() else {
            return Ok(());
        };
        let missing = || SimError::Robot("a multibody joint is missing".to_string());
        let ndofs = physics
            .multibody_joints
            .get(first.handle)
            .ok_or_else(missing)?
            .0
            .ndofs();
        let mut displacement: Vec<Real> = vec![0.0; ndofs];
        for (k, slot) in self.slots.iter().enumerate() {
            let Some(slot) = slot else { continue };
            let (multibody, link_id) = physics
                .multibody_joints
                .get(slot.handle)
                .ok_or_else(missing)?;
            let link = multibody.link(link_id).ok_or_else(missing)?;
            displacement[link.assembly_id()] = q[k] as Real;
        }
        let (multibody, _) = physics
            .multibody_joints
            .get_mut(first.handle)
            .ok_or_else(missing)?;
        multibody.apply_displacements(&displacement);
        multibody.forward_kinematics(&physics.bodies, true);
        multibody.update_rigid_bodies(&mut physics.bodies, true);
        Ok(())
    }

    /// The generalized velocity of the free root: the linear velocity of the root body's
    /// centre of mass and its angular velocity, world axes. This is the multibody's own
    /// state: the rigid bodies' velocities are refreshed from it only at the start of the
    /// next step, so after a step they lag one step behind.
    pub(crate) fn root_velocity(
        &self,
        physics: &PhysicsWorld,
    ) -> Option<(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>)> {
        let multibody = self.multibody(physics)?;
        let v = multibody.generalized_velocity();
        if v.len() < 6 {
            return None;
        }
        let f = |a: usize| v[a] as f64;
        Some((
            nalgebra::Vector3::new(f(0), f(1), f(2)),
            nalgebra::Vector3::new(f(3), f(4), f(5)),
        ))
    }

    /// The pose of the root link as the multibody holds it (current after a step, while the
    /// root rigid body's may lag until the next forward kinematics writes it back).
    pub(crate) fn root_pose(&self, physics: &PhysicsWorld) -> Option<Pose> {
        Some(*self.multibody(physics)?.link(0)?.local_to_world())
    }

    /// Moves the root back to where its twist takes it. Rapier's free root joint carries the
    /// velocity of the root body's centre of mass, `v_c`, and its integrator adds `h v_c` to
    /// the root *origin*, whose velocity is `v_c - w x r` (`r` the centre of mass from the
    /// origin): a rotating base would carry the whole robot sideways by `h w x r` per step
    /// (0.5 mm in 0.3 s of a torso turn, with no force acting). This adds `-h w x r` to the
    /// root's position after every step `h`.
    pub(crate) fn correct_root_drift(
        &self,
        physics: &mut PhysicsWorld,
        h: f64,
    ) -> Result<(), SimError> {
        let shift = self.root_drift(physics, h);
        let multibody = self.multibody_mut(&mut physics.multibody_joints)?;
        shift_root(multibody, &shift);
        multibody.forward_kinematics(&physics.bodies, false);
        multibody.update_rigid_bodies(&mut physics.bodies, false);
        Ok(())
    }

    /// The correction `-h w x r` of [`Self::correct_root_drift`] after a step `h` (zero for a
    /// robot without a free root).
    pub(crate) fn root_drift(&self, physics: &PhysicsWorld, h: f64) -> nalgebra::Vector3<f64> {
        let Some((_, w)) = self.root_velocity(physics) else {
            return nalgebra::Vector3::zeros();
        };
        let root = &physics.bodies[self.root];
        let local = root.local_center_of_mass();
        let rotation = to_iso(root.position()).rotation;
        let r = rotation * nalgebra::Vector3::new(local.x as f64, local.y as f64, local.z as f64);
        -w.cross(&r) * h
    }

    /// The multibody, for writing.
    fn multibody_mut<'a>(
        &self,
        joints: &'a mut MultibodyJointSet,
    ) -> Result<&'a mut Multibody, SimError> {
        let missing = || SimError::Robot("the robot has no multibody joint".to_string());
        let first = self.slots.iter().flatten().next().ok_or_else(missing)?;
        joints
            .get_mut(first.handle)
            .map(|(multibody, _)| multibody)
            .ok_or_else(missing)
    }

    /// The multibody (read-only).
    pub(crate) fn multibody<'a>(&self, physics: &'a PhysicsWorld) -> Option<&'a Multibody> {
        let first = self.slots.iter().flatten().next()?;
        physics.multibody_joints.get(first.handle).map(|(mb, _)| mb)
    }

    /// Joint positions and velocities of the unfrozen joints (frozen entries left as given).
    pub(crate) fn read_joints(
        &self,
        physics: &PhysicsWorld,
        q: &mut DVector<f64>,
        qdot: &mut DVector<f64>,
    ) {
        for (k, slot) in self.slots.iter().enumerate() {
            let Some(slot) = slot else { continue };
            if let Some((multibody, link_id)) = physics.multibody_joints.get(slot.handle)
                && let Some(link) = multibody.link(link_id)
            {
                q[k] = link.joint.coords()[slot.coordinate] as f64;
                qdot[k] = multibody.joint_velocity(link)[0] as f64;
            }
        }
    }
}
