//! Gaussian mixture model on R x S++ (method.md section 5): time-based k-bins
//! initialization and a fixed number of EM iterations with Gauss-Newton means.
//!
//! A data point is `(t_n, M_n)`; its tangent vector at component k is
//! `u_kn = [t_n - mu_t,k ; mandel(Log_mu_M,k(M_n))]` (length `1 + D (D + 1) / 2`, 7 for
//! 3 x 3 ellipsoids); each component has a prior, a mean `(mu_t, mu_M)` and a covariance
//! `Sigma_k` in the tangent space at its mean.

use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DVector, DefaultAllocator, DimDiff, DimSub, OMatrix, U1};
use rayon::prelude::*;

use super::LearnError;
use super::data::{TimedSample, TrainingData};
use crate::spd::{self, SpdPoint, frechet_mean, mandel, mandel_len};

/// Training settings of [`Gmm::fit`] (defaults of method.md section 5).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GmmSettings {
    /// Number of states (Gaussian components) K.
    pub states: usize,
    /// Number of EM iterations (fixed, no convergence test). Default 10.
    pub iterations: usize,
    /// Regularization added to every covariance: `Sigma_k += regularization I`. Default 1e-4.
    pub regularization: f64,
    /// Gauss-Newton steps of each component mean per M-step. Default 10.
    pub mean_steps: usize,
}

impl GmmSettings {
    /// The defaults of method.md section 5 with `states` components.
    pub fn new(states: usize) -> Self {
        GmmSettings {
            states,
            iterations: 10,
            regularization: 1e-4,
            mean_steps: 10,
        }
    }

    fn validate(&self) -> Result<(), LearnError> {
        if self.states == 0 {
            return Err(LearnError::BadSetting {
                name: "states",
                reason: "must be at least 1".into(),
            });
        }
        if self.mean_steps == 0 {
            return Err(LearnError::BadSetting {
                name: "mean_steps",
                reason: "must be at least 1".into(),
            });
        }
        if !(self.regularization.is_finite() && self.regularization > 0.0) {
            return Err(LearnError::BadSetting {
                name: "regularization",
                reason: format!("must be finite and positive, got {}", self.regularization),
            });
        }
        Ok(())
    }
}

/// One Gaussian of the mixture.
#[derive(Debug, Clone, PartialEq)]
pub struct Component<D: DimSub<U1>>
where
    DefaultAllocator: Allocator<D, D>,
{
    /// Prior (mixing weight); the priors sum to one.
    pub prior: f64,
    /// Time part of the mean, `mu_t`.
    pub mean_t: f64,
    /// SPD part of the mean, `mu_M`.
    pub mean_m: OMatrix<f64, D, D>,
    /// Covariance in the tangent space at the mean, `(1 + D (D + 1) / 2)` square; index 0 is
    /// time, then the Mandel coordinates of method.md section 1.
    pub covariance: DMatrix<f64>,
}

/// A GMM on R x S++ learned by [`Gmm::fit`], with its training record.
#[derive(Debug, Clone, PartialEq)]
pub struct Gmm<D: DimSub<U1>>
where
    DefaultAllocator: Allocator<D, D>,
{
    /// The K components.
    pub components: Vec<Component<D>>,
    /// The settings it was trained with.
    pub settings: GmmSettings,
    /// The actions of the training data (empty when unknown or all).
    pub actions: Vec<String>,
    /// Number of demonstrations it was trained on.
    pub demonstrations: usize,
    /// Number of samples it was trained on.
    pub samples: usize,
    /// Total log-likelihood `sum_n ln sum_k prior_k N(u_kn; 0, Sigma_k)` of the training
    /// data under the k-bins initialization.
    pub initial_log_likelihood: f64,
    /// The same after each EM iteration (length `settings.iterations`).
    pub log_likelihood: Vec<f64>,
}

/// A component prepared for evaluating its density: cached mean, Cholesky factor.
struct Prepared<D: DimSub<U1>>
where
    DefaultAllocator: Allocator<D, D>,
{
    point: SpdPoint<D>,
    mean_t: f64,
    log_prior: f64,
    /// `-0.5 (d ln 2 pi + ln det Sigma)`.
    log_norm: f64,
    cholesky: nalgebra::Cholesky<f64, nalgebra::Dyn>,
}

fn spd_context(context: impl Into<String>) -> impl FnOnce(spd::SpdError) -> LearnError {
    let context = context.into();
    move |source| LearnError::Spd { context, source }
}

/// Tangent vector `[t - mu_t ; mandel(Log_mu(M))]` of a sample at a component mean.
fn tangent<D: DimSub<U1>>(
    point: &SpdPoint<D>,
    mean_t: f64,
    sample: &TimedSample<D>,
) -> Result<DVector<f64>, spd::SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let v = mandel(&point.log(&sample.m)?)?;
    let mut u = DVector::zeros(1 + v.len());
    u[0] = sample.t - mean_t;
    u.rows_mut(1, v.len()).copy_from(&v);
    Ok(u)
}

fn prepare<D: DimSub<U1>>(k: usize, c: &Component<D>) -> Result<Prepared<D>, LearnError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let point = SpdPoint::new(&c.mean_m).map_err(spd_context(format!("mean of state {k}")))?;
    let d = c.covariance.nrows() as f64;
    let cholesky = c
        .covariance
        .clone()
        .cholesky()
        .ok_or_else(|| LearnError::Covariance {
            state: k,
            context: "Cholesky factorization failed".into(),
        })?;
    let log_det = 2.0
        * cholesky
            .l_dirty()
            .diagonal()
            .iter()
            .map(|x| x.ln())
            .sum::<f64>();
    Ok(Prepared {
        point,
        mean_t: c.mean_t,
        log_prior: c.prior.ln(),
        log_norm: -0.5 * (d * (2.0 * std::f64::consts::PI).ln() + log_det),
        cholesky,
    })
}

/// Squared Mahalanobis norm `u^T Sigma^-1 u` from the Cholesky factor `Sigma = L L^T`
/// (kept free of the SPD dimension: the tangent space is dynamic).
fn mahalanobis(cholesky: &nalgebra::Cholesky<f64, nalgebra::Dyn>, u: &DVector<f64>) -> f64 {
    let l: &DMatrix<f64> = cholesky.l_dirty();
    l.solve_lower_triangular(u)
        .map_or(f64::INFINITY, |z: DVector<f64>| z.norm_squared())
}

/// `ln N(u; 0, Sigma)` from the prepared Cholesky factor.
fn log_gaussian<D: DimSub<U1>>(p: &Prepared<D>, u: &DVector<f64>) -> f64
where
    DefaultAllocator: Allocator<D, D>,
{
    p.log_norm - 0.5 * mahalanobis(&p.cholesky, u)
}

/// `ln sum_i exp(x_i)` without overflow.
pub(crate) fn log_sum_exp(x: &[f64]) -> f64 {
    let max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if max == f64::NEG_INFINITY {
        return max;
    }
    max + x.iter().map(|v| (v - max).exp()).sum::<f64>().ln()
}

impl<D: DimSub<U1>> Gmm<D>
where
    D: Send + Sync,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
    OMatrix<f64, D, D>: Send + Sync,
{
    /// Size of the tangent vectors, `1 + D (D + 1) / 2`.
    pub fn tangent_dim(&self) -> usize {
        self.components.first().map_or(0, |c| c.covariance.nrows())
    }

    /// Learns the GMM of method.md section 5 from `data`:
    ///
    /// 1. time-based k-bins: every demonstration of `N_d` samples is cut at
    ///    `round(linspace(0, N_d, K + 1))`; bin k of all demonstrations gives prior
    ///    `count_k / N`, `mu_t` the mean time, `mu_M` the Frechet mean of its matrices and
    ///    `Sigma_k = 1/(count_k - 1) sum u u^T + regularization I`;
    /// 2. `settings.iterations` EM iterations: E-step
    ///    `gamma_kn = prior_k N(u_kn; 0, Sigma_k) / sum_j prior_j N(u_jn; 0, Sigma_j)`,
    ///    `h_kn = gamma_kn / sum_n gamma_kn`; M-step `prior_k = sum_n gamma_kn / N`, the mean
    ///    by `settings.mean_steps` Gauss-Newton steps `u = sum_n h_kn u_kn`,
    ///    `mu_t += u_t`, `mu_M = Exp_mu_M(u_M)`, then
    ///    `Sigma_k = sum_n h_kn u_kn u_kn^T + regularization I`.
    ///
    /// Deterministic (no random initialization). Errors name the demonstration and sample
    /// of a bad input, or the state and iteration where learning broke down.
    pub fn fit(data: &TrainingData<D>, settings: &GmmSettings) -> Result<Gmm<D>, LearnError> {
        settings.validate()?;
        let samples = check_data(data, settings.states)?;
        let mut gmm = initialize(data, settings, samples)?;
        let flat: Vec<&TimedSample<D>> = data.demonstrations.iter().flatten().collect();
        let mut log_likelihood = Vec::with_capacity(settings.iterations);
        let (mut gamma, initial) = gmm.e_step(&flat)?;
        for iteration in 1..=settings.iterations {
            gmm.m_step(&flat, &gamma, iteration)?;
            let (g, ll) = gmm.e_step(&flat)?;
            gamma = g;
            log_likelihood.push(ll);
        }
        gmm.initial_log_likelihood = initial;
        gmm.log_likelihood = log_likelihood;
        Ok(gmm)
    }

    /// Total log-likelihood of `samples` under the model (as recorded during training).
    pub fn log_likelihood_of(&self, samples: &[TimedSample<D>]) -> Result<f64, LearnError> {
        let flat: Vec<&TimedSample<D>> = samples.iter().collect();
        Ok(self.e_step(&flat)?.1)
    }

    /// E-step: responsibilities `gamma[k][n]` and the total log-likelihood.
    fn e_step(&self, flat: &[&TimedSample<D>]) -> Result<(Vec<Vec<f64>>, f64), LearnError> {
        let prepared = self
            .components
            .iter()
            .enumerate()
            .map(|(k, c)| prepare(k, c))
            .collect::<Result<Vec<_>, _>>()?;
        // log L_kn, computed per state in parallel (each state's work is independent).
        let log_l: Vec<Vec<f64>> = prepared
            .par_iter()
            .enumerate()
            .map(|(k, p)| {
                flat.iter()
                    .enumerate()
                    .map(|(n, s)| {
                        let u = tangent(&p.point, p.mean_t, s)
                            .map_err(spd_context(format!("sample {n} at state {k}")))?;
                        Ok(p.log_prior + log_gaussian(p, &u))
                    })
                    .collect::<Result<Vec<f64>, LearnError>>()
            })
            .collect::<Result<_, _>>()?;
        let k_count = log_l.len();
        let mut gamma = vec![vec![0.0; flat.len()]; k_count];
        let mut total = 0.0;
        let mut column = vec![0.0; k_count];
        for n in 0..flat.len() {
            for k in 0..k_count {
                column[k] = log_l[k][n];
            }
            let lse = log_sum_exp(&column);
            if !lse.is_finite() {
                return Err(LearnError::NoData(format!(
                    "sample {n} has zero likelihood under every state"
                )));
            }
            total += lse;
            for k in 0..k_count {
                gamma[k][n] = (column[k] - lse).exp();
            }
        }
        Ok((gamma, total))
    }

    /// M-step: priors, Gauss-Newton means and covariances from the responsibilities.
    fn m_step(
        &mut self,
        flat: &[&TimedSample<D>],
        gamma: &[Vec<f64>],
        iteration: usize,
    ) -> Result<(), LearnError> {
        let n_total = flat.len() as f64;
        let settings = self.settings.clone();
        let updated: Vec<Component<D>> = self
            .components
            .par_iter()
            .enumerate()
            .map(|(k, c)| {
                let g = &gamma[k];
                let sum: f64 = g.iter().sum();
                if !(sum > 0.0 && sum.is_finite()) {
                    return Err(LearnError::EmptyState {
                        state: k,
                        iteration,
                    });
                }
                let h: Vec<f64> = g.iter().map(|x| x / sum).collect();
                weighted_moments(flat, &h, sum / n_total, (c.mean_t, &c.mean_m), &settings)
                    .map_err(spd_context(format!("state {k}, EM iteration {iteration}")))
            })
            .collect::<Result<_, _>>()?;
        self.components = updated;
        Ok(())
    }
}

/// The component of prior `prior` with the Gauss-Newton mean (`settings.mean_steps` steps
/// from `(t0, m0)`) and the regularized weighted covariance
/// `sum_n h_n u_n u_n^T + regularization I` at that mean.
fn weighted_moments<D: DimSub<U1>>(
    flat: &[&TimedSample<D>],
    h: &[f64],
    prior: f64,
    (t0, m0): (f64, &OMatrix<f64, D, D>),
    settings: &GmmSettings,
) -> Result<Component<D>, spd::SpdError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let mut mean_t = t0;
    let mut point = SpdPoint::new(m0)?;
    for _ in 0..settings.mean_steps {
        // u = sum_n h_n u_n, with the SPD part accumulated in the whitened frame.
        let mut u_t = 0.0;
        let (rows, cols) = m0.shape_generic();
        let mut w = OMatrix::<f64, D, D>::zeros_generic(rows, cols);
        for (s, &hn) in flat.iter().zip(h) {
            if hn == 0.0 {
                continue;
            }
            u_t += hn * (s.t - mean_t);
            w += point.whitened_log(&s.m)? * hn;
        }
        mean_t += u_t;
        point = SpdPoint::new(&point.exp_whitened(&w)?)?;
    }
    let dim = 1 + mandel_len(m0.nrows());
    let mut covariance = DMatrix::identity(dim, dim) * settings.regularization;
    for (s, &hn) in flat.iter().zip(h) {
        if hn == 0.0 {
            continue;
        }
        let u = tangent(&point, mean_t, s)?;
        covariance.ger(hn, &u, &u, 1.0);
    }
    let covariance = (&covariance + covariance.transpose()) * 0.5;
    Ok(Component {
        prior,
        mean_t,
        mean_m: point.point().clone(),
        covariance,
    })
}

/// Validates the data; returns the total sample count.
fn check_data<D: DimSub<U1>>(data: &TrainingData<D>, states: usize) -> Result<usize, LearnError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    if data.demonstrations.is_empty() || data.is_empty() {
        return Err(LearnError::NoData("no demonstration sample".into()));
    }
    let reference = &data
        .demonstrations
        .iter()
        .flatten()
        .next()
        .map(|s| s.m.clone());
    for (demo, samples) in data.demonstrations.iter().enumerate() {
        if samples.len() < states {
            return Err(LearnError::TooManyStates {
                states,
                detail: format!("demonstration {demo} has {} samples", samples.len()),
            });
        }
        for (sample, s) in samples.iter().enumerate() {
            if !s.t.is_finite() {
                return Err(LearnError::BadTime {
                    location: data.locate(demo, sample),
                    t: s.t,
                });
            }
            if let Some(r) = reference
                && r.shape() != s.m.shape()
            {
                return Err(LearnError::BadSample {
                    location: data.locate(demo, sample),
                    source: spd::SpdError::DimensionMismatch {
                        expected: r.nrows(),
                        got: s.m.nrows(),
                    },
                });
            }
            spd::check_spd(&s.m).map_err(|source| LearnError::BadSample {
                location: data.locate(demo, sample),
                source,
            })?;
        }
    }
    Ok(data.len())
}

/// Time-based k-bins initialization (see [`Gmm::fit`]).
fn initialize<D: DimSub<U1>>(
    data: &TrainingData<D>,
    settings: &GmmSettings,
    total: usize,
) -> Result<Gmm<D>, LearnError>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    let k_count = settings.states;
    let mut bins: Vec<Vec<&TimedSample<D>>> = vec![Vec::new(); k_count];
    for samples in &data.demonstrations {
        let n = samples.len() as f64;
        let edge = |j: usize| (j as f64 * n / k_count as f64).round() as usize;
        for (k, bin) in bins.iter_mut().enumerate() {
            bin.extend(samples[edge(k)..edge(k + 1)].iter());
        }
    }
    let mut components = Vec::with_capacity(k_count);
    for (k, bin) in bins.iter().enumerate() {
        if bin.len() < 2 {
            return Err(LearnError::TooManyStates {
                states: k_count,
                detail: format!("k-bin {k} holds {} sample(s)", bin.len()),
            });
        }
        let count = bin.len() as f64;
        let mean_t = bin.iter().map(|s| s.t).sum::<f64>() / count;
        let matrices: Vec<OMatrix<f64, D, D>> = bin.iter().map(|s| s.m.clone()).collect();
        let context = format!("k-bins initialization of state {k}");
        let mean_m = frechet_mean(&matrices).map_err(spd_context(context.clone()))?;
        let point = SpdPoint::new(&mean_m).map_err(spd_context(context.clone()))?;
        let dim = 1 + mandel_len(mean_m.nrows());
        let mut covariance = DMatrix::zeros(dim, dim);
        for s in bin {
            let u = tangent(&point, mean_t, s).map_err(spd_context(context.clone()))?;
            covariance.ger(1.0, &u, &u, 1.0);
        }
        covariance /= count - 1.0;
        covariance += DMatrix::identity(dim, dim) * settings.regularization;
        let covariance = (&covariance + covariance.transpose()) * 0.5;
        components.push(Component {
            prior: count / total as f64,
            mean_t,
            mean_m,
            covariance,
        });
    }
    Ok(Gmm {
        components,
        settings: settings.clone(),
        actions: data.actions.clone(),
        demonstrations: data.demonstrations.len(),
        samples: total,
        initial_log_likelihood: f64::NAN,
        log_likelihood: Vec::new(),
    })
}
