//! Gaussian mixture regression on R x S++ with parallel transport of the covariances
//! (method.md section 5): the desired SPD matrix and its conditional covariance at a
//! normalized time t.

use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DVector, DefaultAllocator, DimDiff, DimSub, OMatrix, U1};

use super::LearnError;
use super::gmm::{Gmm, log_sum_exp};
use crate::spd::{self, SpdPoint, mandel, transport_map_from, unmandel};

/// Number of fixed-point iterations of the GMR estimate per query.
pub const GMR_ITERATIONS: usize = 10;

/// One GMR output: the estimate and its conditional covariance in the tangent space at it.
#[derive(Debug, Clone, PartialEq)]
pub struct Regression<D: DimSub<U1>>
where
    DefaultAllocator: Allocator<D, D>,
{
    /// The query time.
    pub t: f64,
    /// The estimated SPD matrix `M_hat(t)`.
    pub mean: OMatrix<f64, D, D>,
    /// Conditional covariance (Mandel, `D (D + 1) / 2` square) at `mean`:
    /// `sum_k h_k (Sigma'_MM - Sigma'_Mt Sigma'_tM / Sigma'_tt + u_k u_k^T) - u u^T`.
    pub covariance: DMatrix<f64>,
}

/// One component's part of a GMR estimate at the current point (Mandel coordinates).
struct ComponentEstimate {
    /// Its tangent estimate `u_k`.
    u: DVector<f64>,
    /// Its transported cross-covariance `Sigma'_k,Mt`.
    cross: DVector<f64>,
    /// The transport `T` from its mean to the current point.
    transport: DMatrix<f64>,
}

/// A GMR query engine over a learned [`Gmm`]. It carries the previous output as the start
/// of the next query (method.md section 5); [`Gmr::reset`] forgets it.
pub struct Gmr<'a, D: DimSub<U1>>
where
    DefaultAllocator: Allocator<D, D>,
{
    gmm: &'a Gmm<D>,
    points: Vec<SpdPoint<D>>,
    previous: Option<OMatrix<f64, D, D>>,
}

impl<'a, D: DimSub<U1>> Gmr<'a, D>
where
    D: Send + Sync,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
    OMatrix<f64, D, D>: Send + Sync,
{
    /// Prepares the regression (validates every component mean).
    pub fn new(gmm: &'a Gmm<D>) -> Result<Self, LearnError> {
        if gmm.components.is_empty() {
            return Err(LearnError::NoData("the model has no state".into()));
        }
        let points = gmm
            .components
            .iter()
            .enumerate()
            .map(|(k, c)| {
                SpdPoint::new(&c.mean_m).map_err(|source| LearnError::Spd {
                    context: format!("mean of state {k}"),
                    source,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(Gmr {
            gmm,
            points,
            previous: None,
        })
    }

    /// Forgets the previous output: the next query starts again from the most active mean.
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// Activations `h_k ~ prior_k N(t; mu_t,k, Sigma_k,tt)`, normalized to sum to one.
    pub fn activations(&self, t: f64) -> Vec<f64> {
        let log_h: Vec<f64> = self
            .gmm
            .components
            .iter()
            .map(|c| {
                let var = c.covariance[(0, 0)];
                let d = t - c.mean_t;
                c.prior.ln() - 0.5 * ((2.0 * std::f64::consts::PI * var).ln() + d * d / var)
            })
            .collect();
        let lse = log_sum_exp(&log_h);
        log_h.iter().map(|l| (l - lse).exp()).collect()
    }

    /// The GMR estimate at normalized time `t` (method.md section 5): start from the previous
    /// output (or the mean of the most active state), then [`GMR_ITERATIONS`] times:
    /// transport every `Sigma_k` from `mu_M,k` to the estimate x (`Sigma'_k = T Sigma_k T^T`,
    /// time block unchanged), `u_k = Log_x(mu_M,k) + Sigma'_k,Mt / Sigma'_k,tt (t - mu_t,k)`,
    /// `u = sum_k h_k u_k`, `x <- Exp_x(u)`. The conditional covariance is evaluated at the
    /// final estimate.
    pub fn regress(&mut self, t: f64) -> Result<Regression<D>, LearnError> {
        if !t.is_finite() {
            return Err(LearnError::BadSetting {
                name: "t",
                reason: format!("query time {t} is not finite"),
            });
        }
        let h = self.activations(t);
        let mut x = match &self.previous {
            Some(x) => x.clone(),
            None => {
                let best = h
                    .iter()
                    .enumerate()
                    .fold(
                        (0, f64::NEG_INFINITY),
                        |acc, (k, &v)| {
                            if v > acc.1 { (k, v) } else { acc }
                        },
                    )
                    .0;
                self.gmm.components[best].mean_m.clone()
            }
        };
        let context = |source| LearnError::Spd {
            context: format!("GMR at t = {t}"),
            source,
        };
        let mut step = 0;
        let covariance = loop {
            let here = SpdPoint::new(&x).map_err(context)?;
            if step == GMR_ITERATIONS {
                break self.conditional_covariance(&here, &h, t).map_err(context)?;
            }
            let u = self.tangent_estimate(&here, &h, t).map_err(context)?;
            let u_m: OMatrix<f64, D, D> = unmandel(&u).map_err(context)?;
            x = here.exp(&u_m).map_err(context)?;
            step += 1;
        };
        self.previous = Some(x.clone());
        Ok(Regression {
            t,
            mean: x,
            covariance,
        })
    }

    /// Component `k`'s tangent estimate at `here`, `u_k = Log_x(mu_M,k) + Sigma'_k,Mt /
    /// Sigma'_k,tt (t - mu_t,k)`, and its transported cross-covariance `Sigma'_k,Mt = T
    /// Sigma_k,Mt` (`T` the transport from `mu_M,k` to `here`), with `T` itself.
    fn component_estimate(
        &self,
        k: usize,
        here: &SpdPoint<D>,
        t: f64,
    ) -> Result<ComponentEstimate, spd::SpdError> {
        let (c, point) = (&self.gmm.components[k], &self.points[k]);
        let m = self.gmm.tangent_dim() - 1;
        let tm = transport_map_from(point, here.point())?;
        let s_mt = &tm * c.covariance.view((1, 0), (m, 1));
        let mut uk = mandel(&here.log(point.point())?)?;
        uk += &s_mt * ((t - c.mean_t) / c.covariance[(0, 0)]);
        Ok(ComponentEstimate {
            u: uk,
            cross: s_mt.column(0).into_owned(),
            transport: tm,
        })
    }

    /// `u = sum_k h_k u_k` at `here` (the fixed-point update of [`Self::regress`]).
    fn tangent_estimate(
        &self,
        here: &SpdPoint<D>,
        h: &[f64],
        t: f64,
    ) -> Result<DVector<f64>, spd::SpdError> {
        let mut u = DVector::zeros(self.gmm.tangent_dim() - 1);
        for (k, &hk) in h.iter().enumerate() {
            if hk != 0.0 {
                u += self.component_estimate(k, here, t)?.u * hk;
            }
        }
        Ok(u)
    }

    /// The conditional covariance at `here`: `sum_k h_k (Sigma'_MM - Sigma'_Mt Sigma'_tM /
    /// Sigma'_tt + u_k u_k^T) - u u^T` with `Sigma'_MM = T Sigma_MM T^T`, symmetrized.
    fn conditional_covariance(
        &self,
        here: &SpdPoint<D>,
        h: &[f64],
        t: f64,
    ) -> Result<DMatrix<f64>, spd::SpdError> {
        let m = self.gmm.tangent_dim() - 1;
        let mut u = DVector::zeros(m);
        let mut second = DMatrix::zeros(m, m);
        for (k, &hk) in h.iter().enumerate() {
            if hk == 0.0 {
                continue;
            }
            let ComponentEstimate {
                u: uk,
                cross: s_mt,
                transport: tm,
            } = self.component_estimate(k, here, t)?;
            let c = &self.gmm.components[k];
            let s_mm = &tm * c.covariance.view((1, 1), (m, m)) * tm.transpose();
            u += &uk * hk;
            let conditional =
                s_mm - &s_mt * s_mt.transpose() / c.covariance[(0, 0)] + &uk * uk.transpose();
            second += conditional * hk;
        }
        let covariance = second - &u * u.transpose();
        Ok((&covariance + covariance.transpose()) * 0.5)
    }
}
