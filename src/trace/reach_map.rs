//! The reach map of a sweep over right-hand targets (method.md section 8.13): per cell
//! (start posture, actuation mode, hierarchy, target) whether the hand can reach the target
//! and how the balance held; the summary table per posture, mode and hierarchy (the figure is
//! `figures::ReachMapFigure`).

use std::collections::BTreeMap;

use crate::sim::Actuation;

/// The balance bounds of a cell by actuation mode (m): feet, CoM, final hand error
/// (kinematic 5, 5, 10 mm; motors 10, 10, 20 mm).
pub fn bounds(actuation: Actuation) -> [f64; 3] {
    match actuation {
        Actuation::Kinematic => [0.005, 0.005, 0.010],
        Actuation::Motors => [0.010, 0.010, 0.020],
    }
}

/// One run of the map.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachCell {
    /// The run's folder name.
    pub run: String,
    /// The named start posture.
    pub posture: String,
    /// The actuation mode.
    pub actuation: Actuation,
    /// The hierarchy.
    pub hierarchy: String,
    /// The right hand's target, world (m).
    pub target: [f64; 3],
    /// Whether a posture of the ellipsoid's joints puts the hand there (base and legs at
    /// the start).
    pub reachable: bool,
    /// Whether the run completed.
    pub completed: bool,
    /// Largest foot displacement (m).
    pub feet: f64,
    /// Largest horizontal centre-of-mass error (m).
    pub com: f64,
    /// Largest tilt of the base from upright (rad).
    pub tilt: f64,
    /// Final hand error (m).
    pub hand: f64,
}

impl ReachCell {
    /// Whether a completed cell is within the bounds of its mode.
    pub fn within_bounds(&self) -> bool {
        let [f, c, h] = bounds(self.actuation);
        self.completed && self.feet < f && self.com < c && self.hand < h
    }
}

type Group = (String, String, String);

fn groups(cells: &[ReachCell]) -> BTreeMap<Group, Vec<&ReachCell>> {
    let mut out: BTreeMap<Group, Vec<&ReachCell>> = BTreeMap::new();
    for c in cells {
        let key = (
            c.posture.clone(),
            c.actuation.as_str().to_string(),
            c.hierarchy.clone(),
        );
        out.entry(key).or_default().push(c);
    }
    out
}

fn median_and_worst(mut x: Vec<f64>) -> (f64, f64) {
    if x.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    x.sort_by(f64::total_cmp);
    let n = x.len();
    let median = if n % 2 == 1 {
        x[n / 2]
    } else {
        0.5 * (x[n / 2 - 1] + x[n / 2])
    };
    (median, x[n - 1])
}

/// The cells as CSV, one row per run (full precision; the `csv` crate quotes names that
/// need it).
pub fn cells_csv(cells: &[ReachCell]) -> String {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer
        .write_record([
            "run",
            "posture",
            "actuation",
            "hierarchy",
            "x",
            "y",
            "z",
            "reachable",
            "completed",
            "feet_drift_max",
            "com_err_max",
            "base_tilt_max",
            "pos_err_final",
            "within_bounds",
        ])
        .expect("in memory");
    for c in cells {
        let numbers = [c.target[0], c.target[1], c.target[2]];
        let figures = [c.feet, c.com, c.tilt, c.hand];
        let mut record = vec![
            c.run.clone(),
            c.posture.clone(),
            c.actuation.as_str().to_string(),
            c.hierarchy.clone(),
        ];
        record.extend(numbers.iter().map(f64::to_string));
        record.extend([c.reachable.to_string(), c.completed.to_string()]);
        record.extend(figures.iter().map(f64::to_string));
        record.push(c.within_bounds().to_string());
        writer.write_record(&record).expect("in memory");
    }
    String::from_utf8(writer.into_inner().expect("in memory")).expect("UTF-8 cells")
}

/// The summary per posture, mode and hierarchy as Markdown: cells, reachable, completed
/// and within the bounds (of the reachable ones), and the median and worst feet, CoM, base
/// tilt and hand figures over the reachable completed cells.
pub fn summary_markdown(cells: &[ReachCell]) -> String {
    let mut out = String::from(
        "| posture | mode | hierarchy | cells | reachable | completed | within bounds | feet mm (median / worst) | CoM mm | tilt deg | hand mm |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for ((posture, mode, hierarchy), group) in groups(cells) {
        let reachable: Vec<&&ReachCell> = group.iter().filter(|c| c.reachable).collect();
        let done: Vec<&&&ReachCell> = reachable.iter().filter(|c| c.completed).collect();
        let figure = |f: &dyn Fn(&ReachCell) -> f64, scale: f64| {
            let (m, w) = median_and_worst(done.iter().map(|c| f(c) * scale).collect());
            format!("{m:.1} / {w:.1}")
        };
        out.push_str(&format!(
            "| {posture} | {mode} | {hierarchy} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            group.len(),
            reachable.len(),
            done.len(),
            reachable.iter().filter(|c| c.within_bounds()).count(),
            figure(&|c| c.feet, 1e3),
            figure(&|c| c.com, 1e3),
            figure(&|c| c.tilt, 180.0 / std::f64::consts::PI),
            figure(&|c| c.hand, 1e3),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(hierarchy: &str, reachable: bool, completed: bool, feet_mm: f64) -> ReachCell {
        ReachCell {
            run: format!("{hierarchy}-{feet_mm}"),
            posture: "home".into(),
            actuation: Actuation::Kinematic,
            hierarchy: hierarchy.into(),
            target: [0.5, -0.2, 1.0],
            reachable,
            completed,
            feet: feet_mm * 1e-3,
            com: 0.5 * feet_mm * 1e-3,
            tilt: 0.01,
            hand: 2e-3,
        }
    }

    #[test]
    fn the_median_of_an_even_count_is_the_mean_of_the_middle_two() {
        assert_eq!(median_and_worst(vec![4.0, 1.0, 3.0, 2.0]), (2.5, 4.0));
        assert_eq!(median_and_worst(vec![5.0, 1.0, 3.0]), (3.0, 5.0));
        assert!(median_and_worst(Vec::new()).0.is_nan());
    }

    #[test]
    fn the_summary_counts_reachable_cells_and_leaves_the_others_out_of_the_figures() {
        let cells = [
            cell("position_first", true, true, 1.0),
            cell("position_first", true, true, 7.0),
            cell("position_first", true, false, 900.0),
            cell("position_first", false, true, 300.0),
        ];
        // Within bounds: the first only (7 mm is above the kinematic 5 mm; the failed run
        // is not). Figures over the two reachable completed cells: median 4, worst 7 mm.
        let table = summary_markdown(&cells);
        assert!(
            table.contains(
                "| home | kinematic | position_first | 4 | 3 | 2 | 1 | 4.0 / 7.0 | 2.0 / 3.5 | 0.6 / 0.6 | 2.0 / 2.0 |"
            ),
            "{table}"
        );
        assert_eq!(cells.iter().filter(|c| c.within_bounds()).count(), 1);
        // The CSV keeps every cell, the unreachable one too.
        assert_eq!(cells_csv(&cells).lines().count(), 5);
    }

    #[test]
    fn motors_cells_are_judged_by_the_wider_bounds() {
        let mut c = cell("switching", true, true, 7.0);
        assert!(!c.within_bounds());
        c.actuation = Actuation::Motors;
        assert!(c.within_bounds());
    }
}
