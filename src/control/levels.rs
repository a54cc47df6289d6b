//! The three levels of one command (balance, then the secondary tasks in the hierarchy's
//! order) solved for one set of held joints, in the chosen composition, with the position
//! task's box kept by an active set of its coordinates (method.md sections 6.7 and 6.11).

use std::cell::Cell;
use std::time::Instant;

use nalgebra::{DMatrix, DVector};

use super::grasp::TaskBox;
use super::hierarchy::{Composition, Priority};
use super::literal::literal_composition;
use super::rtp::RecursiveTaskPriority;
use super::task::Task;

/// A box coordinate counts as outside its bounds when it overshoots by more than this
/// (m/s or rad/s).
const BOX_TOLERANCE: f64 = 1e-12;

/// What the lowest level asks: its desired velocity scaled by `scale` (the yield, method.md
/// section 6.17), or nothing (`left_out`: an empty task in its place).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Lowest {
    /// The scale of the lowest level's desired velocity.
    pub scale: f64,
    /// The lowest level is left out.
    pub left_out: bool,
}

/// The rows of the position task with the active box coordinates, reused.
#[derive(Debug, Clone)]
pub(super) struct BoxRows {
    /// The position task and the active rows.
    pub boxed: Task,
    /// The active box coordinates and the bounds they are held at.
    pub active: Vec<(usize, f64)>,
}

impl BoxRows {
    /// No rows yet.
    pub fn new() -> BoxRows {
        BoxRows {
            boxed: Task::new(DMatrix::zeros(0, 0), DVector::zeros(0)),
            active: Vec::new(),
        }
    }
}

/// The levels of one command and how they are composed.
pub(super) struct Levels<'a> {
    /// The secondary task with priority.
    pub priority: Priority,
    /// The top level.
    pub balance: &'a Task,
    /// The position task.
    pub position: &'a Task,
    /// The manipulability task.
    pub manipulability: &'a Task,
    /// The position level's box, when there is one.
    pub task_box: Option<&'a TaskBox>,
    /// The damping thresholds of the three levels, top first.
    pub thresholds: [f64; 3],
    /// How the levels are composed.
    pub composition: Composition,
    /// A task of no rows, for the lowest level left out.
    pub empty: Task,
    /// The hierarchy solves of these levels so far (every [`Levels::solve`]).
    pub solves: Cell<u64>,
    /// When the first solve ended (timing only: it changes no number of the command).
    pub first_solved: Cell<Option<Instant>>,
}

impl Levels<'_> {
    /// The generalized velocity of the levels with `position` as the position task, into
    /// `nu`, the coordinates where `held` is true held at `nu_held`, the lowest level as
    /// `lowest` asks.
    pub fn solve(
        &self,
        recursive: &mut RecursiveTaskPriority,
        position: &Task,
        lowest: Lowest,
        held: &[bool],
        nu_held: &DVector<f64>,
        nu: &mut DVector<f64>,
    ) {
        let (first, second) = match self.priority {
            Priority::Manipulability => (self.manipulability, position),
            Priority::Position => (position, self.manipulability),
        };
        let scaled;
        let second = if lowest.left_out {
            &self.empty
        } else if lowest.scale < 1.0 {
            scaled = Task::new(second.jacobian.clone(), &second.velocity * lowest.scale);
            &scaled
        } else {
            second
        };
        let balance = self.balance;
        match self.composition {
            Composition::Recursive => {
                nu.copy_from(recursive.solve(
                    &[balance, first, second],
                    held,
                    nu_held,
                    &self.thresholds,
                ));
            }
            Composition::Literal => {
                let p0 = DMatrix::from_diagonal(&DVector::from_iterator(
                    balance.jacobian.ncols(),
                    held.iter().map(|&h| if h { 0.0 } else { 1.0 }),
                ));
                let shift = |task: &Task| {
                    Task::new(
                        task.jacobian.clone(),
                        &task.velocity - &task.jacobian * nu_held,
                    )
                };
                let (b, f, s) = (shift(balance), shift(first), shift(second));
                let nu_literal = literal_composition(&b, &f, &s, &p0, self.thresholds);
                nu.copy_from(&(nu_literal + nu_held));
            }
        }
        let solves = self.solves.get() + 1;
        self.solves.set(solves);
        if solves == 1 {
            self.first_solved.set(Some(Instant::now()));
        }
    }

    /// [`Levels::solve`] with the position task's box: while some box coordinate of the
    /// command leaves its bounds, the one that overshoots most joins the position task as
    /// an equality row at the bound it crossed (in `rows`) and the levels are solved again.
    pub fn solve_boxed(
        &self,
        recursive: &mut RecursiveTaskPriority,
        rows: &mut BoxRows,
        lowest: Lowest,
        held: &[bool],
        nu_held: &DVector<f64>,
        nu: &mut DVector<f64>,
    ) {
        let position = self.position;
        self.solve(recursive, position, lowest, held, nu_held, nu);
        let Some(task_box) = self.task_box else {
            return;
        };
        let BoxRows { boxed, active } = rows;
        active.clear();
        let rows = position.velocity.len();
        let dim = self.balance.jacobian.ncols();
        while active.len() < task_box.lower.len() {
            let v = &task_box.jacobian * &*nu;
            let worst = (0..v.len())
                .filter(|i| !active.iter().any(|(a, _)| a == i))
                .filter_map(|i| {
                    let (lo, hi) = (task_box.lower[i], task_box.upper[i]);
                    let excess = (v[i] - hi).max(lo - v[i]);
                    (excess > BOX_TOLERANCE).then(|| (i, excess, v[i].clamp(lo, hi)))
                })
                .max_by(|a, b| a.1.total_cmp(&b.1));
            let Some((i, _, bound)) = worst else {
                break;
            };
            active.push((i, bound));
            boxed.reset(rows + active.len(), dim);
            boxed
                .jacobian
                .rows_mut(0, rows)
                .copy_from(&position.jacobian);
            boxed
                .velocity
                .rows_mut(0, rows)
                .copy_from(&position.velocity);
            for (r, &(i, bound)) in active.iter().enumerate() {
                boxed
                    .jacobian
                    .row_mut(rows + r)
                    .copy_from(&task_box.jacobian.row(i));
                boxed.velocity[rows + r] = bound;
            }
            self.solve(recursive, boxed, lowest, held, nu_held, nu);
        }
    }
}
