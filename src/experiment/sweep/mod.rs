//! Sweeps: many runs of one base scenario, in parallel, one output folder per run and one
//! `summary.csv` row per run.
//!
//! A sweep file (YAML; paths relative to the sweep file's folder):
//!
//! ```yaml
//! base: ../sm_prescrewing.yaml          # the base scenario
//! set: {control.duration: 2.0}          # keys set for every run (optional)
//! grid:                                 # every combination of these values (optional)
//!   control.switch_time: [0.5, 1.0, 1.5]
//! variants:                             # explicit variants, combined with the grid (optional)
//!   - {control.hierarchy: position_first}
//!   - {control.hierarchy: switching, control.switch_time: 1.0}
//! repetitions: 2                        # runs per combination with seeds base, base+1, ...
//! seed_key: demonstrations.synthetic.seed   # the key the repetitions change (default)
//! ```
//!
//! The runs are the product grid x variants x repetitions, in a fixed order (grid keys in
//! name order, the last key fastest; then variants in file order; then repetitions). Run
//! `k` (0-based) is named `NNN_key-value_...` from its parameters and belongs to shard
//! `k mod N`, so `--shard I/N` slices are deterministic and disjoint. The sweep folder
//! holds `runs.json` (every run's index, name and parameters), so that [`collect`] can
//! name, and still report, the runs of a shard that wrote no summary.
//!
//! One concern a file: `expand.rs` (the sweep file and its runs), `shard.rs` (the slices),
//! `manifest.rs` (`runs.json`), `runner.rs` (the runs on worker threads), `summary.rs`
//! (`summary.csv` as typed rows, and its table for a terminal) and `collect.rs` (merging
//! the shards' summaries).

mod collect;
mod expand;
mod manifest;
mod runner;
mod shard;
mod summary;

pub use collect::{Collected, collect};
use expand::value_text;
pub use expand::{RunSpec, Sweep};
pub use manifest::write_manifest;
pub use runner::{RunOutcome, SweepOptions, run_experiment, run_experiments, run_sweep};
pub use shard::Shard;
pub use summary::{RunFigures, SummaryRow, SweepSummary};

use std::path::PathBuf;

use crate::scenario;

/// The most runs a sweep may have unless the user raises the limit (`--max-runs N`): every
/// run's scenario is built and validated before anything runs.
pub const DEFAULT_MAX_RUNS: usize = 10_000;
/// The default key changed by repetitions.
pub const DEFAULT_SEED_KEY: &str = "demonstrations.synthetic.seed";
/// The merged summary of a sweep.
pub const SUMMARY_CSV: &str = "summary.csv";
/// The parameters of a run, in its folder.
pub const PARAMS_FILE: &str = "params.json";
/// The error of a run that failed before producing a summary, in its folder.
pub const ERROR_FILE: &str = "error.txt";
/// The list of a sweep's runs (index, name, parameters), in the sweep folder: collect
/// reads it to name and report the runs of shards that wrote no summary.
pub const RUNS_FILE: &str = "runs.json";
/// The cache of learned models shared by a sweep's runs, in the sweep folder.
pub const CACHE_DIR: &str = ".cache";

/// An error of a sweep file, of its expansion, of shards or of collecting.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A file could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What happened.
        message: String,
    },
    /// The sweep file does not parse (syntax, unknown key, wrong type).
    #[error("{}: {message}", path.display())]
    Parse {
        /// The sweep file.
        path: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A key of the sweep is not a scenario key, or its value does not fit.
    #[error("{}: {section} key `{key}`: {source}", path.display())]
    Key {
        /// The sweep file.
        path: PathBuf,
        /// `set`, `grid`, `variants[i]` or `seed_key`.
        section: String,
        /// The dotted key.
        key: String,
        /// The scenario module's error.
        source: Box<scenario::ScenarioError>,
    },
    /// The grid or the variants leave nothing to run.
    #[error("{}: empty grid: {message}", path.display())]
    Empty {
        /// The sweep file.
        path: PathBuf,
        /// What is empty.
        message: String,
    },
    /// A run's scenario does not validate (an out-of-range value).
    #[error("{}: run {name}: {source}", path.display())]
    Invalid {
        /// The sweep file.
        path: PathBuf,
        /// The run's name.
        name: String,
        /// The scenario error.
        source: Box<scenario::ScenarioError>,
    },
    /// The sweep has more runs than allowed; counted before anything is expanded.
    #[error(
        "{}: the sweep has {} runs, more than the limit of {limit}: make the grid smaller, or \
         pass `--max-runs {}` to run them all",
        path.display(),
        RunCount(*runs),
        RunCount(*runs)
    )]
    TooLarge {
        /// The sweep file.
        path: PathBuf,
        /// Its number of runs (`None`: more than `usize::MAX`).
        runs: Option<usize>,
        /// The limit in force.
        limit: usize,
    },
    /// A `--shard I/N` that is malformed or out of range.
    #[error("--shard `{0}`: expected I/N with 0 <= I < N (for example 0/4)")]
    Shard(String),
    /// Collect found missing or inconsistent shard summaries.
    #[error("{}: {message}", dir.display())]
    Collect {
        /// The sweep output folder.
        dir: PathBuf,
        /// What is missing.
        message: String,
    },
}

/// A run count for messages: the number, or `more than usize::MAX`.
struct RunCount(Option<usize>);

impl std::fmt::Display for RunCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(n) => write!(f, "{n}"),
            None => write!(f, "more than {}", usize::MAX),
        }
    }
}

#[cfg(test)]
mod tests;
