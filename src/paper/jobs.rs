//! The jobs of the paper folder carried out in one worker pool: each human analysis writes
//! its demonstrations and statistics, each run its folder; what they gave is collected by
//! key for the figures, comparisons and claims.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::{PaperError, write};
use crate::experiment::{self, RunOptions, RunReport};
use crate::human::analysis::{Analysis, analyze};
use crate::human::synthetic::{Participant, demonstrate};
use crate::scenario::{Scenario, TransferTask};
use crate::trace::compare::LoadedRun;

/// One simulation of the paper folder.
#[derive(Debug, Clone)]
pub struct RunJob {
    /// Folder relative to the output folder (`runs/NAME`, `sweeps/SWEEP/RUN`).
    pub key: String,
    /// The scenario, scaled.
    pub scenario: Scenario,
}

/// One unit of work of the pool.
pub enum Job {
    /// The statistics of a synthetic participant's demonstrations (figures 4 and 5).
    Human {
        /// The task demonstrated.
        task: TransferTask,
        /// The participant.
        participant: Participant,
        /// Samples per action.
        samples: usize,
    },
    /// A simulation.
    Run(Box<RunJob>),
}

impl Job {
    /// The job's name in progress messages and errors (`human/TASK`, or the run's key).
    fn name(&self) -> String {
        match self {
            Job::Human { task, .. } => format!("human/{}", task.as_str()),
            Job::Run(r) => r.key.clone(),
        }
    }
}

/// What one job gave.
enum Done {
    Human(TransferTask, Box<Analysis>),
    Run(String, Box<RunReport>),
}

/// What the jobs gave, by task and by run key.
pub struct Results {
    /// The human analyses, by task (`sm`, `c5`).
    pub analyses: BTreeMap<&'static str, Analysis>,
    /// The run reports, by key.
    pub reports: BTreeMap<String, RunReport>,
    /// The runs that failed (`KEY: error`), in the order they ended.
    pub failed: Vec<String>,
}

impl Results {
    /// The report of the run `key` (a planned run).
    pub fn report(&self, key: &str) -> &RunReport {
        &self.reports[key]
    }

    /// The run `key` as a row of a comparison (its folder under `out`).
    pub fn loaded_run(&self, out: &Path, key: &str) -> LoadedRun {
        let r = self.report(key);
        LoadedRun {
            name: key.rsplit('/').next().unwrap_or(key).to_string(),
            dir: out.join(key),
            summary: r.summary.clone(),
            trace: Some(r.trace.clone()),
        }
    }
}

/// Carries out every job in `pool` (outputs under `out`, the runs' shared cache in
/// `cache`), with a progress bar on standard error when `progress`.
pub fn run_all(
    pool: &rayon::ThreadPool,
    jobs: &[Job],
    out: &Path,
    cache: &Path,
    progress: bool,
) -> Result<Results, PaperError> {
    let bar = progress_bar(progress, jobs.len());
    let failures = Mutex::new(Vec::new());
    let done: Vec<Result<Done, PaperError>> = pool.install(|| {
        jobs.par_iter()
            .map(|job| {
                let result = execute(job, out, cache);
                if let Ok(Done::Run(key, report)) = &result
                    && let Some(e) = &report.summary.error
                {
                    failures
                        .lock()
                        .expect("not poisoned")
                        .push(format!("{key}: {e}"));
                }
                bar.set_message(job.name());
                bar.inc(1);
                result
            })
            .collect()
    });
    bar.finish_and_clear();
    let mut results = Results {
        analyses: BTreeMap::new(),
        reports: BTreeMap::new(),
        failed: failures.into_inner().expect("not poisoned"),
    };
    for d in done {
        match d? {
            Done::Human(task, a) => {
                results.analyses.insert(task.as_str(), *a);
            }
            Done::Run(key, r) => {
                results.reports.insert(key, *r);
            }
        }
    }
    Ok(results)
}

/// The bar of `len` jobs (hidden unless `shown`).
fn progress_bar(shown: bool, len: usize) -> ProgressBar {
    let bar = if shown {
        ProgressBar::new(len as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs and analyses, {elapsed} {msg}")
            .expect("a valid template"),
    );
    bar
}

/// Carries out one job: an analysis writes its demonstrations and statistics under
/// `human/`, a run its outputs under its key.
fn execute(job: &Job, out: &Path, cache: &Path) -> Result<Done, PaperError> {
    match job {
        Job::Human {
            task,
            participant,
            samples,
        } => {
            let demos = demonstrate(participant, *samples).map_err(|source| {
                PaperError::Demonstrations {
                    job: job.name(),
                    source,
                }
            })?;
            let analysis = analyze(&demos).map_err(|source| PaperError::Analysis {
                job: job.name(),
                source,
            })?;
            let dir = out.join("human").join(task.as_str());
            write(&dir.join("demonstrations.csv"), &demos.to_csv())?;
            write(&dir.join("stats.csv"), &analysis.stats_csv())?;
            Ok(Done::Human(*task, Box::new(analysis)))
        }
        Job::Run(r) => {
            let options = RunOptions {
                out: out.join(&r.key),
                // Claims S5 and S6 read the joints of the SM run's trace.
                joints: true,
                progress: false,
                cache_dir: Some(cache.to_path_buf()),
                observers: Default::default(),
            };
            let report =
                experiment::run(&r.scenario, &options).map_err(|source| PaperError::Run {
                    run: r.key.clone(),
                    source: Box::new(source),
                })?;
            Ok(Done::Run(r.key.clone(), Box::new(report)))
        }
    }
}
