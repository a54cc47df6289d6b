//! `PaperError`: what stops `mantra paper`, each variant with the file or the job at fault
//! and the error of the module that failed (kept as its source).

use std::path::PathBuf;

use super::claims::ClaimError;
use super::sm_posture::PostureError;
use crate::attainable::AttainableError;
use crate::experiment::ExperimentError;
use crate::experiment::sweep::SweepError;
use crate::human::analysis::AnalysisError;
use crate::human::synthetic::SyntheticError;
use crate::plot::PlotError;
use crate::scenario::ScenarioError;
use crate::trace::TraceError;

/// An error of `mantra paper`.
#[derive(Debug, thiserror::Error)]
pub enum PaperError {
    /// A shipped file is missing.
    #[error("{}: missing ({what}); run `mantra paper` from the repository's root or pass --repo", .path.display())]
    Missing {
        /// The file.
        path: PathBuf,
        /// What it is.
        what: String,
    },
    /// A scenario does not load or validate.
    #[error("{}: {source}", .path.display())]
    Scenario {
        /// The scenario or sweep file.
        path: PathBuf,
        /// Why (boxed: the error stays small).
        #[source]
        source: Box<ScenarioError>,
    },
    /// The scenario of figures 4 and 5 does not learn from the synthetic participant.
    #[error("{}: the figures 4/5 need a scenario that learns from the synthetic participant", .path.display())]
    NotSynthetic {
        /// The scenario file.
        path: PathBuf,
    },
    /// A sweep file does not load.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// The worker threads could not be started.
    #[error("worker threads: {0}")]
    Threads(#[source] rayon::ThreadPoolBuildError),
    /// The synthetic participant could not demonstrate.
    #[error("{job}: {source}")]
    Demonstrations {
        /// The analysis (`human/TASK`).
        job: String,
        /// Why.
        #[source]
        source: SyntheticError,
    },
    /// The statistics of the demonstrations could not be computed.
    #[error("{job}: {source}")]
    Analysis {
        /// The analysis (`human/TASK`).
        job: String,
        /// Why.
        #[source]
        source: AnalysisError,
    },
    /// A run could not produce a trace.
    #[error("{run}: {source}")]
    Run {
        /// The run's key (`runs/NAME`, `sweeps/SWEEP/RUN`).
        run: String,
        /// Why (boxed: the error stays small).
        #[source]
        source: Box<ExperimentError>,
    },
    /// The attainable optimum of a run could not be measured or written.
    #[error("{run}: attainable: {source}")]
    Attainable {
        /// The run's key.
        run: String,
        /// Why (boxed: the error stays small).
        #[source]
        source: Box<AttainableError>,
    },
    /// A sweep run's trace lacks the after-switch figures' columns.
    #[error("{run}: {source}")]
    AfterSwitch {
        /// The run's key.
        run: String,
        /// Why.
        #[source]
        source: TraceError,
    },
    /// The posture of the SM run (torso joint, forearm) could not be measured.
    #[error("{run}: {source}")]
    Posture {
        /// The run's key.
        run: String,
        /// Why.
        #[source]
        source: PostureError,
    },
    /// A claim could not be evaluated.
    #[error("claims: {0}")]
    Claims(#[from] ClaimError),
    /// An output could not be written.
    #[error("{}: {source}", .path.display())]
    Output {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A figure could not be drawn or written.
    #[error("{}: {source}", .path.display())]
    Figure {
        /// The figure file.
        path: PathBuf,
        /// Why.
        #[source]
        source: PlotError,
    },
    /// A run folder of an earlier version of a sweep could not be removed.
    #[error("{}: cannot remove a stale run: {source}", .path.display())]
    StaleRun {
        /// The run folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}
