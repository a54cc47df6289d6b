//! Manipulability ellipsoids of plain Jacobians, shared by the robot ([`crate::kinematics`])
//! and the human arm model ([`crate::human`]) (method.md sections 3.1 and 3.2).
//!
//! A Jacobian here is any nalgebra matrix whose first three rows are the linear-velocity
//! rows of a point (the layout of method.md section 1.3), with a selection of its columns:
//! a robot's task uses the actuated columns of some joint groups, a human arm all seven.
//!
//! Dual-arm functions take the right arm first, then the left (`J_d = [J_right; J_left]`),
//! the order of `sides::Sides`, the crate's one convention (method.md section 3.2).
//!
//! Numerics: ellipsoids are sums of outer products of Jacobian columns (no cancellation, so a
//! singular arm gives a finite, positive semi-definite ellipsoid); the force ellipsoid
//! `M^-1` comes from the symmetric eigendecomposition and is refused, with a typed error,
//! when the velocity ellipsoid is not finite or its smallest eigenvalue is at most
//! [`SINGULAR_RATIO`] times its largest.

use std::borrow::Borrow;

use nalgebra::{
    Dim, Matrix, Matrix2, Matrix3, Matrix3x6, Matrix6x3, RawStorage, SymmetricEigen, Vector2,
    Vector3,
};

/// Smallest accepted ratio `l_min / l_max` of a velocity ellipsoid's eigenvalues for its
/// inverse, the force ellipsoid: below it (`cond(J) > 1e6`) the arm is treated as singular.
pub const SINGULAR_RATIO: f64 = 1e-12;

/// A force ellipsoid that does not exist.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum EllipsoidError {
    /// The velocity ellipsoid holds a NaN or an infinity.
    #[error("the velocity manipulability ellipsoid is not finite: no force manipulability")]
    NotFinite,
    /// The velocity ellipsoid is singular (the arm is at a singular posture).
    #[error(
        "the velocity manipulability ellipsoid is singular (eigenvalues {smallest:e} to {largest:e}, ratio below {SINGULAR_RATIO:e}): no force manipulability"
    )]
    Singular {
        /// Its smallest eigenvalue.
        smallest: f64,
        /// Its largest eigenvalue.
        largest: f64,
    },
}

/// The linear-velocity rows (0..3) of column `c` of a Jacobian.
pub fn position_column<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(
    jacobian: &Matrix<f64, R, C, S>,
    c: usize,
) -> Vector3<f64> {
    Vector3::new(jacobian[(0, c)], jacobian[(1, c)], jacobian[(2, c)])
}

/// The velocity of a rigidly held object from those of the right and left hands (paper
/// eq. 9): `G^+T [v_right; v_left] = (v_right + v_left) / 2`, with `G^+` of
/// [`grasp_pseudo_inverse`].
pub fn grasped_velocity(right: &Vector3<f64>, left: &Vector3<f64>) -> Vector3<f64> {
    0.5 * (right + left)
}

/// The 3 x 6 grasp matrix `G = [I3, I3]` of two hands (right, then left) holding one rigid
/// object (paper eq. 9).
pub fn grasp_matrix() -> Matrix3x6<f64> {
    let mut g = Matrix3x6::zeros();
    for k in 0..3 {
        g[(k, k)] = 1.0;
        g[(k, k + 3)] = 1.0;
    }
    g
}

/// `G^+ = G^T (G G^T)^-1 = G^T / 2` (6 x 3), since `G G^T = 2 I3` for `G = [I3, I3]`.
pub fn grasp_pseudo_inverse() -> Matrix6x3<f64> {
    grasp_matrix().transpose() / 2.0
}

/// Velocity manipulability `M = J_p J_p^T = sum_c j_c j_c^T` over the given columns c of
/// the Jacobian's position rows `J_p` (method.md section 3.1).
pub fn velocity_manipulability<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(
    jacobian: &Matrix<f64, R, C, S>,
    columns: impl IntoIterator<Item = impl Borrow<usize>>,
) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    for c in columns {
        let j = position_column(jacobian, *c.borrow());
        m += j * j.transpose();
    }
    m
}

/// Dual-arm velocity manipulability (paper eq. 9) of two hands holding one rigid object:
/// `M_d = G^+T J_d J_d^T G^+` with `J_d = [J_right; J_left]` (position rows, over one set
/// of columns) and `G^+` of [`grasp_pseudo_inverse`], i.e. `M_d = S S^T` with
/// `S = (J_right + J_left) / 2` ([`grasped_velocity`] of each column). Hands on one tree
/// (the robot) share columns; two independent arms (the human) are the block-diagonal case,
/// each arm's Jacobian zero on the other's columns.
pub fn dual_arm_manipulability<R: Dim, C: Dim, S1, S2>(
    right: &Matrix<f64, R, C, S1>,
    left: &Matrix<f64, R, C, S2>,
    columns: impl IntoIterator<Item = impl Borrow<usize>>,
) -> Matrix3<f64>
where
    S1: RawStorage<f64, R, C>,
    S2: RawStorage<f64, R, C>,
{
    let mut m = Matrix3::zeros();
    for c in columns {
        let c = *c.borrow();
        let s = grasped_velocity(&position_column(right, c), &position_column(left, c));
        m += s * s.transpose();
    }
    m
}

/// Force manipulability `M_F = M^-1 = V diag(1 / l) V^T` of a velocity ellipsoid
/// `M = V diag(l) V^T` (single or dual arm), or the error when `M` is not finite or
/// `l_min <= SINGULAR_RATIO * l_max` (method.md section 3.1).
pub fn force_manipulability(velocity: &Matrix3<f64>) -> Result<Matrix3<f64>, EllipsoidError> {
    if !velocity.iter().all(|v| v.is_finite()) {
        return Err(EllipsoidError::NotFinite);
    }
    let eig = SymmetricEigen::new(*velocity);
    let smallest = eig.eigenvalues.min();
    let largest = eig.eigenvalues.max();
    // Finite input: finite eigenvalues, so this also refuses the zero ellipsoid.
    if smallest <= SINGULAR_RATIO * largest.max(f64::MIN_POSITIVE) {
        return Err(EllipsoidError::Singular { smallest, largest });
    }
    let inv = eig.eigenvalues.map(|l| 1.0 / l);
    Ok(eig.eigenvectors * Matrix3::from_diagonal(&inv) * eig.eigenvectors.transpose())
}

/// The three coordinate planes, with their axis indices.
pub const PROJECTIONS: [(&str, usize, usize); 3] = [("xy", 0, 1), ("xz", 0, 2), ("yz", 1, 2)];

/// The boundary of the shadow of the ellipsoid `{x : x^T m^-1 x <= 1}` on the plane of axes
/// (i, j): `points + 1` points `V diag(sqrt(l)) [cos t, sin t]` (closed, the first point
/// repeated) of the eigenpairs `(l, V)` of the 2 x 2 block `m[(i, j), (i, j)]`, for the
/// figures 4-6 and the posture snapshots.
pub fn projected_ellipse(m: &Matrix3<f64>, i: usize, j: usize, points: usize) -> Vec<(f64, f64)> {
    let sub = Matrix2::new(m[(i, i)], m[(i, j)], m[(j, i)], m[(j, j)]);
    let eig = SymmetricEigen::new(sub);
    let axes =
        eig.eigenvectors * Matrix2::from_diagonal(&eig.eigenvalues.map(|l| l.max(0.0).sqrt()));
    (0..=points)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / points as f64;
            let p = axes * Vector2::new(a.cos(), a.sin());
            (p.x, p.y)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, Matrix6xX, SMatrix};

    #[test]
    fn projected_ellipse_has_the_sub_matrix_as_shape() {
        let m = Matrix3::new(4.0, 1.0, 0.5, 1.0, 2.0, 0.3, 0.5, 0.3, 1.0);
        for &(_, i, j) in &PROJECTIONS {
            let pts = projected_ellipse(&m, i, j, 360);
            let sub = Matrix2::new(m[(i, i)], m[(i, j)], m[(j, i)], m[(j, j)]);
            let inv = sub.try_inverse().unwrap();
            // Every boundary point p satisfies p^T S^-1 p = 1.
            for (x, y) in &pts {
                let p = Vector2::new(*x, *y);
                assert!(((p.transpose() * inv * p)[0] - 1.0).abs() < 1e-12);
            }
            // Its extent along the first axis is sqrt(S_11), the shadow of the ellipsoid.
            let x_max = pts.iter().map(|p| p.0).fold(f64::MIN, f64::max);
            assert!((x_max - m[(i, i)].sqrt()).abs() < 1e-3, "{x_max}");
        }
    }

    /// A deterministic "random" 6 x n Jacobian (a fixed linear congruential stream).
    fn jacobian(n: usize, seed: u64) -> Matrix6xX<f64> {
        let mut state = seed;
        Matrix6xX::from_fn(n, |_, _| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        })
    }

    #[test]
    fn velocity_ellipsoid_is_j_jt_of_the_selected_columns() {
        let j = jacobian(9, 1);
        let columns = [0, 2, 3, 7];
        let jp = DMatrix::from_fn(3, columns.len(), |r, k| j[(r, columns[k])]);
        let expected = &jp * jp.transpose();
        let m = velocity_manipulability(&j, columns);
        assert!((m - expected).amax() < 1e-15);
        assert_eq!(m, m.transpose());
        let all = velocity_manipulability(&j, 0..9);
        let top = j.fixed_rows::<3>(0);
        assert!((all - top * top.transpose()).amax() < 1e-14);
    }

    #[test]
    fn dual_arm_ellipsoid_is_the_grasp_formula_written_out() {
        let right = jacobian(8, 2);
        let left = jacobian(8, 3);
        let columns = [0, 1, 4, 5, 6];
        // J_d = [J_right; J_left] (6 x k, position rows), M_d = G^+T J_d J_d^T G^+.
        let mut jd = DMatrix::zeros(6, columns.len());
        for (k, &c) in columns.iter().enumerate() {
            for r in 0..3 {
                jd[(r, k)] = right[(r, c)];
                jd[(r + 3, k)] = left[(r, c)];
            }
        }
        let gp = DMatrix::from_fn(6, 3, |i, j| grasp_pseudo_inverse()[(i, j)]);
        let expected = gp.transpose() * &jd * jd.transpose() * &gp;
        let md = dual_arm_manipulability(&right, &left, columns);
        assert!((md - expected.clone()).amax() < 1e-14, "{md} vs {expected}");
        // The order of the hands does not change M_d.
        assert!((dual_arm_manipulability(&left, &right, columns) - md).amax() < 1e-15);
        // G^+ is the Moore-Penrose inverse of G.
        let (g, gp) = (grasp_matrix(), grasp_pseudo_inverse());
        assert_eq!(g * gp, Matrix3::identity());
        assert!((gp * g * gp - gp).amax() < 1e-15);
        assert!(((gp * g).transpose() - gp * g).amax() < 1e-15);
        let v = nalgebra::Vector6::new(1.0, 2.0, 3.0, 10.0, 20.0, 30.0);
        assert_eq!(g * v, Vector3::new(11.0, 22.0, 33.0));
    }

    #[test]
    fn independent_arms_are_the_block_diagonal_case() {
        // Two 7-joint arms on no common joint: J_d = blkdiag(J_right, J_left), and
        // M_d = (J_right J_right^T + J_left J_left^T) / 4.
        let jr = SMatrix::<f64, 3, 7>::from_fn(|i, j| ((i * 7 + j) as f64 * 0.37).sin());
        let jl = SMatrix::<f64, 3, 7>::from_fn(|i, j| ((i * 7 + j) as f64 * 0.91).cos());
        let mut right = SMatrix::<f64, 3, 14>::zeros();
        let mut left = SMatrix::<f64, 3, 14>::zeros();
        right.fixed_view_mut::<3, 7>(0, 0).copy_from(&jr);
        left.fixed_view_mut::<3, 7>(0, 7).copy_from(&jl);
        let md = dual_arm_manipulability(&right, &left, 0..14);
        let expected = 0.25 * (jr * jr.transpose() + jl * jl.transpose());
        assert!((md - expected).amax() < 1e-14);
    }

    #[test]
    fn force_ellipsoid_is_the_explicit_inverse() {
        let j = jacobian(7, 4);
        let m = velocity_manipulability(&j, 0..7);
        let explicit = m.try_inverse().unwrap();
        let f = force_manipulability(&m).unwrap();
        assert!(
            (f - explicit).amax() < 1e-10 * explicit.amax(),
            "{f} vs {explicit}"
        );
        assert!((f * m - Matrix3::identity()).amax() < 1e-12);
        assert!((f - f.transpose()).amax() < 1e-12 * f.amax());
    }

    #[test]
    fn singular_arms_give_finite_ellipsoids_and_typed_errors() {
        // Every column in one plane (a stretched planar arm): M is finite, rank 2.
        let mut j = jacobian(6, 5);
        for c in 0..6 {
            j[(2, c)] = 0.0;
        }
        let m = velocity_manipulability(&j, 0..6);
        assert!(m.iter().all(|v| v.is_finite()));
        assert_eq!(m[(2, 2)], 0.0);
        assert!(matches!(
            force_manipulability(&m),
            Err(EllipsoidError::Singular { smallest, largest })
                if smallest.abs() < 1e-12 && largest > 0.1
        ));
        // All columns parallel: rank 1 (single and dual).
        let mut r = Matrix6xX::zeros(3);
        let mut l = Matrix6xX::zeros(3);
        for c in 0..3 {
            r[(0, c)] = 1.0 + c as f64;
            l[(0, c)] = 2.0;
        }
        let md = dual_arm_manipulability(&r, &l, 0..3);
        assert!(md.iter().all(|v| v.is_finite()));
        assert!(force_manipulability(&md).is_err());
        // No columns at all: the zero ellipsoid, refused.
        let zero = velocity_manipulability(&j, [0usize; 0]);
        assert_eq!(zero, Matrix3::zeros());
        let err = force_manipulability(&zero).unwrap_err();
        assert_eq!(
            err,
            EllipsoidError::Singular {
                smallest: 0.0,
                largest: 0.0
            }
        );
        assert!(err.to_string().contains("singular"), "{err}");
        // Nearly singular beyond the ratio, and just within it.
        let thin = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 0.5e-12));
        assert!(force_manipulability(&thin).is_err());
        let slim = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 2e-12));
        assert!((force_manipulability(&slim).unwrap()[(2, 2)] - 0.5e12).abs() < 1.0);
        // Not finite: an error, not NaN.
        let mut nan = Matrix3::identity();
        nan[(1, 2)] = f64::NAN;
        assert_eq!(force_manipulability(&nan), Err(EllipsoidError::NotFinite));
        nan[(1, 2)] = f64::INFINITY;
        assert_eq!(force_manipulability(&nan), Err(EllipsoidError::NotFinite));
    }
}
