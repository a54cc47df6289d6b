//! `run`: one transfer experiment from a resolved scenario to its output folder.

use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nalgebra::{DVector, Vector3};

use super::desired::desired_profile;
use super::error::ExperimentError;
use super::robot::{Evaluation, RobotKinematics};
use crate::control::{
    self, BalanceReference, Controller, Hierarchy, VelocityBounds, joint_velocity_bounds,
    minimum_jerk,
};
use crate::kinematics::{BaseKind, Model, Postures};
use crate::scenario::{Actuation, HierarchyKind, Scenario, Target};
use crate::sim::{self, BasePose, SimConfig, World};
use crate::spd;
use crate::trace::summary::{Failure, RunInfo, Summary};
use crate::trace::table::{StepRecord, Trace};
use crate::trace::write_atomic;

/// Trace columns of the load's centre (world, m), present when the world has a load.
pub const LOAD_COLUMNS: [&str; 3] = ["load_x", "load_y", "load_z"];

/// Margin kept from every joint limit by the command, rad or m.
const LIMIT_MARGIN: f64 = 0.02;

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
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), ExperimentError> {
    write_atomic(path, bytes).map_err(|e| ExperimentError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

fn sim_error(e: sim::SimError) -> ExperimentError {
    ExperimentError::Simulation {
        message: e.to_string(),
    }
}

/// The simulator configuration of a scenario, the base starting at `base` when the posture
/// gives one.
fn sim_config(s: &Scenario, base: Option<BasePose>) -> SimConfig {
    let mut c = SimConfig {
        gravity: s.world.gravity,
        ground: s.world.ground,
        base_pose: base,
        ground_friction: s.world.ground_friction,
        physics_step: s.physics.step,
        control_period: s.control.period,
        actuation: match s.physics.actuation {
            Actuation::Kinematic => sim::Actuation::Kinematic,
            Actuation::Motors => sim::Actuation::Motors,
        },
        load: s.world.load.as_ref().map(|l| sim::LoadConfig {
            mass: l.mass,
            size: l.size,
            ..sim::LoadConfig::default()
        }),
        props: s
            .world
            .props
            .iter()
            .map(|p| sim::BoxProp {
                name: p.name.clone(),
                position: p.position,
                yaw: 0.0,
                size: p.size,
                friction: 0.8,
            })
            .collect(),
        ..SimConfig::default()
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
    c
}

/// The hand references of a run: minimum-jerk from the initial hand position to the
/// target over `reach_time`, starting at the switch for `switching` and at 0 otherwise;
/// `hold` keeps the initial positions.
struct References {
    start: Vec<Vector3<f64>>,
    goal: Vec<Vector3<f64>>,
    begin: f64,
    length: f64,
}

impl References {
    fn new(s: &Scenario, hands: &[Vector3<f64>]) -> References {
        let begin = match s.hierarchy() {
            HierarchyKind::Switching => s.control.switch_time,
            _ => 0.0,
        };
        let remaining = (s.control.duration - begin).max(s.control.period);
        let length = s.control.reach_time.unwrap_or(0.6 * remaining);
        let goal = match s.target() {
            Target::Hold => hands.to_vec(),
            Target::Point(p) => vec![Vector3::from(p); hands.len()],
        };
        References {
            start: hands.to_vec(),
            goal,
            begin,
            length,
        }
    }

    fn at(&self, t: f64) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
        self.start
            .iter()
            .zip(&self.goal)
            .map(|(a, b)| minimum_jerk(a, b, t - self.begin, self.length))
            .unzip()
    }
}

/// Runs a scenario and writes its outputs into `options.out`: `scenario.yaml` (resolved),
/// `model.yaml` (learned model, when learned), `profile.csv` (desired profile),
/// `trace.csv`, `summary.json`. A failure inside the control loop (fall, NaN, joint
/// limit) ends the run early: what was simulated is written, marked `failed` with the
/// error and the control step, and returned as a report. Errors before the loop are
/// returned as errors.
pub fn run(s: &Scenario, options: &RunOptions) -> Result<RunReport, ExperimentError> {
    let out = &options.out;
    write(&out.join("scenario.yaml"), s.to_yaml().as_bytes())?;

    // The controller's model and the initial posture.
    let kin = |e: crate::kinematics::KinematicsError| ExperimentError::Kinematics {
        message: e.to_string(),
    };
    let model = Model::from_urdf_file(&s.robot.urdf, BaseKind::Floating).map_err(kin)?;
    let postures_file = s
        .robot
        .urdf
        .parent()
        .unwrap_or(Path::new("."))
        .join("postures.yaml");
    let postures = Postures::read(&postures_file).map_err(kin)?;
    let q0 = postures
        .configuration(&model, &s.robot.posture)
        .map_err(kin)?;
    let base = postures.has_base(&s.robot.posture).then(|| {
        let p = q0.base_position;
        let r = q0.base_orientation.quaternion();
        BasePose {
            position: [p.x, p.y, p.z],
            quaternion: [r.w, r.i, r.j, r.k],
        }
    });

    // The desired profile, one point per control step.
    let dt = s.control.period;
    let duration = s.control.duration;
    let steps = (duration / dt).round() as usize;
    let cache_dir = options
        .cache_dir
        .clone()
        .unwrap_or_else(|| out.parent().unwrap_or(Path::new(".")).join(".cache"));
    let desired = desired_profile(s, steps + 1, &cache_dir)?;
    if let Some(text) = &desired.model_yaml {
        write(&out.join("model.yaml"), text.as_bytes())?;
    }
    let profile_csv = desired
        .profile
        .to_csv()
        .map_err(|e| ExperimentError::Learning {
            message: e.to_string(),
        })?;
    write(&out.join("profile.csv"), profile_csv.as_bytes())?;

    // The world.
    let mut world = World::from_urdf_file(&s.robot.urdf, q0.joints.as_slice(), sim_config(s, base))
        .map_err(sim_error)?;
    let frozen = world.frozen_joints();
    let joint_names: Vec<String> = model.joint_names().iter().map(|n| n.to_string()).collect();
    let lower: Vec<f64> = model.joints().iter().map(|j| j.lower).collect();
    let upper: Vec<f64> = model.joints().iter().map(|j| j.upper).collect();
    let vmax: Vec<f64> = model
        .joints()
        .iter()
        .map(|j| if j.velocity > 0.0 { j.velocity } else { 1.0 })
        .collect();
    let mut robot = RobotKinematics::new(model, s.task, &s.end_effectors(), &s.ellipsoid_joints())?;
    // A load gripped by both hands fixes their relative pose: the hands' orientations are
    // held along with their positions, which needs their angular Jacobians.
    let gripped = s.world.load.is_some();
    robot.set_hand_orientations(gripped);

    // References from the initial state.
    let state0 = world.read_state();
    let eval0 = robot.evaluate(&state0)?;
    let balance = BalanceReference {
        feet: eval0.feet.clone(),
        com: eval0.com,
        k_feet: s.control.gains.feet,
        k_com: s.control.gains.com,
        no_rolling: s.control.no_rolling,
        hold_base_orientation: s.control.hold_base_orientation,
        hold_base_height: s.control.hold_base_height,
    };
    let references = References::new(s, &eval0.hands);
    let hold_orientations = gripped.then(|| eval0.hand_rotations.clone());
    let controller = Controller {
        hierarchy: Hierarchy::new(s.hierarchy(), s.control.switch_time),
        composition: s.control.composition,
        damping_threshold: s.control.damping_threshold,
    };

    // Extra trace columns: the load's centre when there is a load, then the joints.
    let with_load = state0.load_pose.is_some();
    let mut extra: Vec<String> = Vec::new();
    if with_load {
        extra.extend(LOAD_COLUMNS.iter().map(|c| c.to_string()));
    }
    if options.joints {
        extra.extend(joint_names.iter().map(|n| format!("q_{n}")));
    }
    let mut trace = Trace::standard(&extra).map_err(|e| ExperimentError::Output {
        path: out.join("trace.csv"),
        message: e.to_string(),
    })?;

    let bar = if options.progress {
        ProgressBar::new(steps as u64)
    } else {
        ProgressBar::with_draw_target(Some(steps as u64), ProgressDrawTarget::hidden())
    };
    if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} steps ({eta})") {
        bar.set_style(style);
    }
    bar.set_message(s.name.clone());

    let started = Instant::now();
    let mut physics_time = 0.0;
    let mut failure: Option<Failure> = None;
    let mut simulated = 0.0;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let state = world.read_state();
        let eval = match robot.evaluate(&state) {
            Ok(e) => e,
            Err(e) => {
                failure = Some(Failure {
                    error: e.to_string(),
                    step: Some(k),
                });
                break;
            }
        };
        let md = match desired.profile.at(t, duration) {
            Ok(m) => m,
            Err(e) => {
                failure = Some(Failure {
                    error: e.to_string(),
                    step: Some(k),
                });
                break;
            }
        };
        let priority = controller.hierarchy.priority(t);
        let record = errors(&eval, &eval0, &references, &balance, s);
        let (dist, e_m) = match manipulability_error(&eval, &md) {
            Ok(v) => v,
            Err(e) => {
                failure = Some(Failure {
                    error: format!("manipulability at control step {k}: {e}"),
                    step: Some(k),
                });
                break;
            }
        };
        let mut extra_values: Vec<f64> = Vec::with_capacity(extra.len());
        if with_load {
            match state.load_pose {
                Some(pose) => extra_values.extend(pose.translation.vector.iter()),
                None => {
                    failure = Some(Failure {
                        error: format!("the load is missing from the state at control step {k}"),
                        step: Some(k),
                    });
                    break;
                }
            }
        }
        if options.joints {
            extra_values.extend(state.q.iter());
        }
        let pushed = trace.push_step(&StepRecord {
            t,
            priority,
            manip_dist: dist,
            pos_err: record.pos_err,
            com_err: record.com_err,
            feet_drift: record.feet_drift,
            base_pose: state.base_pose,
            m: eval.manipulability,
            md,
            extra: &extra_values,
        });
        if let Err(e) = pushed {
            failure = Some(Failure {
                error: e.to_string(),
                step: Some(k),
            });
            break;
        }
        simulated = t;
        if k == steps {
            break;
        }

        // The command.
        let (refs, ref_vel) = references.at(t);
        let balance_task = control::balance_task(
            &balance,
            &eval.foot_jacobians,
            &eval.feet,
            &eval.com_jacobian,
            &eval.com,
        );
        let mut position_task = control::position_task(
            &eval.hand_jacobians,
            &eval.hands,
            &refs,
            &ref_vel,
            s.control.gains.position,
        );
        if let Some(orientations) = &hold_orientations {
            position_task = control::with_orientation_hold(
                position_task,
                &eval.hand_angular_jacobians,
                &eval.hand_rotations,
                orientations,
                s.control.gains.position,
            );
        }
        let manip_task = control::manipulability_task(
            &eval.manipulability_jacobian,
            &e_m,
            s.control.gains.manipulability,
        );
        let q: Vec<f64> = state.q.iter().copied().collect();
        let mut bounds = joint_velocity_bounds(&q, &lower, &upper, &vmax, dt, LIMIT_MARGIN);
        for (b, f) in bounds.iter_mut().zip(&frozen) {
            if *f {
                *b = VelocityBounds {
                    lower: 0.0,
                    upper: 0.0,
                };
            }
        }
        let command = controller.command(t, &balance_task, &position_task, &manip_task, &bounds);
        let nv = command.nu.len();
        let qdot: Vec<f64> = command
            .nu
            .rows(nv - q.len(), q.len())
            .iter()
            .copied()
            .collect();
        let sent = world.send_command(&qdot);
        let stepped = Instant::now();
        let result = sent.and_then(|_| world.step());
        physics_time += stepped.elapsed().as_secs_f64();
        if let Err(e) = result {
            failure = Some(Failure {
                error: e.to_string(),
                step: Some(k),
            });
            break;
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    // The simulated time of a failed run is what was simulated before the failure.
    let simulated_time = if failure.is_some() {
        world.time()
    } else {
        simulated
    };

    write(&out.join("trace.csv"), trace.to_csv_string().as_bytes())?;
    let summary = Summary::from_trace(
        RunInfo {
            scenario: s.name.clone(),
            task: s.task.as_str().to_string(),
            hierarchy: s.hierarchy().as_str().to_string(),
            switch_time: s.control.switch_time,
        },
        &trace,
        wall,
        simulated_time,
        failure,
    )
    .map_err(|e| ExperimentError::Output {
        path: out.join("summary.json"),
        message: e.to_string(),
    })?
    .with_time_split(physics_time);
    write(&out.join("summary.json"), summary.to_json().as_bytes())?;
    Ok(RunReport {
        summary,
        trace,
        cached_model: desired.cached,
    })
}

/// The error columns of one step.
struct StepErrors {
    pos_err: f64,
    com_err: f64,
    feet_drift: f64,
}

fn errors(
    eval: &Evaluation,
    eval0: &Evaluation,
    references: &References,
    balance: &BalanceReference,
    s: &Scenario,
) -> StepErrors {
    let pos_err = match s.target() {
        Target::Hold => eval
            .hands
            .iter()
            .zip(&eval0.hands)
            .map(|(h, h0)| (h - h0).norm())
            .fold(0.0, f64::max),
        Target::Point(_) => eval
            .hands
            .iter()
            .zip(&references.goal)
            .map(|(h, g)| (h - g).norm())
            .fold(0.0, f64::max),
    };
    let com_err = (eval.com - balance.com).xy().norm();
    let feet_drift = eval
        .feet
        .iter()
        .zip(&balance.feet)
        .map(|(f, f0)| (f - f0).norm())
        .fold(0.0, f64::max);
    StepErrors {
        pos_err,
        com_err,
        feet_drift,
    }
}

/// The affine-invariant distance between the robot's and the desired ellipsoid and the
/// Mandel vector of `Log_M(M_hat)` (the manipulability task's error).
fn manipulability_error(
    eval: &Evaluation,
    md: &nalgebra::Matrix3<f64>,
) -> Result<(f64, DVector<f64>), spd::SpdError> {
    let point = spd::SpdPoint::new(&eval.manipulability)?;
    let dist = point.distance(md)?;
    let log = point.log(md)?;
    let e = spd::mandel3(&log);
    Ok((dist, DVector::from_iterator(6, e.iter().copied())))
}
