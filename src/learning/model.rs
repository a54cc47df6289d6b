//! The model file: a learned [`Gmm`] as YAML (serde-saphyr), with its priors, means,
//! covariances, training settings and log-likelihood after each EM iteration.
//!
//! ```yaml
//! format: mantra-gmm-spd
//! dimension: 3              # D, the SPD matrices are D x D
//! settings: { states: 6, iterations: 10, regularization: 0.0001, mean_steps: 10 }
//! actions: [Ca, Pl, Fm]
//! demonstrations: 15
//! samples: 900
//! initial_log_likelihood: 1234.5
//! log_likelihood: [1300.2, ...]          # after each EM iteration
//! components:
//!   - prior: 0.16
//!     mean_t: 0.08
//!     mean_m: [[..3..], [..3..], [..3..]]     # rows
//!     covariance: [[..7..], ...]             # rows; index 0 time, then Mandel order
//! ```

use std::path::Path;

use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DefaultAllocator, DimDiff, DimSub, Dyn, OMatrix, U1};
use serde::{Deserialize, Serialize};

use super::LearnError;
use super::gmm::{Component, Gmm, GmmSettings};
use crate::spd::{self, mandel_len};

/// The `format` tag of model files.
pub const MODEL_FORMAT: &str = "mantra-gmm-spd";

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    format: String,
    dimension: usize,
    settings: GmmSettings,
    #[serde(default)]
    actions: Vec<String>,
    demonstrations: usize,
    samples: usize,
    initial_log_likelihood: f64,
    log_likelihood: Vec<f64>,
    components: Vec<ComponentFile>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ComponentFile {
    prior: f64,
    mean_t: f64,
    mean_m: Vec<Vec<f64>>,
    covariance: Vec<Vec<f64>>,
}

fn rows_of(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

fn matrix_of(rows: &[Vec<f64>], n: usize, what: &str) -> Result<DMatrix<f64>, String> {
    if rows.len() != n || rows.iter().any(|r| r.len() != n) {
        return Err(format!("{what} must be {n} x {n}"));
    }
    Ok(DMatrix::from_fn(n, n, |i, j| rows[i][j]))
}

impl<D: DimSub<U1>> Gmm<D>
where
    D: Send + Sync,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
    OMatrix<f64, D, D>: Send + Sync,
{
    /// The model as YAML text (see the module documentation for the layout).
    pub fn to_yaml(&self) -> Result<String, LearnError> {
        let file = ModelFile {
            format: MODEL_FORMAT.into(),
            dimension: self.components.first().map_or(0, |c| c.mean_m.nrows()),
            settings: self.settings.clone(),
            actions: self.actions.clone(),
            demonstrations: self.demonstrations,
            samples: self.samples,
            initial_log_likelihood: self.initial_log_likelihood,
            log_likelihood: self.log_likelihood.clone(),
            components: self
                .components
                .iter()
                .map(|c| ComponentFile {
                    prior: c.prior,
                    mean_t: c.mean_t,
                    mean_m: c
                        .mean_m
                        .row_iter()
                        .map(|r| r.iter().copied().collect())
                        .collect(),
                    covariance: rows_of(&c.covariance),
                })
                .collect(),
        };
        serde_saphyr::to_string(&file).map_err(|e| LearnError::ModelFile {
            path: "<model>".into(),
            reason: e.to_string(),
        })
    }

    /// Parses and validates a model from YAML text; `path` names it in errors. Checks the
    /// format tag, that `dimension` is D (for static D), the matrix sizes, SPD means,
    /// positive-definite covariances and priors that sum to one.
    pub fn from_yaml(text: &str, path: &str) -> Result<Self, LearnError> {
        let bad = |reason: String| LearnError::ModelFile {
            path: path.into(),
            reason,
        };
        let file: ModelFile = serde_saphyr::from_str(text).map_err(|e| bad(e.to_string()))?;
        if file.format != MODEL_FORMAT {
            return Err(bad(format!(
                "format is {:?}, expected {MODEL_FORMAT:?}",
                file.format
            )));
        }
        let n = file.dimension;
        if n == 0 || D::try_to_usize().is_some_and(|d| d != n) {
            return Err(bad(format!(
                "dimension {n} does not fit this use (expected {})",
                D::try_to_usize().map_or("at least 1".into(), |d| d.to_string())
            )));
        }
        if file.components.is_empty() {
            return Err(bad("the model has no component".into()));
        }
        if file.components.len() != file.settings.states {
            return Err(bad(format!(
                "{} components but settings.states is {}",
                file.components.len(),
                file.settings.states
            )));
        }
        let dim = D::from_usize(n);
        let mut components = Vec::new();
        for (k, c) in file.components.iter().enumerate() {
            let at = |reason: String| bad(format!("component {k}: {reason}"));
            if !(c.prior.is_finite() && c.prior > 0.0) {
                return Err(at(format!("prior {} is not positive", c.prior)));
            }
            if !c.mean_t.is_finite() {
                return Err(at(format!("mean_t {} is not finite", c.mean_t)));
            }
            let m = matrix_of(&c.mean_m, n, "mean_m").map_err(at)?;
            let mean_m = OMatrix::<f64, D, D>::from_fn_generic(dim, dim, |i, j| m[(i, j)]);
            spd::check_spd(&mean_m).map_err(|e| at(format!("mean_m: {e}")))?;
            let covariance =
                matrix_of(&c.covariance, 1 + mandel_len(n), "covariance").map_err(at)?;
            spd::check_spd::<Dyn>(&covariance).map_err(|e| at(format!("covariance: {e}")))?;
            components.push(Component {
                prior: c.prior,
                mean_t: c.mean_t,
                mean_m,
                covariance,
            });
        }
        let sum: f64 = components.iter().map(|c| c.prior).sum();
        if (sum - 1.0).abs() > 1e-6 {
            return Err(bad(format!("priors sum to {sum}, not 1")));
        }
        Ok(Gmm {
            components,
            settings: file.settings,
            actions: file.actions,
            demonstrations: file.demonstrations,
            samples: file.samples,
            initial_log_likelihood: file.initial_log_likelihood,
            log_likelihood: file.log_likelihood,
        })
    }

    /// Writes the model to `path` atomically ([`crate::io::write_atomic`]).
    pub fn save(&self, path: &Path) -> Result<(), LearnError> {
        let text = self.to_yaml()?;
        crate::io::write_atomic(path, text.as_bytes()).map_err(|e| LearnError::ModelFile {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })
    }

    /// Reads and validates a model file.
    pub fn load(path: &Path) -> Result<Self, LearnError> {
        let text = std::fs::read_to_string(path).map_err(|e| LearnError::ModelFile {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::from_yaml(&text, &path.display().to_string())
    }
}
