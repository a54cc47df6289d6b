//! Manipulability ellipsoids and their Jacobians (method.md section 3).
//!
//! Ellipsoids use the position rows (0..3) of point Jacobians and a set of columns (the
//! actuated columns, or a joint group: see [`joint_group_columns`](super::joint_group_columns)).
//! Manipulability Jacobians keep every one of the `model.nv()` columns: column k is the
//! Mandel vector `[m11, m22, m33, s m12, s m23, s m13]` (s = sqrt 2) of `dM/dq_k`.

use nalgebra::{Matrix3, Matrix6xX, SymmetricEigen, Vector3};

use super::error::KinematicsError;
use super::kinematics_derivatives::column_derivative;
use super::model::{LinkId, Model};
use crate::spd::{mandel3 as mandel, unmandel3 as unmandel};

fn position_column(jacobian: &Matrix6xX<f64>, c: usize) -> Vector3<f64> {
    jacobian.fixed_view::<3, 1>(0, c).into()
}

/// Velocity manipulability of one point: `M = J_p J_p^T` over the given columns, with
/// `J_p` the position rows of `jacobian`.
pub fn velocity_manipulability(jacobian: &Matrix6xX<f64>, columns: &[usize]) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    for &c in columns {
        let j = position_column(jacobian, c);
        m += j * j.transpose();
    }
    m
}

/// Dual-arm velocity manipulability (paper eq. 9) with the grasp matrix `G = [I3, I3]`:
/// `M_d = G^+T J_d J_d^T G^+` with `J_d = [J_left; J_right]` (position rows, all columns
/// shared by both arms) and `G^+ = G^T (G G^T)^-1 = [I3; I3] / 2`, so that
/// `G^+T J_d = (J_left + J_right) / 2`.
pub fn dual_velocity_manipulability(
    left: &Matrix6xX<f64>,
    right: &Matrix6xX<f64>,
    columns: &[usize],
) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    for &c in columns {
        let s = 0.5 * (position_column(left, c) + position_column(right, c));
        m += s * s.transpose();
    }
    m
}

/// Inverse of a symmetric positive-definite ellipsoid by eigendecomposition, or the error
/// naming the smallest eigenvalue when the ellipsoid is (numerically) singular.
fn spd_inverse(m: &Matrix3<f64>) -> Result<Matrix3<f64>, KinematicsError> {
    let eig = SymmetricEigen::new(*m);
    let smallest = eig.eigenvalues.min();
    let largest = eig.eigenvalues.max();
    let invertible = smallest.is_finite() && smallest > 1e-12 * largest.max(f64::MIN_POSITIVE);
    if !invertible {
        return Err(KinematicsError::SingularEllipsoid { smallest });
    }
    let inv = eig.eigenvalues.map(|l| 1.0 / l);
    Ok(eig.eigenvectors * Matrix3::from_diagonal(&inv) * eig.eigenvectors.transpose())
}

/// Force manipulability `M_F = M^-1` of a velocity manipulability ellipsoid (single or
/// dual arm).
pub fn force_manipulability(velocity: &Matrix3<f64>) -> Result<Matrix3<f64>, KinematicsError> {
    spd_inverse(velocity)
}

fn resize(model: &Model, out: &mut Matrix6xX<f64>) {
    if out.ncols() != model.nv() {
        *out = Matrix6xX::zeros(model.nv());
    }
}

/// Manipulability Jacobian of the velocity ellipsoid of one point on `link`
/// (`jacobian` its point Jacobian at the current configuration), into `out`
/// (6 x `model.nv()`): column k is the Mandel vector of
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
/// [`dual_velocity_manipulability`]) into `out` (6 x `model.nv()`): column k is the Mandel
/// vector of `dM_d/dq_k = G^+T (dJ_d/dq_k J_d^T + J_d dJ_d/dq_k^T) G^+`, i.e. with
/// `S = (J_left + J_right) / 2`: `(dS/dq_k) S^T + S (dS/dq_k)^T`.
pub fn dual_manipulability_jacobian(
    model: &Model,
    left_link: LinkId,
    left: &Matrix6xX<f64>,
    right_link: LinkId,
    right: &Matrix6xX<f64>,
    columns: &[usize],
    out: &mut Matrix6xX<f64>,
) {
    resize(model, out);
    let lb = model.link(left_link).body;
    let rb = model.link(right_link).body;
    for k in 0..model.nv() {
        let mut a = Matrix3::zeros();
        for &c in columns {
            let (dl, _) = column_derivative(model, lb, left, c, k);
            let (dr, _) = column_derivative(model, rb, right, c, k);
            let s = 0.5 * (position_column(left, c) + position_column(right, c));
            a += (0.5 * (dl + dr)) * s.transpose();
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
    let inv = spd_inverse(velocity)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_ellipsoid_is_the_inverse_and_singular_ones_are_refused() {
        let m = Matrix3::new(2.0, 0.3, -0.4, 0.3, 1.5, 0.7, -0.4, 0.7, 3.0);
        let f = force_manipulability(&m).unwrap();
        assert!((f * m - Matrix3::identity()).norm() < 1e-12);
        let singular = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        let err = force_manipulability(&singular).unwrap_err();
        assert!(err.to_string().contains("singular"), "{err}");
    }
}
