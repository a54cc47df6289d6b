//! The reach map as a figure (`mantra reach-map`, method.md section 8.13).

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::{FONT_FAMILY, Figure, PlotError};
use crate::sim::Actuation;
use crate::trace::reach_map::{ReachCell, bounds};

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
