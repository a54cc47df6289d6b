//! The error of learning, regression and of the model and profile files.

use std::path::PathBuf;

use crate::spd::SpdError;

/// Why learning, regression or reading a model / profile refused its input.
#[derive(Debug, thiserror::Error)]
pub enum LearnError {
    /// No demonstration, or no sample at all.
    #[error("no training data: {0}")]
    NoData(String),
    /// A sample's time is not finite.
    #[error("{location}: time {t} is not finite")]
    BadTime {
        /// The sample: file line when known, demonstration and sample index (zero-based).
        location: String,
        /// The time.
        t: f64,
    },
    /// A sample's matrix is not SPD, or its size differs from the others.
    #[error("{location}: {source}")]
    BadSample {
        /// The sample: file line when known, demonstration and sample index (zero-based).
        location: String,
        /// Why the matrix was refused.
        #[source]
        source: SpdError,
    },
    /// More states than the data can support (every k-bin needs samples).
    #[error(
        "{states} states need at least {states} samples in every demonstration and 2 per state; {detail}"
    )]
    TooManyStates {
        /// Requested number of states.
        states: usize,
        /// Which demonstration or bin is short.
        detail: String,
    },
    /// A training setting out of range.
    #[error("invalid setting {name}: {reason}")]
    BadSetting {
        /// The setting.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A state received no responsibility at all (its Gaussians underflowed everywhere).
    #[error("state {state} lost all its data at EM iteration {iteration}; use fewer states")]
    EmptyState {
        /// Zero-based state index.
        state: usize,
        /// One-based EM iteration.
        iteration: usize,
    },
    /// A covariance lost positive definiteness.
    #[error("covariance of state {state} is not positive definite ({context})")]
    Covariance {
        /// Zero-based state index.
        state: usize,
        /// Where it happened.
        context: String,
    },
    /// An SPD operation failed during learning or regression.
    #[error("{context}: {source}")]
    Spd {
        /// Where it happened.
        context: String,
        /// The SPD error.
        #[source]
        source: SpdError,
    },
    /// A model file (YAML) that cannot be read or is inconsistent.
    #[error("{}: {reason}", path.display())]
    ModelFile {
        /// The file.
        path: PathBuf,
        /// What is wrong (with line and column for YAML syntax errors).
        reason: String,
    },
    /// A profile file (CSV) that cannot be read or is inconsistent.
    #[error("{}: row {row}: {reason}", path.display())]
    ProfileFile {
        /// The file.
        path: PathBuf,
        /// One-based line of the file (the header is line 1).
        row: usize,
        /// What is wrong.
        reason: String,
    },
}
