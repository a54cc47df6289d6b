//! `run`: one transfer experiment from a resolved scenario to its output folder.

use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::control_loop::{ControlLoop, RunFailure};
use super::desired::{DesiredProfile, desired_profile};
use super::error::ExperimentError;
use super::robot::description_of;
use super::tally::RunTally;
use super::timing::{RunTimes, lap};
use crate::control::HierarchyKind;
use crate::control::LIMIT_MARGIN;
use crate::io::write_atomic;
use crate::kinematics::{BaseKind, JointChange, Model, Postures};
use crate::observe::{ControlStep, ObserverError, Observers, RunObserver, RunStart};
use crate::robot::RobotDescription;
use crate::scenario::Scenario;
use crate::scene::Posture;
use crate::sim::{BasePose, RobotState, SimConfig, World};
use crate::trace::summary::{EarlyStop, JointGap, RunInfo, Summary};
use crate::trace::table::{Trace, TraceRow};

/// How a run is carried out.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Add the joint positions (`q_<joint>` columns) to the trace.
    pub joints: bool,
    /// Show a progress bar (on standard error).
    pub progress: bool,
    /// Folder of learned models keyed by demonstrations and settings (default: `.cache`
    /// next to the output folder).
    pub cache_dir: Option<PathBuf>,
    /// The run's observers (default: none; the Rerun recorder is one).
    pub observers: Observers,
}

/// What a run produced: its summary (status `failed` with the error and the control step
/// when the simulation stopped early) and its trace.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The content of `summary.json`.
    pub summary: Summary,
    /// The content of `trace.csv`.
    pub trace: Trace,
    /// Whether the model came from the cache.
    pub cached_model: bool,
    /// Where the run's wall time went.
    pub times: RunTimes,
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), ExperimentError> {
    write_atomic(path, bytes).map_err(|source| ExperimentError::Output {
        path: path.to_path_buf(),
        source,
    })
}

/// The simulator configuration of a scenario on `robot`, the base starting at `base` when
/// the posture gives one.
fn sim_config(s: &Scenario, robot: &RobotDescription, base: Option<BasePose>) -> SimConfig {
    let mut c = SimConfig {
        gravity: s.world.gravity,
        ground: s.world.ground,
        base_pose: base,
        ground_friction: s.world.ground_friction,
        physics_step: s.physics.step,
        control_period: s.control.period,
        actuation: s.physics.actuation,
        multibody_split: s.physics.multibody_split,
        load: s.world.load.clone(),
        props: s.world.props.clone(),
        ..SimConfig::for_robot(robot)
    };
    if let Some(n) = s.physics.solver_iterations {
        c.solver_iterations = n;
    }
    if let Some(n) = s.physics.pgs_iterations {
        c.pgs_iterations = n;
    }
    if let Some(on) = s.physics.friction_in_bias_pass {
        c.friction_in_bias_pass = on;
    }
    if let Some(frozen) = &s.physics.frozen_joints {
        c.frozen_joints = frozen.clone();
    }
    if let Some(gains) = &s.physics.motor_gains {
        c.motor_gains = gains.gains();
    }
    c
}

/// A run's simulation before its first control step: the desired profile (and the
/// learned model's text), the simulated world at the scenario's initial posture and the
/// control loop with its references from the world's first state.
pub struct Prepared {
    /// The desired profile over the run, one point per control step.
    pub desired: DesiredProfile,
    /// The simulated world.
    pub world: World,
    /// The control loop.
    pub control: ControlLoop,
    /// The number of control periods (`round(duration / period)`); the loop visits the
    /// states `0..=steps`.
    pub steps: usize,
    /// The control period, s.
    pub period: f64,
    /// The joints of the named start posture moved into the robot's operational ranges
    /// (and the leg joints re-solved with them) before the run; empty when none was outside.
    pub start_changes: Vec<JointChange>,
    /// Wall time spent on the desired profile (learning or reading the model, the GMR), s.
    pub desired_time: f64,
}

/// How the control loop of [`Prepared::simulate`] ended.
#[derive(Debug, Clone)]
pub struct Simulated {
    /// The failure that ended it early, with its control step.
    pub failure: Option<EarlyStop>,
    /// The time of the last traced state, s.
    pub last_traced: f64,
    /// Wall time spent in physics steps, s.
    pub physics_time: f64,
}

/// Builds what a run of scenario `s` needs before its control loop: the robot model and
/// the initial posture (from the postures file of the robot's description), the desired
/// profile (learned
/// models cached in `cache_dir`), the world and the [`ControlLoop`]. `mantra run` and the
/// control-step benchmark start from here.
pub fn prepare(s: &Scenario, cache_dir: &Path, joints: bool) -> Result<Prepared, ExperimentError> {
    let model = Model::from_urdf_file(&s.robot.urdf, BaseKind::Floating)?;
    let robot = description_of(s)?;
    let postures = Postures::read(&robot.postures)?;
    let named = postures.configuration(&model, &s.robot.posture)?;
    let (q0, start_changes) =
        super::start_posture::into_operational_ranges(&model, &robot, &named, LIMIT_MARGIN)
            .map_err(|source| ExperimentError::StartPosture {
                posture: s.robot.posture.clone(),
                source,
            })?;
    let base = postures.has_base(&s.robot.posture).then(|| {
        let p = q0.base_position;
        let r = q0.base_orientation.quaternion();
        BasePose {
            position: [p.x, p.y, p.z],
            quaternion: [r.w, r.i, r.j, r.k],
        }
    });

    // The desired profile, one point per control step.
    let period = s.control.period;
    let steps = (s.control.duration / period).round() as usize;
    let started = Instant::now();
    let desired = desired_profile(s, steps + 1, cache_dir)?;
    let desired_time = started.elapsed().as_secs_f64();

    let config = sim_config(s, &robot, base);
    let world = World::from_urdf_file(&s.robot.urdf, q0.joints.as_slice(), config)?;
    let control = ControlLoop::new(
        s,
        model,
        &world.read_state(),
        desired.profile.clone(),
        world.frozen_joints(),
        joints,
    )?;
    Ok(Prepared {
        desired,
        world,
        control,
        steps,
        period,
        start_changes,
        desired_time,
    })
}

impl Prepared {
    /// The control loop: for `k = 0..=steps`, `t = k period`, read the state, take the
    /// control step, hand the state and its trace row to `observe`, then (before the last
    /// state) send the joint velocities and step the physics over one period. The first
    /// failure ends the loop; it is returned with its step.
    pub fn simulate(
        &mut self,
        mut observe: impl FnMut(&RobotState, &TraceRow<'_>) -> Result<(), RunFailure>,
    ) -> Simulated {
        self.simulate_steps(|state, step| observe(state, &step.row))
    }

    /// [`Prepared::simulate`], handing `observe` the whole control step (the trace row,
    /// the kinematics at the state, the references).
    pub fn simulate_steps(
        &mut self,
        mut observe: impl FnMut(&RobotState, &ControlStep<'_>) -> Result<(), RunFailure>,
    ) -> Simulated {
        let mut physics_time = 0.0;
        let mut last_traced = 0.0;
        let mut run = || -> Result<(), (usize, RunFailure)> {
            for k in 0..=self.steps {
                let at = |e: RunFailure| (k, e);
                let t = k as f64 * self.period;
                let state = self.world.read_state();
                let step = self.control.step(t, &state).map_err(at)?;
                observe(&state, &step).map_err(at)?;
                last_traced = t;
                if k == self.steps {
                    break;
                }
                let stepped = Instant::now();
                let result = self
                    .world
                    .send_command(step.qdot)
                    .and_then(|_| self.world.step());
                physics_time += stepped.elapsed().as_secs_f64();
                result.map_err(|e| at(e.into()))?;
            }
            Ok(())
        };
        let failure = run().err().map(|(k, e)| EarlyStop {
            error: e.to_string(),
            step: Some(k),
        });
        Simulated {
            failure,
            last_traced,
            physics_time,
        }
    }
}

/// Runs a scenario and writes its outputs into `options.out`: `scenario.yaml` (resolved),
/// `model.yaml` (learned model, when learned), `profile.csv` (desired profile),
/// `trace.csv`, `postures.csv`, `summary.json`. A failure inside the control loop (fall,
/// NaN, joint limit) ends the run early: what was simulated is written, marked `failed`
/// with the error and the control step, and returned as a report. Errors before the loop
/// are returned as errors. The outputs of an earlier run in `options.out` are removed
/// first. The observers of `options` see every step; they finish after the outputs are
/// written, and the first observer's error is then the run's result.
pub fn run(s: &Scenario, options: &RunOptions) -> Result<RunReport, ExperimentError> {
    let run_started = Instant::now();
    let mut clock = run_started;
    let out = &options.out;
    super::outputs::clear_stale_outputs(out)?;
    write(&out.join("scenario.yaml"), s.to_yaml().as_bytes())?;
    let cache_dir = options
        .cache_dir
        .clone()
        .unwrap_or_else(|| out.parent().unwrap_or(Path::new(".")).join(".cache"));
    let mut io = lap(&mut clock);
    let mut prepared = prepare(s, &cache_dir, options.joints)?;
    let setup = lap(&mut clock) - prepared.desired_time;
    write_desired(out, &prepared.desired)?;
    io += lap(&mut clock);
    let trace_error = |file: &str| {
        let path = out.join(file);
        move |source| ExperimentError::Trace { path, source }
    };
    let mut trace =
        Trace::standard(&prepared.control.extra_columns()).map_err(trace_error("trace.csv"))?;
    let bar = progress_bar(s, prepared.steps as u64, options.progress);
    let mut postures = PostureSampler::new(s, &prepared);
    let mut observers = Watching::start(s, out, &prepared, &options.observers)?;
    let mut tally = RunTally::new();
    let mut pushing = 0.0;
    let started = Instant::now();
    let simulated = prepared.simulate_steps(|state, step| {
        let pushed = Instant::now();
        trace.push_step(&step.row)?;
        pushing += pushed.elapsed().as_secs_f64();
        tally.push(step);
        postures.push(state, step.row.t);
        observers.observe(state, step);
        bar.inc(1);
        Ok(())
    });
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    clock = Instant::now();
    let summary = write_outputs(s, out, &prepared, &trace, postures, wall, &simulated)?;
    let summary = tally
        .into_summary(summary)
        .with_start_changes(prepared.start_changes.clone());
    write(&out.join("summary.json"), summary.to_json().as_bytes())?;
    observers.finish()?;
    io += lap(&mut clock);
    let control = &prepared.control;
    let mut times = RunTimes::from_loop(control.times(), control.controller().solve_times());
    times.desired_s += prepared.desired_time;
    times.trace_s += pushing;
    times.setup_s = setup;
    times.physics_s = simulated.physics_time;
    times.io_s = io;
    times.wall_s = run_started.elapsed().as_secs_f64();
    Ok(RunReport {
        summary,
        trace,
        cached_model: prepared.desired.cached,
        times,
    })
}

/// Writes the postures and the trace of a finished loop and returns the summary computed
/// from the trace (with the physics' share of the loop's `wall` time).
fn write_outputs(
    s: &Scenario,
    out: &Path,
    prepared: &Prepared,
    trace: &Trace,
    postures: PostureSampler,
    wall: f64,
    simulated: &Simulated,
) -> Result<Summary, ExperimentError> {
    let trace_error = |file: &str| {
        let path = out.join(file);
        move |source| ExperimentError::Trace { path, source }
    };
    let joint_names = prepared.control.robot().model().joint_names();
    let postures_csv = crate::scene::postures_csv(&joint_names, &postures.finish())
        .map_err(trace_error(crate::scene::POSTURES_FILE))?;
    write(
        &out.join(crate::scene::POSTURES_FILE),
        postures_csv.as_bytes(),
    )?;
    // The simulated time of a failed run is what was simulated before the failure.
    let simulated_time = if simulated.failure.is_some() {
        prepared.world.time()
    } else {
        simulated.last_traced
    };
    write(&out.join("trace.csv"), trace.to_csv_string().as_bytes())?;
    let info = RunInfo {
        scenario: s.name.clone(),
        task: s.task.as_str().to_string(),
        hierarchy: s.hierarchy().as_str().to_string(),
        switch_time: s.control.switch_time,
    };
    let failure = simulated.failure.clone();
    Ok(
        Summary::from_trace(info, trace, wall, simulated_time, failure)
            .map_err(trace_error("summary.json"))?
            .with_time_split(simulated.physics_time)
            .with_joint_gap(joint_gap(&prepared.world)),
    )
}

/// The gap of the joints between the robot's multibodies over the run so far (`None` for a
/// robot of one multibody or one rigid body).
fn joint_gap(world: &World) -> Option<JointGap> {
    let (max_m, mean_m) = world.joint_gap_stats()?;
    Some(JointGap { max_m, mean_m })
}

/// Writes the learned model (when the run learned one) and the desired profile.
fn write_desired(out: &Path, desired: &DesiredProfile) -> Result<(), ExperimentError> {
    if let Some(text) = &desired.model_yaml {
        write(&out.join("model.yaml"), text.as_bytes())?;
    }
    let profile_csv = desired.profile.to_csv()?;
    write(&out.join("profile.csv"), profile_csv.as_bytes())
}

/// The run's progress bar over `steps` control steps (hidden unless `shown`).
fn progress_bar(s: &Scenario, steps: u64, shown: bool) -> ProgressBar {
    let bar = if shown {
        ProgressBar::new(steps)
    } else {
        ProgressBar::with_draw_target(Some(steps), ProgressDrawTarget::hidden())
    };
    if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} steps ({eta})") {
        bar.set_style(style);
    }
    bar.set_message(s.name.clone());
    bar
}

/// The postures `postures.csv` keeps: the first step, the switch (the first step with
/// `t >= switch_time`, for a switching hierarchy) and the last step traced
/// ([`crate::scene::snapshot_steps`]).
struct PostureSampler {
    kept: [usize; 3],
    postures: Vec<Posture>,
    last: Posture,
    steps: usize,
}

impl PostureSampler {
    fn new(s: &Scenario, prepared: &Prepared) -> PostureSampler {
        let switch_step = (s.hierarchy() == HierarchyKind::Switching).then(|| {
            (s.control.switch_time / prepared.period - 1e-9)
                .ceil()
                .max(0.0) as usize
        });
        let kept = crate::scene::snapshot_steps(prepared.steps, switch_step);
        PostureSampler {
            postures: Vec::with_capacity(kept.len()),
            kept,
            last: Posture {
                t: 0.0,
                configuration: prepared.world.read_state().configuration(),
            },
            steps: 0,
        }
    }

    /// The state of the next control step, at `t`.
    fn push(&mut self, state: &RobotState, t: f64) {
        let last = &mut self.last;
        last.t = t;
        last.configuration.base_position = state.base_pose.translation.vector;
        last.configuration.base_orientation = state.base_pose.rotation;
        last.configuration.joints.copy_from(&state.q);
        let keep = self.kept[..self.kept.len() - 1].contains(&self.steps);
        if keep && self.postures.last().is_none_or(|p| p.t < t) {
            self.postures.push(last.clone());
        }
        self.steps += 1;
    }

    /// The kept postures, the last traced one included.
    fn finish(mut self) -> Vec<Posture> {
        if self.steps > 0 && self.postures.last().is_none_or(|p| p.t < self.last.t) {
            self.postures.push(self.last);
        }
        self.postures
    }
}

/// An observer's error, naming the file it writes in the run folder `out`.
fn observer_error(out: &Path, o: &dyn RunObserver, source: ObserverError) -> ExperimentError {
    ExperimentError::Observer {
        path: out.join(o.output()),
        source,
    }
}

/// A run's observers while it runs, each with the error that stopped it.
struct Watching<'a> {
    out: &'a Path,
    observers: Vec<(Box<dyn RunObserver>, Option<ObserverError>)>,
}

impl<'a> Watching<'a> {
    /// Makes the run's observers and starts them; the first error stops the run.
    fn start(
        s: &Scenario,
        out: &'a Path,
        prepared: &Prepared,
        observers: &Observers,
    ) -> Result<Watching<'a>, ExperimentError> {
        let start = RunStart {
            scenario: s,
            out,
            model: prepared.control.robot().model(),
            first: prepared.control.robot().evaluation(),
            profile: &prepared.desired.profile,
        };
        let mut watching = Watching {
            out,
            observers: Vec::new(),
        };
        for mut o in observers.make() {
            o.start(&start)
                .map_err(|e| observer_error(out, o.as_ref(), e))?;
            watching.observers.push((o, None));
        }
        Ok(watching)
    }

    /// Shows every observer still without an error the step.
    fn observe(&mut self, state: &RobotState, step: &ControlStep<'_>) {
        for (o, error) in &mut self.observers {
            if error.is_none() {
                *error = o.observe(state, step).err();
            }
        }
    }

    /// Finishes every observer without an error; the first error, in order.
    fn finish(self) -> Result<(), ExperimentError> {
        for (mut o, error) in self.observers {
            let finished = match error {
                Some(e) => Err(e),
                None => o.finish(),
            };
            finished.map_err(|e| observer_error(self.out, o.as_ref(), e))?;
        }
        Ok(())
    }
}

/// The states a run visits and its control loop, to replay control steps on them
/// (benchmarks, tests).
pub struct StateLog {
    /// The control loop the run used (it keeps no state from step to step but its
    /// references and buffers, so it replays any recorded state).
    pub control: ControlLoop,
    /// The time and the state of every control step, as the run's loop read them.
    pub states: Vec<(f64, RobotState)>,
    /// The failure that ended the run early.
    pub failure: Option<EarlyStop>,
}

/// Runs scenario `s` through the same [`prepare`] and [`Prepared::simulate`] as [`run`]
/// (without the joint columns and without outputs) and records the states of its control
/// loop.
pub fn collect_states(s: &Scenario, cache_dir: &Path) -> Result<StateLog, ExperimentError> {
    let mut prepared = prepare(s, cache_dir, false)?;
    let mut states = Vec::with_capacity(prepared.steps + 1);
    let simulated = prepared.simulate(|state, record| {
        states.push((record.t, state.clone()));
        Ok(())
    });
    Ok(StateLog {
        control: prepared.control,
        states,
        failure: simulated.failure,
    })
}
