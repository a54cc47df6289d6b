//! The hierarchies of the secondary tasks and the switch between them (paper eqs. 11-12).

use std::cell::Cell;
use std::time::Instant;

use nalgebra::{DMatrix, DVector, Matrix6xX};

use super::grasp::TaskBox;
use super::levels::{BoxRows, Levels, Lowest};
use super::limits::{Saturation, VelocityBounds};
use super::manipulability_yield::{ManipulabilityYield, YIELD_FRACTIONS, YieldSettings};
use super::oscillation::{OscillationGuard, OscillationSettings};
use super::rtp::RecursiveTaskPriority;
use super::task::Task;
use super::wheel_heading::WheelHeadingHold;

/// The secondary task that has priority at a control step (method.md section 6); traces
/// record it in their `priority` column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Priority {
    /// Manipulability above position (eq. 11).
    Manipulability,
    /// Position above manipulability (eq. 12).
    Position,
}

impl Priority {
    /// The name written in traces (`manipulability`, `position`).
    pub fn as_str(self) -> &'static str {
        match self {
            Priority::Manipulability => "manipulability",
            Priority::Position => "position",
        }
    }

    /// Parses the name written in traces.
    pub fn parse(text: &str) -> Option<Priority> {
        match text {
            "manipulability" => Some(Priority::Manipulability),
            "position" => Some(Priority::Position),
            _ => None,
        }
    }
}

/// The hierarchy of the two secondary tasks (method.md section 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HierarchyKind {
    /// Manipulability above position for the whole run (eq. 11).
    ManipulabilityFirst,
    /// Position above manipulability for the whole run (eq. 12).
    PositionFirst,
    /// Manipulability first before `switch_time`, position first afterwards.
    Switching,
}

impl HierarchyKind {
    /// The name used in files.
    pub fn as_str(self) -> &'static str {
        match self {
            HierarchyKind::ManipulabilityFirst => "manipulability_first",
            HierarchyKind::PositionFirst => "position_first",
            HierarchyKind::Switching => "switching",
        }
    }
}

/// How the priorities are composed (method.md sections 6 and 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Composition {
    /// Recursive task priority: each task projected into the null space of all above.
    #[default]
    Recursive,
    /// The paper's eqs. 10-12 as written.
    Literal,
}

/// The hierarchy of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hierarchy {
    /// Manipulability first throughout.
    ManipulabilityFirst,
    /// Position first throughout.
    PositionFirst,
    /// Manipulability first while the time is below `t`, position first from `t` on.
    Switching {
        /// Switching time, s.
        t: f64,
    },
}

impl Hierarchy {
    /// The hierarchy of a kind and its switch time (used by [`Hierarchy::Switching`] only).
    pub fn new(kind: HierarchyKind, switch_time: f64) -> Hierarchy {
        match kind {
            HierarchyKind::ManipulabilityFirst => Hierarchy::ManipulabilityFirst,
            HierarchyKind::PositionFirst => Hierarchy::PositionFirst,
            HierarchyKind::Switching => Hierarchy::Switching { t: switch_time },
        }
    }

    /// The task with priority at time `t`.
    pub fn priority(&self, t: f64) -> Priority {
        match *self {
            Hierarchy::ManipulabilityFirst => Priority::Manipulability,
            Hierarchy::PositionFirst => Priority::Position,
            Hierarchy::Switching { t: ts } if t < ts => Priority::Manipulability,
            Hierarchy::Switching { .. } => Priority::Position,
        }
    }
}

/// The whole-body velocity controller: balance first, then the two secondary tasks in the
/// hierarchy's order, composed recursively (default) or literally, within joint bounds. It
/// keeps the workspaces of its solvers and its last command, so that a controller called
/// at every control step allocates nothing on the recursive composition's usual path.
#[derive(Debug, Clone)]
pub struct Controller {
    /// The hierarchy of the secondary tasks.
    pub hierarchy: Hierarchy,
    /// How the priorities are composed.
    pub composition: Composition,
    /// Damped least-squares threshold on the smallest singular value, per task.
    pub thresholds: DampingThresholds,
    recursive: RecursiveTaskPriority,
    saturation: Saturation,
    /// The solver and saturation of the top level solved alone (for
    /// [`Command::top_residual_alone`]); kept apart so that the command's solve is unchanged.
    alone: (RecursiveTaskPriority, Saturation),
    /// The saturation of the levels above the lowest, solved alone for the yield.
    upper: Saturation,
    /// Scales the manipulability task down where, as the lowest level, it would raise an
    /// upper level's residual.
    yielding: ManipulabilityYield,
    /// The position task with the box coordinates the command holds at their bounds.
    box_rows: BoxRows,
    /// Raises the manipulability task's damping while the command oscillates.
    guard: OscillationGuard,
    /// The time of the last command, for the guard's release.
    last_time: Option<f64>,
    command: Command,
    times: SolveTimes,
}

/// What the commands of a [`Controller`] cost so far: how many it gave, how many
/// hierarchy solves they took and the wall time of the first solve of each command against
/// that of the rest. The rest are the re-solves the joints' saturation asks for (a joint
/// held at its bound, the yield's trials, the top level solved alone) and, with a relative
/// grasp, those of the common-pose box. Measured with [`std::time::Instant`] only: the
/// timing changes no number of any command.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolveTimes {
    /// Commands given ([`Controller::command_in_box`] calls).
    pub commands: u64,
    /// Hierarchy solves (at least one per command; the top level solved alone counts one).
    pub solves: u64,
    /// Wall time of the first solve of every command, s.
    pub first_solve_s: f64,
    /// Wall time of the rest of every command (the re-solves and the command's residuals), s.
    pub resolve_s: f64,
}

impl SolveTimes {
    /// The solves beyond the first of each command.
    pub fn resolves(&self) -> u64 {
        self.solves.saturating_sub(self.commands)
    }
}

/// The damping threshold of each task's level (method.md section 6.2): its damped inverse
/// damps below this smallest singular value. A larger threshold makes a level less
/// aggressive near a singularity, and slower to track (section 8.12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingThresholds {
    /// The top level (balance, and what joins it).
    pub balance: f64,
    /// The hand task.
    pub position: f64,
    /// The manipulability task.
    pub manipulability: f64,
}

impl DampingThresholds {
    /// One threshold for every level.
    pub fn uniform(threshold: f64) -> DampingThresholds {
        DampingThresholds {
            balance: threshold,
            position: threshold,
            manipulability: threshold,
        }
    }
}

/// One control step's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// Generalized velocity `nu` (6 base + n joints); the robot is sent the joint part.
    pub nu: DVector<f64>,
    /// The secondary task that had priority.
    pub priority: Priority,
    /// Joints held at a velocity bound (indices into the joint vector).
    pub held: Vec<usize>,
    /// The top level's residual `|xdot_b - J_b nu|` (Euclidean norm over its rows, m/s and
    /// rad/s as the rows define them) under this command.
    pub top_residual: f64,
    /// The same residual for the top level solved alone within the same joint bounds: what
    /// remains of it when no lower level asks for anything (solved only when the command
    /// held joints beyond those held from the start; otherwise the top level's solution is
    /// the one it has alone, and this equals `top_residual`). `top_residual -
    /// top_residual_alone` is the part of the top level's error that the lower levels cause
    /// through the joints they drive to a bound.
    pub top_residual_alone: f64,
    /// The weight of the oscillation guard's raised damping on the manipulability task
    /// under this command (0: its own threshold; [`OscillationGuard`]).
    pub raised_damping: f64,
    /// The scale of the manipulability task's desired velocity under this command (1: its
    /// own; below 1 while it yields, [`ManipulabilityYield`]).
    pub manipulability_scale: f64,
    /// The largest wheel heading rate the command leaves, rad/s: zero once
    /// [`Controller::hold_wheel_headings`] has set the steering joints, unless one is at a
    /// bound ([`WheelHeadingHold`]).
    pub heading_rate_left: f64,
}

/// `|xdot - A nu|` without allocating.
fn residual_norm(task: &Task, nu: &DVector<f64>) -> f64 {
    (0..task.velocity.len())
        .map(|i| task.velocity[i] - task.jacobian.row(i).tr_dot(nu))
        .map(|r| r * r)
        .sum::<f64>()
        .sqrt()
}

impl Controller {
    /// A controller with empty workspaces.
    pub fn new(
        hierarchy: Hierarchy,
        composition: Composition,
        thresholds: DampingThresholds,
    ) -> Self {
        Controller {
            hierarchy,
            composition,
            thresholds,
            recursive: RecursiveTaskPriority::new(),
            saturation: Saturation::default(),
            alone: (RecursiveTaskPriority::new(), Saturation::default()),
            upper: Saturation::default(),
            yielding: ManipulabilityYield::new(YieldSettings::default()),
            box_rows: BoxRows::new(),
            guard: OscillationGuard::new(OscillationSettings::default()),
            last_time: None,
            command: Command {
                nu: DVector::zeros(0),
                priority: hierarchy.priority(0.0),
                held: Vec::new(),
                top_residual: 0.0,
                top_residual_alone: 0.0,
                raised_damping: 0.0,
                manipulability_scale: 1.0,
                heading_rate_left: 0.0,
            },
            times: SolveTimes::default(),
        }
    }

    /// What the commands cost so far ([`SolveTimes`]).
    pub fn solve_times(&self) -> SolveTimes {
        self.times
    }

    /// The controller with the manipulability task's yield settings (default:
    /// [`YieldSettings::default`]).
    pub fn with_manipulability_yield(mut self, settings: YieldSettings) -> Self {
        self.yielding = ManipulabilityYield::new(settings);
        self
    }

    /// The controller with the oscillation guard's settings (default:
    /// [`OscillationSettings::default`]).
    pub fn with_oscillation_guard(mut self, settings: OscillationSettings) -> Self {
        self.guard = OscillationGuard::new(settings);
        self
    }

    /// The generalized velocity at time `t` for the balance, position and manipulability
    /// tasks, with joint `j`'s velocity (generalized index `6 + j`) kept within
    /// `bounds[j]` by saturation in the null space ([`Saturation`]). Under position first
    /// the manipulability task, the lowest level, yields where the saturation would make it
    /// cost the levels above ([`ManipulabilityYield`]).
    pub fn command(
        &mut self,
        t: f64,
        balance: &Task,
        position: &Task,
        manipulability: &Task,
        bounds: &[VelocityBounds],
    ) -> &Command {
        self.command_in_box(t, balance, position, None, manipulability, bounds)
    }

    /// [`Controller::command`] with task coordinates kept within a box as well
    /// (`lower <= A nu <= upper`, [`TaskBox`]) at the position task's level: while some
    /// coordinate of the command leaves its bounds, the one that overshoots most is added to
    /// the position task as an equality row at the bound it crossed (`a_i nu = upper_i` or
    /// `lower_i`) and the hierarchy is solved again, so the tasks below compensate with the
    /// remaining freedom (an active set, as [`Saturation`] does for joints, inside which it
    /// runs). Without a box this is [`Controller::command`].
    pub fn command_in_box(
        &mut self,
        t: f64,
        balance: &Task,
        position: &Task,
        task_box: Option<&TaskBox>,
        manipulability: &Task,
        bounds: &[VelocityBounds],
    ) -> &Command {
        let priority = self.hierarchy.priority(t);
        let dim = balance.jacobian.ncols();
        let offset = dim - bounds.len();
        let th = self.thresholds;
        let manipulability_threshold = self.guard.threshold(th.manipulability);
        let (first_threshold, second_threshold) = match priority {
            Priority::Manipulability => (manipulability_threshold, th.position),
            Priority::Position => (th.position, manipulability_threshold),
        };
        let levels = Levels {
            priority,
            balance,
            position,
            manipulability,
            task_box,
            thresholds: [th.balance, first_threshold, second_threshold],
            composition: self.composition,
            empty: Task::new(DMatrix::zeros(0, dim), DVector::zeros(0)),
            solves: Cell::new(0),
            first_solved: Cell::new(None),
        };
        let started = Instant::now();
        let dt = self.last_time.map_or(0.0, |last| t - last);
        let held_from_start = bounds.iter().filter(|b| b.lower == b.upper).count();
        let yields = self.yielding.settings().enabled && priority == Priority::Position;
        let ceiling = if yields {
            self.yielding.ceiling(dt)
        } else {
            1.0
        };
        let lowest = Lowest {
            scale: ceiling,
            left_out: false,
        };
        let (recursive, rows) = (&mut self.recursive, &mut self.box_rows);
        self.saturation
            .solve(dim, offset, bounds, |held, nu_held, nu| {
                levels.solve_boxed(recursive, rows, lowest, held, nu_held, nu)
            });
        let lowest = if yields && self.saturation.held().len() > held_from_start {
            self.yield_lowest(&levels, bounds, ceiling)
        } else {
            lowest
        };
        self.yielding.set(if yields { lowest.scale } else { 1.0 });
        let alone = self.finish_command(&levels, bounds, lowest.left_out, dt, t);
        let finished = Instant::now();
        let first = levels.first_solved.get().unwrap_or(finished);
        let times = &mut self.times;
        times.commands += 1;
        times.solves += levels.solves.get() + u64::from(alone);
        times.first_solve_s += first.saturating_duration_since(started).as_secs_f64();
        times.resolve_s += finished.saturating_duration_since(first).as_secs_f64();
        &self.command
    }

    /// The yield (method.md 6.17), once the saturation held joints beyond those held from
    /// the start: where the command leaves the balance or the hand task further from its
    /// target than the levels above alone do (solved into `upper`), the lowest level's
    /// demand is scaled down from `ceiling` by [`YIELD_FRACTIONS`] until it does not, and
    /// left out if none will do. Returns what the lowest level then asks.
    fn yield_lowest(
        &mut self,
        levels: &Levels<'_>,
        bounds: &[VelocityBounds],
        ceiling: f64,
    ) -> Lowest {
        let dim = levels.balance.jacobian.ncols();
        let offset = dim - bounds.len();
        let (recursive, rows) = (&mut self.recursive, &mut self.box_rows);
        let upper_only = Lowest {
            scale: ceiling,
            left_out: true,
        };
        self.upper.solve(dim, offset, bounds, |held, nu_held, nu| {
            levels.solve_boxed(recursive, rows, upper_only, held, nu_held, nu)
        });
        let tolerance = self.yielding.settings().tolerance;
        let alone = self.upper.velocity();
        let (balance, position) = (levels.balance, levels.position);
        let (balance_alone, position_alone) = (
            residual_norm(balance, alone),
            residual_norm(position, alone),
        );
        let keeps_upper = |nu: &DVector<f64>| {
            residual_norm(balance, nu) <= balance_alone + tolerance
                && residual_norm(position, nu) <= position_alone + tolerance
        };
        if keeps_upper(self.saturation.velocity()) {
            return Lowest {
                scale: ceiling,
                left_out: false,
            };
        }
        for fraction in YIELD_FRACTIONS {
            let lowest = Lowest {
                scale: ceiling * fraction,
                left_out: false,
            };
            self.saturation
                .solve(dim, offset, bounds, |held, nu_held, nu| {
                    levels.solve_boxed(recursive, rows, lowest, held, nu_held, nu)
                });
            if keeps_upper(self.saturation.velocity()) {
                return lowest;
            }
        }
        Lowest {
            scale: 0.0,
            left_out: true,
        }
    }

    /// The command from the saturation's solution (from `upper` when the lowest level was
    /// `left_out`), with what the step measured: the guard's weight, the yield's scale, the
    /// held joints, the top level's residual and, when joints beyond those held from the
    /// start were held, its residual solved alone. Returns whether the top level was solved
    /// alone.
    fn finish_command(
        &mut self,
        levels: &Levels<'_>,
        bounds: &[VelocityBounds],
        left_out: bool,
        dt: f64,
        time: f64,
    ) -> bool {
        let balance = levels.balance;
        let dim = balance.jacobian.ncols();
        let offset = dim - bounds.len();
        let held_from_start = bounds.iter().filter(|b| b.lower == b.upper).count();
        let solution = if left_out {
            &self.upper
        } else {
            &self.saturation
        };
        let command = &mut self.command;
        if command.nu.len() != dim {
            command.nu = DVector::zeros(dim);
        }
        command.nu.copy_from(solution.velocity());
        command.raised_damping = self.guard.weight();
        command.manipulability_scale = self.yielding.scale();
        self.guard.observe(&command.nu.as_slice()[offset..], dt);
        self.last_time = Some(time);
        command.priority = levels.priority;
        command.held.clear();
        command.held.extend_from_slice(solution.held());
        command.top_residual = residual_norm(balance, &command.nu);
        // With no joint held beyond those held from the start, the top level was solved
        // once, before the lower levels, which moved only in its null space: its solution
        // is the one it has alone.
        let alone = command.held.len() > held_from_start;
        command.top_residual_alone = if alone {
            let (solver, saturation) = &mut self.alone;
            let top = &levels.thresholds[..1];
            saturation.solve(dim, offset, bounds, |held, nu_held, nu| {
                nu.copy_from(solver.solve(&[balance], held, nu_held, top));
            });
            residual_norm(balance, saturation.velocity())
        } else {
            command.top_residual
        };
        command.heading_rate_left = 0.0;
        alone
    }

    /// The last command ([`Controller::command_in_box`], then
    /// [`Controller::hold_wheel_headings`]).
    pub fn last_command(&self) -> &Command {
        &self.command
    }

    /// The last command with every foot's steering joint set so that each wheel's heading
    /// returns to its start (`turns`, rad, the wheels' turns since then;
    /// [`WheelHeadingHold::apply`], within `bounds`, the bounds of that command);
    /// [`Command::heading_rate_left`] says what a bound left. The top level's
    /// residuals stay those of the hierarchy's solution: a steering joint turns its wheel
    /// about an axis through the wheel's centre, which the balance rows barely see.
    pub fn hold_wheel_headings(
        &mut self,
        hold: &WheelHeadingHold,
        foot_jacobians: &[Matrix6xX<f64>],
        turns: &[f64],
        bounds: &[VelocityBounds],
    ) -> &Command {
        let command = &mut self.command;
        command.heading_rate_left = hold.apply(foot_jacobians, turns, bounds, &mut command.nu);
        &self.command
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switching_changes_priority_at_the_switch_time() {
        let h = Hierarchy::new(HierarchyKind::Switching, 1.0);
        assert_eq!(h.priority(0.99), Priority::Manipulability);
        assert_eq!(h.priority(1.0), Priority::Position);
        let p = Hierarchy::new(HierarchyKind::PositionFirst, 1.0);
        assert_eq!(p.priority(0.0), Priority::Position);
        let m = Hierarchy::new(HierarchyKind::ManipulabilityFirst, 1.0);
        assert_eq!(m.priority(5.0), Priority::Manipulability);
    }

    #[test]
    fn the_manipulability_task_yields_where_it_would_take_the_balance_joints() {
        // Balance nu0 + nu1 = 1, hand nu2 = 0.5, the manipulability task (lowest, position
        // first) nu0 = -10. At scale s its motion in the upper levels' null space asks for
        // nu0 = -10 s, nu1 = 1 + 10 s. For s > 0.2 j0 overshoots its bound -1 the most, the
        // saturation holds it there and j1 (bound 1.5) cannot give the 2 the balance then
        // needs: 0.5 short. For s <= 0.2 j1 overshoots most and is held at 1.5, and the
        // balance is met with nu0 = -0.5. Without the yield the command is the first; with
        // it 1/2 and 1/4 fail and 1/8 keeps the balance. The next step (10 ms later,
        // recovery 0.2 s) starts from the ceiling 0.125 + 0.05.
        let balance = Task::new(
            DMatrix::from_row_slice(1, 3, &[1.0, 1.0, 0.0]),
            DVector::from_vec(vec![1.0]),
        );
        let position = Task::new(
            DMatrix::from_row_slice(1, 3, &[0.0, 0.0, 1.0]),
            DVector::from_vec(vec![0.5]),
        );
        let manip = Task::new(
            DMatrix::from_row_slice(1, 3, &[1.0, 0.0, 0.0]),
            DVector::from_vec(vec![-10.0]),
        );
        let bound = |b: f64| VelocityBounds {
            lower: -b,
            upper: b,
        };
        let bounds = [bound(1.0), bound(1.5), bound(1.0)];
        let controller = |settings| {
            Controller::new(
                Hierarchy::PositionFirst,
                Composition::Recursive,
                DampingThresholds::uniform(1e-6),
            )
            .with_manipulability_yield(settings)
        };
        let off = YieldSettings {
            enabled: false,
            ..YieldSettings::default()
        };
        let mut pushed = controller(off);
        let c = pushed.command(0.0, &balance, &position, &manip, &bounds);
        assert!((c.top_residual - 0.5).abs() < 1e-9, "{}", c.top_residual);
        assert_eq!(c.manipulability_scale, 1.0);

        let mut yielding = controller(YieldSettings::default());
        let c = yielding
            .command(0.0, &balance, &position, &manip, &bounds)
            .clone();
        assert_eq!(c.manipulability_scale, 0.125);
        assert!(c.top_residual.abs() < 1e-9, "{}", c.top_residual);
        for (v, want) in c.nu.iter().zip([-0.5, 1.5, 0.5]) {
            assert!((v - want).abs() < 1e-9, "{}", c.nu);
        }
        let c = yielding.command(0.01, &balance, &position, &manip, &bounds);
        assert!((c.manipulability_scale - 0.175).abs() < 1e-12);
        assert!(c.top_residual.abs() < 1e-9, "{}", c.top_residual);
        // Manipulability first: the yield does not act.
        let mut first = Controller::new(
            Hierarchy::ManipulabilityFirst,
            Composition::Recursive,
            DampingThresholds::uniform(1e-6),
        );
        let c = first.command(0.0, &balance, &position, &manip, &bounds);
        assert_eq!(c.manipulability_scale, 1.0);
    }

    #[test]
    fn the_top_residual_separates_what_the_lower_levels_cause() {
        // Balance nu0 + nu1 = 1; the lower task wants nu0 = -10. Alone, (0.5, 0.5) meets
        // the balance within the bounds. With the lower task the saturation first holds j0
        // at -1 (the bound the lower task pushes it to), and j1 can then give only 1.5 of
        // the 2 the balance needs: residual 1 - (-1 + 1.5) = 0.5, all of it from below.
        let balance = Task::new(
            DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
            DVector::from_vec(vec![1.0]),
        );
        let position = Task::new(
            DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            DVector::from_vec(vec![-10.0]),
        );
        let manip = Task::new(DMatrix::zeros(0, 2), DVector::zeros(0));
        let bounds = [
            VelocityBounds {
                lower: -1.0,
                upper: 1.0,
            },
            VelocityBounds {
                lower: -1.5,
                upper: 1.5,
            },
        ];
        let mut c = Controller::new(
            Hierarchy::PositionFirst,
            Composition::Recursive,
            DampingThresholds::uniform(1e-6),
        );
        let pushed = c.command(0.0, &balance, &position, &manip, &bounds).clone();
        assert_eq!(pushed.held, vec![0, 1]);
        assert!((pushed.top_residual - 0.5).abs() < 1e-9);
        assert!(pushed.top_residual_alone.abs() < 1e-9);
        // Without the push both residuals are the balance's own (0 here).
        let idle = Task::new(DMatrix::zeros(0, 2), DVector::zeros(0));
        let calm = c.command(0.0, &balance, &idle, &manip, &bounds).clone();
        assert!(calm.top_residual.abs() < 1e-9);
        assert_eq!(calm.top_residual, calm.top_residual_alone);
    }

    #[test]
    fn each_level_is_damped_below_its_own_threshold() {
        // The manipulability task, second under position first, is one row of singular
        // value 0.1 on a coordinate no other task uses: undamped below threshold 0.05 it is
        // met exactly (nu = 1 / 0.1), damped below 0.2 it gets
        // s / (s^2 + lambda^2) = 0.1 / (0.01 + 0.03) = 2.5 per unit of desired velocity.
        let balance = Task::new(
            DMatrix::from_row_slice(1, 3, &[1.0, 0.0, 0.0]),
            DVector::from_vec(vec![0.0]),
        );
        let position = Task::new(
            DMatrix::from_row_slice(1, 3, &[0.0, 1.0, 0.0]),
            DVector::from_vec(vec![0.5]),
        );
        let manip = Task::new(
            DMatrix::from_row_slice(1, 3, &[0.0, 0.0, 0.1]),
            DVector::from_vec(vec![1.0]),
        );
        let wide = [VelocityBounds {
            lower: -100.0,
            upper: 100.0,
        }; 3];
        for (threshold, expected) in [(0.05, 10.0), (0.2, 2.5)] {
            let thresholds = DampingThresholds {
                manipulability: threshold,
                ..DampingThresholds::uniform(0.05)
            };
            let mut c =
                Controller::new(Hierarchy::PositionFirst, Composition::Recursive, thresholds);
            let nu = c
                .command(0.0, &balance, &position, &manip, &wide)
                .nu
                .clone();
            assert!((nu[2] - expected).abs() < 1e-9, "{threshold}: {nu}");
            assert!((nu[1] - 0.5).abs() < 1e-12);
            let mut literal =
                Controller::new(Hierarchy::PositionFirst, Composition::Literal, thresholds);
            let nu = literal
                .command(0.0, &balance, &position, &manip, &wide)
                .nu
                .clone();
            assert!((nu[2] - expected).abs() < 1e-9, "literal {threshold}: {nu}");
        }
    }

    #[test]
    fn the_task_with_priority_wins_a_conflict() {
        // Generalized velocity [base, j0, j1]. Balance pins the base; position wants
        // j0 + j1 = 1, manipulability wants j0 + j1 = -1 and j0 - j1 = 0.5.
        let balance = Task::new(
            DMatrix::from_row_slice(1, 3, &[1.0, 0.0, 0.0]),
            DVector::from_vec(vec![0.0]),
        );
        let position = Task::new(
            DMatrix::from_row_slice(1, 3, &[0.0, 1.0, 1.0]),
            DVector::from_vec(vec![1.0]),
        );
        let manip = Task::new(
            DMatrix::from_row_slice(2, 3, &[0.0, 1.0, 1.0, 0.0, 1.0, -1.0]),
            DVector::from_vec(vec![-1.0, 0.5]),
        );
        let wide = [VelocityBounds {
            lower: -10.0,
            upper: 10.0,
        }; 2];
        let mut c = Controller::new(
            Hierarchy::Switching { t: 1.0 },
            Composition::Recursive,
            DampingThresholds::uniform(1e-6),
        );
        let before = c.command(0.5, &balance, &position, &manip, &wide).clone();
        assert_eq!(before.priority, Priority::Manipulability);
        assert!(manip.residual(&before.nu).norm() < 1e-9);
        let after = c.command(1.5, &balance, &position, &manip, &wide).clone();
        assert_eq!(after.priority, Priority::Position);
        assert!(position.residual(&after.nu).norm() < 1e-9);
        // The remaining freedom (j0 - j1) still serves manipulability.
        assert!((manip.residual(&after.nu)[1]).abs() < 1e-9);
        assert!(balance.residual(&after.nu).norm() < 1e-9);

        // With a bound on j0 the position task is still met through j1.
        let tight = [
            VelocityBounds {
                lower: -0.1,
                upper: 0.1,
            },
            VelocityBounds {
                lower: -10.0,
                upper: 10.0,
            },
        ];
        let held = c.command(1.5, &balance, &position, &manip, &tight).clone();
        assert_eq!(held.held, vec![0]);
        assert!(held.nu[1].abs() <= 0.1 + 1e-12);
        assert!(position.residual(&held.nu).norm() < 1e-9);
    }

    #[test]
    fn a_box_row_is_held_at_its_bound_and_the_rest_still_serves_the_tasks() {
        // nu = [j0, j1]; manipulability wants j0 = 2 and j1 = 1 (below an empty position
        // task); the box bounds j0 + j1 to at most 1.
        let balance = Task::new(DMatrix::zeros(0, 2), DVector::zeros(0));
        let position = Task::new(DMatrix::zeros(0, 2), DVector::zeros(0));
        let manip = Task::new(DMatrix::identity(2, 2), DVector::from_vec(vec![2.0, 1.0]));
        let task_box = TaskBox {
            jacobian: DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
            lower: DVector::from_vec(vec![-1.0]),
            upper: DVector::from_vec(vec![1.0]),
        };
        let wide = [VelocityBounds {
            lower: -10.0,
            upper: 10.0,
        }; 2];
        let mut c = Controller::new(
            Hierarchy::PositionFirst,
            Composition::Recursive,
            DampingThresholds::uniform(1e-6),
        );
        let free = c.command(0.0, &balance, &position, &manip, &wide).clone();
        assert!((free.nu[0] - 2.0).abs() < 1e-9 && (free.nu[1] - 1.0).abs() < 1e-9);
        let boxed = c
            .command_in_box(0.0, &balance, &position, Some(&task_box), &manip, &wide)
            .clone();
        // On the bound j0 + j1 = 1, the least-squares rest of (2, 1): (1, 0).
        assert!(
            (boxed.nu[0] + boxed.nu[1] - 1.0).abs() < 1e-9,
            "{}",
            boxed.nu
        );
        assert!((boxed.nu[0] - 1.0).abs() < 1e-9, "{}", boxed.nu);
    }
}
