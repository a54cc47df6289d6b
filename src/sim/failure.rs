//! PhysicsFailure detection after every physics step: non-finite state, a fallen base, a joint
//! beyond its limit.

use nalgebra::{DVector, Isometry3, Vector3};

use super::config::FallLimits;
use super::description::ActuatedJoint;
use super::error::PhysicsFailure;

/// Angle between the base z axis and the world z axis, degrees.
pub(crate) fn tilt_deg(base: &Isometry3<f64>) -> f64 {
    let z = base.rotation * Vector3::z();
    z.z.clamp(-1.0, 1.0).acos().to_degrees()
}

/// Everything the checks look at.
pub(crate) struct CheckedState<'a> {
    /// Physics step index.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
    /// Base pose.
    pub base: &'a Isometry3<f64>,
    /// Whether the base's linear and angular velocities are finite.
    pub twist_finite: bool,
    /// Joint positions (kinematics order).
    pub q: &'a DVector<f64>,
    /// Joint velocities.
    pub qdot: &'a DVector<f64>,
}

/// The first failure found in `snapshot`, checked in the order: non-finite values, fall,
/// joint limits (frozen joints are not checked: they do not move).
pub(crate) fn check(
    snapshot: &CheckedState<'_>,
    joints: &[ActuatedJoint],
    initial_height: f64,
    limits: &FallLimits,
    tolerance: f64,
) -> Option<PhysicsFailure> {
    let CheckedState {
        step,
        time,
        base,
        twist_finite,
        q,
        qdot,
    } = *snapshot;
    let pose_finite = base.translation.vector.iter().all(|x| x.is_finite())
        && base.rotation.coords.iter().all(|x| x.is_finite());
    if !pose_finite || !twist_finite {
        return Some(PhysicsFailure::NonFinite {
            step,
            time,
            what: "base pose or twist".to_string(),
        });
    }
    for (k, joint) in joints.iter().enumerate() {
        if !q[k].is_finite() || !qdot[k].is_finite() {
            return Some(PhysicsFailure::NonFinite {
                step,
                time,
                what: format!("joint {} state", joint.name),
            });
        }
    }
    let height = base.translation.vector.z;
    let tilt = tilt_deg(base);
    if height < initial_height - limits.max_height_drop
        || height > initial_height + limits.max_height_rise
        || tilt > limits.max_tilt_deg
    {
        return Some(PhysicsFailure::Fall {
            step,
            time,
            height,
            initial_height,
            tilt_deg: tilt,
        });
    }
    for (k, joint) in joints.iter().enumerate() {
        if joint.frozen {
            continue;
        }
        if q[k] < joint.lower - tolerance || q[k] > joint.upper + tolerance {
            return Some(PhysicsFailure::JointLimit {
                step,
                time,
                joint: joint.name.clone(),
                q: q[k],
                lower: joint.lower,
                upper: joint.upper,
            });
        }
    }
    None
}
