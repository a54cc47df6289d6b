//! The robot as Rapier multibodies (one, or one per leg and one for the rest, see
//! [`MultibodySplit`]) with free-floating roots, built from rapier3d-urdf's reading of the
//! prepared description, and access to its joint coordinates in the kinematics' order.

use std::collections::HashMap;

use nalgebra::{DVector, Isometry3, Quaternion, Translation3, UnitQuaternion};
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfRobot};

use super::config::{Actuation, MotorGains, MultibodySplit};
use super::description::{Description, JointKind};
use super::error::SimError;
use super::split::{
    InsertedJoint, cut_coordinate, cut_gap, cut_joints, insert_links, place_cut_child,
    root_multibody,
};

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

/// The Rapier joint carrying a joint of the kinematics' order.
#[derive(Debug, Clone, Copy)]
pub(crate) enum SlotJoint {
    /// A multibody joint (its child body's handle).
    Multibody(MultibodyJointHandle),
    /// An impulse joint between two multibodies' roots: a cut of [`MultibodySplit::Legs`].
    Impulse(ImpulseJointHandle),
}

/// Where a joint of the kinematics' order lives in the robot's multibodies.
#[derive(Debug, Clone, Copy)]
pub(crate) struct JointSlot {
    /// The Rapier joint.
    pub joint: SlotJoint,
    /// The joint's child body.
    pub body: RigidBodyHandle,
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

/// The slot of every joint in kinematics order (`None` for frozen joints), from the
/// inserted `joints` with their child bodies `children` and their kinematics indices
/// `kin_index` ([`actuate_joints`]). A cut joint must be revolute.
fn joint_slots(
    description: &Description,
    joints: &[InsertedJoint],
    children: &[RigidBodyHandle],
    kin_index: Vec<Option<usize>>,
) -> Result<Vec<Option<JointSlot>>, SimError> {
    let mut slots = vec![None; description.joints.len()];
    for ((joint, body), k) in joints.iter().zip(children).zip(kin_index) {
        let Some(k) = k else { continue };
        let name = &description.joints[k].name;
        let (axis, coordinate) = match description.joints[k].kind {
            JointKind::Revolute => (JointAxis::AngX, 3),
            JointKind::Prismatic => (JointAxis::LinX, 0),
        };
        let joint = match *joint {
            InsertedJoint::Multibody(handle) => SlotJoint::Multibody(handle.ok_or_else(|| {
                SimError::Robot(format!(
                    "joint `{name}` could not be inserted into the multibody"
                ))
            })?),
            InsertedJoint::Impulse(_) if axis != JointAxis::AngX => {
                return Err(SimError::Robot(format!(
                    "joint `{name}` is prismatic: only revolute joints can join two multibodies"
                )));
            }
            InsertedJoint::Impulse(handle) => SlotJoint::Impulse(handle),
        };
        slots[k] = Some(JointSlot {
            joint,
            body: *body,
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
    /// Per joint in kinematics order: its slot, `None` for frozen joints.
    pub slots: Vec<Option<JointSlot>>,
    /// The root body of every multibody of the robot, the base's first.
    roots: Vec<RigidBodyHandle>,
    /// The cut joints ([`MultibodySplit::Legs`]), each with its kinematics index (`None` for
    /// a frozen one).
    cuts: Vec<(ImpulseJointHandle, Option<usize>)>,
}

/// What [`RobotMultibody::insert`] builds the robot with besides the description.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Insertion<'a> {
    /// The root link's pose.
    pub base: &'a Isometry3<f64>,
    /// The joint positions (kinematics order).
    pub q0: &'a [f64],
    /// The motor gains.
    pub gains: MotorGains,
    /// The friction of the robot's colliders.
    pub wheel_friction: f64,
    /// The foot links (links of the original URDF).
    pub feet: &'a [String],
    /// How the robot is cut into multibodies.
    pub split: MultibodySplit,
}

impl RobotMultibody {
    /// Inserts the prepared robot (motors mode) with its root at `at.base`, its joints at
    /// `at.q0` (kinematics order), every body unable to sleep, self-contacts disabled, every
    /// joint with a motor holding `q0` within its effort limit, cut into multibodies as
    /// `at.split` says.
    pub(crate) fn insert(
        description: &Description,
        at: Insertion<'_>,
        physics: &mut PhysicsWorld,
    ) -> Result<Self, SimError> {
        let options = UrdfLoaderOptions {
            create_colliders_from_collision_shapes: true,
            create_colliders_from_visual_shapes: false,
            apply_imported_mass_props: true,
            enable_joint_collisions: false,
            make_roots_fixed: false,
            shift: to_pose(at.base),
            collider_blueprint: robot_collider(
                ColliderBuilder::default(),
                at.wheel_friction,
                Actuation::Motors,
            ),
            rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
            squeeze_empty_fixed_links: false,
            ..UrdfLoaderOptions::default()
        };
        let mut urdf =
            UrdfRobot::from_robot(&description.robot, options, std::path::Path::new("."));
        let kin_index = actuate_joints(&mut urdf, description, at.q0, at.gains);
        let cut = cut_joints(&urdf, description, at.feet, at.split);
        let link_names: Vec<String> = urdf
            .links
            .iter()
            .map(|l| description.robot.links[l.urdf_link_index].name.clone())
            .collect();
        let child_links: Vec<usize> = urdf.joints.iter().map(|j| j.link2).collect();
        let (links, joints) = insert_links(urdf, &cut, physics);
        let children: Vec<RigidBodyHandle> = child_links.iter().map(|&l| links[l]).collect();
        let bodies: HashMap<String, RigidBodyHandle> = link_names.into_iter().zip(links).collect();
        let root = *bodies.get(&description.root).ok_or_else(|| {
            SimError::Robot(format!("root link `{}` has no body", description.root))
        })?;
        let mut roots = vec![root];
        let mut cuts = Vec::new();
        for ((joint, child), k) in joints.iter().zip(&children).zip(&kin_index) {
            if let InsertedJoint::Impulse(handle) = joint {
                cuts.push((*handle, *k));
                if physics.multibody_joints.rigid_body_link(*child).is_some() {
                    roots.push(*child);
                }
            }
        }
        let slots = joint_slots(description, &joints, &children, kin_index)?;
        let robot = Self {
            root,
            bodies,
            slots,
            roots,
            cuts,
        };
        robot.set_configuration(at.q0, physics)?;
        Ok(robot)
    }

    /// Puts the joints at `q` (kinematics order; frozen entries ignored) and the bodies where
    /// the forward kinematics places them: the base's multibody from its root body's pose,
    /// then every cut joint's child where the joint places it, with its own multibody.
    fn set_configuration(&self, q: &[f64], physics: &mut PhysicsWorld) -> Result<(), SimError> {
        self.pose_multibody(self.root, q, physics)?;
        for &(cut, k) in &self.cuts {
            let child = place_cut_child(physics, cut, k.map_or(0.0, |k| q[k]))?;
            self.pose_multibody(child, q, physics)?;
        }
        Ok(())
    }

    /// Puts the joints of the multibody rooted at `root` (nothing for a body of no
    /// multibody) at `q` and its links where its forward kinematics places them from the
    /// root body's pose.
    fn pose_multibody(
        &self,
        root: RigidBodyHandle,
        q: &[f64],
        physics: &mut PhysicsWorld,
    ) -> Result<(), SimError> {
        let joints = &mut physics.multibody_joints;
        let Some(index) = joints.rigid_body_link(root).map(|l| l.multibody) else {
            return Ok(());
        };
        let missing = || SimError::Robot("a multibody joint is missing".to_string());
        let multibody = joints.get_multibody(index).ok_or_else(missing)?;
        let mut displacement: Vec<Real> = vec![0.0; multibody.ndofs()];
        for (k, slot) in self.slots.iter().enumerate() {
            let Some(slot) = slot else { continue };
            let Some(link) = joints.rigid_body_link(slot.body) else {
                continue;
            };
            if matches!(slot.joint, SlotJoint::Multibody(_)) && link.multibody == index {
                let link = multibody.link(link.id).ok_or_else(missing)?;
                displacement[link.assembly_id()] = q[k] as Real;
            }
        }
        let multibody = joints.get_multibody_mut(index).ok_or_else(missing)?;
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
        free_root_velocity(root_multibody(physics, self.root)?)
    }

    /// The pose of the root link as the multibody holds it (current after a step, while the
    /// root rigid body's may lag until the next forward kinematics writes it back).
    pub(crate) fn root_pose(&self, physics: &PhysicsWorld) -> Option<Pose> {
        Some(
            *root_multibody(physics, self.root)?
                .link(0)?
                .local_to_world(),
        )
    }

    /// Moves every multibody's root back to where its twist takes it. Rapier's free root
    /// joint carries the velocity of the root body's centre of mass, `v_c`, and its
    /// integrator adds `h v_c` to the root *origin*, whose velocity is `v_c - w x r` (`r` the
    /// centre of mass from the origin): a rotating base would carry the whole robot sideways
    /// by `h w x r` per step (0.5 mm in 0.3 s of a torso turn, with no force acting). This
    /// adds `-h w x r` to each root's position after every step `h`.
    pub(crate) fn correct_root_drift(
        &self,
        physics: &mut PhysicsWorld,
        h: f64,
    ) -> Result<(), SimError> {
        let missing = || SimError::Robot("the robot has no multibody".to_string());
        for &root in &self.roots {
            let shift = root_drift(physics, root, h);
            let joints = &mut physics.multibody_joints;
            let index = joints.rigid_body_link(root).ok_or_else(missing)?.multibody;
            let multibody = joints.get_multibody_mut(index).ok_or_else(missing)?;
            shift_root(multibody, &shift);
            multibody.forward_kinematics(&physics.bodies, false);
            multibody.update_rigid_bodies(&mut physics.bodies, false);
        }
        Ok(())
    }

    /// The number of degrees of freedom Rapier simulates for the robot: those of its
    /// multibodies, and 6 for every cut joint's child that is a lone rigid body.
    pub(crate) fn dof_count(&self, physics: &PhysicsWorld) -> usize {
        let multibodies: usize = self
            .roots
            .iter()
            .filter_map(|&root| root_multibody(physics, root))
            .map(Multibody::ndofs)
            .sum();
        multibodies + 6 * (self.cuts.len() + 1 - self.roots.len())
    }

    /// The largest distance between the two frames of a cut joint, m (`None` for a robot
    /// that is one multibody).
    pub(crate) fn joint_gap(&self, physics: &PhysicsWorld) -> Option<f64> {
        self.cuts
            .iter()
            .map(|&(cut, _)| cut_gap(physics, cut))
            .reduce(f64::max)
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
            match slot.joint {
                SlotJoint::Multibody(handle) => {
                    if let Some((multibody, link_id)) = physics.multibody_joints.get(handle)
                        && let Some(link) = multibody.link(link_id)
                    {
                        q[k] = link.joint.coords()[slot.coordinate] as f64;
                        qdot[k] = multibody.joint_velocity(link)[0] as f64;
                    }
                }
                SlotJoint::Impulse(handle) => {
                    if let Some((position, rate)) = cut_coordinate(physics, handle) {
                        q[k] = position;
                        qdot[k] = rate;
                    }
                }
            }
        }
    }
}

/// Sets the motor of the joint of `slot`: towards `target` at `velocity` with `gains`.
pub(crate) fn drive(
    physics: &mut PhysicsWorld,
    slot: &JointSlot,
    target: f64,
    velocity: f64,
    gains: MotorGains,
) {
    let data = match slot.joint {
        SlotJoint::Multibody(handle) => physics
            .multibody_joints
            .get_mut(handle)
            .and_then(|(multibody, link_id)| multibody.link_mut(link_id))
            .map(|link| &mut link.joint.data),
        SlotJoint::Impulse(handle) => physics
            .impulse_joints
            .get_mut(handle, false)
            .map(|joint| &mut joint.data),
    };
    if let Some(data) = data {
        data.set_motor(
            slot.axis,
            target as Real,
            velocity as Real,
            gains.stiffness as Real,
            gains.damping as Real,
        );
    }
}

/// The velocity of the free root of `multibody`: its centre of mass's linear velocity and
/// its angular velocity, world axes (`None` for a fixed root).
fn free_root_velocity(
    multibody: &Multibody,
) -> Option<(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>)> {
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

/// The correction `-h w x r` of [`RobotMultibody::correct_root_drift`] for the multibody
/// rooted at `root` after a step `h` (zero for a multibody without a free root).
fn root_drift(physics: &PhysicsWorld, root: RigidBodyHandle, h: f64) -> nalgebra::Vector3<f64> {
    let Some((_, w)) = root_multibody(physics, root).and_then(free_root_velocity) else {
        return nalgebra::Vector3::zeros();
    };
    let body = &physics.bodies[root];
    let local = body.local_center_of_mass();
    let rotation = to_iso(body.position()).rotation;
    let r = rotation * nalgebra::Vector3::new(local.x as f64, local.y as f64, local.z as f64);
    -w.cross(&r) * h
}
