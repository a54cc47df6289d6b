//! The run figure in the layout of the paper's figure 6: the desired (`md_*`) and the
//! reproduced (`m_*`) manipulability ellipsoids at regular times, projected on the xy, xz
//! and yz planes, below them the manipulability distance and the position error over
//! time, with the switch time marked, and (when the run's postures are known) the posture
//! snapshots of [`super::snapshot`].
//!
//! The ellipsoids project as [`crate::ellipsoid::projected_ellipse`] does.

use nalgebra::{Matrix2, Matrix3, SymmetricEigen};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::Chart;
use crate::ellipsoid::{PROJECTIONS, projected_ellipse};
use crate::plot::{FONT_FAMILY, Figure, PlotError};
use crate::trace::compare::format_significant;
use crate::trace::{Priority, Trace};

/// The time of the first row whose priority differs from the first row's, if any.
pub fn switch_time_of(trace: &Trace) -> Option<f64> {
    let p = trace.priorities().ok()?;
    let first: Priority = *p.first()?;
    p.iter().position(|&q| q != first).map(|k| trace.times()[k])
}

/// The figure of one run (see the module documentation).
pub struct TransferFigure<'a> {
    trace: &'a Trace,
    /// Rows at which ellipsoids are drawn.
    rows: Vec<usize>,
    switch_time: Option<f64>,
    title: String,
    snapshots: Option<super::snapshot::Snapshots>,
}

/// The desired (`md_*`) and the reproduced (`m_*`) manipulability of one row.
type EllipsePair = (Matrix3<f64>, Matrix3<f64>);

/// Pixel height of the posture snapshots' row.
const SNAPSHOT_HEIGHT: u32 = 420;

impl<'a> TransferFigure<'a> {
    /// The figure with the posture snapshots drawn below the error curves.
    pub fn with_snapshots(mut self, snapshots: super::snapshot::Snapshots) -> Self {
        self.snapshots = Some(snapshots);
        self
    }

    /// The figure of `trace` with `ellipses` ellipsoid pairs at regular times (at least
    /// 2); `switch_time` marks the switch (by default the first change of priority).
    pub fn new(
        trace: &'a Trace,
        ellipses: usize,
        switch_time: Option<f64>,
        title: String,
    ) -> Result<TransferFigure<'a>, PlotError> {
        if trace.len() < 2 {
            return Err(PlotError::Data(format!(
                "a trace of {} rows cannot be plotted (at least 2)",
                trace.len()
            )));
        }
        if ellipses < 2 {
            return Err(PlotError::Data(format!(
                "{ellipses} ellipses asked for, at least 2"
            )));
        }
        for name in ["manip_dist", "pos_err"] {
            trace.numbers(name)?;
        }
        for prefix in ["m", "md"] {
            trace.matrix(prefix, 0)?;
        }
        let n = ellipses.min(trace.len());
        let last = trace.len() - 1;
        let rows = (0..n).map(|k| (k * last + (n - 1) / 2) / (n - 1)).collect();
        Ok(TransferFigure {
            trace,
            rows,
            switch_time: switch_time.or_else(|| switch_time_of(trace)),
            title,
            snapshots: None,
        })
    }

    fn time_range(&self) -> (f64, f64) {
        let t = self.trace.times();
        let (a, b) = (t[0], t[t.len() - 1]);
        let pad = (b - a) / (self.rows.len() - 1) as f64 / 2.0;
        (a - pad, b + pad)
    }

    /// The switch time, if known, as a dashed red line from `y.0` to `y.1`.
    fn draw_switch<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<DB>,
        y: (f64, f64),
    ) -> Result<(), PlotError> {
        if let Some(ts) = self.switch_time {
            chart
                .draw_series(DashedLineSeries::new(
                    [(ts, y.0), (ts, y.1)],
                    6,
                    4,
                    RED.stroke_width(2),
                ))
                .map_err(PlotError::draw)?;
        }
        Ok(())
    }
}

impl Figure for TransferFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let extra = if self.snapshots.is_some() {
            SNAPSHOT_HEIGHT
        } else {
            0
        };
        (1400, 1180 + extra)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let root = root
            .titled(&self.title, (FONT_FAMILY, 22))
            .map_err(PlotError::draw)?;
        let root = match &self.snapshots {
            Some(snapshots) => {
                let height = root.dim_in_pixel().1;
                let (upper, lower) = root.split_vertically(height - SNAPSHOT_HEIGHT);
                snapshots.draw_on(&lower)?;
                upper
            }
            None => root,
        };
        let (top, bottom) = root.split_vertically(650);
        let ellipse_panels = top.split_evenly((3, 1));
        let line_panels = bottom.split_evenly((2, 1));
        let t = self.time_range();
        let matrices = self.ellipse_matrices()?;
        let r_max = largest_semi_axis(&matrices);
        for (panel, &projection) in ellipse_panels.iter().zip(&PROJECTIONS) {
            self.draw_ellipse_panel(panel, projection, &matrices, r_max, t)?;
        }
        for (panel, (name, label)) in line_panels.iter().zip([
            ("manip_dist", "manipulability distance"),
            ("pos_err", "position error (m)"),
        ]) {
            self.draw_line_panel(panel, name, label, t)?;
        }
        Ok(())
    }
}

/// The largest semi-axis of the projections of all `matrices` on all planes (1 if none
/// is positive): one scale for every ellipse of the figure.
fn largest_semi_axis(matrices: &[EllipsePair]) -> f64 {
    let r_max = matrices
        .iter()
        .flat_map(|(a, b)| [a, b])
        .flat_map(|m| {
            PROJECTIONS.iter().map(move |&(_, i, j)| {
                let sub = Matrix2::new(m[(i, i)], m[(i, j)], m[(j, i)], m[(j, j)]);
                SymmetricEigen::new(sub).eigenvalues.max().max(0.0).sqrt()
            })
        })
        .fold(0.0, f64::max);
    if r_max > 0.0 { r_max } else { 1.0 }
}

impl TransferFigure<'_> {
    /// The desired and the reproduced manipulability at each row drawn.
    fn ellipse_matrices(&self) -> Result<Vec<EllipsePair>, PlotError> {
        self.rows
            .iter()
            .map(|&r| Ok((self.trace.matrix("md", r)?, self.trace.matrix("m", r)?)))
            .collect()
    }

    /// The panel of the ellipses projected on one plane (`plane`, axes `i` and `j`) over
    /// the time range `(t0, t1)`: desired filled, reproduced outlined, scaled so that
    /// `r_max` fills 45 % of the spacing between two ellipses.
    fn draw_ellipse_panel<DB: DrawingBackend>(
        &self,
        panel: &DrawingArea<DB, Shift>,
        (plane, i, j): (&str, usize, usize),
        matrices: &[EllipsePair],
        r_max: f64,
        (t0, t1): (f64, f64),
    ) -> Result<(), PlotError> {
        let mut chart = ChartBuilder::on(panel)
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1, -1.0..1.0)
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .y_labels(0)
            .y_desc(plane)
            .label_style((FONT_FAMILY, 13))
            .axis_desc_style((FONT_FAMILY, 18))
            .draw()
            .map_err(PlotError::draw)?;
        let (w, h) = chart.plotting_area().dim_in_pixel();
        let spacing_px = w as f64 / self.rows.len() as f64;
        let px_per_unit = (0.45 * spacing_px).min(0.45 * h as f64) / r_max;
        let (sx, sy) = (
            px_per_unit * (t1 - t0) / w as f64,
            px_per_unit * 2.0 / h as f64,
        );
        for (&row, (md, m)) in self.rows.iter().zip(matrices) {
            let tc = self.trace.times()[row];
            let place = |pts: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
                pts.into_iter()
                    .map(|(u, v)| (tc + u * sx, v * sy))
                    .collect()
            };
            chart
                .draw_series([Polygon::new(
                    place(projected_ellipse(md, i, j, 64)),
                    GREEN.mix(0.35).filled(),
                )])
                .map_err(PlotError::draw)?;
            chart
                .draw_series([PathElement::new(
                    place(projected_ellipse(m, i, j, 64)),
                    BLUE.stroke_width(2),
                )])
                .map_err(PlotError::draw)?;
        }
        self.draw_switch(&mut chart, (-1.0, 1.0))
    }

    /// The panel of the trace's column `name` over the time range `(t0, t1)`, its axis
    /// described by `label`.
    fn draw_line_panel<DB: DrawingBackend>(
        &self,
        panel: &DrawingArea<DB, Shift>,
        name: &str,
        label: &str,
        (t0, t1): (f64, f64),
    ) -> Result<(), PlotError> {
        let v = self.trace.numbers(name)?;
        let y_max = v.iter().copied().fold(0.0, f64::max);
        let y_max = if y_max > 0.0 { 1.05 * y_max } else { 1.0 };
        let mut chart = ChartBuilder::on(panel)
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1, 0.0..y_max)
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(label)
            .label_style((FONT_FAMILY, 13))
            .axis_desc_style((FONT_FAMILY, 15))
            .y_label_formatter(&|y| format_significant(*y))
            .draw()
            .map_err(PlotError::draw)?;
        chart
            .draw_series(LineSeries::new(
                self.trace.times().iter().copied().zip(v.iter().copied()),
                BLACK.stroke_width(2),
            ))
            .map_err(PlotError::draw)?;
        self.draw_switch(&mut chart, (0.0, y_max))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipse_rows_are_regular_and_switch_is_found() {
        let mut trace = Trace::standard::<&str>(&[]).unwrap();
        for k in 0..11 {
            let mut cells = vec![
                crate::trace::Cell::Number(k as f64 * 0.1),
                crate::trace::Cell::Priority(if k < 4 {
                    Priority::Manipulability
                } else {
                    Priority::Position
                }),
            ];
            cells.extend(
                (0..crate::trace::table::STANDARD_COLUMNS.len() - 2)
                    .map(|c| crate::trace::Cell::Number(if c >= 5 { 0.2 } else { 0.1 })),
            );
            trace.push_row(&cells).unwrap();
        }
        let f = TransferFigure::new(&trace, 6, None, "x".into()).unwrap();
        assert_eq!(f.rows, vec![0, 2, 4, 6, 8, 10]);
        assert_eq!(f.switch_time, Some(0.4));
        assert!(TransferFigure::new(&trace, 1, None, "x".into()).is_err());
        let svg = crate::plot::render_svg(&f).unwrap();
        assert!(svg.contains("manipulability distance"));
    }
}
