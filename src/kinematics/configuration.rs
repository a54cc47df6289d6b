//! Configurations (base pose + joint vector) and their integration along a velocity.
//!
//! Coordinates (method.md section 1): base position (3), base orientation (unit quaternion),
//! then the n joint positions in the model's coordinate order. Velocities have
//! `model.nv()` entries: for a floating base the base linear velocity (world frame, of the
//! base origin) and angular velocity (world frame) first, then the joint rates.

use nalgebra::{DVector, UnitQuaternion, Vector3};

use super::error::KinematicsError;
use super::model::{BaseKind, Model};

/// A configuration of the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Configuration {
    /// Position of the root link's origin in the world.
    pub base_position: Vector3<f64>,
    /// Orientation of the root link in the world.
    pub base_orientation: UnitQuaternion<f64>,
    /// Joint positions in the model's coordinate order (length `model.n_joints()`).
    pub joints: DVector<f64>,
}

impl Configuration {
    /// The neutral configuration: base at the world origin, unrotated, every joint at 0.
    pub fn neutral(model: &Model) -> Configuration {
        Configuration {
            base_position: Vector3::zeros(),
            base_orientation: UnitQuaternion::identity(),
            joints: DVector::zeros(model.n_joints()),
        }
    }

    /// Checks that the joint vector has the model's length and that every number is finite.
    pub fn check(&self, model: &Model) -> Result<(), KinematicsError> {
        let bad = |message: String| KinematicsError::BadConfiguration {
            robot: model.name().to_string(),
            message,
        };
        if self.joints.len() != model.n_joints() {
            return Err(bad(format!(
                "the configuration has {} joint values, the model {} actuated joints",
                self.joints.len(),
                model.n_joints()
            )));
        }
        if let Some(i) = self.joints.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!(
                "joint `{}` has the value {}, which is not finite",
                model.joints()[i].name,
                self.joints[i]
            )));
        }
        let q = self.base_orientation.quaternion();
        if !self.base_position.iter().all(|v| v.is_finite())
            || !q.coords.iter().all(|v| v.is_finite())
        {
            return Err(bad("the base pose is not finite".to_string()));
        }
        Ok(())
    }
}

/// Integrates a velocity `v` (length `model.nv()`) over `dt` from `q`:
/// `p <- p + v_lin dt`, `R <- exp(omega dt) R` (world-frame angular velocity),
/// `q_j <- q_j + qdot_j dt`. With a fixed base the base pose is unchanged.
pub fn integrate(model: &Model, q: &Configuration, v: &DVector<f64>, dt: f64) -> Configuration {
    let mut out = q.clone();
    let nb = model.base_dofs();
    if model.base() == BaseKind::Floating {
        out.base_position += Vector3::new(v[0], v[1], v[2]) * dt;
        let omega = Vector3::new(v[3], v[4], v[5]) * dt;
        out.base_orientation = UnitQuaternion::from_scaled_axis(omega) * q.base_orientation;
    }
    for i in 0..model.n_joints() {
        out.joints[i] += v[nb + i] * dt;
    }
    out
}
