//! The derivative of the matrix logarithm (method.md section 2.6): for a symmetric positive
//! definite `S = V diag(l) V^T` and a symmetric direction `E`, the Daleckii-Krein formula
//! `D logm(S)[E] = V (F o (V^T E V)) V^T`, `o` the entrywise product, with the divided
//! differences `F_ij = (log l_i - log l_j) / (l_i - l_j)` and `F_ii = 1 / l_i`.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, DimDiff, DimSub, OMatrix, U1};

use super::SpdError;
use super::functions::{Eigen, spd_eigen, symmetrize};

/// Relative gap `|l_i - l_j| / max(l_i, l_j)` below which the divided difference
/// `(log l_i - log l_j) / (l_i - l_j)` is replaced by its limit at the midpoint,
/// `2 / (l_i + l_j)` (its error there is below `gap^2 / 12` relative, under 1e-13).
const EQUAL_EIGENVALUES: f64 = 1e-6;

/// The divided difference of `log` at `a` and `b` (both > 0).
fn log_divided_difference(a: f64, b: f64) -> f64 {
    if (a - b).abs() <= EQUAL_EIGENVALUES * a.max(b) {
        2.0 / (a + b)
    } else {
        (a.ln() - b.ln()) / (a - b)
    }
}

/// The Frechet derivative of `logm` at an SPD matrix, its eigendecomposition computed
/// once for any number of directions.
#[derive(Debug, Clone)]
pub struct LogDerivative<D: Dim>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    eigen: Eigen<D>,
    divided: OMatrix<f64, D, D>,
}

impl<D> LogDerivative<D>
where
    D: Dim + DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    /// The derivative at `s`, or the error when `s` is not SPD (see [`spd_eigen`]).
    pub fn at(s: &OMatrix<f64, D, D>) -> Result<LogDerivative<D>, SpdError> {
        let eigen = spd_eigen(s)?;
        let (n, _) = s.shape_generic();
        let l = &eigen.values;
        let divided = OMatrix::from_fn_generic(n, n, |i, j| log_divided_difference(l[i], l[j]));
        Ok(LogDerivative { eigen, divided })
    }

    /// `logm(s)`, from the same eigendecomposition.
    pub fn log(&self) -> Result<OMatrix<f64, D, D>, SpdError> {
        self.eigen.map("logm", f64::ln)
    }

    /// `D logm(s)[e] = V (F o (V^T e V)) V^T` for a symmetric direction `e` (exactly
    /// symmetric result).
    pub fn apply(&self, e: &OMatrix<f64, D, D>) -> OMatrix<f64, D, D> {
        let v = &self.eigen.vectors;
        let rotated = v.transpose() * e * v;
        symmetrize(&(v * rotated.component_mul(&self.divided) * v.transpose()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spd::logm;
    use nalgebra::Matrix3;

    fn spd(a: [f64; 9]) -> Matrix3<f64> {
        let a = Matrix3::from_row_slice(&a);
        a * a.transpose() + Matrix3::identity() * 0.1
    }

    /// Central finite differences of `logm` along `e` (step 1e-5): the derivative agrees to
    /// 1e-8, for distinct eigenvalues and for a repeated one.
    #[test]
    fn matches_finite_differences() {
        let e = Matrix3::new(0.3, -0.2, 0.5, -0.2, 1.1, 0.05, 0.5, 0.05, -0.7);
        for s in [
            spd([1.0, 0.2, -0.4, 0.0, 0.8, 0.3, 0.1, -0.5, 1.3]),
            Matrix3::from_diagonal(&nalgebra::Vector3::new(2.0, 2.0, 0.5)),
            Matrix3::identity() * 3.0,
        ] {
            let derivative = LogDerivative::at(&s).unwrap().apply(&e);
            let h = 1e-5;
            let fd = (logm(&(s + e * h)).unwrap() - logm(&(s - e * h)).unwrap()) / (2.0 * h);
            assert!(
                (derivative - fd).abs().max() < 1e-8,
                "{derivative} vs {fd} at {s}"
            );
        }
    }

    /// At a multiple of the identity the derivative is `e / c` (every divided difference is
    /// `1 / c`).
    #[test]
    fn at_a_scaled_identity_divides_by_the_scale() {
        let e = Matrix3::new(0.3, -0.2, 0.5, -0.2, 1.1, 0.05, 0.5, 0.05, -0.7);
        let d = LogDerivative::at(&(Matrix3::identity() * 4.0)).unwrap();
        assert!((d.apply(&e) - e / 4.0).abs().max() < 1e-15);
    }

    /// A matrix that is not SPD is refused with the toolbox's error.
    #[test]
    fn refuses_a_matrix_that_is_not_spd() {
        let s = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, -1.0, 2.0));
        assert!(matches!(
            LogDerivative::at(&s),
            Err(SpdError::NotPositiveDefinite { .. })
        ));
    }
}
