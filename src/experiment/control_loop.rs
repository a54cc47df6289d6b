//! The control loop's unit: one control step from the state the simulator reports to the
//! joint velocities sent back and the trace row, with every reference, workspace and buffer
//! kept from step to step. `mantra run`, the benchmarks and any other caller share it.

use std::time::Instant;

use nalgebra::Vector3;

use super::error::ExperimentError;
use super::robot::{RobotKinematics, description_of};
use super::timing::{LoopTimes, lap};
use crate::control::{
    BalanceReference, BalanceSettings, CarriedLoad, Controller, Evaluation, Grasp, HandGoal,
    Hierarchy, HierarchyKind, JointLimits, LIMIT_MARGIN, TransferController, TransferSettings,
    WheelHeadingHold,
};
use crate::kinematics::Model;
use crate::learning::Profile;
use crate::observe::ControlStep;
use crate::robot::{RobotDescription, RobotError};
use crate::scenario::{GraspMode, Scenario, Target};
use crate::sim::RobotState;
use crate::spd;
use crate::trace::table::TraceRow;

/// Trace columns of the load's centre (world, m), present when the world has a load.
pub const LOAD_COLUMNS: [&str; 3] = ["load_x", "load_y", "load_z"];

/// Why a run stopped inside its control loop (recorded in the summary with the step).
#[derive(Debug, thiserror::Error)]
pub enum RunFailure {
    /// The kinematics could not be evaluated at the reported state.
    #[error(transparent)]
    Kinematics(#[from] ExperimentError),
    /// The desired profile could not be evaluated.
    #[error(transparent)]
    Profile(#[from] crate::learning::LearnError),
    /// The robot's ellipsoid is not SPD (or the distance to the desired one is undefined).
    #[error("manipulability: {0}")]
    Manipulability(#[from] spd::SpdError),
    /// The world has a load but the state does not report it.
    #[error("the load is missing from the state")]
    MissingLoad,
    /// The trace refused the step's row.
    #[error(transparent)]
    Trace(#[from] crate::trace::TraceError),
    /// The simulator refused the command or failed to step.
    #[error(transparent)]
    Simulation(#[from] crate::sim::SimError),
}

/// The control loop of one run: the robot's kinematics evaluated at the reported state,
/// the desired ellipsoid of the profile, the [`TransferController`] built from the scenario
/// and the trace row, with every buffer kept from step to step.
pub struct ControlLoop {
    robot: RobotKinematics,
    profile: Profile,
    duration: f64,
    controller: TransferController,
    with_load: bool,
    joints_in_trace: bool,
    extra: Vec<f64>,
    times: LoopTimes,
}

impl ControlLoop {
    /// The control loop of scenario `s` on `model`, with its references taken at the first
    /// state `first`, the desired ellipsoid from `profile` (over normalized time), joints
    /// where `frozen` is true held still, and the joint positions in the trace rows when
    /// `joints_in_trace`.
    pub fn new(
        s: &Scenario,
        model: Model,
        first: &RobotState,
        profile: Profile,
        frozen: Vec<bool>,
        joints_in_trace: bool,
    ) -> Result<ControlLoop, ExperimentError> {
        let description = description_of(s)?;
        let limits = joint_limits(&description, &model, frozen);
        let relative = s.control.grasp == GraspMode::Relative;
        let mut robot = RobotKinematics::new(
            model,
            s.task,
            &description,
            &s.end_effectors(),
            &s.ellipsoid_joints(),
        )?
        .with_momentum(relative);
        let steering_columns = if s.control.hold_wheel_heading {
            steering_columns(&description, robot.model())?
        } else {
            Vec::new()
        };
        let eval0 = robot.evaluate(first)?;
        let steering = steering_hold(
            &description,
            steering_columns,
            s.control.gains.feet,
            &eval0.foot_jacobians,
        )?;
        let settings = transfer_settings(s, eval0.hands.len(), limits, steering);
        let controller = TransferController::new(settings, eval0);
        let with_load = first.load_pose.is_some();
        let n = robot.model().joints().len();
        let extra = usize::from(with_load) * LOAD_COLUMNS.len() + usize::from(joints_in_trace) * n;
        Ok(ControlLoop {
            robot,
            profile,
            duration: s.control.duration,
            controller,
            with_load,
            joints_in_trace,
            extra: Vec::with_capacity(extra),
            times: LoopTimes::default(),
        })
    }

    /// The robot's kinematics (its model; the evaluation of the last step).
    pub fn robot(&self) -> &RobotKinematics {
        &self.robot
    }

    /// The wall time of the parts of the steps taken so far ([`LoopTimes`]).
    pub fn times(&self) -> LoopTimes {
        self.times
    }

    /// The transfer controller.
    pub fn controller(&self) -> &TransferController {
        &self.controller
    }

    /// Per joint (kinematics order), the positions the controller keeps it within: its
    /// operational range, or its URDF limits, narrowed by `LIMIT_MARGIN` on both sides.
    pub fn joint_ranges(&self) -> Vec<(f64, f64)> {
        let l = self.controller.limits();
        l.lower
            .iter()
            .zip(&l.upper)
            .map(|(l, u)| (l + LIMIT_MARGIN, u - LIMIT_MARGIN))
            .collect()
    }

    /// The names of the extra trace columns of the rows this loop gives: the load's centre
    /// ([`LOAD_COLUMNS`]) when the first state had a load, then `q_<joint>` per joint when
    /// the joint positions are traced.
    pub fn extra_columns(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        if self.with_load {
            names.extend(LOAD_COLUMNS.iter().map(|c| c.to_string()));
        }
        if self.joints_in_trace {
            names.extend(
                self.robot
                    .model()
                    .joint_names()
                    .iter()
                    .map(|n| format!("q_{n}")),
            );
        }
        names
    }

    /// One control step at time `t` from the reported `state`: the kinematics at the
    /// state, the desired ellipsoid `M_hat(t / duration)`, the command of
    /// [`TransferController::step`] and the trace row (errors against the references,
    /// `d(M, M_hat)`).
    pub fn step(&mut self, t: f64, state: &RobotState) -> Result<ControlStep<'_>, RunFailure> {
        let mut clock = Instant::now();
        let times = &mut self.times;
        times.steps += 1;
        self.robot.evaluate(state)?;
        times.kinematics_s += lap(&mut clock);
        let eval = self.robot.evaluation();
        let md = self.profile.at(t, self.duration)?;
        times.desired_s += lap(&mut clock);
        self.extra.clear();
        if self.with_load {
            let pose = state.load_pose.ok_or(RunFailure::MissingLoad)?;
            self.extra.extend(pose.translation.vector.iter());
        }
        if self.joints_in_trace {
            self.extra.extend(state.q.iter());
        }
        times.row_s += lap(&mut clock);
        let figures =
            self.controller
                .step(t, eval, state.q.as_slice(), state.load_pose.as_ref(), &md)?;
        times.controller_s += lap(&mut clock);
        let c = &self.controller;
        let command = c.command();
        let (pos_err, com_err, feet_drift) = errors(eval, c.hand_goals(), c.balance());
        let row = TraceRow {
            t,
            priority: command.priority,
            manip_dist: figures.manipulability_distance,
            pos_err,
            com_err,
            feet_drift,
            base_pose: state.base_pose,
            m: eval.manipulability,
            md,
            extra: &self.extra,
        };
        times.row_s += lap(&mut clock);
        Ok(ControlStep {
            command,
            qdot: c.joint_velocities(),
            row,
            data: self.robot.data(),
            evaluation: eval,
            hand_references: c.hand_references(),
            hand_goals: c.hand_goals(),
            feet_references: &c.balance().feet,
            reference_rate: figures.reference_rate,
            reference_time: figures.reference_time,
            wheel_turn: figures.wheel_turn,
        })
    }
}

/// The joints' limits the controller keeps (kinematics order): each joint's operational
/// range, if it has one, or its URDF limits; its velocity limit (1 where the URDF gives
/// none); held still where `frozen`.
fn joint_limits(description: &RobotDescription, model: &Model, frozen: Vec<bool>) -> JointLimits {
    let (lower, upper): (Vec<f64>, Vec<f64>) = model
        .joints()
        .iter()
        .map(|j| {
            description
                .operational_range(&j.name)
                .map_or((j.lower, j.upper), |r| (r.lower, r.upper))
        })
        .unzip();
    let vmax = model
        .joints()
        .iter()
        .map(|j| if j.velocity > 0.0 { j.velocity } else { 1.0 })
        .collect();
    JointLimits {
        lower,
        upper,
        vmax,
        frozen,
    }
}

/// The transfer controller's settings of scenario `s` with `hands` end-effectors. A load
/// gripped by both hands fixes their relative pose: with a fixed grasp the hands'
/// orientations are held along with their positions; with a relative grasp the relative
/// pose is held and the common point kept within its bound.
fn transfer_settings(
    s: &Scenario,
    hands: usize,
    limits: JointLimits,
    steering: WheelHeadingHold,
) -> TransferSettings {
    let c = &s.control;
    let path_begin = match s.hierarchy() {
        HierarchyKind::Switching => c.switch_time,
        _ => 0.0,
    };
    let remaining = (c.duration - path_begin).max(c.period);
    let relative = c.grasp == GraspMode::Relative && hands == 2;
    let grasp = match (&s.world.load, relative) {
        (_, true) => Grasp::Relative {
            bound: c.grasp_bound,
            rotation_bound: c.grasp_rotation_bound,
            carried: s
                .world
                .load
                .as_ref()
                .map(|l| CarriedLoad::uniform_box(l.mass, l.size)),
        },
        (Some(_), false) => Grasp::Fixed,
        (None, false) => Grasp::Free,
    };
    TransferSettings {
        period: c.period,
        k_position: c.gains.position,
        k_manipulability: c.gains.manipulability,
        error_clamp: c.manipulability_error_clamp,
        balance: BalanceSettings {
            k_feet: c.gains.feet,
            k_com: c.gains.com,
            no_rolling: c.no_rolling,
            hold_base_orientation: c.hold_base_orientation,
            hold_base_height: c.hold_base_height,
        },
        goal: match s.target() {
            Target::Hold => HandGoal::Hold,
            Target::Point(p) => HandGoal::Point(Vector3::from(p)),
        },
        path_begin,
        path_length: c.reach_time.unwrap_or(0.6 * remaining),
        time_scaling: c.time_scaling,
        grasp,
        limits,
        controller: Controller::new(
            Hierarchy::new(s.hierarchy(), c.switch_time),
            c.composition,
            s.control.damping_thresholds(),
        )
        .with_oscillation_guard(c.oscillation_guard)
        .with_manipulability_yield(c.manipulability_yield),
        steering,
    }
}

/// The generalized columns (`6 + j`) of the description's steering joints, in foot order.
fn steering_columns(
    description: &RobotDescription,
    model: &Model,
) -> Result<Vec<usize>, RobotError> {
    description
        .steering
        .iter()
        .enumerate()
        .map(|(f, joint)| {
            model.joint_index(joint).map(|j| 6 + j).ok_or_else(|| {
                steering_error(
                    description,
                    f,
                    format!("steering joint `{joint}` is not an actuated joint of the model"),
                )
            })
        })
        .collect()
}

fn steering_error(description: &RobotDescription, f: usize, message: String) -> RobotError {
    description.invalid(format!("steering[{f}]"), &description.steering[f], message)
}

/// The hold of the steering joints at `columns` with the feet's gain `gain`, each checked
/// at the first state: it must turn its foot about the vertical (`|J_f,wz[a]| >= 0.5`)
/// about an axis within 1 cm of the wheel's centre (`|J_f,v[a]| <= 0.01` m/rad), or
/// setting it would move the foot the balance task holds.
fn steering_hold(
    description: &RobotDescription,
    columns: Vec<usize>,
    gain: f64,
    foot_jacobians: &[nalgebra::Matrix6xX<f64>],
) -> Result<WheelHeadingHold, RobotError> {
    let invalid = |f: usize, message: String| steering_error(description, f, message);
    for (f, (&a, jf)) in columns.iter().zip(foot_jacobians).enumerate() {
        let joint = &description.steering[f];
        let foot = &description.feet[f];
        let turn = jf[(5, a)];
        let lever = jf.fixed_view::<3, 1>(0, a).norm();
        if turn.abs() < 0.5 {
            return Err(invalid(
                f,
                format!(
                    "steering joint `{joint}` turns foot `{foot}` about the vertical at {turn:.3} rad/rad at the start posture: its axis must be near vertical (at least 0.5)"
                ),
            ));
        }
        if lever > 0.01 {
            return Err(invalid(
                f,
                format!(
                    "steering joint `{joint}` moves the centre of foot `{foot}` by {lever:.4} m/rad: its axis must pass within 1 cm of the wheel's centre"
                ),
            ));
        }
    }
    Ok(WheelHeadingHold::new(columns, gain))
}

/// The error columns of one step: the largest hand distance to its goal (the initial
/// position for `hold`), the horizontal CoM error and the largest foot drift.
fn errors(
    eval: &Evaluation,
    goals: &[Vector3<f64>],
    balance: &BalanceReference,
) -> (f64, f64, f64) {
    let pos_err = eval
        .hands
        .iter()
        .zip(goals)
        .map(|(h, g)| (h - g).norm())
        .fold(0.0, f64::max);
    let com_err = (eval.com - balance.com).xy().norm();
    let feet_drift = eval
        .feet
        .iter()
        .zip(&balance.feet)
        .map(|(f, f0)| (f - f0).norm())
        .fold(0.0, f64::max);
    (pos_err, com_err, feet_drift)
}
