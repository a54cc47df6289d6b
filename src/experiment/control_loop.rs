//! The control loop's unit: one control step from the state the simulator reports to the
//! joint velocities sent back and the trace row, with every reference, workspace and buffer
//! kept from step to step. `mantra run`, the benchmarks and any other caller share it.

use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};

use super::error::ExperimentError;
use super::robot::{Evaluation, RobotKinematics, description_of};
use crate::control::HierarchyKind;
use crate::control::{
    self, BalanceReference, CarriedLoad, Command, Controller, Hierarchy, JointMotion,
    OrientationHold, RelativeGrasp, Task, TaskBox, TimeScaling, VelocityBounds, WheelHeadingHold,
    heading_turn, joint_velocity_bounds,
};
use crate::kinematics::Model;
use crate::learning::Profile;
use crate::minimum_jerk::minimum_jerk;
use crate::robot::{RobotDescription, RobotError};
use crate::scenario::{GraspMode, Scenario, Target};
use crate::sim::RobotState;
use crate::spd;
use crate::trace::table::StepRecord;

/// Trace columns of the load's centre (world, m), present when the world has a load.
pub const LOAD_COLUMNS: [&str; 3] = ["load_x", "load_y", "load_z"];

/// Margin kept from every joint limit by the command, rad or m.
pub(super) const LIMIT_MARGIN: f64 = 0.02;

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

    /// Whether some hand's reference moves at `t` (inside its path, towards a goal that is
    /// not its start).
    fn moving(&self, t: f64) -> bool {
        t >= self.begin && t < self.begin + self.length && self.start != self.goal
    }

    /// The reference positions and velocities at `t`, into `positions` and `velocities`.
    fn at(&self, t: f64, positions: &mut [Vector3<f64>], velocities: &mut [Vector3<f64>]) {
        for (h, (a, b)) in self.start.iter().zip(&self.goal).enumerate() {
            (positions[h], velocities[h]) = minimum_jerk(a, b, t - self.begin, self.length);
        }
    }
}

/// What one control step gives: the command, the joint velocities to send (its joint
/// part), the trace row, and what the step computed on the way (the kinematics at the
/// state, the references).
pub struct ControlStep<'a> {
    /// The controller's command (generalized velocity, priority, held joints).
    pub command: &'a Command,
    /// The joint part of `command.nu`, in the kinematics' joint order.
    pub qdot: &'a [f64],
    /// The trace row of the state the step was given.
    pub record: StepRecord<'a>,
    /// The kinematics evaluated at the state (every link pose, the hands, feet and centre
    /// of mass).
    pub robot: &'a RobotKinematics,
    /// The hand reference positions `x_ref(t)` of this step, world, end-effector order.
    pub hand_references: &'a [Vector3<f64>],
    /// The hand goals (the target, or the initial positions for `hold`).
    pub hand_goals: &'a [Vector3<f64>],
    /// The balance task's foot references (the feet at the first state).
    pub feet_references: &'a [Vector3<f64>],
    /// The rate of the hand reference's clock at this step (1: the run's own time;
    /// [`TimeScaling`]).
    pub reference_rate: f64,
    /// The hand reference's time at this step, s.
    pub reference_time: f64,
    /// The largest turn of a wheel about the vertical since the first state, rad (its
    /// absolute value; [`heading_turn`]).
    pub wheel_turn: f64,
}

/// The control loop of one run: balance, position and manipulability tasks, composed in
/// the scenario's hierarchy within joint bounds (method.md section 6), with the references
/// fixed from the first state (foot positions, centre of mass, hand positions and, when a
/// load is gripped, hand orientations).
pub struct ControlLoop {
    robot: RobotKinematics,
    profile: Profile,
    duration: f64,
    dt: f64,
    k_x: f64,
    k_m: f64,
    /// The manipulability task's error clamp `d_max` (`control.manipulability_error_clamp`).
    max_distance: f64,
    balance: BalanceReference,
    references: References,
    /// The hand reference's clock.
    time_scaling: TimeScaling,
    hold_orientations: Option<Vec<UnitQuaternion<f64>>>,
    grasp: Option<RelativeGrasp>,
    task_box: TaskBox,
    carried: Option<CarriedLoad>,
    momentum_rows: nalgebra::Matrix3xX<f64>,
    /// The top level when it holds more than the balance task (relative grasp).
    top_level: Task,
    /// A task of no rows: the position level of a relative grasp, below its box.
    no_task: Task,
    lower: Vec<f64>,
    upper: Vec<f64>,
    vmax: Vec<f64>,
    frozen: Vec<bool>,
    with_load: bool,
    joints_in_trace: bool,
    controller: Controller,
    /// The steering joints that keep the wheels' headings (empty: none held).
    steering: WheelHeadingHold,
    /// The foot orientations at the first state, for [`ControlStep::wheel_turn`].
    start_foot_rotations: Vec<UnitQuaternion<f64>>,
    /// Each wheel's turn about the vertical since the first state, rad.
    wheel_turns: Vec<f64>,
    balance_task: Task,
    position_task: Task,
    manipulability_task: Task,
    reference_positions: Vec<Vector3<f64>>,
    reference_velocities: Vec<Vector3<f64>>,
    bounds: Vec<VelocityBounds>,
    extra: Vec<f64>,
    qdot: Vec<f64>,
}

fn empty_task() -> Task {
    Task::new(nalgebra::DMatrix::zeros(0, 0), nalgebra::DVector::zeros(0))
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
        // The controller keeps every joint within its operational range, if it has one.
        let (lower, upper): (Vec<f64>, Vec<f64>) = model
            .joints()
            .iter()
            .map(|j| {
                description
                    .operational_range(&j.name)
                    .map_or((j.lower, j.upper), |r| (r.lower, r.upper))
            })
            .unzip();
        let vmax: Vec<f64> = model
            .joints()
            .iter()
            .map(|j| if j.velocity > 0.0 { j.velocity } else { 1.0 })
            .collect();
        let n = lower.len();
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
        let start_foot_rotations = eval0.foot_rotations.clone();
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
        // A load gripped by both hands fixes their relative pose: with a fixed grasp the
        // hands' orientations are held along with their positions; with a relative grasp
        // the relative pose is held and the common point kept within its bound.
        let relative = relative && eval0.hands.len() == 2;
        let carried = s
            .world
            .load
            .as_ref()
            .filter(|_| relative)
            .map(|l| CarriedLoad::uniform_box(l.mass, l.size));
        let hold_orientations =
            (s.world.load.is_some() && !relative).then(|| eval0.hand_rotations.clone());
        let grasp = relative.then(|| {
            RelativeGrasp::new(
                &[eval0.hands[0], eval0.hands[1]],
                &[eval0.hand_rotations[0], eval0.hand_rotations[1]],
                s.control.grasp_bound,
                s.control.grasp_rotation_bound,
            )
        });
        let hands = eval0.hands.len();
        let with_load = first.load_pose.is_some();
        let extra = usize::from(with_load) * LOAD_COLUMNS.len() + usize::from(joints_in_trace) * n;
        Ok(ControlLoop {
            robot,
            profile,
            duration: s.control.duration,
            dt: s.control.period,
            k_x: s.control.gains.position,
            k_m: s.control.gains.manipulability,
            max_distance: s.control.manipulability_error_clamp,
            balance,
            references,
            time_scaling: TimeScaling::new(s.control.time_scaling),
            hold_orientations,
            grasp,
            task_box: TaskBox::empty(),
            carried,
            momentum_rows: nalgebra::Matrix3xX::zeros(0),
            top_level: empty_task(),
            no_task: empty_task(),
            lower,
            upper,
            vmax,
            frozen,
            with_load,
            joints_in_trace,
            controller: Controller::new(
                Hierarchy::new(s.hierarchy(), s.control.switch_time),
                s.control.composition,
                s.control.damping_thresholds(),
            )
            .with_oscillation_guard(s.control.oscillation_guard)
            .with_manipulability_yield(s.control.manipulability_yield),
            steering,
            wheel_turns: Vec::with_capacity(start_foot_rotations.len()),
            start_foot_rotations,
            balance_task: empty_task(),
            position_task: empty_task(),
            manipulability_task: empty_task(),
            reference_positions: vec![Vector3::zeros(); hands],
            reference_velocities: vec![Vector3::zeros(); hands],
            bounds: Vec::with_capacity(n),
            extra: Vec::with_capacity(extra),
            qdot: vec![0.0; n],
        })
    }

    /// The robot's kinematics (its model; the evaluation of the last step).
    pub fn robot(&self) -> &RobotKinematics {
        &self.robot
    }

    /// Per joint (kinematics order), the positions the controller keeps it within: its
    /// operational range, or its URDF limits, narrowed by `LIMIT_MARGIN` on both sides.
    pub fn joint_ranges(&self) -> Vec<(f64, f64)> {
        self.lower
            .iter()
            .zip(&self.upper)
            .map(|(l, u)| (l + LIMIT_MARGIN, u - LIMIT_MARGIN))
            .collect()
    }

    /// The hand orientations the hand task holds (a load gripped with a fixed grasp).
    pub fn held_orientations(&self) -> Option<&[UnitQuaternion<f64>]> {
        self.hold_orientations.as_deref()
    }

    /// The relative grasp that takes the hand task's place, when the scenario has one.
    pub fn relative_grasp(&self) -> Option<&RelativeGrasp> {
        self.grasp.as_ref()
    }

    /// Per joint, whether it is frozen (held still by the simulator and the controller).
    pub fn frozen_joints(&self) -> &[bool] {
        &self.frozen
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
    /// state, the desired ellipsoid `M_hat(t / duration)`, the trace row (errors against
    /// the references, `d(M, M_hat)`) and the command of the hierarchy at `t` for the
    /// balance task, the hand task (`xdot = xdot_ref + K_x (x_ref - x)`, with the
    /// orientation hold when a load is gripped; with a relative grasp instead the
    /// relative-pose task and the common-pose box, and the carried angular momentum held at
    /// zero in the balance task, method.md section 6.11) and the manipulability task
    /// (`J_m nu = K_M c vec(Log_M(M_hat))`, `c` the error clamp), within the joint velocity
    /// bounds that keep every joint `LIMIT_MARGIN` inside its limits over one period (frozen
    /// joints held at 0). The hand reference `x_ref(tau)` runs on the clock of
    /// [`TimeScaling`], its velocity scaled by the clock's rate.
    pub fn step(&mut self, t: f64, state: &RobotState) -> Result<ControlStep<'_>, RunFailure> {
        self.robot.evaluate(state)?;
        let eval = self.robot.evaluation();
        let md = self.profile.at(t, self.duration)?;
        let (dist, e_m) = manipulability_error(&eval.manipulability, &md)?;
        self.extra.clear();
        if self.with_load {
            let pose = state.load_pose.ok_or(RunFailure::MissingLoad)?;
            self.extra.extend(pose.translation.vector.iter());
        }
        if self.joints_in_trace {
            self.extra.extend(state.q.iter());
        }

        // The command. The hand reference runs on its own clock, slowed while the last
        // command neared the joints' velocity limits; its velocity is scaled by the rate.
        let moving = self.references.moving(self.time_scaling.time(t));
        let motion = JointMotion {
            qdot: &self.qdot,
            vmax: &self.vmax,
            frozen: &self.frozen,
        };
        let (reference_time, reference_rate) = self.time_scaling.step(t, self.dt, motion, moving);
        self.references.at(
            reference_time,
            &mut self.reference_positions,
            &mut self.reference_velocities,
        );
        for v in &mut self.reference_velocities {
            *v *= reference_rate;
        }
        control::balance_task(
            &self.balance,
            &eval.foot_jacobians,
            &eval.feet,
            &eval.com_jacobian,
            &eval.com,
            &mut self.balance_task,
        );
        match &self.grasp {
            None => control::position_task(
                &eval.hand_jacobians,
                &eval.hands,
                &self.reference_positions,
                &self.reference_velocities,
                self.hold_orientations
                    .as_deref()
                    .map(|reference| OrientationHold {
                        current: &eval.hand_rotations,
                        reference,
                    }),
                self.k_x,
                &mut self.position_task,
            ),
            Some(grasp) => {
                control::relative_pose_task(
                    &eval.hand_jacobians,
                    &eval.hands,
                    &eval.hand_rotations,
                    grasp,
                    self.k_x,
                    &mut self.position_task,
                );
                control::common_pose_box(
                    &eval.hand_jacobians,
                    &eval.hands,
                    &eval.hand_rotations,
                    grasp,
                    self.k_x,
                    &mut self.task_box,
                );
            }
        }
        control::manipulability_task(
            &eval.manipulability_jacobian,
            &e_m,
            control::error_clamp(dist, self.max_distance),
            self.k_m,
            &mut self.manipulability_task,
        );
        joint_velocity_bounds(
            state.q.as_slice(),
            &self.lower,
            &self.upper,
            &self.vmax,
            self.dt,
            LIMIT_MARGIN,
            &mut self.bounds,
        );
        for (b, f) in self.bounds.iter_mut().zip(&self.frozen) {
            if *f {
                *b = VelocityBounds {
                    lower: 0.0,
                    upper: 0.0,
                };
            }
        }
        // The top level: the balance task, and with a relative grasp the carried angular
        // momentum held at zero and the relative pose the welded load imposes. The load
        // makes the relative pose a physical constraint, so it is not traded against
        // balance below it: at the position task's level, in the balance task's null
        // space, the hands drifted 10 mm / 0.028 rad apart (4.4 mm / 0.016 rad here).
        let carried_momentum = match (&self.carried, &state.load_pose) {
            (Some(load), Some(load_pose)) => {
                control::carried_angular_momentum(
                    &eval.momentum_matrix,
                    &eval.hand_jacobians[0],
                    &eval.hands[0],
                    load_pose,
                    load,
                    &eval.com,
                    &mut self.momentum_rows,
                );
                true
            }
            _ => false,
        };
        let stacked = carried_momentum || self.grasp.is_some();
        if stacked {
            let rows = self.balance_task.velocity.len();
            let dim = self.balance_task.jacobian.ncols();
            let momentum = if carried_momentum { 3 } else { 0 };
            let grasp = if self.grasp.is_some() {
                self.position_task.velocity.len()
            } else {
                0
            };
            let top = &mut self.top_level;
            top.reset(rows + momentum + grasp, dim);
            top.jacobian
                .rows_mut(0, rows)
                .copy_from(&self.balance_task.jacobian);
            top.velocity
                .rows_mut(0, rows)
                .copy_from(&self.balance_task.velocity);
            if carried_momentum {
                top.jacobian
                    .rows_mut(rows, 3)
                    .copy_from(&self.momentum_rows);
            }
            if grasp > 0 {
                top.jacobian
                    .rows_mut(rows + momentum, grasp)
                    .copy_from(&self.position_task.jacobian);
                top.velocity
                    .rows_mut(rows + momentum, grasp)
                    .copy_from(&self.position_task.velocity);
            }
        }
        let balance = if stacked {
            &self.top_level
        } else {
            &self.balance_task
        };
        // With a relative grasp the position level holds only the common-pose box.
        let position = if self.grasp.is_some() {
            self.no_task.reset(0, self.balance_task.jacobian.ncols());
            &self.no_task
        } else {
            &self.position_task
        };
        self.controller.command_in_box(
            t,
            balance,
            position,
            self.grasp.is_some().then_some(&self.task_box),
            &self.manipulability_task,
            &self.bounds,
        );
        self.wheel_turns.clear();
        self.wheel_turns.extend(
            eval.foot_rotations
                .iter()
                .zip(&self.start_foot_rotations)
                .map(|(r, r0)| heading_turn(r, r0)),
        );
        let command = self.controller.hold_wheel_headings(
            &self.steering,
            &eval.foot_jacobians,
            &self.wheel_turns,
            &self.bounds,
        );
        let wheel_turn = self
            .wheel_turns
            .iter()
            .fold(0.0, |m: f64, t| m.max(t.abs()));
        let n = self.qdot.len();
        let nv = command.nu.len();
        self.qdot
            .copy_from_slice(command.nu.rows(nv - n, n).as_slice());

        let (pos_err, com_err, feet_drift) = errors(eval, &self.references, &self.balance);
        let record = StepRecord {
            t,
            priority: command.priority,
            manip_dist: dist,
            pos_err,
            com_err,
            feet_drift,
            base_pose: state.base_pose,
            m: eval.manipulability,
            md,
            extra: &self.extra,
        };
        Ok(ControlStep {
            command,
            qdot: &self.qdot,
            record,
            robot: &self.robot,
            hand_references: &self.reference_positions,
            hand_goals: &self.references.goal,
            feet_references: &self.balance.feet,
            reference_rate,
            reference_time,
            wheel_turn,
        })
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
    references: &References,
    balance: &BalanceReference,
) -> (f64, f64, f64) {
    let pos_err = eval
        .hands
        .iter()
        .zip(&references.goal)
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

/// The affine-invariant distance `d(M, M_hat)` between the robot's and the desired
/// ellipsoid and the Mandel vector of `Log_M(M_hat)` (the manipulability task's error).
fn manipulability_error(
    m: &Matrix3<f64>,
    md: &Matrix3<f64>,
) -> Result<(f64, Vector6<f64>), spd::SpdError> {
    let point = spd::SpdPoint::new(m)?;
    let dist = point.distance(md)?;
    let log = point.log(md)?;
    Ok((dist, spd::mandel3(&log)))
}
