//! Why `mantra attainable` could not measure a run.

use std::path::PathBuf;

use crate::experiment::ExperimentError;
use crate::scenario::ScenarioError;
use crate::spd::SpdError;
use crate::trace::TraceError;

/// An error of the attainable optimum.
#[derive(Debug, thiserror::Error)]
pub enum AttainableError {
    /// The run folder's scenario could not be loaded.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// Its trace or summary could not be read or written.
    #[error(transparent)]
    Trace(#[from] TraceError),
    /// The run could not be prepared or simulated again.
    #[error(transparent)]
    Experiment(#[from] ExperimentError),
    /// A desired or current ellipsoid is not SPD.
    #[error("{0}")]
    Spd(#[from] SpdError),
    /// The folder has no trace rows.
    #[error("{}: the trace has no rows: nothing to measure", path.display())]
    EmptyTrace {
        /// The trace file.
        path: PathBuf,
    },
    /// Simulating the run's scenario again did not give its trace.
    #[error(
        "{}: row {row} (t = {t} s): manip_dist is {stored} in the trace but {again} when the \
         scenario is simulated again; the run was made by another build or machine: run it \
         again with `mantra run {} --out {}`",
        trace.display(),
        scenario.display(),
        folder.display()
    )]
    NotReproduced {
        /// The trace file.
        trace: PathBuf,
        /// The scenario file.
        scenario: PathBuf,
        /// The run folder.
        folder: PathBuf,
        /// The first row that differs (1-based data row).
        row: usize,
        /// Its time, s.
        t: f64,
        /// The traced value (NaN when the trace ended there).
        stored: f64,
        /// The value simulated again (NaN when the simulation ended there).
        again: f64,
    },
    /// A sweep folder that is no reach map.
    #[error("{}: {message}", path.display())]
    Sweep {
        /// The folder or run.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An option out of its range.
    #[error("{flag} must be at least {least}, got {got}")]
    Option {
        /// The flag.
        flag: &'static str,
        /// The smallest accepted value.
        least: usize,
        /// The value given.
        got: usize,
    },
}
