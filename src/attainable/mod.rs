//! The attainable manipulability of a run (method.md section 13): at sampled times, the
//! smallest distance to the desired ellipsoid over the postures of the joints that build
//! the ellipsoid (the base, the legs and the other joints where the run had them; the hands
//! held at their references while the position task leads), within the joint ranges the
//! controller uses, from several starts; beside it, the lower bound that the columns no
//! free joint moves put on the distance.
//!
//! - [`optimum`]: the projected Levenberg-Marquardt solver with equality constraints;
//! - [`posture`]: the robot's ellipsoid as its problem;
//! - [`bound`]: the fixed-column bound;
//! - [`report`]: `attainable.csv` and the summary's `attainable`.

pub mod bound;
mod error;
pub mod hold;
pub mod optimum;
pub mod posture;
pub mod reach;
pub mod report;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use nalgebra::{DVector, Matrix3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

pub use bound::{EllipsoidKind, fixed_column_bound};
pub use error::AttainableError;
pub use hold::Hold;
pub use optimum::{Linearization, Optimum, Problem, Settings, minimize};
pub use posture::{PostureProblem, fixed_columns};
pub use report::Attainable;

use crate::control::Priority;
use crate::experiment::{Prepared, RobotKinematics, prepare};
use crate::scenario::{Scenario, TransferTask};
use crate::sim::RobotState;
use crate::trace::Trace;

/// How many times and starts [`attainable`] uses.
#[derive(Debug, Clone, PartialEq)]
pub struct AttainableOptions {
    /// Sampled times (at least 2): evenly spaced rows of the trace, the first, the switch
    /// (when inside the run) and the last among them.
    pub times: usize,
    /// Optimizer starts per time (at least 1): the run's posture, then draws near it and in
    /// the whole joint box, alternately (seeded by the row, so deterministic).
    pub starts: usize,
    /// The solver's stopping rules.
    pub settings: Settings,
    /// The learned-model cache of the run (default: `.cache` beside the run folder, where
    /// `mantra run` keeps it).
    pub cache_dir: Option<PathBuf>,
}

impl Default for AttainableOptions {
    /// 20 times, 32 starts, the solver's defaults.
    fn default() -> AttainableOptions {
        AttainableOptions {
            times: 20,
            starts: 32,
            settings: Settings::default(),
            cache_dir: None,
        }
    }
}

/// One sampled state of the run, as simulated again.
#[derive(Debug, Clone)]
struct Sample {
    row: usize,
    t: f64,
    priority: Priority,
    desired: Matrix3<f64>,
    run_distance: f64,
    state: RobotState,
    hold: Hold,
}

/// The measured optimum at one sampled time.
#[derive(Debug, Clone, PartialEq)]
pub struct AttainableRow {
    /// Time, s.
    pub t: f64,
    /// The task with priority (the hands are held at their references under `position`).
    pub priority: Priority,
    /// The run's distance.
    pub run: f64,
    /// The best distance found, with the posture of the free joints (`None` when no start
    /// met the hands' references).
    pub best: Option<(f64, DVector<f64>)>,
    /// The fixed-column lower bound.
    pub bound: f64,
}

/// The trace rows sampled: `times` evenly spaced rows of `0..rows`, the row of the switch
/// `switch` (when given) replacing its nearest inner row.
pub fn sampled_rows(rows: usize, times: usize, switch: Option<usize>) -> Vec<usize> {
    let last = rows - 1;
    let mut out: Vec<usize> = (0..times)
        .map(|i| ((i * last) as f64 / (times - 1) as f64).round() as usize)
        .collect();
    if let Some(s) = switch.filter(|s| !out.contains(s))
        && times > 2
    {
        let nearest = (1..times - 1)
            .min_by_key(|&i| out[i].abs_diff(s))
            .expect("an inner row");
        out[nearest] = s;
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The row of the switch, when the run switches inside its trace.
fn switch_row(s: &Scenario, trace: &Trace) -> Option<usize> {
    let t = trace.times();
    let ts = s.control.switch_time;
    let inside = ts > t[0] && ts <= t[t.len() - 1];
    inside.then(|| t.iter().position(|&x| x >= ts - 1e-9).expect("inside"))
}

/// The run folder's files.
struct RunFolder {
    folder: PathBuf,
    scenario: PathBuf,
    trace: PathBuf,
}

impl RunFolder {
    fn new(folder: &Path) -> RunFolder {
        RunFolder {
            folder: folder.to_path_buf(),
            scenario: folder.join("scenario.yaml"),
            trace: folder.join("trace.csv"),
        }
    }

    /// The model cache `mantra run` used for this folder (`.cache` beside it).
    fn cache(&self) -> PathBuf {
        self.folder
            .parent()
            .unwrap_or(Path::new("."))
            .join(".cache")
    }

    fn mismatch(&self, row: usize, t: f64, stored: f64, again: f64) -> AttainableError {
        AttainableError::NotReproduced {
            trace: self.trace.clone(),
            scenario: self.scenario.clone(),
            folder: self.folder.clone(),
            row: row + 1,
            t,
            stored,
            again,
        }
    }
}

/// Simulates the run again and keeps the states of `rows`, checking every row's
/// `manip_dist` against the trace bit for bit.
fn resimulate(
    prepared: &mut Prepared,
    trace: &Trace,
    rows: &[usize],
    files: &RunFolder,
) -> Result<Vec<Sample>, AttainableError> {
    let stored = trace.numbers("manip_dist")?;
    let times = trace.times();
    let grasp = prepared.control.controller().relative_grasp().cloned();
    let rotations = prepared
        .control
        .controller()
        .held_orientations()
        .map(<[_]>::to_vec);
    let hold_of = |priority: Priority, references: &[Vector3<f64>]| match (priority, &grasp) {
        (Priority::Manipulability, _) => Hold::Free,
        (Priority::Position, Some(g)) => Hold::Relative(g.clone()),
        (Priority::Position, None) => Hold::Poses {
            positions: references.to_vec(),
            rotations: rotations.clone(),
        },
    };
    let mut samples = Vec::with_capacity(rows.len());
    let mut first_mismatch = None;
    let mut seen = 0;
    prepared.simulate_steps(|state, step| {
        let k = seen;
        seen += 1;
        let d = step.row.manip_dist;
        if first_mismatch.is_none() && stored.get(k).is_none_or(|s| s.to_bits() != d.to_bits()) {
            first_mismatch = Some((k, step.row.t, stored.get(k).copied(), d));
        }
        if rows.contains(&k) {
            samples.push(Sample {
                row: k,
                t: times[k.min(times.len() - 1)],
                priority: step.row.priority,
                desired: step.row.md,
                run_distance: d,
                state: state.clone(),
                hold: hold_of(step.row.priority, step.hand_references),
            });
        }
        Ok(())
    });
    if let Some((k, t, s, d)) = first_mismatch {
        return Err(files.mismatch(k, t, s.unwrap_or(f64::NAN), d));
    }
    if seen < stored.len() {
        return Err(files.mismatch(seen, times[seen], stored[seen], f64::NAN));
    }
    Ok(samples)
}

/// The joints varied: the ellipsoid's, frozen ones left out (coordinate indices).
pub(crate) fn free_joints(robot: &RobotKinematics, frozen: &[bool]) -> Vec<usize> {
    let base = robot.model().base_dofs();
    robot
        .ellipsoid_columns()
        .iter()
        .map(|c| c - base)
        .filter(|&j| !frozen[j])
        .collect()
}

/// The box searched: each free joint's range (a continuous joint within half a turn either
/// side of its value in `own`), then the slack variables' bounds.
pub(crate) fn search_box(
    free: &[usize],
    ranges: &[(f64, f64)],
    own: &DVector<f64>,
    slack: Vec<(f64, f64)>,
) -> (Vec<f64>, Vec<f64>) {
    free.iter()
        .enumerate()
        .map(|(i, &j)| {
            let (l, u) = ranges[j];
            (l.max(own[i] - PI), u.min(own[i] + PI))
        })
        .chain(slack)
        .unzip()
}

/// Start `k` of a search: `own` (the run's posture), then alternately a draw within a
/// quarter of each range of it (the constraints can be restored from there) and a draw in
/// the whole box.
pub(crate) fn start_point(
    k: usize,
    own: &DVector<f64>,
    lower: &[f64],
    upper: &[f64],
    rng: &mut ChaCha8Rng,
) -> DVector<f64> {
    match k {
        0 => own.clone(),
        _ if k % 2 == 1 => DVector::from_fn(lower.len(), |i, _| {
            let r = 0.25 * (upper[i] - lower[i]);
            (own[i] + rng.random_range(-r..=r)).clamp(lower[i], upper[i])
        }),
        _ => DVector::from_fn(lower.len(), |i, _| rng.random_range(lower[i]..=upper[i])),
    }
}

/// The best of `starts` optimizer runs at one sample.
fn best_posture(
    sample: &Sample,
    robot: &RobotKinematics,
    free: &[usize],
    ranges: &[(f64, f64)],
    kind: EllipsoidKind,
    options: &AttainableOptions,
) -> Result<AttainableRow, AttainableError> {
    let mut problem = PostureProblem::new(
        robot.clone(),
        sample.state.clone(),
        free.to_vec(),
        &sample.desired,
        sample.hold.clone(),
    )?;
    let bound = fixed_column_bound(&problem.fixed_column_ellipsoid()?, &sample.desired, kind)?;
    let own = problem.run_posture()?;
    let (lower, upper) = search_box(free, ranges, &own, sample.hold.slack_bounds());
    let mut rng = ChaCha8Rng::seed_from_u64(sample.row as u64);
    let mut best: Option<(f64, DVector<f64>)> = None;
    for k in 0..options.starts {
        let start = start_point(k, &own, &lower, &upper, &mut rng);
        // A start at a singular posture (no ellipsoid) gives no candidate.
        let Ok(o) = minimize(&mut problem, &start, &lower, &upper, &options.settings) else {
            continue;
        };
        if o.feasible(&options.settings) && best.as_ref().is_none_or(|(v, _)| o.value < *v) {
            best = Some((o.value, o.x.rows(0, free.len()).into_owned()));
        }
    }
    Ok(AttainableRow {
        t: sample.t,
        priority: sample.priority,
        run: sample.run_distance,
        best,
        bound,
    })
}

/// The attainable optimum of the run in `folder` (its `scenario.yaml` and `trace.csv`):
/// the run is simulated again (and must give its trace bit for bit) to recover its
/// states, then each sampled time is optimized (in parallel; the result does not depend
/// on the number of threads).
pub fn attainable(
    folder: &Path,
    options: &AttainableOptions,
) -> Result<Attainable, AttainableError> {
    for (flag, least, got) in [
        ("--times", 2, options.times),
        ("--starts", 1, options.starts),
    ] {
        if got < least {
            return Err(AttainableError::Option { flag, least, got });
        }
    }
    let files = RunFolder::new(folder);
    let s = Scenario::load(&files.scenario)?;
    let trace = Trace::read_csv(&files.trace)?;
    if trace.is_empty() {
        return Err(AttainableError::EmptyTrace { path: files.trace });
    }
    let switch = switch_row(&s, &trace);
    let rows = sampled_rows(trace.len(), options.times, switch);
    let cache = options.cache_dir.clone().unwrap_or_else(|| files.cache());
    let mut prepared = prepare(&s, &cache, false)?;
    let samples = resimulate(&mut prepared, &trace, &rows, &files)?;
    let robot = prepared.control.robot();
    let model = robot.model();
    let free = free_joints(robot, &prepared.control.controller().limits().frozen);
    let ranges = prepared.control.joint_ranges();
    let kind = match s.task {
        TransferTask::Sm => EllipsoidKind::Velocity,
        TransferTask::C5 => EllipsoidKind::Force,
    };
    let measured = samples
        .par_iter()
        .map(|sample| best_posture(sample, robot, &free, &ranges, kind, options))
        .collect::<Result<Vec<_>, _>>()?;
    let names = free
        .iter()
        .map(|&j| model.joints()[j].name.clone())
        .collect();
    Ok(Attainable::new(
        names,
        measured,
        switch.map(|r| trace.times()[r]),
        options,
    ))
}
