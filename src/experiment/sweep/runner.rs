//! The parallel runner: the runs of a sweep (or of one shard) on a pool of worker threads,
//! each into its own folder, failures recorded without stopping the others, `--resume`
//! skipping the runs whose outputs are complete.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::{
    CACHE_DIR, ERROR_FILE, PARAMS_FILE, RunSpec, SUMMARY_CSV, Shard, Sweep, SweepError,
    SweepSummary, write_manifest,
};
use crate::experiment::{ExperimentError, RunOptions};
use crate::io::write_atomic;
use crate::observe::Observers;
use crate::scenario::Scenario;
use crate::trace::summary::{RunStatus, Summary};

/// What happened to one run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// The run.
    pub spec: RunSpec,
    /// Its summary, when it got one (completed, or failed inside the control loop).
    pub summary: Option<Summary>,
    /// The error of a run that failed before producing a summary.
    pub error: Option<String>,
    /// Whether it was skipped because its outputs were complete (`--resume`).
    pub resumed: bool,
}

impl RunOutcome {
    /// The error of a failed run (failed inside the control loop, or before it produced a
    /// summary); `None` for a completed run.
    pub fn failure(&self) -> Option<String> {
        match (&self.summary, &self.error) {
            (Some(s), _) if s.status == RunStatus::Failed => {
                Some(s.error.clone().unwrap_or_default())
            }
            (Some(_), _) => None,
            (None, e) => Some(e.clone().unwrap_or_default()),
        }
    }
}

/// How to carry out a sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Output folder: one sub-folder per run, and the summary.
    pub out: PathBuf,
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// Skip runs whose `summary.json` exists.
    pub resume: bool,
    /// Only this slice of the runs.
    pub shard: Option<Shard>,
    /// Show a progress bar (on standard error, only on a terminal).
    pub progress: bool,
}

/// Runs the sweep's runs (those of the shard) in parallel with `run_one(spec, dir)`, which
/// writes the run's outputs into `dir` and returns its summary, or an error when the run
/// could not produce one; the sweep writes `dir/summary.json` last (and `dir/error.txt`
/// for an error), so `--resume` skips exactly the runs with a `summary.json`. Failures are
/// recorded, never stop the other runs. Writes `runs.json` (see [`write_manifest`]) first,
/// `summary.csv` (or the shard's summary file) last, and returns the outcomes in sweep
/// order.
pub fn run_sweep<F>(
    sweep: &Sweep,
    options: &SweepOptions,
    run_one: F,
) -> Result<Vec<RunOutcome>, SweepError>
where
    F: Fn(&RunSpec, &Path) -> Result<Summary, ExperimentError> + Sync,
{
    write_manifest(sweep, &options.out)?;
    let selected: Vec<&RunSpec> = sweep
        .runs
        .iter()
        .filter(|r| options.shard.is_none_or(|s| s.contains(r.index)))
        .collect();
    let bar = if options.progress {
        ProgressBar::new(selected.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} [eta {eta}] {msg}")
            .expect("a valid template"),
    );
    let failures = Mutex::new(0usize);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.max(1))
        .build()
        .map_err(|e| SweepError::Io {
            path: options.out.clone(),
            message: format!("cannot start the worker threads: {e}"),
        })?;
    let outcomes: Vec<RunOutcome> = pool.install(|| {
        selected
            .par_iter()
            .map(|spec| {
                let dir = options.out.join(&spec.name);
                let summary_path = dir.join("summary.json");
                if options.resume
                    && let Ok(summary) = Summary::read(&summary_path)
                {
                    bar.inc(1);
                    return RunOutcome {
                        spec: (*spec).clone(),
                        summary: Some(summary),
                        error: None,
                        resumed: true,
                    };
                }
                let params: serde_json::Map<String, serde_json::Value> =
                    spec.params.iter().cloned().collect();
                let prepared = std::fs::create_dir_all(&dir)
                    .map_err(|source| ExperimentError::Output {
                        path: dir.clone(),
                        source,
                    })
                    .and_then(|_| {
                        let _ = std::fs::remove_file(dir.join(ERROR_FILE));
                        let path = dir.join(PARAMS_FILE);
                        write_atomic(
                            &path,
                            serde_json::to_string_pretty(&params)
                                .expect("JSON values serialize")
                                .as_bytes(),
                        )
                        .map_err(|source| ExperimentError::Output { path, source })
                    });
                // The summary is (re)written here, last, so that its presence marks a
                // run whose outputs are complete.
                let result = prepared
                    .and_then(|_| run_one(spec, &dir))
                    .and_then(|summary| {
                        summary
                            .write(&summary_path)
                            .map_err(ExperimentError::SummaryFile)
                            .map(|_| summary)
                    });
                let outcome = match result {
                    Ok(summary) => RunOutcome {
                        spec: (*spec).clone(),
                        summary: Some(summary),
                        error: None,
                        resumed: false,
                    },
                    Err(error) => {
                        let error = error.to_string();
                        let _ = write_atomic(&dir.join(ERROR_FILE), error.as_bytes());
                        RunOutcome {
                            spec: (*spec).clone(),
                            summary: None,
                            error: Some(error),
                            resumed: false,
                        }
                    }
                };
                let failed = outcome
                    .summary
                    .as_ref()
                    .is_none_or(|s| s.status == RunStatus::Failed);
                if failed {
                    let mut n = failures.lock().expect("not poisoned");
                    *n += 1;
                    bar.set_message(format!("{n} failed"));
                }
                bar.inc(1);
                outcome
            })
            .collect()
    });
    bar.finish_and_clear();
    let file = match options.shard {
        Some(s) => s.summary_file(),
        None => SUMMARY_CSV.to_string(),
    };
    SweepSummary::of(&sweep.param_names, &outcomes).write(&options.out.join(file))?;
    Ok(outcomes)
}

/// One run of a sweep as an experiment: its scenario built from `spec.scenario` (relative
/// paths from the base scenario file `base`), [`crate::experiment::run`] into `dir`, learned
/// models cached in `cache`.
pub fn run_experiment(
    base: &Path,
    cache: &Path,
    spec: &RunSpec,
    dir: &Path,
    observers: &Observers,
) -> Result<Summary, ExperimentError> {
    let scenario = Scenario::from_value(spec.scenario.clone(), base)?;
    let options = RunOptions {
        out: dir.to_path_buf(),
        joints: false,
        progress: false,
        cache_dir: Some(cache.to_path_buf()),
        observers: observers.clone(),
    };
    crate::experiment::run(&scenario, &options).map(|report| report.summary)
}

/// [`run_sweep`] with every run an experiment ([`run_experiment`], each with fresh
/// `observers`: with the Rerun recorder, each run writes its recording), the learned models shared through the cache folder
/// `OUT/.cache`: what `mantra sweep` runs.
pub fn run_experiments(
    sweep: &Sweep,
    options: &SweepOptions,
    observers: &Observers,
) -> Result<Vec<RunOutcome>, SweepError> {
    let cache = options.out.join(CACHE_DIR);
    run_sweep(sweep, options, |spec, dir| {
        run_experiment(&sweep.base, &cache, spec, dir, observers)
    })
}
