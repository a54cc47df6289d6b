//! Matrix functions of symmetric and SPD matrices by symmetric eigendecomposition
//! (method.md section 2): `f(A) = V diag(f(l)) V^T` with `A = V diag(l) V^T`.
//!
//! Every function validates its input (square, finite, symmetric within
//! [`SYMMETRY_TOLERANCE`], and positive definite where the function needs it) and returns
//! an exactly symmetric result, or a [`SpdError`]; none panics or returns NaN.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, DimDiff, DimSub, OMatrix, OVector, SymmetricEigen, U1};

use super::SpdError;

/// Relative symmetry tolerance: `|a_ij - a_ji| <= SYMMETRY_TOLERANCE * max_kl |a_kl|`.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Iteration budget of the symmetric eigen-solver (it converges in a few dozen sweeps).
const EIGEN_MAX_ITERATIONS: usize = 10_000;

/// A symmetric eigendecomposition `A = V diag(values) V^T`, eigenvectors in the columns of
/// `vectors` (orthonormal).
#[derive(Debug, Clone, PartialEq)]
pub struct Eigen<D: Dim>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// The eigenvalues `l_i` (in the solver's order, not sorted).
    pub values: OVector<f64, D>,
    /// The orthonormal eigenvectors, one per column.
    pub vectors: OMatrix<f64, D, D>,
}

impl<D: Dim> Eigen<D>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// The matrix function `V diag(f(l)) V^T`, exactly symmetric. Errors with
    /// [`SpdError::Overflow`] naming `operation` when a value of `f` is not finite.
    pub fn map(
        &self,
        operation: &'static str,
        f: impl Fn(f64) -> f64,
    ) -> Result<OMatrix<f64, D, D>, SpdError> {
        let mut scaled = self.vectors.clone();
        for (j, &l) in self.values.iter().enumerate() {
            let fl = f(l);
            if !fl.is_finite() {
                return Err(SpdError::Overflow { operation });
            }
            scaled.column_mut(j).scale_mut(fl);
        }
        let out = symmetrize(&(scaled * self.vectors.transpose()));
        check_finite_result(&out, operation)?;
        Ok(out)
    }

    /// The smallest eigenvalue.
    pub fn min(&self) -> f64 {
        self.values.min()
    }

    /// The largest eigenvalue.
    pub fn max(&self) -> f64 {
        self.values.max()
    }
}

/// `(A + A^T) / 2`.
pub(crate) fn symmetrize<D: Dim>(a: &OMatrix<f64, D, D>) -> OMatrix<f64, D, D>
where
    DefaultAllocator: Allocator<D, D>,
{
    (a + a.transpose()) * 0.5
}

fn check_finite_result<D: Dim>(
    a: &OMatrix<f64, D, D>,
    operation: &'static str,
) -> Result<(), SpdError>
where
    DefaultAllocator: Allocator<D, D>,
{
    if a.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(SpdError::Overflow { operation })
    }
}

/// Checks that `a` is a non-empty square matrix of finite numbers, symmetric within
/// [`SYMMETRY_TOLERANCE`] (relative to its largest element).
pub fn check_symmetric<D: Dim>(a: &OMatrix<f64, D, D>) -> Result<(), SpdError>
where
    DefaultAllocator: Allocator<D, D>,
{
    let (rows, cols) = a.shape();
    if rows != cols || rows == 0 {
        return Err(SpdError::NotSquare { rows, cols });
    }
    let mut max_abs = 0.0_f64;
    for c in 0..cols {
        for r in 0..rows {
            let value = a[(r, c)];
            if !value.is_finite() {
                return Err(SpdError::NonFinite {
                    row: r,
                    col: c,
                    value,
                });
            }
            max_abs = max_abs.max(value.abs());
        }
    }
    let tolerance = SYMMETRY_TOLERANCE * max_abs;
    for r in 0..rows {
        for c in r + 1..cols {
            let difference = (a[(r, c)] - a[(c, r)]).abs();
            if difference > tolerance {
                return Err(SpdError::NotSymmetric {
                    row: r,
                    col: c,
                    difference,
                });
            }
        }
    }
    Ok(())
}

/// Checks that two matrices of one operation have the same size.
pub(crate) fn check_same_dim<D: Dim>(
    a: &OMatrix<f64, D, D>,
    b: &OMatrix<f64, D, D>,
) -> Result<(), SpdError>
where
    DefaultAllocator: Allocator<D, D>,
{
    if a.shape() == b.shape() {
        Ok(())
    } else {
        Err(SpdError::DimensionMismatch {
            expected: a.nrows(),
            got: b.nrows(),
        })
    }
}

/// Symmetric eigendecomposition of a symmetric matrix (validated by [`check_symmetric`];
/// the symmetric part `(A + A^T) / 2` is decomposed).
pub fn symmetric_eigen<D>(a: &OMatrix<f64, D, D>) -> Result<Eigen<D>, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    check_symmetric(a)?;
    let eig = SymmetricEigen::try_new(symmetrize(a), f64::EPSILON, EIGEN_MAX_ITERATIONS)
        .ok_or(SpdError::NoConvergence)?;
    if !eig.eigenvalues.iter().all(|l| l.is_finite()) {
        return Err(SpdError::NoConvergence);
    }
    Ok(Eigen {
        values: eig.eigenvalues,
        vectors: eig.eigenvectors,
    })
}

/// Symmetric eigendecomposition of an SPD matrix: as [`symmetric_eigen`], and every
/// eigenvalue must be strictly positive ([`SpdError::NotPositiveDefinite`] otherwise).
pub fn spd_eigen<D>(a: &OMatrix<f64, D, D>) -> Result<Eigen<D>, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let eig = symmetric_eigen(a)?;
    let eigenvalue = eig.min();
    if eigenvalue > 0.0 {
        Ok(eig)
    } else {
        Err(SpdError::NotPositiveDefinite { eigenvalue })
    }
}

/// Checks that `a` is symmetric positive definite.
pub fn check_spd<D>(a: &OMatrix<f64, D, D>) -> Result<(), SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    spd_eigen(a).map(|_| ())
}

/// Principal square root `A^1/2 = V diag(sqrt(l)) V^T` of an SPD matrix.
pub fn sqrtm<D>(a: &OMatrix<f64, D, D>) -> Result<OMatrix<f64, D, D>, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    spd_eigen(a)?.map("sqrtm", f64::sqrt)
}

/// Inverse square root `A^-1/2 = V diag(1 / sqrt(l)) V^T` of an SPD matrix.
pub fn inv_sqrtm<D>(a: &OMatrix<f64, D, D>) -> Result<OMatrix<f64, D, D>, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    spd_eigen(a)?.map("inv_sqrtm", |l| 1.0 / l.sqrt())
}

/// The pair `(A^1/2, A^-1/2)`.
pub type SqrtPair<D> = (OMatrix<f64, D, D>, OMatrix<f64, D, D>);

/// Both `A^1/2` and `A^-1/2` from one eigendecomposition of the SPD matrix `A`.
pub fn sqrt_and_inv_sqrt<D>(a: &OMatrix<f64, D, D>) -> Result<SqrtPair<D>, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let eig = spd_eigen(a)?;
    Ok((
        eig.map("sqrtm", f64::sqrt)?,
        eig.map("inv_sqrtm", |l| 1.0 / l.sqrt())?,
    ))
}

/// Real power `A^p = V diag(l^p) V^T` of an SPD matrix.
pub fn powm<D>(a: &OMatrix<f64, D, D>, p: f64) -> Result<OMatrix<f64, D, D>, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    spd_eigen(a)?.map("powm", |l| l.powf(p))
}

/// Principal logarithm `logm(A) = V diag(ln l) V^T` of an SPD matrix (a symmetric matrix).
pub fn logm<D>(a: &OMatrix<f64, D, D>) -> Result<OMatrix<f64, D, D>, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    spd_eigen(a)?.map("logm", f64::ln)
}

/// Exponential `expm(L) = V diag(exp l) V^T` of a symmetric matrix (an SPD matrix).
pub fn expm<D>(l: &OMatrix<f64, D, D>) -> Result<OMatrix<f64, D, D>, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    symmetric_eigen(l)?.map("expm", f64::exp)
}

/// Volume index `det(M) = prod_i l_i` of an SPD matrix.
pub fn det<D>(m: &OMatrix<f64, D, D>) -> Result<f64, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    Ok(spd_eigen(m)?.values.iter().product())
}

/// Isotropy index `cond(M) = l_max / l_min` of an SPD matrix (1 for a sphere).
pub fn cond<D>(m: &OMatrix<f64, D, D>) -> Result<f64, SpdError>
where
    D: DimSub<U1>,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let eig = spd_eigen(m)?;
    let c = eig.max() / eig.min();
    if c.is_finite() {
        Ok(c)
    } else {
        Err(SpdError::Overflow { operation: "cond" })
    }
}
