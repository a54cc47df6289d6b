//! The damped least-squares inverse (method.md section 6).

use nalgebra::{DMatrix, SymmetricEigen};

/// Squared singular values below this fraction of the largest count as zero.
///
/// Chosen by the runs' sensitivity, not only by rounding (`docs/method.md` 8.8): at `1e-12`
/// and `1e-13` near-redundant directions of the balance task (squared singular values of
/// 1e-14 to 1e-12 of the trace) straddle the level, so whether a lower task may use them was
/// decided by rounding, and SM runs whose targets differ by 1e-7 m ended up to 0.4 % apart
/// in manip_dist and 0.4 mm in feet drift; at `1e-11`, `1e-10` and `1e-9` the members agree
/// to 1e-4 and the results to 0.05 %. `1e-10` is the middle of that plateau; a direction
/// below it would need joint rates 1e5 times those of the task's strongest direction.
pub(crate) const NULL_RELATIVE: f64 = 1e-10;

/// Damped least-squares inverse `A^+ = A^T (A A^T + lambda^2 I)^-1`.
///
/// The damping is off (`lambda = 0`, the Moore-Penrose inverse) while the smallest singular
/// value `s_min` of `A` is at least `threshold`, and grows continuously below it:
/// `lambda^2 = threshold^2 - s_min^2` (so `lambda` reaches `threshold` at a singularity).
/// Computed from the symmetric eigendecomposition of the smaller Gram matrix (`A A^T` for a
/// wide `A`, `A^T A` for a tall one). Directions whose squared singular value is below
/// [`NULL_RELATIVE`] (`1e-10`) times the largest are numerically null and are left out, as a rank-revealing pseudo-inverse does: this keeps rounding noise of a
/// projected, rank-deficient task from being amplified by a small damping. A matrix with a
/// zero dimension gives the (transposed) empty matrix.
pub fn damped_pinv(a: &DMatrix<f64>, threshold: f64) -> DMatrix<f64> {
    let (m, n) = a.shape();
    if m == 0 || n == 0 {
        return DMatrix::zeros(n, m);
    }
    if m > n {
        return damped_pinv(&a.transpose(), threshold).transpose();
    }
    // Wide (or square): A A^T = U diag(s^2) U^T, A^+ = A^T U diag(1 / (s^2 + lambda^2)) U^T.
    let gram = a * a.transpose();
    let eig = SymmetricEigen::new(gram);
    let s2_min = eig.eigenvalues.min().max(0.0);
    let null_level = NULL_RELATIVE * eig.eigenvalues.max().max(0.0);
    let t2 = threshold * threshold;
    let lambda2 = if s2_min < t2 { t2 - s2_min } else { 0.0 };
    let mut scaled = eig.eigenvectors.clone();
    for (j, mut col) in scaled.column_iter_mut().enumerate() {
        let s2 = eig.eigenvalues[j].max(0.0);
        let d = s2 + lambda2;
        col *= if s2 > null_level && d > 0.0 {
            1.0 / d
        } else {
            0.0
        };
    }
    a.transpose() * scaled * eig.eigenvectors.transpose()
}

/// The orthogonal projector `A^# A` onto the row space of `A` (`^#` the undamped,
/// rank-revealing pseudo-inverse, same null level as [`damped_pinv`]). Null-space
/// projectors `I - A^# A` are built from it: a damped inverse would make them leak, and a
/// lower task would then disturb a higher one whenever damping is on.
pub fn row_space_projector(a: &DMatrix<f64>) -> DMatrix<f64> {
    let (m, n) = a.shape();
    if m == 0 || n == 0 {
        return DMatrix::zeros(n, n);
    }
    let gram = a * a.transpose();
    let eig = SymmetricEigen::new(gram);
    let null_level = NULL_RELATIVE * eig.eigenvalues.max().max(0.0);
    let mut projector = DMatrix::zeros(n, n);
    for (j, s2) in eig.eigenvalues.iter().enumerate() {
        if *s2 > null_level && *s2 > 0.0 {
            let v = a.transpose() * eig.eigenvectors.column(j) / s2.sqrt();
            projector += &v * v.transpose();
        }
    }
    projector
}

/// The smallest singular value of `A` (0 for an empty matrix).
pub fn smallest_singular_value(a: &DMatrix<f64>) -> f64 {
    let (m, n) = a.shape();
    if m == 0 || n == 0 {
        return 0.0;
    }
    let gram = if m <= n {
        a * a.transpose()
    } else {
        a.transpose() * a
    };
    SymmetricEigen::new(gram).eigenvalues.min().max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moore_penrose(a: &DMatrix<f64>) -> DMatrix<f64> {
        a.clone().pseudo_inverse(1e-12).unwrap()
    }

    #[test]
    fn well_conditioned_matrices_get_the_exact_pseudo_inverse() {
        let a = DMatrix::from_row_slice(2, 3, &[1.0, 0.5, -0.2, 0.3, 2.0, 0.7]);
        let p = damped_pinv(&a, 0.045);
        assert!((&p - moore_penrose(&a)).abs().max() < 1e-12);
        assert!((&a * &p - DMatrix::identity(2, 2)).abs().max() < 1e-12);
        let tall = a.transpose();
        let pt = damped_pinv(&tall, 0.045);
        assert!((&pt - moore_penrose(&tall)).abs().max() < 1e-12);
    }

    #[test]
    fn damping_switches_on_below_the_threshold_only() {
        // Singular values 1 and s.
        for (s, damped) in [(0.1, false), (0.05, false), (0.04, true), (0.0, true)] {
            let a = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 0.0, s, 0.0]);
            let p = damped_pinv(&a, 0.045);
            let lambda2: f64 = if damped {
                0.045f64.powi(2) - s * s
            } else {
                0.0
            };
            let expect_small = if s == 0.0 { 0.0 } else { s / (s * s + lambda2) };
            assert!((p[(1, 1)] - expect_small).abs() < 1e-9, "s = {s}");
            assert!((p[(0, 0)] - 1.0 / (1.0 + lambda2)).abs() < 1e-12);
            assert!(p.iter().all(|x| x.is_finite()));
        }
        let a = DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, 0.02]);
        assert!((smallest_singular_value(&a) - 0.02).abs() < 1e-12);
    }

    #[test]
    fn the_row_space_projector_is_exact_even_where_damping_is_on() {
        // Rank 2 in 3 rows (row 3 = row 1 + row 2), one small singular value.
        let a = DMatrix::from_row_slice(
            3,
            4,
            &[1.0, 0.0, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 1.0, 0.01, 0.0, 0.0],
        );
        let p = row_space_projector(&a);
        assert!((&p * &p - &p).abs().max() < 1e-9);
        assert!((&p - p.transpose()).abs().max() < 1e-12);
        assert!((&a * &p - &a).abs().max() < 1e-9);
        let null = DMatrix::identity(4, 4) - &p;
        assert!((&a * &null).abs().max() < 1e-9);
        assert!((p.trace() - 2.0).abs() < 1e-9);
    }
}
