//! What the controller may know about the simulated robot.

use nalgebra::{DVector, Isometry3, Vector3};

use crate::sides::Sides;

/// The state the simulator reports after a step, in world coordinates (z up) and SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotState {
    /// Simulated time, s.
    pub time: f64,
    /// Pose of the base (root) link frame.
    pub base_pose: Isometry3<f64>,
    /// Linear velocity of the base link origin, world axes.
    pub base_linear_velocity: Vector3<f64>,
    /// Angular velocity of the base, world axes.
    pub base_angular_velocity: Vector3<f64>,
    /// Joint positions in the kinematics' coordinate order (frozen joints at their value).
    pub q: DVector<f64>,
    /// Joint velocities in the same order (zero for frozen joints).
    pub qdot: DVector<f64>,
    /// Poses of the hand link frames (`None` for a robot without hands).
    pub hands: Option<Sides<Isometry3<f64>>>,
    /// Pose of the load's centre, axes along its edges (`None` without a load).
    pub load_pose: Option<Isometry3<f64>>,
    /// Contact force of the ground on each foot (config order), world axes, N: the normal
    /// impulses of the last physics step divided by its length.
    pub foot_forces: Vec<Vector3<f64>>,
    /// Whether each foot had an active contact with the ground in the last physics step.
    pub feet_in_contact: Vec<bool>,
}

impl RobotState {
    /// The configuration in the kinematics' coordinates: base pose, then the joints.
    pub fn configuration(&self) -> crate::kinematics::Configuration {
        crate::kinematics::Configuration {
            base_position: self.base_pose.translation.vector,
            base_orientation: self.base_pose.rotation,
            joints: self.q.clone(),
        }
    }

    /// The generalized velocity in the kinematics' layout (length 6 + n): base origin
    /// linear velocity, base angular velocity (world axes), then the joint rates.
    pub fn generalized_velocity(&self) -> DVector<f64> {
        let n = self.qdot.len();
        let mut nu = DVector::zeros(6 + n);
        nu.fixed_rows_mut::<3>(0)
            .copy_from(&self.base_linear_velocity);
        nu.fixed_rows_mut::<3>(3)
            .copy_from(&self.base_angular_velocity);
        nu.rows_mut(6, n).copy_from(&self.qdot);
        nu
    }
}
