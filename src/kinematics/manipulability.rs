//! Manipulability Jacobians (method.md section 3.4) of the ellipsoids of
//! [`crate::ellipsoid`].
//!
//! Ellipsoids use the position rows (0..3) of point Jacobians and a set of columns (the
//! actuated columns, or a joint group: see [`RobotDescription::joint_group_columns`](crate::robot::RobotDescription::joint_group_columns)).
//! Manipulability Jacobians keep every one of the `model.nv()` columns: column k is the
//! Mandel vector `[m11, m22, m33, s m12, s m23, s m13]` (s = sqrt 2) of `dM/dq_k`.

use nalgebra::{Matrix3, Matrix6xX};

use super::error::KinematicsError;
use super::kinematics_derivatives::column_derivative;
use super::model::{LinkId, Model};
use crate::ellipsoid::{self, grasped_velocity, position_column};
use crate::spd::{mandel3 as mandel, unmandel3 as unmandel};

fn resize(model: &Model, out: &mut Matrix6xX<f64>) {
    if out.ncols() != model.nv() {
        *out = Matrix6xX::zeros(model.nv());
    }
}

/// Manipulability Jacobian of the velocity ellipsoid
/// ([`ellipsoid::velocity_manipulability`]) of one point on `link` (`jacobian` its point
/// Jacobian at the current configuration), into `out` (6 x `model.nv()`): column k is the Mandel vector of
/// `dM/dq_k = (dJ/dq_k) J^T + J (dJ/dq_k)^T`, J restricted to `columns` (position rows).
pub fn manipulability_jacobian(
    model: &Model,
    link: LinkId,
    jacobian: &Matrix6xX<f64>,
    columns: &[usize],
    out: &mut Matrix6xX<f64>,
) {
    resize(model, out);
    let body = model.link(link).body;
    for k in 0..model.nv() {
        let mut a = Matrix3::zeros();
        for &c in columns {
            let (dv, _) = column_derivative(model, body, jacobian, c, k);
            a += dv * position_column(jacobian, c).transpose();
        }
        let dm = a + a.transpose();
        out.fixed_view_mut::<6, 1>(0, k).copy_from(&mandel(&dm));
    }
}

/// Manipulability Jacobian of the dual-arm velocity ellipsoid `M_d` (see
/// [`ellipsoid::dual_arm_manipulability`]; right hand first) into `out` (6 x `model.nv()`):
/// column k is the Mandel vector of `dM_d/dq_k = G^+T (dJ_d/dq_k J_d^T + J_d dJ_d/dq_k^T) G^+`,
/// i.e. with `S = (J_right + J_left) / 2`: `(dS/dq_k) S^T + S (dS/dq_k)^T`.
pub fn dual_manipulability_jacobian(
    model: &Model,
    right_link: LinkId,
    right: &Matrix6xX<f64>,
    left_link: LinkId,
    left: &Matrix6xX<f64>,
    columns: &[usize],
    out: &mut Matrix6xX<f64>,
) {
    resize(model, out);
    let rb = model.link(right_link).body;
    let lb = model.link(left_link).body;
    for k in 0..model.nv() {
        let mut a = Matrix3::zeros();
        for &c in columns {
            let (dr, _) = column_derivative(model, rb, right, c, k);
            let (dl, _) = column_derivative(model, lb, left, c, k);
            let s = grasped_velocity(&position_column(right, c), &position_column(left, c));
            a += grasped_velocity(&dr, &dl) * s.transpose();
        }
        let dm = a + a.transpose();
        out.fixed_view_mut::<6, 1>(0, k).copy_from(&mandel(&dm));
    }
}

/// Manipulability Jacobian of a force ellipsoid `M_F = M^-1` from the velocity ellipsoid
/// `velocity` and its manipulability Jacobian `velocity_jacobian` (single or dual arm):
/// `dM^-1/dq_k = -M^-1 (dM/dq_k) M^-1`, column by column in Mandel form, into `out`.
pub fn force_manipulability_jacobian(
    velocity: &Matrix3<f64>,
    velocity_jacobian: &Matrix6xX<f64>,
    out: &mut Matrix6xX<f64>,
) -> Result<(), KinematicsError> {
    let inv = ellipsoid::force_manipulability(velocity)?;
    if out.ncols() != velocity_jacobian.ncols() {
        *out = Matrix6xX::zeros(velocity_jacobian.ncols());
    }
    for k in 0..velocity_jacobian.ncols() {
        let dm = unmandel(&velocity_jacobian.fixed_view::<6, 1>(0, k).into());
        let df = -(inv * dm * inv);
        out.fixed_view_mut::<6, 1>(0, k).copy_from(&mandel(&df));
    }
    Ok(())
}
