//! The transfer controller: from what the robot reports at one control step (its
//! [`Evaluation`], joint positions, the load's pose) and the desired ellipsoid to the
//! command, through the balance, hand and manipulability tasks composed in a hierarchy
//! within joint bounds (method.md section 6). It keeps every reference, workspace and
//! buffer from step to step, and knows nothing of scenarios or simulators.

use nalgebra::{Isometry3, Matrix3, Matrix3xX, UnitQuaternion, Vector3, Vector6};

use super::evaluation::Evaluation;
use super::hand_reference::{HandGoal, HandReferences};
use super::{
    BalanceReference, CarriedLoad, Command, Controller, JointMotion, OrientationHold,
    RelativeGrasp, SolveTimes, Task, TaskBox, TimeScaling, TimeScalingSettings, VelocityBounds,
    WheelHeadingHold, balance_task, carried_angular_momentum, common_pose_box, error_clamp,
    heading_turn, joint_velocity_bounds, manipulability_task, position_task, relative_pose_task,
};
use crate::spd;

/// Margin kept from every joint limit by the command, rad or m.
pub const LIMIT_MARGIN: f64 = 0.02;

/// The balance task's gains and the rows it holds beyond the feet and the centre of mass
/// (its references are the first evaluation's feet and centre of mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceSettings {
    /// Foot gain `K_f`, 1/s.
    pub k_feet: f64,
    /// Centre-of-mass gain `K_com`, 1/s.
    pub k_com: f64,
    /// Also hold each wheel's rotation about the horizontal axes.
    pub no_rolling: bool,
    /// Also hold the base orientation.
    pub hold_base_orientation: bool,
    /// Also hold the base height.
    pub hold_base_height: bool,
}

/// How the hands hold what they carry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Grasp {
    /// Nothing held: the hand task is the hands' positions.
    Free,
    /// A load gripped with a fixed grasp: the hands' orientations are held with their
    /// positions (at the first evaluation's).
    Fixed,
    /// Two hands gripping one load: their relative pose is held in the top level and their
    /// common pose kept within `bound` (m) and `rotation_bound` (rad) of its start
    /// (method.md section 6.11); with `carried`, the load's angular momentum is held at 0.
    Relative {
        /// Bound on the common point's distance from its start, m.
        bound: f64,
        /// Bound on the common orientation's angle from its start, rad.
        rotation_bound: f64,
        /// The load the hands carry, when there is one.
        carried: Option<CarriedLoad>,
    },
}

/// The joints' limits as the controller keeps them, in the kinematics' joint order.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimits {
    /// Lower position limits (the operational range's, or the URDF's), rad or m.
    pub lower: Vec<f64>,
    /// Upper position limits, rad or m.
    pub upper: Vec<f64>,
    /// Velocity limits, rad/s or m/s.
    pub vmax: Vec<f64>,
    /// Joints held still (their velocity bounds are 0).
    pub frozen: Vec<bool>,
}

/// Everything the transfer controller is built from but the first evaluation.
#[derive(Debug, Clone)]
pub struct TransferSettings {
    /// The control period `dt`, s.
    pub period: f64,
    /// Position gain `K_x`, 1/s.
    pub k_position: f64,
    /// Manipulability gain `K_M`, 1/s.
    pub k_manipulability: f64,
    /// The manipulability task's error clamp `d_max` (method.md section 6.15).
    pub error_clamp: f64,
    /// The balance task.
    pub balance: BalanceSettings,
    /// Where the hands go.
    pub goal: HandGoal,
    /// When the hands' path starts, s.
    pub path_begin: f64,
    /// How long it lasts, s.
    pub path_length: f64,
    /// The hand reference's clock (method.md section 6.16).
    pub time_scaling: TimeScalingSettings,
    /// How the hands hold the load.
    pub grasp: Grasp,
    /// The joints' limits.
    pub limits: JointLimits,
    /// The hierarchy and its solver.
    pub controller: Controller,
    /// The steering joints that keep the wheels' headings (empty: none held).
    pub steering: WheelHeadingHold,
}

/// What one control step gives besides the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFigures {
    /// `d(M, M_hat)`, the affine-invariant distance of the robot's ellipsoid to the
    /// desired one.
    pub manipulability_distance: f64,
    /// The rate of the hand reference's clock (1: the run's own time).
    pub reference_rate: f64,
    /// The hand reference's time, s.
    pub reference_time: f64,
    /// The largest turn of a wheel about the vertical since the first evaluation, rad.
    pub wheel_turn: f64,
}

/// The task levels of one step, rebuilt in place.
struct Levels {
    balance: Task,
    position: Task,
    manipulability: Task,
    /// The top level when it holds more than the balance task (relative grasp).
    top: Task,
    /// A task of no rows: the position level of a relative grasp, below its box.
    none: Task,
    task_box: TaskBox,
    momentum_rows: Matrix3xX<f64>,
}

fn empty_task() -> Task {
    Task::new(nalgebra::DMatrix::zeros(0, 0), nalgebra::DVector::zeros(0))
}

/// The controller of a transfer run: the balance task on top, then the hand and the
/// manipulability tasks in the hierarchy's order, within joint velocity bounds that keep
/// every joint [`LIMIT_MARGIN`] inside its limits over one period, the steering joints set
/// last so that no wheel turns.
pub struct TransferController {
    period: f64,
    k_position: f64,
    k_manipulability: f64,
    error_clamp: f64,
    balance: BalanceReference,
    references: HandReferences,
    time_scaling: TimeScaling,
    hold_orientations: Option<Vec<UnitQuaternion<f64>>>,
    grasp: Option<RelativeGrasp>,
    carried: Option<CarriedLoad>,
    limits: JointLimits,
    controller: Controller,
    steering: WheelHeadingHold,
    start_foot_rotations: Vec<UnitQuaternion<f64>>,
    wheel_turns: Vec<f64>,
    levels: Levels,
    reference_positions: Vec<Vector3<f64>>,
    reference_velocities: Vec<Vector3<f64>>,
    bounds: Vec<VelocityBounds>,
    qdot: Vec<f64>,
}

impl TransferController {
    /// The controller of `settings`, its references taken from the first evaluation
    /// `first` (feet, centre of mass, hand positions and, for a grasp, orientations). A
    /// relative grasp needs two hands; with another number of hands it holds none.
    pub fn new(settings: TransferSettings, first: &Evaluation) -> TransferController {
        let s = settings;
        let balance = BalanceReference {
            feet: first.feet.clone(),
            com: first.com,
            k_feet: s.balance.k_feet,
            k_com: s.balance.k_com,
            no_rolling: s.balance.no_rolling,
            hold_base_orientation: s.balance.hold_base_orientation,
            hold_base_height: s.balance.hold_base_height,
        };
        let (mut grasp, mut carried, mut hold_orientations) = (None, None, None);
        match s.grasp {
            Grasp::Free => {}
            Grasp::Fixed => hold_orientations = Some(first.hand_rotations.clone()),
            Grasp::Relative {
                bound,
                rotation_bound,
                carried: load,
            } if first.hands.len() == 2 => {
                let (p, r) = (&first.hands, &first.hand_rotations);
                grasp = Some(RelativeGrasp::new(
                    &[p[0], p[1]],
                    &[r[0], r[1]],
                    bound,
                    rotation_bound,
                ));
                carried = load;
            }
            Grasp::Relative { .. } => {}
        }
        let hands = first.hands.len();
        let n = s.limits.lower.len();
        TransferController {
            period: s.period,
            k_position: s.k_position,
            k_manipulability: s.k_manipulability,
            error_clamp: s.error_clamp,
            balance,
            references: HandReferences::new(&first.hands, s.goal, s.path_begin, s.path_length),
            time_scaling: TimeScaling::new(s.time_scaling),
            hold_orientations,
            grasp,
            carried,
            limits: s.limits,
            controller: s.controller,
            steering: s.steering,
            start_foot_rotations: first.foot_rotations.clone(),
            wheel_turns: Vec::with_capacity(first.foot_rotations.len()),
            levels: Levels {
                balance: empty_task(),
                position: empty_task(),
                manipulability: empty_task(),
                top: empty_task(),
                none: empty_task(),
                task_box: TaskBox::empty(),
                momentum_rows: Matrix3xX::zeros(0),
            },
            reference_positions: vec![Vector3::zeros(); hands],
            reference_velocities: vec![Vector3::zeros(); hands],
            bounds: Vec::with_capacity(n),
            qdot: vec![0.0; n],
        }
    }

    /// The balance task's references (the feet and centre of mass at the first evaluation).
    pub fn balance(&self) -> &BalanceReference {
        &self.balance
    }

    /// The hand goals (the target, or the first positions for a hold).
    pub fn hand_goals(&self) -> &[Vector3<f64>] {
        self.references.goals()
    }

    /// The hand reference positions `x_ref` of the last step.
    pub fn hand_references(&self) -> &[Vector3<f64>] {
        &self.reference_positions
    }

    /// The joints' limits.
    pub fn limits(&self) -> &JointLimits {
        &self.limits
    }

    /// The hand orientations the hand task holds (a load gripped with a fixed grasp).
    pub fn held_orientations(&self) -> Option<&[UnitQuaternion<f64>]> {
        self.hold_orientations.as_deref()
    }

    /// The relative grasp that takes the hand task's place, when there is one.
    pub fn relative_grasp(&self) -> Option<&RelativeGrasp> {
        self.grasp.as_ref()
    }

    /// The last command ([`TransferController::step`]).
    pub fn command(&self) -> &Command {
        self.controller.last_command()
    }

    /// What the commands cost so far: commands, hierarchy solves, first solves against
    /// re-solves ([`Controller::solve_times`]).
    pub fn solve_times(&self) -> SolveTimes {
        self.controller.solve_times()
    }

    /// The joint part of the last command, in the kinematics' joint order.
    pub fn joint_velocities(&self) -> &[f64] {
        &self.qdot
    }

    /// One control step at time `t`: the balance task, the hand task (`xdot = xdot_ref +
    /// K_x (x_ref - x)`, with the orientation hold for a fixed grasp; for a relative grasp
    /// the relative-pose task in the top level, the common-pose box and the carried angular
    /// momentum held at zero, method.md section 6.11) and the manipulability task (`J_m nu
    /// = K_M c vec(Log_M(M_hat))`, `c` the error clamp) at `eval`, with the joints at `q`,
    /// the load at `load_pose` and the desired ellipsoid `desired`; the command is then
    /// [`TransferController::command`]. The hand reference
    /// `x_ref(tau)` runs on the clock of [`TimeScaling`], its velocity scaled by the rate.
    pub fn step(
        &mut self,
        t: f64,
        eval: &Evaluation,
        q: &[f64],
        load_pose: Option<&Isometry3<f64>>,
        desired: &Matrix3<f64>,
    ) -> Result<StepFigures, spd::SpdError> {
        let (dist, e_m) = manipulability_error(&eval.manipulability, desired)?;
        let (reference_time, reference_rate) = self.advance_references(t);
        balance_task(
            &self.balance,
            &eval.foot_jacobians,
            &eval.feet,
            &eval.com_jacobian,
            &eval.com,
            &mut self.levels.balance,
        );
        self.hand_task(eval);
        manipulability_task(
            &eval.manipulability_jacobian,
            &e_m,
            error_clamp(dist, self.error_clamp),
            self.k_manipulability,
            &mut self.levels.manipulability,
        );
        self.joint_bounds(q);
        let stacked = self.top_level(eval, load_pose);
        let levels = &mut self.levels;
        let top = if stacked {
            &levels.top
        } else {
            &levels.balance
        };
        // With a relative grasp the position level holds only the common-pose box.
        let position = if self.grasp.is_some() {
            levels.none.reset(0, levels.balance.jacobian.ncols());
            &levels.none
        } else {
            &levels.position
        };
        self.controller.command_in_box(
            t,
            top,
            position,
            self.grasp.is_some().then_some(&levels.task_box),
            &levels.manipulability,
            &self.bounds,
        );
        let wheel_turn = self.hold_wheel_headings(eval);
        let command = self.controller.last_command();
        let (n, nv) = (self.qdot.len(), command.nu.len());
        self.qdot
            .copy_from_slice(command.nu.rows(nv - n, n).as_slice());
        Ok(StepFigures {
            manipulability_distance: dist,
            reference_rate,
            reference_time,
            wheel_turn,
        })
    }

    /// The hand references at `t` on the reference's clock (slowed while the last command
    /// neared the joints' velocity limits), their velocities scaled by its rate; returns the
    /// clock's time and rate.
    fn advance_references(&mut self, t: f64) -> (f64, f64) {
        let moving = self.references.moving(self.time_scaling.time(t));
        let motion = JointMotion {
            qdot: &self.qdot,
            vmax: &self.limits.vmax,
            frozen: &self.limits.frozen,
        };
        let (time, rate) = self.time_scaling.step(t, self.period, motion, moving);
        self.references.at(
            time,
            &mut self.reference_positions,
            &mut self.reference_velocities,
        );
        for v in &mut self.reference_velocities {
            *v *= rate;
        }
        (time, rate)
    }

    /// The hand task: the hands' positions (and orientations for a fixed grasp), or for a
    /// relative grasp the relative-pose task and the common-pose box.
    fn hand_task(&mut self, eval: &Evaluation) {
        let levels = &mut self.levels;
        match &self.grasp {
            None => position_task(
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
                self.k_position,
                &mut levels.position,
            ),
            Some(grasp) => {
                relative_pose_task(
                    &eval.hand_jacobians,
                    &eval.hands,
                    &eval.hand_rotations,
                    grasp,
                    self.k_position,
                    &mut levels.position,
                );
                common_pose_box(
                    &eval.hand_jacobians,
                    &eval.hands,
                    &eval.hand_rotations,
                    grasp,
                    self.k_position,
                    &mut levels.task_box,
                );
            }
        }
    }

    /// The joint velocity bounds at `q` over one period, frozen joints held at 0.
    fn joint_bounds(&mut self, q: &[f64]) {
        let l = &self.limits;
        joint_velocity_bounds(
            q,
            &l.lower,
            &l.upper,
            &l.vmax,
            self.period,
            LIMIT_MARGIN,
            &mut self.bounds,
        );
        for (b, f) in self.bounds.iter_mut().zip(&l.frozen) {
            if *f {
                *b = VelocityBounds {
                    lower: 0.0,
                    upper: 0.0,
                };
            }
        }
    }

    /// The top level, when it holds more than the balance task: with a relative grasp the
    /// carried angular momentum held at zero and the relative pose the welded load imposes.
    /// The load makes the relative pose a physical constraint, so it is not traded against
    /// balance below it: at the position task's level, in the balance task's null space,
    /// the hands drifted 10 mm / 0.028 rad apart (4.4 mm / 0.016 rad here). Returns whether
    /// the top level is stacked.
    fn top_level(&mut self, eval: &Evaluation, load_pose: Option<&Isometry3<f64>>) -> bool {
        let levels = &mut self.levels;
        let carried_momentum = match (&self.carried, load_pose) {
            (Some(load), Some(load_pose)) => {
                carried_angular_momentum(
                    &eval.momentum_matrix,
                    &eval.hand_jacobians[0],
                    &eval.hands[0],
                    load_pose,
                    load,
                    &eval.com,
                    &mut levels.momentum_rows,
                );
                true
            }
            _ => false,
        };
        let stacked = carried_momentum || self.grasp.is_some();
        if !stacked {
            return false;
        }
        let balance = &levels.balance;
        let rows = balance.velocity.len();
        let momentum = if carried_momentum { 3 } else { 0 };
        let grasp = if self.grasp.is_some() {
            levels.position.velocity.len()
        } else {
            0
        };
        let top = &mut levels.top;
        top.reset(rows + momentum + grasp, balance.jacobian.ncols());
        top.jacobian.rows_mut(0, rows).copy_from(&balance.jacobian);
        top.velocity.rows_mut(0, rows).copy_from(&balance.velocity);
        if carried_momentum {
            top.jacobian
                .rows_mut(rows, 3)
                .copy_from(&levels.momentum_rows);
        }
        if grasp > 0 {
            let position = &levels.position;
            top.jacobian
                .rows_mut(rows + momentum, grasp)
                .copy_from(&position.jacobian);
            top.velocity
                .rows_mut(rows + momentum, grasp)
                .copy_from(&position.velocity);
        }
        true
    }

    /// Sets the steering joints so that no wheel turns about the vertical (method.md
    /// section 6.18); returns the largest wheel turn since the first evaluation, rad.
    fn hold_wheel_headings(&mut self, eval: &Evaluation) -> f64 {
        self.wheel_turns.clear();
        self.wheel_turns.extend(
            eval.foot_rotations
                .iter()
                .zip(&self.start_foot_rotations)
                .map(|(r, r0)| heading_turn(r, r0)),
        );
        self.controller.hold_wheel_headings(
            &self.steering,
            &eval.foot_jacobians,
            &self.wheel_turns,
            &self.bounds,
        );
        self.wheel_turns
            .iter()
            .fold(0.0, |m: f64, t| m.max(t.abs()))
    }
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
