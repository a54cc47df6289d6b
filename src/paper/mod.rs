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
mod error;
mod index;
mod jobs;
mod outputs;
mod plan;
pub mod sm_posture;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use crate::attainable::{self, AttainableOptions};
use crate::io::write_atomic;
use crate::trace::{AttainableSummary, Summary};
use claims::{Claim, SmRun};
pub use error::PaperError;
use jobs::Results;
use plan::{Plan, participant, run_key};
use sm_posture::SmJoints;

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

/// Regenerates the paper folder (see the module documentation).
pub fn run_paper(options: &PaperOptions) -> Result<PaperReport, PaperError> {
    let started = Instant::now();
    let out = &options.out;
    let index_path = out.join("index.md");
    // An index describes a complete folder: the old one goes first.
    let _ = std::fs::remove_file(&index_path);
    let plan = Plan::new(options)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.max(1))
        .build()
        .map_err(PaperError::Threads)?;
    let cache = out.join(".cache");
    let results = jobs::run_all(&pool, &plan.jobs, out, &cache, options.progress)?;
    outputs::human_figures(out, &results)?;
    outputs::figure6(out, &plan.figure6, &results)?;
    let hierarchy_table = outputs::hierarchy_comparison(out, &results)?;
    let mut sweep_rows = BTreeMap::new();
    for sweep in &plan.sweeps {
        sweep_rows.insert(sweep.file, outputs::sweep_outputs(out, sweep, &results)?);
    }
    let claims = paper_claims(&pool, out, &cache, &plan, &results)?;
    write(&out.join("claims.csv"), &index::claims_csv(&claims))?;
    write(
        &out.join("sweeps")
            .join(stem(AFTER_SWITCH_SWEEP))
            .join("after_switch.md"),
        &after_switch::report(&sweep_rows[AFTER_SWITCH_SWEEP]),
    )?;
    let wall_time_s = started.elapsed().as_secs_f64();
    let runs = results.reports.len();
    let summaries: BTreeMap<String, Summary> = plan
        .figure6
        .iter()
        .filter(|(_, present)| *present)
        .map(|(e, _)| {
            let key = run_key(stem(e.file));
            (key.clone(), results.report(&key).summary.clone())
        })
        .collect();
    let page = index::Page {
        options,
        figure6: &plan.figure6,
        summaries: &summaries,
        sm_participant: participant(&plan.sm)?.0,
        c5_participant: participant(&plan.c5)?.0,
        claims: &claims,
        hierarchy_table: &hierarchy_table,
        switch_time_rows: &sweep_rows[SWITCH_TIME_SWEEP],
        after_switch_rows: &sweep_rows[AFTER_SWITCH_SWEEP],
        runs,
        analyses: results.analyses.len(),
        failed: &results.failed,
        wall_time_s,
    };
    write(&index_path, &page.markdown())?;
    Ok(PaperReport {
        index: index_path,
        claims,
        runs,
        failed: results.failed,
        wall_time_s,
    })
}

/// Every claim of the paper, from the analyses and the runs; the attainable optima of the
/// runs of claims S4, S4r and C3 are measured in `pool` (with the runs' cache `cache`) and
/// written into their folders.
fn paper_claims(
    pool: &rayon::ThreadPool,
    out: &Path,
    cache: &Path,
    plan: &Plan,
    results: &Results,
) -> Result<Vec<Claim>, PaperError> {
    let sm_key = run_key(SM_RUN);
    let right_arm_key = run_key(SM_RIGHT_ARM_RUN);
    let c5_key = run_key(C5_RUN);
    let relative_key = run_key(C5_RELATIVE_RUN);
    let sm_report = results.report(&sm_key);
    let posture = |source| PaperError::Posture {
        run: sm_key.clone(),
        source,
    };
    let joints = SmJoints::of(&plan.sm).map_err(posture)?;
    let forearm_yaw =
        sm_posture::forearm_yaws(&plan.sm, &joints, &sm_report.trace).map_err(posture)?;
    let keys = [
        sm_key.clone(),
        right_arm_key.clone(),
        c5_key.clone(),
        relative_key.clone(),
    ];
    let optima = pool.install(|| attainable_of(out, cache, &keys))?;
    let switch_time = plan.sm.control.switch_time;
    let trace = |key: &str| &results.report(key).trace;
    let mut all = claims::human_claims(&results.analyses["sm"], &results.analyses["c5"]);
    all.extend(claims::sm_claims(&SmRun {
        trace: &sm_report.trace,
        switch_time,
        torso_column: &joints.torso_column(),
        forearm_yaw,
        attainable: optima.get(&sm_key),
    })?);
    all.push(claims::s4_claim(
        "S4r",
        "SM, the ellipsoid of the right arm alone (ellipsoid_joints [right_arm]): after the \
         switch the robot reaches the target while still tracking the desired manipulability \
         accurately",
        trace(&right_arm_key),
        switch_time,
        optima.get(&right_arm_key),
    )?);
    all.extend(claims::c5_claims(
        trace(&c5_key),
        trace(&run_key(C5_UNTRACKED_RUN)),
        results.reports.get(&relative_key).map(|r| &r.trace),
        claims::C5Attainable {
            fixed: optima.get(&c5_key),
            relative: optima.get(&relative_key),
        },
    )?);
    let summary_of = |f: &str| &results.report(&run_key(stem(f))).summary;
    all.extend(claims::hierarchy_claims(
        summary_of(HIERARCHY_RUNS[0]),
        summary_of(HIERARCHY_RUNS[1]),
        summary_of(HIERARCHY_RUNS[2]),
    )?);
    Ok(all)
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
            let fail = |source| PaperError::Attainable {
                run: key.clone(),
                source: Box::new(source),
            };
            let a = attainable::attainable(&dir, &options).map_err(fail)?;
            a.write(&dir).map_err(fail)?;
            Ok((key.clone(), a.summary()))
        })
        .collect()
}

/// The name of a scenario or sweep file without its `.yaml`.
fn stem(file: &str) -> &str {
    file.strip_suffix(".yaml").unwrap_or(file)
}

/// Writes `text` to `path` atomically.
fn write(path: &Path, text: &str) -> Result<(), PaperError> {
    write_atomic(path, text.as_bytes()).map_err(|source| PaperError::Output {
        path: path.to_path_buf(),
        source,
    })
}
