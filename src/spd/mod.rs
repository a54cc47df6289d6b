//! The SPD manifold with the affine-invariant metric (method.md section 2).
//!
//! Functions are generic over the matrix size `D` of nalgebra's `OMatrix<f64, D, D>`:
//! `Matrix3<f64>` (static, allocation free: the control loop and the GMM hot loops) and
//! `DMatrix<f64>` (any size) alike. Every matrix function goes through a symmetric
//! eigendecomposition. Inputs are validated: not square, not finite, asymmetric beyond
//! [`SYMMETRY_TOLERANCE`] or not positive definite gives a typed [`SpdError`], never a
//! panic or a NaN.
//!
//! - [`functions`]: `sqrtm`, `inv_sqrtm`, `logm`, `expm`, `powm`, `det`, `cond`.
//! - [`maps`]: `Exp_S`, `Log_S`, the distance, geodesics, [`SpdPoint`] (cached base point).
//! - [`transport`]: parallel transport on matrices and as the Mandel map `T(S1, S2)`.
//! - [`log_derivative`]: the Frechet derivative of `logm` (Daleckii-Krein).
//! - [`mandel`]: Mandel vectorization, order `[m11, m22, m33, s m12, s m23, s m13]`.
//! - [`mean`]: weighted Frechet mean and the covariance tensor.

pub mod error;
pub mod functions;
pub mod log_derivative;
pub mod mandel;
pub mod maps;
pub mod mean;
pub mod transport;

pub use error::SpdError;
pub use functions::{
    Eigen, SYMMETRY_TOLERANCE, SqrtPair, check_spd, check_symmetric, cond, det, expm, inv_sqrtm,
    logm, powm, spd_eigen, sqrt_and_inv_sqrt, sqrtm, symmetric_eigen,
};
pub use log_derivative::LogDerivative;
pub use mandel::{mandel, mandel_dim, mandel_element, mandel_len, mandel3, unmandel, unmandel3};
pub use maps::{SpdPoint, distance, exp_map, geodesic, log_map};
pub use mean::{covariance_tensor, frechet_mean, weighted_frechet_mean};
pub use transport::{
    transport, transport_map, transport_map_from, transport_matrix, transport_matrix_from,
};

#[cfg(test)]
mod tests;
