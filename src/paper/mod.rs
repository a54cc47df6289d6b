//! `mantra paper`: every result of the paper that mantra covers, regenerated from the
//! repository's shipped scenarios and sweeps into one folder, with an `index.md` that
//! shows each figure next to the claims it supports (method.md section 7).
//!
//! The folder holds the human statistics of the synthetic participant the shipped
//! scenarios learn from (figures 4 and 5), the run figures (figure 6) of [`FIGURE6_RUNS`],
//! the three SM hierarchies side by side ([`HIERARCHY_RUNS`]), the sweeps of [`SWEEPS`] and
//! `claims.csv`, the paper's qualitative claims with the measured figure of each and its
//! verdict ([`claims`]), computed from the runs. Every run, analysis and figure is an
//! independent job of one worker pool; files are written atomically and `index.md` last
//! (an earlier one is removed first, so an index always describes a complete folder).

pub mod after_switch;
pub mod claims;
mod index;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::attainable::{self, AttainableError, AttainableOptions};
use crate::experiment::sweep::{
    RunOutcome, RunSpec, Sweep, SweepError, SweepSummary, write_manifest,
};
use crate::experiment::{self, RunOptions};
use crate::figures::{AnalysisFigure, ErrorTracesFigure, TransferFigure};
use crate::human::analysis::{Analysis, analyze};
use crate::human::synthetic::{Participant, demonstrate};
use crate::io::write_atomic;
use crate::kinematics::{self, BaseKind, Configuration, Model};
use crate::plot::save_figure;
use crate::scenario::{self, Scenario, TransferTask};
use crate::trace::compare::{ComparisonTable, RunRecord};
use crate::trace::{AttainableSummary, Summary, Trace};
use after_switch::AfterSwitchRow;
use claims::{Claim, SmRun};

/// A run drawn in the layout of the paper's figure 6.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Figure6Run {
    /// The scenario file under `scenarios/`; a file that is not in the repository is left
    /// out (the index says so).
    pub file: &'static str,
    /// The caption in the index.
    pub caption: &'static str,
}

/// The runs of figure 6, in index order. Adding a shipped scenario here adds its run, its
/// figure and its place in the index.
pub const FIGURE6_RUNS: &[Figure6Run] = &[
    Figure6Run {
        file: "sm_prescrewing.yaml",
        caption: "SM pre-screwing, switching hierarchy (manipulability first, then position first)",
    },
    Figure6Run {
        file: "c5_carrying.yaml",
        caption: "C5 carrying, fixed grasp (both hands held, as in the paper)",
    },
    Figure6Run {
        file: "c5_carrying_relative.yaml",
        caption: "C5 carrying, relative grasp (the hands keep their relative pose and may move together)",
    },
];

/// The SM switching run of the claims S1-S6 (a [`FIGURE6_RUNS`] entry).
pub const SM_RUN: &str = "sm_prescrewing";
/// The C5 fixed-grasp run of the claims C1, C2.
pub const C5_RUN: &str = "c5_carrying";
/// The C5 relative-grasp run of claim C3, when shipped.
pub const C5_RELATIVE_RUN: &str = "c5_carrying_relative";
/// The SM switching run with the ellipsoid of the right arm alone (`ellipsoid_joints:
/// [right_arm]`), the second variant of claim S4.
pub const SM_RIGHT_ARM_RUN: &str = "sm_prescrewing_right_arm";
/// The C5 fixed-grasp run without the manipulability task (`K_M = 0`), the reference of
/// claims C1, C2.
pub const C5_UNTRACKED_RUN: &str = "c5_carrying_untracked";

/// The three SM hierarchies side by side: manipulability first, switching, position first.
pub const HIERARCHY_RUNS: [&str; 3] = [
    "sm_manipulability_first.yaml",
    "sm_prescrewing.yaml",
    "sm_position_first.yaml",
];

/// The sweep of the switch time.
pub const SWITCH_TIME_SWEEP: &str = "switch_time.yaml";
/// The sweep of what the SM tracking after the switch depends on.
pub const AFTER_SWITCH_SWEEP: &str = "sm_after_switch.yaml";
/// The sweeps under `scenarios/sweeps/`, each into `sweeps/NAME/`.
pub const SWEEPS: [&str; 2] = [SWITCH_TIME_SWEEP, AFTER_SWITCH_SWEEP];

/// The torso joint whose rotation claim S5 measures.
pub const TORSO_JOINT: &str = "torso_yaw";
/// The right elbow joint: the forearm of claim S6 goes from it to the hand.
pub const RIGHT_ELBOW_JOINT: &str = "j_arm2_4";

/// How `mantra paper` is carried out.
#[derive(Debug, Clone)]
pub struct PaperOptions {
    /// The repository (its `scenarios/` folder).
    pub repo: PathBuf,
    /// The output folder.
    pub out: PathBuf,
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// Show a progress bar on standard error.
    pub progress: bool,
    /// Factor on every run's duration, switch time and reach time (1: the paper's
    /// setting; smaller for a quick check, which the index states).
    pub time_scale: f64,
}

/// What `mantra paper` produced.
#[derive(Debug, Clone)]
pub struct PaperReport {
    /// The index file.
    pub index: PathBuf,
    /// Every claim with its measured figure and verdict.
    pub claims: Vec<Claim>,
    /// The simulation runs carried out.
    pub runs: usize,
    /// Runs that failed (name and error).
    pub failed: Vec<String>,
    /// Wall time of the whole command, s.
    pub wall_time_s: f64,
}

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
    #[error("{}: {message}", .path.display())]
    Scenario {
        /// The scenario or sweep file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A sweep file does not load.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A run could not produce a trace, or an analysis failed.
    #[error("{name}: {message}")]
    Job {
        /// The run or analysis.
        name: String,
        /// Why.
        message: String,
    },
    /// An output could not be written.
    #[error("{}: {message}", .path.display())]
    Output {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
}

/// One simulation of the paper folder.
#[derive(Debug, Clone)]
struct RunJob {
    /// Folder relative to the output folder (`runs/NAME`, `sweeps/SWEEP/RUN`).
    key: String,
    scenario: Scenario,
    joints: bool,
}

/// One unit of work of the pool.
enum Job {
    Human {
        task: TransferTask,
        participant: Participant,
        samples: usize,
    },
    Run(Box<RunJob>),
}

impl Job {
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
    Run(String, Box<experiment::RunReport>),
}

/// A resolved scenario with its duration, switch time and reach time multiplied by `scale`.
fn scaled(value: serde_json::Value, path: &Path, scale: f64) -> Result<Scenario, PaperError> {
    let err = |e: scenario::ScenarioError| PaperError::Scenario {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let s = Scenario::from_value(value.clone(), path).map_err(err)?;
    if scale == 1.0 {
        return Ok(s);
    }
    let mut v = value;
    let mut set = |key: &str, x: f64| scenario::set_key(&mut v, key, serde_json::json!(x));
    set("control.duration", s.control.duration * scale).map_err(err)?;
    set("control.switch_time", s.control.switch_time * scale).map_err(err)?;
    if let Some(r) = s.control.reach_time {
        set("control.reach_time", r * scale).map_err(err)?;
    }
    Scenario::from_value(v, path).map_err(err)
}

fn load_scenario(repo: &Path, file: &str, scale: f64) -> Result<Scenario, PaperError> {
    let path = repo.join("scenarios").join(file);
    if !path.is_file() {
        return Err(PaperError::Missing {
            path,
            what: "a shipped scenario".into(),
        });
    }
    let value = scenario::load_value(&path).map_err(|e| PaperError::Scenario {
        path: path.clone(),
        message: e.to_string(),
    })?;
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
    let error = |e: scenario::ScenarioError| PaperError::Scenario {
        path: path.clone(),
        message: e.to_string(),
    };
    let mut scenario = scenario::load_value(&path).map_err(error)?;
    scenario::set_key(&mut scenario, "name", serde_json::json!(name))
        .and_then(|_| scenario::set_key(&mut scenario, key, value))
        .map_err(error)?;
    scaled(scenario, &path, scale)
}

/// The attainable optimum of each run in `keys` (those present), written into its folder.
fn attainable_of(
    out: &Path,
    cache: &Path,
    keys: &[String],
) -> Result<BTreeMap<String, AttainableSummary>, PaperError> {
    let options = AttainableOptions {
        cache_dir: Some(cache.to_path_buf()),
        ..AttainableOptions::default()
    };
    keys.par_iter()
        .filter(|key| out.join(key).join("trace.csv").is_file())
        .map(|key| {
            let dir = out.join(key);
            let fail = |e: AttainableError| PaperError::Job {
                name: format!("{key}: attainable"),
                message: e.to_string(),
            };
            let a = attainable::attainable(&dir, &options).map_err(fail)?;
            a.write(&dir).map_err(fail)?;
            Ok((key.clone(), a.summary()))
        })
        .collect()
}

fn stem(file: &str) -> &str {
    file.strip_suffix(".yaml").unwrap_or(file)
}

/// The synthetic participant a scenario learns from, and its samples per action.
fn participant(s: &Scenario) -> Result<(Participant, usize), PaperError> {
    let syn = s
        .demonstrations
        .synthetic
        .clone()
        .ok_or_else(|| PaperError::Scenario {
            path: PathBuf::from(format!("scenarios/{}.yaml", s.name)),
            message: "the figures 4/5 need a scenario that learns from the synthetic participant"
                .into(),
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

fn write(path: &Path, text: &str) -> Result<(), PaperError> {
    write_atomic(path, text.as_bytes()).map_err(|e| PaperError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

fn figure_error(path: &Path) -> impl Fn(crate::plot::PlotError) -> PaperError + '_ {
    move |e| PaperError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// A sweep of the paper folder: its expansion and the job key of each run.
struct PaperSweep {
    file: &'static str,
    sweep: Sweep,
}

impl PaperSweep {
    fn key(&self, spec: &RunSpec) -> String {
        format!("sweeps/{}/{}", stem(self.file), spec.name)
    }
}

/// The yaw about the vertical, in the base frame, of the forearm (elbow joint to hand
/// link origin) at row `row` of a trace with the joint and base-pose columns.
fn forearm_yaw(model: &Model, hand: &str, trace: &Trace, row: usize) -> Result<f64, String> {
    let col = |name: &str| -> Result<f64, String> {
        trace
            .numbers(name)
            .map(|v| v[row])
            .map_err(|e| e.to_string())
    };
    let joints: Vec<f64> = model
        .joint_names()
        .iter()
        .map(|n| col(&format!("q_{n}")))
        .collect::<Result<_, _>>()?;
    let orientation = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        col("base_qw")?,
        col("base_qx")?,
        col("base_qy")?,
        col("base_qz")?,
    ));
    let q = Configuration {
        base_position: nalgebra::Vector3::new(col("base_x")?, col("base_y")?, col("base_z")?),
        base_orientation: orientation,
        joints: nalgebra::DVector::from_vec(joints),
    };
    let mut data = kinematics::Data::new(model);
    kinematics::forward_kinematics(model, &mut data, &q).map_err(|e| e.to_string())?;
    let elbow = model
        .joint_index(RIGHT_ELBOW_JOINT)
        .ok_or_else(|| format!("no joint {RIGHT_ELBOW_JOINT} in the model"))?;
    let hand = model.link_id(hand).map_err(|e| e.to_string())?;
    let forearm = kinematics::link_pose(&data, hand).translation.vector - data.origin[elbow];
    let local = orientation.inverse() * forearm;
    Ok(local.y.atan2(local.x))
}

/// Regenerates the paper folder (see the module documentation).
pub fn run_paper(options: &PaperOptions) -> Result<PaperReport, PaperError> {
    let started = Instant::now();
    let repo = &options.repo;
    let out = &options.out;
    let scale = options.time_scale;
    let index_path = out.join("index.md");
    // An index describes a complete folder: the old one goes first.
    let _ = std::fs::remove_file(&index_path);

    // The jobs: the human analyses, the figure-6 runs, the references, the sweeps.
    let mut figure6: Vec<(Figure6Run, bool)> = Vec::new();
    let mut jobs: Vec<Job> = Vec::new();
    let mut run_keys: Vec<String> = Vec::new();
    let mut add_run = |jobs: &mut Vec<Job>, key: String, scenario: Scenario| {
        if !run_keys.contains(&key) {
            run_keys.push(key.clone());
            jobs.push(Job::Run(Box::new(RunJob {
                key,
                scenario,
                joints: true,
            })));
        }
    };
    for entry in FIGURE6_RUNS {
        let present = repo.join("scenarios").join(entry.file).is_file();
        figure6.push((*entry, present));
        if present {
            let s = load_scenario(repo, entry.file, scale)?;
            add_run(&mut jobs, format!("runs/{}", stem(entry.file)), s);
        }
    }
    for file in HIERARCHY_RUNS {
        let s = load_scenario(repo, file, scale)?;
        add_run(&mut jobs, format!("runs/{}", stem(file)), s);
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
        add_run(&mut jobs, format!("runs/{name}"), s);
    }
    for s in [&sm, &c5] {
        let (participant, samples) = participant(s)?;
        jobs.push(Job::Human {
            task: s.task,
            participant,
            samples,
        });
    }
    let mut sweeps = Vec::new();
    for file in SWEEPS {
        let path = repo.join("scenarios/sweeps").join(file);
        if !path.is_file() {
            return Err(PaperError::Missing {
                path,
                what: "a shipped sweep".into(),
            });
        }
        let sweep = Sweep::load(&path)?;
        let paper_sweep = PaperSweep { file, sweep };
        for spec in &paper_sweep.sweep.runs {
            let s = scaled(spec.scenario.clone(), &paper_sweep.sweep.base, scale)?;
            add_run(&mut jobs, paper_sweep.key(spec), s);
        }
        let dir = out.join("sweeps").join(stem(file));
        remove_stale_runs(&dir, &paper_sweep.sweep)?;
        write_manifest(&paper_sweep.sweep, &dir)?;
        sweeps.push(paper_sweep);
    }

    // Every job in one pool.
    let bar = if options.progress {
        ProgressBar::new(jobs.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs and analyses, {elapsed} {msg}")
            .expect("a valid template"),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.max(1))
        .build()
        .map_err(|e| PaperError::Job {
            name: "worker threads".into(),
            message: e.to_string(),
        })?;
    let cache = out.join(".cache");
    let failures = Mutex::new(Vec::new());
    let done: Vec<Result<Done, PaperError>> = pool.install(|| {
        jobs.par_iter()
            .map(|job| {
                let result = execute(job, out, &cache);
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
    let mut analyses: BTreeMap<&'static str, Analysis> = BTreeMap::new();
    let mut reports: BTreeMap<String, experiment::RunReport> = BTreeMap::new();
    for d in done {
        match d? {
            Done::Human(task, a) => {
                analyses.insert(task.as_str(), *a);
            }
            Done::Run(key, r) => {
                reports.insert(key, *r);
            }
        }
    }
    let runs = reports.len();
    let report = |key: &str| -> &experiment::RunReport { &reports[key] };
    let record = |key: &str| -> RunRecord {
        let r = report(key);
        RunRecord {
            name: key.rsplit('/').next().unwrap_or(key).to_string(),
            dir: out.join(key),
            summary: r.summary.clone(),
            trace: Some(r.trace.clone()),
        }
    };

    // Figures 4 and 5.
    for (task, file) in [("sm", "figure4_sm.svg"), ("c5", "figure5_c5.svg")] {
        let path = out.join("human").join(file);
        let figure = AnalysisFigure {
            analysis: &analyses[task],
            stride: 2,
        };
        save_figure(&figure, &path).map_err(figure_error(&path))?;
    }
    // Figure 6.
    for (entry, present) in &figure6 {
        if !present {
            continue;
        }
        let key = format!("runs/{}", stem(entry.file));
        let r = report(&key);
        let s = &r.summary;
        let switch = (s.hierarchy == "switching").then_some(s.switch_time);
        let title = format!("{} ({}, {})", s.scenario, s.task, s.hierarchy);
        let path = out.join(&key).join("figure6.svg");
        let figure =
            TransferFigure::new(&r.trace, 8, switch, title).map_err(figure_error(&path))?;
        save_figure(&figure, &path).map_err(figure_error(&path))?;
    }
    // Comparisons: the hierarchies, and each sweep.
    let compare = |dir: &Path, records: &[RunRecord]| -> Result<ComparisonTable, PaperError> {
        let table = ComparisonTable::new(records);
        write(&dir.join("comparison.csv"), &table.to_csv())?;
        write(&dir.join("comparison.md"), &table.to_markdown())?;
        let path = dir.join("comparison.svg");
        let figure = ErrorTracesFigure::new(records).map_err(figure_error(&path))?;
        save_figure(&figure, &path).map_err(figure_error(&path))?;
        Ok(table)
    };
    let hierarchy_records: Vec<RunRecord> = HIERARCHY_RUNS
        .iter()
        .map(|f| record(&format!("runs/{}", stem(f))))
        .collect();
    let hierarchy_table = compare(&out.join("hierarchies"), &hierarchy_records)?;
    let mut sweep_rows: BTreeMap<&str, Vec<AfterSwitchRow>> = BTreeMap::new();
    let mut sweep_tables: BTreeMap<&str, ComparisonTable> = BTreeMap::new();
    for ps in &sweeps {
        let dir = out.join("sweeps").join(stem(ps.file));
        let outcomes: Vec<RunOutcome> = ps
            .sweep
            .runs
            .iter()
            .map(|spec| RunOutcome {
                spec: spec.clone(),
                summary: Some(report(&ps.key(spec)).summary.clone()),
                error: None,
                resumed: false,
            })
            .collect();
        write(
            &dir.join(crate::experiment::sweep::SUMMARY_CSV),
            &SweepSummary::of(&ps.sweep.param_names, &outcomes).to_csv(),
        )?;
        let records: Vec<RunRecord> = ps.sweep.runs.iter().map(|s| record(&ps.key(s))).collect();
        sweep_tables.insert(ps.file, compare(&dir, &records)?);
        let rows = ps
            .sweep
            .runs
            .iter()
            .map(|spec| {
                let r = report(&ps.key(spec));
                AfterSwitchRow::new(&spec.name, &spec.params, &r.trace, &r.summary).map_err(|e| {
                    PaperError::Job {
                        name: ps.key(spec),
                        message: e.to_string(),
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        sweep_rows.insert(ps.file, rows);
    }

    // The claims.
    let claim_error = |e: claims::ClaimError| PaperError::Job {
        name: "claims".into(),
        message: e.to_string(),
    };
    let mut all = claims::human_claims(&analyses["sm"], &analyses["c5"]);
    let sm_key = format!("runs/{SM_RUN}");
    let sm_report = report(&sm_key);
    let model =
        Model::from_urdf_file(&sm.robot.urdf, BaseKind::Floating).map_err(|e| PaperError::Job {
            name: sm_key.clone(),
            message: e.to_string(),
        })?;
    let hand = sm.end_effectors()[0].clone();
    let yaw = |row| {
        forearm_yaw(&model, &hand, &sm_report.trace, row).map_err(|message| PaperError::Job {
            name: sm_key.clone(),
            message,
        })
    };
    let last = sm_report.trace.len().saturating_sub(1);
    let right_arm_key = format!("runs/{SM_RIGHT_ARM_RUN}");
    let c5_key = format!("runs/{C5_RUN}");
    let relative_key = format!("runs/{C5_RELATIVE_RUN}");
    let optima = pool.install(|| {
        attainable_of(
            out,
            &cache,
            &[
                sm_key.clone(),
                right_arm_key.clone(),
                c5_key.clone(),
                relative_key.clone(),
            ],
        )
    })?;
    all.extend(
        claims::sm_claims(&SmRun {
            trace: &sm_report.trace,
            switch_time: sm.control.switch_time,
            torso_column: &format!("q_{TORSO_JOINT}"),
            forearm_yaw: (yaw(0)?, yaw(last)?),
            attainable: optima.get(&sm_key),
        })
        .map_err(claim_error)?,
    );
    all.push(
        claims::s4_claim(
            "S4r",
            "SM, the ellipsoid of the right arm alone (ellipsoid_joints [right_arm]): after \
             the switch the robot reaches the target while still tracking the desired \
             manipulability accurately",
            &report(&right_arm_key).trace,
            sm.control.switch_time,
            optima.get(&right_arm_key),
        )
        .map_err(claim_error)?,
    );
    all.extend(
        claims::c5_claims(
            &report(&c5_key).trace,
            &report(&format!("runs/{C5_UNTRACKED_RUN}")).trace,
            reports.get(&relative_key).map(|r| &r.trace),
            claims::C5Attainable {
                fixed: optima.get(&c5_key),
                relative: optima.get(&relative_key),
            },
        )
        .map_err(claim_error)?,
    );
    let summary_of = |f: &str| &report(&format!("runs/{}", stem(f))).summary;
    all.extend(
        claims::hierarchy_claims(
            summary_of(HIERARCHY_RUNS[0]),
            summary_of(HIERARCHY_RUNS[1]),
            summary_of(HIERARCHY_RUNS[2]),
        )
        .map_err(claim_error)?,
    );
    write(&out.join("claims.csv"), &index::claims_csv(&all))?;
    write(
        &out.join("sweeps")
            .join(stem(AFTER_SWITCH_SWEEP))
            .join("after_switch.md"),
        &after_switch::report(&sweep_rows[AFTER_SWITCH_SWEEP]),
    )?;

    let failed = failures.into_inner().expect("not poisoned");
    let wall_time_s = started.elapsed().as_secs_f64();
    let page = index::Page {
        options,
        figure6: &figure6,
        summaries: &figure6
            .iter()
            .filter(|(_, present)| *present)
            .map(|(e, _)| {
                let key = format!("runs/{}", stem(e.file));
                (key.clone(), report(&key).summary.clone())
            })
            .collect::<BTreeMap<String, Summary>>(),
        sm_participant: participant(&sm)?.0,
        c5_participant: participant(&c5)?.0,
        claims: &all,
        hierarchy_table: &hierarchy_table,
        switch_time_rows: &sweep_rows[SWITCH_TIME_SWEEP],
        after_switch_rows: &sweep_rows[AFTER_SWITCH_SWEEP],
        runs,
        failed: &failed,
        wall_time_s,
    };
    write(&index_path, &page.markdown())?;
    Ok(PaperReport {
        index: index_path,
        claims: all,
        runs,
        failed,
        wall_time_s,
    })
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
            std::fs::remove_dir_all(&path).map_err(|e| PaperError::Output {
                path: path.clone(),
                message: format!("cannot remove a stale run: {e}"),
            })?;
        }
    }
    Ok(())
}

/// Carries out one job: an analysis writes its demonstrations and statistics under
/// `human/`, a run its outputs under its key.
fn execute(job: &Job, out: &Path, cache: &Path) -> Result<Done, PaperError> {
    let fail = |message: String| PaperError::Job {
        name: job.name(),
        message,
    };
    match job {
        Job::Human {
            task,
            participant,
            samples,
        } => {
            let demos = demonstrate(participant, *samples).map_err(|e| fail(e.to_string()))?;
            let analysis = analyze(&demos).map_err(|e| fail(e.to_string()))?;
            let dir = out.join("human").join(task.as_str());
            write(&dir.join("demonstrations.csv"), &demos.to_csv())?;
            write(&dir.join("stats.csv"), &analysis.stats_csv())?;
            Ok(Done::Human(*task, Box::new(analysis)))
        }
        Job::Run(r) => {
            let options = RunOptions {
                out: out.join(&r.key),
                joints: r.joints,
                progress: false,
                cache_dir: Some(cache.to_path_buf()),
                observers: Default::default(),
            };
            let report = experiment::run(&r.scenario, &options).map_err(|e| fail(e.to_string()))?;
            Ok(Done::Run(r.key.clone(), Box::new(report)))
        }
    }
}
