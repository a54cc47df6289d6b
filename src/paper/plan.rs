//! The jobs of the paper folder, planned from the shipped scenarios and sweeps: the
//! figure-6 runs, the hierarchies, the reference variants, the human analyses and every
//! run of the sweeps, each scenario scaled by the option's time scale.

use std::path::{Path, PathBuf};

use super::jobs::{Job, RunJob};
use super::{
    C5_RUN, C5_UNTRACKED_RUN, FIGURE6_RUNS, Figure6Run, HIERARCHY_RUNS, PaperError, PaperOptions,
    SM_RIGHT_ARM_RUN, SM_RUN, SWEEPS, stem,
};
use crate::experiment::sweep::{RunSpec, Sweep, write_manifest};
use crate::human::synthetic::Participant;
use crate::scenario::{self, Scenario, ScenarioError, TransferTask};

/// Everything `mantra paper` runs, and what its outputs need of the shipped files.
pub struct Plan {
    /// The jobs, each run once.
    pub jobs: Vec<Job>,
    /// The figure-6 entries and whether each scenario is in the repository.
    pub figure6: Vec<(Figure6Run, bool)>,
    /// The sweeps of [`SWEEPS`].
    pub sweeps: Vec<PaperSweep>,
    /// The SM switching run's scenario ([`SM_RUN`]).
    pub sm: Scenario,
    /// The C5 fixed-grasp run's scenario ([`C5_RUN`]).
    pub c5: Scenario,
}

/// A sweep of the paper folder: its expansion and the job key of each run.
pub struct PaperSweep {
    /// The sweep file under `scenarios/sweeps/`.
    pub file: &'static str,
    /// Its expansion.
    pub sweep: Sweep,
}

impl PaperSweep {
    /// The job key of a run of the sweep (`sweeps/SWEEP/RUN`).
    pub fn key(&self, spec: &RunSpec) -> String {
        format!("sweeps/{}/{}", stem(self.file), spec.name)
    }
}

/// The key of the shipped run `name` (`runs/NAME`).
pub fn run_key(name: &str) -> String {
    format!("runs/{name}")
}

impl Plan {
    /// Loads every shipped scenario and sweep of the paper folder, and prepares each
    /// sweep's folder (stale runs removed, manifest written).
    pub fn new(options: &PaperOptions) -> Result<Plan, PaperError> {
        let (repo, scale) = (options.repo.as_path(), options.time_scale);
        let mut jobs = Vec::new();
        let mut figure6 = Vec::new();
        for entry in FIGURE6_RUNS {
            let present = repo.join("scenarios").join(entry.file).is_file();
            figure6.push((*entry, present));
            if present {
                let s = load_scenario(repo, entry.file, scale)?;
                add_run(&mut jobs, run_key(stem(entry.file)), s);
            }
        }
        for file in HIERARCHY_RUNS {
            let s = load_scenario(repo, file, scale)?;
            add_run(&mut jobs, run_key(stem(file)), s);
        }
        let sm = load_scenario(repo, &format!("{SM_RUN}.yaml"), scale)?;
        let c5 = load_scenario(repo, &format!("{C5_RUN}.yaml"), scale)?;
        for (base, name, key, value) in [
            (
                C5_RUN,
                C5_UNTRACKED_RUN,
                "control.gains.manipulability",
                serde_json::json!(0.0),
            ),
            (
                SM_RUN,
                SM_RIGHT_ARM_RUN,
                "control.ellipsoid_joints",
                serde_json::json!(["right_arm"]),
            ),
        ] {
            let s = variant(repo, base, name, key, value, scale)?;
            add_run(&mut jobs, run_key(name), s);
        }
        for s in [&sm, &c5] {
            let (participant, samples) = participant(s)?;
            jobs.push(Job::Human {
                task: s.task,
                participant,
                samples,
            });
        }
        let sweeps = SWEEPS
            .into_iter()
            .map(|file| plan_sweep(&mut jobs, options, file))
            .collect::<Result<_, _>>()?;
        Ok(Plan {
            jobs,
            figure6,
            sweeps,
            sm,
            c5,
        })
    }
}

/// Adds the run `key` of `scenario` unless a run of that key is planned already.
fn add_run(jobs: &mut Vec<Job>, key: String, scenario: Scenario) {
    if !jobs
        .iter()
        .any(|j| matches!(j, Job::Run(r) if r.key == key))
    {
        jobs.push(Job::Run(Box::new(RunJob { key, scenario })));
    }
}

/// Loads the shipped sweep `file`, adds its runs and prepares its folder.
fn plan_sweep(
    jobs: &mut Vec<Job>,
    options: &PaperOptions,
    file: &'static str,
) -> Result<PaperSweep, PaperError> {
    let path = options.repo.join("scenarios/sweeps").join(file);
    if !path.is_file() {
        return Err(PaperError::Missing {
            path,
            what: "a shipped sweep".into(),
        });
    }
    let sweep = Sweep::load(&path)?;
    let paper_sweep = PaperSweep { file, sweep };
    for spec in &paper_sweep.sweep.runs {
        let s = scaled(
            spec.scenario.clone(),
            &paper_sweep.sweep.base,
            options.time_scale,
        )?;
        add_run(jobs, paper_sweep.key(spec), s);
    }
    let dir = options.out.join("sweeps").join(stem(file));
    remove_stale_runs(&dir, &paper_sweep.sweep)?;
    write_manifest(&paper_sweep.sweep, &dir)?;
    Ok(paper_sweep)
}

/// The error of the scenario file at `path`.
fn scenario_error(path: &Path) -> impl Fn(ScenarioError) -> PaperError + '_ {
    move |e| PaperError::Scenario {
        path: path.to_path_buf(),
        source: Box::new(e),
    }
}

/// A resolved scenario with its duration, switch time and reach time multiplied by `scale`.
fn scaled(value: serde_json::Value, path: &Path, scale: f64) -> Result<Scenario, PaperError> {
    let err = scenario_error(path);
    let s = Scenario::from_value(value.clone(), path).map_err(&err)?;
    if scale == 1.0 {
        return Ok(s);
    }
    let mut v = value;
    let mut set = |key: &str, x: f64| scenario::set_key(&mut v, key, serde_json::json!(x));
    set("control.duration", s.control.duration * scale).map_err(&err)?;
    set("control.switch_time", s.control.switch_time * scale).map_err(&err)?;
    if let Some(r) = s.control.reach_time {
        set("control.reach_time", r * scale).map_err(&err)?;
    }
    Scenario::from_value(v, path).map_err(err)
}

/// The shipped scenario `file` (under `scenarios/`), scaled by `scale`.
fn load_scenario(repo: &Path, file: &str, scale: f64) -> Result<Scenario, PaperError> {
    let path = repo.join("scenarios").join(file);
    if !path.is_file() {
        return Err(PaperError::Missing {
            path,
            what: "a shipped scenario".into(),
        });
    }
    let value = scenario::load_value(&path).map_err(scenario_error(&path))?;
    scaled(value, &path, scale)
}

/// The shipped scenario `base` renamed `name` with `key` set to `value`.
fn variant(
    repo: &Path,
    base: &str,
    name: &str,
    key: &str,
    value: serde_json::Value,
    scale: f64,
) -> Result<Scenario, PaperError> {
    let path = repo.join("scenarios").join(format!("{base}.yaml"));
    let error = scenario_error(&path);
    let mut scenario = scenario::load_value(&path).map_err(&error)?;
    scenario::set_key(&mut scenario, "name", serde_json::json!(name))
        .and_then(|_| scenario::set_key(&mut scenario, key, value))
        .map_err(error)?;
    scaled(scenario, &path, scale)
}

/// The synthetic participant a scenario learns from, and its samples per action.
pub fn participant(s: &Scenario) -> Result<(Participant, usize), PaperError> {
    let syn = s
        .demonstrations
        .synthetic
        .clone()
        .ok_or_else(|| PaperError::NotSynthetic {
            path: PathBuf::from(format!("scenarios/{}.yaml", s.name)),
        })?;
    let task = match syn.task.unwrap_or(s.task) {
        TransferTask::Sm => crate::human::DemonstratedTask::SM,
        TransferTask::C5 => crate::human::DemonstratedTask::C5,
    };
    Ok((
        Participant {
            task,
            stature: syn.stature,
            trials: syn.trials,
            seed: syn.seed,
        },
        syn.samples,
    ))
}

/// Removes the run folders of an earlier version of a sweep (sub-folders of `dir` with a
/// `summary.json` whose name is no run of `sweep`), so that the folder never mixes two.
fn remove_stale_runs(dir: &Path, sweep: &Sweep) -> Result<(), PaperError> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if path.join("summary.json").is_file() && !sweep.runs.iter().any(|r| r.name == name) {
            std::fs::remove_dir_all(&path)
                .map_err(|source| PaperError::StaleRun { path, source })?;
        }
    }
    Ok(())
}
