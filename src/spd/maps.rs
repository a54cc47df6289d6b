//! Exponential and logarithmic maps, the affine-invariant distance, geodesics and the
//! Riemannian norm of tangent vectors (method.md section 2).
//!
//! [`SpdPoint`] caches `S^1/2` and `S^-1/2` of a base point, so that many maps at the same
//! point (a GMM mean, the controller's current ellipsoid) cost one eigendecomposition each.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, DimDiff, DimSub, OMatrix, U1};

use super::SpdError;
use super::functions::{check_same_dim, check_symmetric, spd_eigen, symmetric_eigen, symmetrize};

/// An SPD base point `S` with `S^1/2` and `S^-1/2`, for repeated maps at `S`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpdPoint<D: DimSub<U1>>
where
    DefaultAllocator: Allocator<D, D>,
{
    point: OMatrix<f64, D, D>,
    sqrt: OMatrix<f64, D, D>,
    inv_sqrt: OMatrix<f64, D, D>,
}

impl<D: DimSub<U1>> SpdPoint<D>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    /// Validates `s` as SPD and computes its square root and inverse square root.
    pub fn new(s: &OMatrix<f64, D, D>) -> Result<Self, SpdError> {
        let eig = spd_eigen(s)?;
        Ok(SpdPoint {
            point: symmetrize(s),
            sqrt: eig.map("sqrtm", f64::sqrt)?,
            inv_sqrt: eig.map("inv_sqrtm", |l| 1.0 / l.sqrt())?,
        })
    }

    /// The base point `S` (symmetrized).
    pub fn point(&self) -> &OMatrix<f64, D, D> {
        &self.point
    }

    /// `S^1/2`.
    pub fn sqrt(&self) -> &OMatrix<f64, D, D> {
        &self.sqrt
    }

    /// `S^-1/2`.
    pub fn inv_sqrt(&self) -> &OMatrix<f64, D, D> {
        &self.inv_sqrt
    }

    /// The whitened matrix `S^-1/2 X S^-1/2` (symmetrized).
    pub fn whiten(&self, x: &OMatrix<f64, D, D>) -> OMatrix<f64, D, D> {
        symmetrize(&(&self.inv_sqrt * x * &self.inv_sqrt))
    }

    /// The inverse of [`Self::whiten`]: `S^1/2 Y S^1/2` (symmetrized).
    pub fn unwhiten(&self, y: &OMatrix<f64, D, D>) -> OMatrix<f64, D, D> {
        symmetrize(&(&self.sqrt * y * &self.sqrt))
    }

    /// Whitened logarithm `logm(S^-1/2 X S^-1/2)` of an SPD matrix `X`: the tangent vector
    /// `Log_S(X)` expressed in the orthonormal frame at `S`.
    pub fn whitened_log(&self, x: &OMatrix<f64, D, D>) -> Result<OMatrix<f64, D, D>, SpdError> {
        check_same_dim(&self.point, x)?;
        check_symmetric(x)?;
        // X is SPD iff its congruent S^-1/2 X S^-1/2 is (Sylvester's law of inertia).
        let eig = spd_eigen(&self.whiten(x))?;
        eig.map("logm", f64::ln)
    }

    /// Logarithmic map `Log_S(X) = S^1/2 logm(S^-1/2 X S^-1/2) S^1/2` (a symmetric matrix).
    pub fn log(&self, x: &OMatrix<f64, D, D>) -> Result<OMatrix<f64, D, D>, SpdError> {
        Ok(self.unwhiten(&self.whitened_log(x)?))
    }

    /// Exponential map `Exp_S(L) = S^1/2 expm(S^-1/2 L S^-1/2) S^1/2` of a symmetric `L`.
    pub fn exp(&self, l: &OMatrix<f64, D, D>) -> Result<OMatrix<f64, D, D>, SpdError> {
        check_same_dim(&self.point, l)?;
        check_symmetric(l)?;
        self.exp_whitened(&self.whiten(l))
    }

    /// `S^1/2 expm(W) S^1/2` for a whitened tangent vector `W` (the inverse of
    /// [`Self::whitened_log`]).
    pub fn exp_whitened(&self, w: &OMatrix<f64, D, D>) -> Result<OMatrix<f64, D, D>, SpdError> {
        let e = symmetric_eigen(w)?.map("expm", f64::exp)?;
        let out = self.unwhiten(&e);
        if out.iter().all(|v| v.is_finite()) {
            Ok(out)
        } else {
            Err(SpdError::Overflow { operation: "Exp" })
        }
    }

    /// Affine-invariant distance `d(S, X) = || logm(S^-1/2 X S^-1/2) ||_F`.
    pub fn distance(&self, x: &OMatrix<f64, D, D>) -> Result<f64, SpdError> {
        check_same_dim(&self.point, x)?;
        check_symmetric(x)?;
        let eig = spd_eigen(&self.whiten(x))?;
        Ok(eig
            .values
            .iter()
            .map(|l| l.ln().powi(2))
            .sum::<f64>()
            .sqrt())
    }

    /// Riemannian norm of a tangent vector at `S`: `||L||_S = || S^-1/2 L S^-1/2 ||_F`.
    pub fn norm(&self, l: &OMatrix<f64, D, D>) -> Result<f64, SpdError> {
        check_same_dim(&self.point, l)?;
        check_symmetric(l)?;
        Ok(self.whiten(l).norm())
    }
}

/// Exponential map `Exp_S(L) = S^1/2 expm(S^-1/2 L S^-1/2) S^1/2` (`S` SPD, `L` symmetric).
pub fn exp_map<D: DimSub<U1>>(
    s: &OMatrix<f64, D, D>,
    l: &OMatrix<f64, D, D>,
) -> Result<OMatrix<f64, D, D>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    SpdPoint::new(s)?.exp(l)
}

/// Logarithmic map `Log_S(X) = S^1/2 logm(S^-1/2 X S^-1/2) S^1/2` (`S`, `X` SPD).
pub fn log_map<D: DimSub<U1>>(
    s: &OMatrix<f64, D, D>,
    x: &OMatrix<f64, D, D>,
) -> Result<OMatrix<f64, D, D>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    SpdPoint::new(s)?.log(x)
}

/// Affine-invariant distance `d(A, B) = || logm(A^-1/2 B A^-1/2) ||_F`.
pub fn distance<D: DimSub<U1>>(
    a: &OMatrix<f64, D, D>,
    b: &OMatrix<f64, D, D>,
) -> Result<f64, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    SpdPoint::new(a)?.distance(b)
}

/// Point at parameter `t` of the geodesic from `A` (t = 0) to `B` (t = 1):
/// `A^1/2 (A^-1/2 B A^-1/2)^t A^1/2 = Exp_A(t Log_A(B))`.
pub fn geodesic<D: DimSub<U1>>(
    a: &OMatrix<f64, D, D>,
    b: &OMatrix<f64, D, D>,
    t: f64,
) -> Result<OMatrix<f64, D, D>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let p = SpdPoint::new(a)?;
    let w = p.whitened_log(b)?;
    p.exp_whitened(&(w * t))
}
