//! The simulated world: the [`World`] struct, its state readout and accessors; the
//! controller interface is `read_state` here, `send_command` / `step` in `sim/stepping.rs`.
//! Building a world is in `sim/building.rs`, the kinematic mode's momentum model in
//! `sim/momentum.rs`.

use nalgebra::{DVector, Isometry3, Vector3, Vector6};
use rapier3d::prelude::*;

use crate::sides::Sides;

use super::config::{Actuation, SimConfig};
use super::description::Description;
use super::error::PhysicsFailure;
use super::error::SimError;
use super::momentum::MomentumModel;
use super::rigid_robot::RigidRobot;
use super::robot::{RobotMultibody, to_iso};
use super::state::RobotState;

/// A foot: the body carrying the wheel and the wheel's ball collider.
#[derive(Debug, Clone, Copy)]
pub(super) struct Foot {
    /// The wheel's ball collider.
    pub(super) collider: ColliderHandle,
}

/// The robot as Rapier holds it.
pub(super) enum RobotBody {
    /// Motors mode: one multibody of the robot's links and joints.
    Articulated(RobotMultibody),
    /// Kinematic mode: one rigid body of the current shape (`sim::rigid_robot`).
    Rigid(RigidRobot),
}

impl RobotBody {
    /// The robot's multibody (motors mode).
    pub(super) fn multibody(&self) -> Result<&RobotMultibody, SimError> {
        match self {
            RobotBody::Articulated(robot) => Ok(robot),
            RobotBody::Rigid(_) => Err(SimError::Robot(
                "the robot is one rigid body in kinematic mode, not a multibody".to_string(),
            )),
        }
    }

    /// The robot's rigid body (kinematic mode), for writing.
    pub(super) fn rigid_robot_mut(&mut self) -> Result<&mut RigidRobot, SimError> {
        match self {
            RobotBody::Rigid(robot) => Ok(robot),
            RobotBody::Articulated(_) => Err(SimError::Robot(
                "the robot is a multibody in motors mode, not one rigid body".to_string(),
            )),
        }
    }
}

/// The Rapier world holding the robot, the ground, the optional load and the props.
///
/// The controller talks to it only through [`World::read_state`], [`World::send_command`]
/// and [`World::step`]; joint vectors follow the kinematics' coordinate order (actuated URDF
/// joints in depth-first order from the root, children in file order), see
/// [`World::joint_names`].
pub struct World {
    /// The settings it was built with.
    pub(super) config: SimConfig,
    /// Rapier's bodies, colliders, joints and pipeline.
    pub(super) physics: PhysicsWorld,
    /// The robot as the simulator uses it.
    pub(super) description: Description,
    /// The robot's bodies.
    pub(super) robot: RobotBody,
    /// The feet, in the order of `links.feet`.
    pub(super) feet: Vec<Foot>,
    /// The ground's collider, if there is a ground.
    pub(super) ground: Option<ColliderHandle>,
    /// Kinematic mode: the model that gives the base the reaction of the joint motion.
    pub(super) momentum: MomentumModel,
    /// The hand links, if the robot has hands.
    pub(super) hands: Option<Sides<String>>,
    /// The load's body, if there is a load.
    pub(super) load: Option<RigidBodyHandle>,
    /// The radius of the feet's balls, m.
    pub(super) wheel_radius: f64,
    /// The initial joint positions (kinematics order).
    pub(super) q0: DVector<f64>,
    /// The joint-velocity command (kinematics order, zero for frozen joints).
    pub(super) command: DVector<f64>,
    /// Motor mode: the integrated command the motors track.
    pub(super) motor_reference: DVector<f64>,
    /// Kinematic mode: the prescribed joint positions and rates (kinematics order).
    pub(super) prescribed: (DVector<f64>, DVector<f64>),
    /// Kinematic mode: the momentum the robot carries, `[p; L_O]` (angular part about the
    /// world origin), once the first step has read it from the state.
    pub(super) carried: Option<Vector6<f64>>,
    /// The base height at the start, m.
    pub(super) initial_height: f64,
    /// Physics steps simulated so far.
    pub(super) physics_steps: u64,
    /// The failure that stopped the run, if any.
    pub(super) failure: Option<PhysicsFailure>,
    /// The largest and the sum of [`World::joint_gap`] after every physics step, and the
    /// number of steps (`None` without cut joints or before the first step).
    pub(super) joint_gaps: Option<(f64, f64, u64)>,
}

impl World {
    /// The configuration the world was built with.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Names of the actuated joints in the kinematics' coordinate order: the order of every
    /// joint vector of this interface.
    pub fn joint_names(&self) -> Vec<&str> {
        self.description
            .joints
            .iter()
            .map(|j| j.name.as_str())
            .collect()
    }

    /// Per joint (kinematics order), whether it is frozen: held at its initial value, its
    /// command ignored. Wheel joints are always frozen.
    pub fn frozen_joints(&self) -> Vec<bool> {
        self.description.joints.iter().map(|j| j.frozen).collect()
    }

    /// Per joint (kinematics order), its URDF position range `(lower, upper)` (infinite for
    /// continuous joints).
    pub fn joint_limits(&self) -> Vec<(f64, f64)> {
        self.description
            .joints
            .iter()
            .map(|j| (j.lower, j.upper))
            .collect()
    }

    /// The initial joint positions.
    pub fn initial_q(&self) -> &DVector<f64> {
        &self.q0
    }

    /// The initial base height (wheels just touching the ground), m.
    pub fn initial_base_height(&self) -> f64 {
        self.initial_height
    }

    /// The wheel radius used for the foot contacts, m.
    pub fn wheel_radius(&self) -> f64 {
        self.wheel_radius
    }

    /// Number of physics steps simulated so far.
    pub fn physics_steps(&self) -> u64 {
        self.physics_steps
    }

    /// Simulated time, s (`physics_steps * physics_step`).
    pub fn time(&self) -> f64 {
        self.physics_steps as f64 * self.config.physics_step
    }

    /// The failure that stopped the run, if any.
    pub fn failure(&self) -> Option<&PhysicsFailure> {
        self.failure.as_ref()
    }

    /// Number of Rapier rigid bodies of the robot: one in kinematic mode, one per link
    /// (after merging fixed links) in motors mode.
    pub fn robot_body_count(&self) -> usize {
        match &self.robot {
            RobotBody::Articulated(robot) => robot.bodies.len(),
            RobotBody::Rigid(_) => 1,
        }
    }

    /// Number of degrees of freedom Rapier simulates for the robot: 6 in kinematic mode, the
    /// free root's 6 plus the unfrozen joints in motors mode, and 6 more for every leg of
    /// [`super::MultibodySplit::Legs`] (its own free root, held to the base by the hip's
    /// impulse joint instead of the hip's one DoF).
    pub fn robot_dof_count(&self) -> usize {
        match &self.robot {
            RobotBody::Articulated(robot) => robot.dof_count(&self.physics),
            RobotBody::Rigid(_) => 6,
        }
    }

    /// The largest distance between the two frames of a joint that joins two of the
    /// robot's multibodies (the hips of [`super::MultibodySplit::Legs`]), m, now: `None`
    /// when the robot is one multibody or one rigid body, whose joints have no gap.
    pub fn joint_gap(&self) -> Option<f64> {
        match &self.robot {
            RobotBody::Articulated(robot) => robot.joint_gap(&self.physics),
            RobotBody::Rigid(_) => None,
        }
    }

    /// The largest and the mean of [`World::joint_gap`] over the physics steps so far, m
    /// (`None` as for [`World::joint_gap`], or before the first step).
    pub fn joint_gap_stats(&self) -> Option<(f64, f64)> {
        let (max, sum, steps) = self.joint_gaps?;
        Some((max, sum / steps.max(1) as f64))
    }

    /// World pose of the frame of any link of the original URDF (merged links included), or
    /// `None` for an unknown link: in kinematic mode the kinematics' at the current state.
    pub fn link_pose(&self, link: &str) -> Option<Isometry3<f64>> {
        match &self.robot {
            RobotBody::Articulated(robot) => {
                let (body, offset) = self.description.link_frames.get(link)?;
                let handle = robot.bodies.get(body)?;
                Some(to_iso(self.physics.bodies.get(*handle)?.position()) * offset)
            }
            RobotBody::Rigid(_) => {
                let m = &self.momentum;
                let id = m.model.link_id(link).ok()?;
                Some(*crate::kinematics::link_pose(&m.data, id))
            }
        }
    }

    /// The robot's root body: the base link's.
    pub(super) fn root_body(&self) -> RigidBodyHandle {
        match &self.robot {
            RobotBody::Articulated(robot) => robot.root,
            RobotBody::Rigid(robot) => robot.body,
        }
    }

    /// The joint positions and velocities (kinematics order): the prescribed ones in
    /// kinematic mode, the multibody's otherwise.
    pub(super) fn joint_state(&self) -> (DVector<f64>, DVector<f64>) {
        if self.config.actuation == Actuation::Kinematic {
            return self.prescribed.clone();
        }
        let mut q = self.q0.clone();
        let mut qdot = DVector::zeros(q.len());
        if let RobotBody::Articulated(robot) = &self.robot {
            robot.read_joints(&self.physics, &mut q, &mut qdot);
        }
        (q, qdot)
    }

    /// The base pose and twist (base link origin's linear velocity, angular velocity, world
    /// axes): the robot body's in kinematic mode; in motors mode from the multibody's root
    /// link and generalized velocity (current after a step, unlike the rigid body's), the
    /// velocity moved from the root's centre of mass to its origin.
    pub(super) fn base_twist(&self) -> (Isometry3<f64>, Vector3<f64>, Vector3<f64>) {
        let robot = match &self.robot {
            RobotBody::Articulated(robot) => robot,
            RobotBody::Rigid(robot) => return robot.twist(&self.physics),
        };
        let root = &self.physics.bodies[robot.root];
        let base_pose = to_iso(&robot.root_pose(&self.physics).unwrap_or(*root.position()));
        let (v_com, w) = robot.root_velocity(&self.physics).unwrap_or_else(|| {
            let (v, w) = (root.linvel(), root.angvel());
            (
                Vector3::new(v.x as f64, v.y as f64, v.z as f64),
                Vector3::new(w.x as f64, w.y as f64, w.z as f64),
            )
        });
        let r = base_pose.rotation * self.root_centre_of_mass();
        (base_pose, v_com - w.cross(&r), w)
    }

    /// The root body's centre of mass in its own frame.
    pub(super) fn root_centre_of_mass(&self) -> Vector3<f64> {
        let local = self.physics.bodies[self.root_body()].local_center_of_mass();
        Vector3::new(local.x as f64, local.y as f64, local.z as f64)
    }

    /// The current state: base pose and twist (the linear velocity is that of the base link
    /// origin), joint positions and velocities, hand and load poses, foot contact forces.
    pub fn read_state(&self) -> RobotState {
        let (base_pose, v, w) = self.base_twist();
        let (q, qdot) = self.joint_state();
        let h = self.config.physics_step;
        let mut foot_forces = Vec::with_capacity(self.feet.len());
        let mut feet_in_contact = Vec::with_capacity(self.feet.len());
        for foot in &self.feet {
            let pair = self.ground.and_then(|ground| {
                self.physics
                    .narrow_phase
                    .contact_pair(foot.collider, ground)
            });
            let (force, contact) = match pair {
                Some(pair) => {
                    // `total_impulse` is the normal impulse along the manifold normal, which
                    // points out of the pair's first collider: the ground pushes the foot
                    // the other way.
                    let impulse = pair.total_impulse();
                    let sign = if pair.collider1 == foot.collider {
                        -1.0
                    } else {
                        1.0
                    };
                    let f = Vector3::new(impulse.x as f64, impulse.y as f64, impulse.z as f64)
                        * (sign / h);
                    (f, pair.has_any_active_contact())
                }
                None => (Vector3::zeros(), false),
            };
            foot_forces.push(force);
            feet_in_contact.push(contact);
        }
        RobotState {
            time: self.time(),
            base_pose,
            base_linear_velocity: v,
            base_angular_velocity: w,
            q,
            qdot,
            hands: self.hands.as_ref().and_then(|h| {
                Some(Sides::new(
                    self.link_pose(&h.right)?,
                    self.link_pose(&h.left)?,
                ))
            }),
            load_pose: self.load.map(|h| to_iso(self.physics.bodies[h].position())),
            foot_forces,
            feet_in_contact,
        }
    }
}
