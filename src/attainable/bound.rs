//! The lower bound that fixed Jacobian columns put on the manipulability distance
//! (method.md section 13.3).
//!
//! When the velocity ellipsoid is `M = M_F + M_V` with `M_F` fixed and `M_V` positive
//! semi-definite, whitening by the desired ellipsoid gives `S >= A`, hence (Weyl) every
//! eigenvalue `s_i >= a_i` in decreasing order, and since `log^2` grows above 1:
//! `d^2 = sum log^2 s_i >= sum_(a_i > 1) log^2 a_i`, attained by `S = V diag(max(a_i, 1)) V^T`.

use nalgebra::Matrix3;

use crate::spd::{SpdError, sqrt_and_inv_sqrt, symmetric_eigen};

/// Which ellipsoid the desired one is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EllipsoidKind {
    /// `M = J J^T` (SM).
    Velocity,
    /// `M = (J J^T)^-1` (C5, dual-arm): `d(M^-1, M_hat) = d(M, M_hat^-1)`, so the bound is
    /// that of the velocity ellipsoid against `M_hat^-1`.
    Force,
}

/// `sqrt(sum_(a_i > 1) log^2 a_i)`, `a_i` the eigenvalues of `A = M_hat^-1/2 M_F M_hat^-1/2`
/// (velocity) or `M_hat^1/2 M_F M_hat^1/2` (force): no ellipsoid whose velocity form is at
/// least `fixed` (`M_F`, positive semi-definite) is closer to `desired` than this.
pub fn fixed_column_bound(
    fixed: &Matrix3<f64>,
    desired: &Matrix3<f64>,
    kind: EllipsoidKind,
) -> Result<f64, SpdError> {
    let (sqrt, inv_sqrt) = sqrt_and_inv_sqrt(desired)?;
    let w = match kind {
        EllipsoidKind::Velocity => inv_sqrt,
        EllipsoidKind::Force => sqrt,
    };
    let a = w * fixed * w;
    let a = symmetric_eigen(&((a + a.transpose()) * 0.5))?;
    Ok(a.values
        .iter()
        .filter(|&&l| l > 1.0)
        .map(|l| l.ln().powi(2))
        .fold(0.0, |sum, x| sum + x)
        .sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spd::distance;
    use nalgebra::{Matrix3, Vector3};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_matrix(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
        Matrix3::from_fn(|_, _| rng.random_range(-1.0..1.0))
    }

    /// For 2000 random desired ellipsoids, fixed parts (rank 1 to 3) and free parts, the
    /// distance of `M_F + M_V` (or its inverse) is never below the bound, and the bound is
    /// attained by the ellipsoid that raises only the whitened eigenvalues below 1.
    #[test]
    fn bounds_every_completion_and_is_attained() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for k in 0..2000 {
            let a = random_matrix(&mut rng);
            let desired = a * a.transpose() + Matrix3::identity() * 0.05;
            let columns = 1 + k % 3;
            let mut fixed = Matrix3::zeros();
            for _ in 0..columns {
                let s: Vector3<f64> = 2.0 * Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                fixed += s * s.transpose();
            }
            let b = random_matrix(&mut rng);
            let m = fixed + b * b.transpose() + Matrix3::identity() * 1e-3;
            for kind in [EllipsoidKind::Velocity, EllipsoidKind::Force] {
                let bound = fixed_column_bound(&fixed, &desired, kind).unwrap();
                let ellipsoid = match kind {
                    EllipsoidKind::Velocity => m,
                    EllipsoidKind::Force => m.try_inverse().unwrap(),
                };
                let d = distance(&ellipsoid, &desired).unwrap();
                assert!(d >= bound - 1e-9, "d {d} below bound {bound}");
            }
            // Attained (velocity): M = W^-1 V diag(max(a, 1)) V^T W^-1 is at least M_F.
            let (sqrt, inv_sqrt) = sqrt_and_inv_sqrt(&desired).unwrap();
            let whitened = symmetric_eigen(&(inv_sqrt * fixed * inv_sqrt)).unwrap();
            let raised = whitened.map("test", |l| l.max(1.0)).unwrap();
            let best = sqrt * raised * sqrt;
            let bound = fixed_column_bound(&fixed, &desired, EllipsoidKind::Velocity).unwrap();
            assert!((distance(&best, &desired).unwrap() - bound).abs() < 1e-9);
            let rest = best - fixed;
            let rest = (rest + rest.transpose()) * 0.5;
            assert!(symmetric_eigen(&rest).unwrap().min() > -1e-9);
        }
    }

    /// One fixed column `s` against `M_hat = I`: the bound is `max(0, log |s|^2)`.
    #[test]
    fn one_column_against_the_identity() {
        for (s, expected) in [(0.5, 0.0), (2.0, 4f64.ln())] {
            let v = Vector3::new(s, 0.0, 0.0);
            let b = fixed_column_bound(
                &(v * v.transpose()),
                &Matrix3::identity(),
                EllipsoidKind::Velocity,
            )
            .unwrap();
            assert!((b - expected).abs() < 1e-12, "{b} vs {expected}");
        }
    }
}
