//! Turning the joint-velocity command into joint motion: exact kinematic joints, or joint
//! motors that track the integrated command.

use nalgebra::DVector;
use rapier3d::prelude::*;

use super::config::MotorGains;
use super::description::ActuatedJoint;
use super::robot::{RobotMultibody, drive};

/// The velocity a kinematic joint can follow for a whole control period `period` without
/// leaving its range: `clamp(qdot_cmd, (lower - q) / T, (upper - q) / T)` (an already
/// violated bound only allows motion back inside).
pub(crate) fn limited_velocity(joint: &ActuatedJoint, q: f64, qdot: f64, period: f64) -> f64 {
    let low = ((joint.lower - q) / period).min(0.0);
    let high = ((joint.upper - q) / period).max(0.0);
    qdot.clamp(low, high)
}

/// Advances the motor references by one physics step `h`: `q_ref <- clamp(q_ref + h qdot,
/// lower, upper)`, feed-forward velocity `qdot` (zero where the reference is clamped), and
/// writes them into the joint motors.
pub(crate) fn advance_motor_targets(
    robot: &RobotMultibody,
    physics: &mut PhysicsWorld,
    joints: &[ActuatedJoint],
    reference: &mut DVector<f64>,
    qdot: &DVector<f64>,
    h: f64,
    gains: MotorGains,
) {
    for (k, slot) in robot.slots.iter().enumerate() {
        let Some(slot) = slot else { continue };
        let joint = &joints[k];
        let unclamped = reference[k] + h * qdot[k];
        reference[k] = unclamped.clamp(joint.lower, joint.upper);
        let velocity = if reference[k] == unclamped {
            qdot[k]
        } else {
            0.0
        };
        drive(physics, slot, reference[k], velocity, gains);
    }
}
