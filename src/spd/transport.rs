//! Parallel transport of tangent vectors along the geodesic from `S1` to `S2`
//! (method.md section 2): `E = S1^1/2 (S1^-1/2 S2 S1^-1/2)^1/2 S1^-1/2` (= `(S2 S1^-1)^1/2`),
//! a tangent vector `L` at `S1` goes to `E L E^T` at `S2`. In Mandel coordinates the map is
//! linear, `vec(E L E^T) = T vec(L)`, and a covariance `Sigma` at `S1` goes to `T Sigma T^T`.

use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DefaultAllocator, DimDiff, DimSub, OMatrix, U1};

use super::SpdError;
use super::functions::{check_same_dim, check_symmetric, symmetrize};
use super::mandel::congruence_map;
use super::maps::SpdPoint;

/// The transport matrix `E = S1^1/2 (S1^-1/2 S2 S1^-1/2)^1/2 S1^-1/2` from the cached base
/// point `S1` to the SPD matrix `S2`.
pub fn transport_matrix_from<D: DimSub<U1>>(
    s1: &SpdPoint<D>,
    s2: &OMatrix<f64, D, D>,
) -> Result<OMatrix<f64, D, D>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    check_same_dim(s1.point(), s2)?;
    check_symmetric(s2)?;
    let half = super::functions::spd_eigen(&s1.whiten(s2))?.map("sqrtm", f64::sqrt)?;
    Ok(s1.sqrt() * half * s1.inv_sqrt())
}

/// The transport matrix `E = S1^1/2 (S1^-1/2 S2 S1^-1/2)^1/2 S1^-1/2` (`S1`, `S2` SPD).
pub fn transport_matrix<D: DimSub<U1>>(
    s1: &OMatrix<f64, D, D>,
    s2: &OMatrix<f64, D, D>,
) -> Result<OMatrix<f64, D, D>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    transport_matrix_from(&SpdPoint::new(s1)?, s2)
}

/// Parallel transport `E L E^T` of the symmetric tangent vector `L` from `S1` to `S2`.
pub fn transport<D: DimSub<U1>>(
    s1: &OMatrix<f64, D, D>,
    s2: &OMatrix<f64, D, D>,
    l: &OMatrix<f64, D, D>,
) -> Result<OMatrix<f64, D, D>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    check_same_dim(s1, l)?;
    check_symmetric(l)?;
    let e = transport_matrix(s1, s2)?;
    Ok(symmetrize(&(&e * l * e.transpose())))
}

/// The Mandel-coordinate matrix `T(S1, S2)` of the transport from the cached `S1` to `S2`:
/// `mandel(E L E^T) = T mandel(L)`, size `D (D + 1) / 2` square.
pub fn transport_map_from<D: DimSub<U1>>(
    s1: &SpdPoint<D>,
    s2: &OMatrix<f64, D, D>,
) -> Result<DMatrix<f64>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    Ok(congruence_map(&transport_matrix_from(s1, s2)?))
}

/// The Mandel-coordinate matrix `T(S1, S2)` of the parallel transport from `S1` to `S2`;
/// a covariance `Sigma` (Mandel) in the tangent space at `S1` transports to `T Sigma T^T`.
pub fn transport_map<D: DimSub<U1>>(
    s1: &OMatrix<f64, D, D>,
    s2: &OMatrix<f64, D, D>,
) -> Result<DMatrix<f64>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    transport_map_from(&SpdPoint::new(s1)?, s2)
}
