//! The reach map of a sweep over right-hand targets (method.md section 8.13): per cell
//! (start posture, actuation mode, hierarchy, target) whether the hand can reach the target
//! and how the balance held; the summary table per posture, mode and hierarchy, and the
//! figure (a top view per posture and mode, one row per hierarchy, colour = feet drift).

use std::collections::BTreeMap;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::{FONT_FAMILY, Figure, PlotError};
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

/// The map: one panel per start posture and mode (columns) and hierarchy (rows), the
/// targets seen from above (x forward, y to the left), coloured from green (feet drift at
/// most a tenth of the mode's bound) to red (ten times the bound or more) on a log scale;
/// a circle is a target at the shoulder's height, a triangle above it, a square below
/// (drawn 1.5 cm apart so they do not hide each other), a grey cross a target the hand
/// cannot reach, a black ring a failed run.
pub struct ReachMapFigure<'a> {
    cells: &'a [ReachCell],
    shoulder_z: f64,
    columns: Vec<(String, Actuation)>,
    rows: Vec<String>,
}

impl<'a> ReachMapFigure<'a> {
    /// The figure of `cells`, elevations judged against the shoulder height `shoulder_z`.
    pub fn new(cells: &'a [ReachCell], shoulder_z: f64) -> Result<ReachMapFigure<'a>, PlotError> {
        if cells.is_empty() {
            return Err(PlotError::Data("the reach map has no cells".into()));
        }
        let mut columns: Vec<(String, Actuation)> = cells
            .iter()
            .map(|c| (c.posture.clone(), c.actuation))
            .collect();
        columns.sort_by(|a, b| (&a.0, a.1.as_str()).cmp(&(&b.0, b.1.as_str())));
        columns.dedup();
        let mut rows: Vec<String> = cells.iter().map(|c| c.hierarchy.clone()).collect();
        rows.sort();
        rows.dedup();
        Ok(ReachMapFigure {
            cells,
            shoulder_z,
            columns,
            rows,
        })
    }
}

/// Green to red by `log10(feet / bound)` from -1 to 1.
fn drift_color(feet: f64, bound: f64) -> HSLColor {
    let s = ((feet.max(1e-9) / bound).log10() + 1.0) / 2.0;
    HSLColor(0.33 * (1.0 - s.clamp(0.0, 1.0)), 0.85, 0.45)
}

impl Figure for ReachMapFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (
            360 * self.columns.len() as u32,
            380 * self.rows.len() as u32 + 40,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (x0, x1, y0, y1) = self.cells.iter().fold(
            (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
            |(a, b, c, d), cell| {
                let [x, y, _] = cell.target;
                (a.min(x), b.max(x), c.min(y), d.max(y))
            },
        );
        let pad = 0.05;
        let (title, body) = root.split_vertically(40);
        title
            .draw(&Text::new(
                "reach map: feet drift (green <= bound / 10, red >= 10 x bound; x: unreachable)",
                (10, 10),
                (FONT_FAMILY, 16).into_font(),
            ))
            .map_err(PlotError::draw)?;
        let panels = body.split_evenly((self.rows.len(), self.columns.len()));
        for (p, panel) in panels.iter().enumerate() {
            let hierarchy = &self.rows[p / self.columns.len()];
            let (posture, mode) = &self.columns[p % self.columns.len()];
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("{posture}, {}, {hierarchy}", mode.as_str()),
                    (FONT_FAMILY, 15),
                )
                .margin(8)
                .x_label_area_size(30)
                .y_label_area_size(44)
                .build_cartesian_2d((y1 + pad)..(y0 - pad), (x0 - pad)..(x1 + pad))
                .map_err(PlotError::draw)?;
            chart
                .configure_mesh()
                .x_desc("y (m)")
                .y_desc("x (m)")
                .light_line_style(WHITE)
                .label_style((FONT_FAMILY, 12))
                .draw()
                .map_err(PlotError::draw)?;
            let bound = bounds(*mode)[0];
            for c in self.cells.iter().filter(|c| {
                &c.posture == posture && c.actuation == *mode && &c.hierarchy == hierarchy
            }) {
                let [x, y, z] = c.target;
                let dz = z - self.shoulder_z;
                let at = (y + 0.015 * dz.signum() * f64::from(dz.abs() > 0.05), x);
                let color = drift_color(c.feet, bound);
                let style = color.filled();
                let drawn = match () {
                    _ if !c.reachable => chart.draw_series([Cross::new(
                        at,
                        4,
                        RGBColor(140, 140, 140).stroke_width(2),
                    )]),
                    _ if dz > 0.05 => chart.draw_series([TriangleMarker::new(at, 5, style)]),
                    _ if dz < -0.05 => chart.draw_series([Rectangle::new(
                        [(at.0 - 0.006, at.1 - 0.006), (at.0 + 0.006, at.1 + 0.006)],
                        style,
                    )]),
                    _ => chart.draw_series([Circle::new(at, 4, style)]),
                };
                drawn.map_err(PlotError::draw)?;
                if c.reachable && !c.completed {
                    chart
                        .draw_series([Circle::new(at, 7, BLACK.stroke_width(1))])
                        .map_err(PlotError::draw)?;
                }
            }
        }
        Ok(())
    }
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
