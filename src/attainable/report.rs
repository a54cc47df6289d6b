//! What `mantra attainable` writes: `attainable.csv` (one row per sampled time) and the
//! `attainable` block of `summary.json`.

use std::path::Path;

use super::{AttainableError, AttainableOptions, AttainableRow};
use crate::trace::{AttainableSummary, Cell, Summary, Trace};

pub use crate::experiment::ATTAINABLE_FILE;

/// The columns of `attainable.csv` before the free joints' `q_<joint>` columns.
pub const ATTAINABLE_COLUMNS: [&str; 6] = ["t", "priority", "best_d", "run_d", "regret", "bound"];

/// The attainable optimum of a run: per sampled time, the best distance and its posture.
#[derive(Debug, Clone, PartialEq)]
pub struct Attainable {
    /// The joints varied, in the order of each row's posture.
    pub free_joints: Vec<String>,
    /// The sampled times, in order.
    pub rows: Vec<AttainableRow>,
    /// The time of the switch, when sampled.
    pub switch: Option<f64>,
    /// The options used.
    pub options: AttainableOptions,
}

fn mean(x: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = x.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

impl Attainable {
    /// The optimum from its measured rows.
    pub fn new(
        free_joints: Vec<String>,
        rows: Vec<AttainableRow>,
        switch: Option<f64>,
        options: &AttainableOptions,
    ) -> Attainable {
        Attainable {
            free_joints,
            rows,
            switch,
            options: options.clone(),
        }
    }

    /// The sampled row at time `t`.
    fn at(&self, t: f64) -> Option<&AttainableRow> {
        self.rows.iter().find(|r| r.t == t)
    }

    /// The summary's `attainable` block; means over the rows with a best distance.
    pub fn summary(&self) -> AttainableSummary {
        let feasible = || {
            self.rows
                .iter()
                .filter_map(|r| Some((r, r.best.as_ref()?.0)))
        };
        let at_switch = self.switch.and_then(|t| self.at(t));
        let end = self.rows.last().expect("at least two rows");
        AttainableSummary {
            free_joints: self.free_joints.clone(),
            times: self.rows.len(),
            starts: self.options.starts,
            best_at_switch: at_switch.and_then(|r| Some(r.best.as_ref()?.0)),
            run_at_switch: at_switch.map(|r| r.run),
            bound_at_switch: at_switch.map(|r| r.bound),
            best_at_end: end.best.as_ref().map(|b| b.0),
            run_at_end: end.run,
            bound_at_end: end.bound,
            mean_best: mean(feasible().map(|(_, b)| b)),
            mean_run: mean(feasible().map(|(r, _)| r.run)),
            mean_regret: mean(feasible().map(|(r, b)| r.run - b)),
            infeasible_at: self
                .rows
                .iter()
                .filter(|r| r.best.is_none())
                .map(|r| r.t)
                .collect(),
        }
    }

    /// The table of `attainable.csv`: `t, priority, best_d, run_d, regret, bound` and the
    /// best posture's `q_<joint>`; rows without a best distance are left out (the summary
    /// lists their times).
    pub fn table(&self) -> Result<Trace, AttainableError> {
        let mut names: Vec<String> = ATTAINABLE_COLUMNS.iter().map(|c| c.to_string()).collect();
        names.extend(self.free_joints.iter().map(|j| format!("q_{j}")));
        let mut table = Trace::new(&names)?;
        for r in &self.rows {
            let Some((best, posture)) = &r.best else {
                continue;
            };
            let mut cells = vec![
                Cell::Number(r.t),
                Cell::Priority(r.priority),
                Cell::Number(*best),
                Cell::Number(r.run),
                Cell::Number(r.run - best),
                Cell::Number(r.bound),
            ];
            cells.extend(posture.iter().map(|&q| Cell::Number(q)));
            table.push_row(&cells)?;
        }
        Ok(table)
    }

    /// Writes `attainable.csv` into `folder` and adds the summary block to its
    /// `summary.json` (both atomically).
    pub fn write(&self, folder: &Path) -> Result<(), AttainableError> {
        self.table()?.write_csv(&folder.join(ATTAINABLE_FILE))?;
        let path = folder.join("summary.json");
        Summary::read(&path)?
            .with_attainable(self.summary())
            .write(&path)?;
        Ok(())
    }
}
