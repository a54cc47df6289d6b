//! Weighted Frechet (Karcher) mean and the covariance tensor of a set of SPD matrices
//! (method.md section 2).

use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DefaultAllocator, DimDiff, DimSub, OMatrix, U1};

use super::SpdError;
use super::functions::{check_same_dim, check_spd};
use super::mandel::mandel;
use super::maps::SpdPoint;

/// Convergence threshold on the whitened norm `||X^-1/2 u X^-1/2||_F` of the tangent mean
/// `u` (scale free, hence relative).
pub const FRECHET_TOLERANCE: f64 = 1e-12;

/// Iteration cap of the Frechet mean.
pub const FRECHET_MAX_ITERATIONS: usize = 50;

/// Tolerance on `|sum w_n - 1|` for the weights of [`weighted_frechet_mean`].
pub const WEIGHT_SUM_TOLERANCE: f64 = 1e-9;

fn check_samples<D: DimSub<U1>>(
    samples: &[OMatrix<f64, D, D>],
    operation: &'static str,
    needed: usize,
) -> Result<(), SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    if samples.len() < needed {
        return Err(SpdError::TooFewSamples {
            operation,
            needed,
            got: samples.len(),
        });
    }
    for (index, s) in samples.iter().enumerate() {
        check_same_dim(&samples[0], s).map_err(|e| e.at_sample(index))?;
        check_spd(s).map_err(|e| e.at_sample(index))?;
    }
    Ok(())
}

/// Weighted Frechet mean `argmin_X sum_n w_n d(X, Sigma_n)^2` by the fixed-point iteration
/// `X <- Exp_X( sum_n w_n Log_X(Sigma_n) )` started at the first sample, until the whitened
/// norm of the tangent mean is below [`FRECHET_TOLERANCE`] or after
/// [`FRECHET_MAX_ITERATIONS`] iterations. Weights must be finite, non-negative, one per
/// sample and sum to one (within [`WEIGHT_SUM_TOLERANCE`]).
pub fn weighted_frechet_mean<D: DimSub<U1>>(
    samples: &[OMatrix<f64, D, D>],
    weights: &[f64],
) -> Result<OMatrix<f64, D, D>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    check_samples(samples, "the Frechet mean", 1)?;
    if weights.len() != samples.len() {
        return Err(SpdError::InvalidWeights {
            reason: format!("{} weights for {} samples", weights.len(), samples.len()),
        });
    }
    if let Some(i) = weights.iter().position(|w| !w.is_finite() || *w < 0.0) {
        return Err(SpdError::InvalidWeights {
            reason: format!("weight {i} is {}", weights[i]),
        });
    }
    let sum: f64 = weights.iter().sum();
    if (sum - 1.0).abs() > WEIGHT_SUM_TOLERANCE {
        return Err(SpdError::InvalidWeights {
            reason: format!("they sum to {sum}, not 1"),
        });
    }
    let mut x = samples[0].clone();
    for _ in 0..FRECHET_MAX_ITERATIONS {
        let p = SpdPoint::new(&x)?;
        let mut u = OMatrix::<f64, D, D>::zeros_generic(x.shape_generic().0, x.shape_generic().1);
        for (s, &w) in samples.iter().zip(weights) {
            if w > 0.0 {
                u += p.whitened_log(s)? * w;
            }
        }
        if u.norm() < FRECHET_TOLERANCE {
            break;
        }
        x = p.exp_whitened(&u)?;
    }
    Ok(x)
}

/// Frechet mean with equal weights `1 / N` (see [`weighted_frechet_mean`]).
pub fn frechet_mean<D: DimSub<U1>>(
    samples: &[OMatrix<f64, D, D>],
) -> Result<OMatrix<f64, D, D>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let w = vec![1.0 / samples.len().max(1) as f64; samples.len()];
    weighted_frechet_mean(samples, &w)
}

/// Covariance tensor in Mandel form in the tangent space at `mean`:
/// `S = 1/(N-1) sum_n vec(Log_mean(Sigma_n)) vec(Log_mean(Sigma_n))^T`
/// (`D (D + 1) / 2` square; needs `N >= 2`).
pub fn covariance_tensor<D: DimSub<U1>>(
    samples: &[OMatrix<f64, D, D>],
    mean: &OMatrix<f64, D, D>,
) -> Result<DMatrix<f64>, SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    check_samples(samples, "the covariance tensor", 2)?;
    let p = SpdPoint::new(mean)?;
    let m = super::mandel::mandel_len(mean.nrows());
    let mut s = DMatrix::zeros(m, m);
    for (index, x) in samples.iter().enumerate() {
        let v = mandel(&p.log(x).map_err(|e| e.at_sample(index))?)?;
        s.ger(1.0, &v, &v, 1.0);
    }
    Ok(s / (samples.len() - 1) as f64)
}
