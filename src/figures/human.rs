//! The layout of the paper's figures 4 and 5: three rows of 2-D projections (xy, xz, yz)
//! of the mean ellipsoids along the task, with the vertical-axis standard deviation as
//! error bars and the action boundaries labelled with their codes, then a row for det
//! and one for cond (mean and a one-standard-deviation band).
//!
//! Text uses the bundled DejaVu Sans font ([`crate::plot`]), so no system font
//! is needed.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ellipsoid::{PROJECTIONS, projected_ellipse};
use crate::human::Action;
use crate::human::analysis::Analysis;
use crate::plot::{Figure, PlotError};

/// The analysis figure of one demonstration set.
pub struct AnalysisFigure<'a> {
    /// The statistics drawn.
    pub analysis: &'a Analysis,
    /// Draw one ellipse every `stride` subsamples (1: every one).
    pub stride: usize,
}

const WIDTH: u32 = 1400;
const ROW: u32 = 190;

impl Figure for AnalysisFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (WIDTH, 5 * ROW + 40)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let a = self.analysis;
        if a.stats.is_empty() {
            return Err(PlotError::Data("no statistics to draw".into()));
        }
        let title = format!(
            "{} - {} manipulability ({} arm, {} frame), {} trials",
            a.task, a.kind, a.arms, a.frame, a.trials
        );
        let (top, body) = root.split_vertically(40);
        top.draw(&Text::new(title, (10, 10), ("sans-serif", 20).into_font()))
            .map_err(PlotError::draw)?;
        let rows = body.split_evenly((5, 1));
        let layout = Layout::of(a);
        for (r, &projection) in PROJECTIONS.iter().enumerate() {
            self.draw_projection_row(&rows[r], r == 0, projection, &layout)?;
        }
        let series: [(&str, Vec<(f64, f64)>); 2] = [
            (
                "det",
                a.stats.iter().map(|s| (s.det_mean, s.det_std)).collect(),
            ),
            (
                "cond",
                a.stats.iter().map(|s| (s.cond_mean, s.cond_std)).collect(),
            ),
        ];
        for (r, (name, values)) in series.iter().enumerate() {
            draw_band_row(&rows[3 + r], name, values, &layout)?;
        }
        Ok(())
    }
}

/// What the rows of the figure share: the action boundaries, the horizontal extent and
/// the scales of the ellipses and of the error bars.
struct Layout {
    /// The first subsample of each action, with that action.
    bounds: Vec<(usize, Action)>,
    /// The right end of the horizontal axis: the number of subsamples.
    x_max: f64,
    /// Plot units per ellipsoid unit: the largest semi-axis of all spans 2.5 subsamples.
    scale: f64,
    /// Scale of the vertical standard deviations: the largest is 3 (0 if all are 0).
    std_scale: f64,
    /// Half the height of a projection row, in plot units (a subsample's width is 1).
    half_h: f64,
}

impl Layout {
    /// The layout of the (non-empty) statistics of `a`.
    fn of(a: &Analysis) -> Layout {
        // Action boundaries: first subsample of each action.
        let mut bounds = Vec::new();
        for (k, s) in a.stats.iter().enumerate() {
            if k == 0 || a.stats[k - 1].action != s.action {
                bounds.push((k, s.action));
            }
        }
        let x_max = a.stats.len() as f64;
        let largest = a
            .stats
            .iter()
            .map(|s| s.mean.symmetric_eigenvalues().max().sqrt())
            .fold(0.0, f64::max);
        let scale = if largest > 0.0 { 2.5 / largest } else { 1.0 };
        let max_std = a.stats.iter().map(|s| s.std_vertical).fold(0.0, f64::max);
        let std_scale = if max_std > 0.0 { 3.0 / max_std } else { 0.0 };
        let plot_w = (WIDTH - 90) as f64;
        let half_h = 0.5 * (ROW - 40) as f64 * x_max / plot_w;
        Layout {
            bounds,
            x_max,
            scale,
            std_scale,
            half_h,
        }
    }
}

impl AnalysisFigure<'_> {
    /// One row of mean ellipses projected on a plane (`name`, axes `i` and `j`), with the
    /// vertical standard deviations as bars, between the action boundaries (labelled
    /// with the actions' codes when `labelled`).
    fn draw_projection_row<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        labelled: bool,
        (name, i, j): (&str, usize, usize),
        layout: &Layout,
    ) -> Result<(), PlotError> {
        let half_h = layout.half_h;
        let mut chart = ChartBuilder::on(area)
            .margin(5)
            .x_label_area_size(20)
            .y_label_area_size(60)
            .caption(
                format!("mean ellipsoids, {name} projection (bars: std along z)"),
                ("sans-serif", 14),
            )
            .build_cartesian_2d(-1.0..layout.x_max, -half_h..half_h)
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .y_labels(0)
            .x_desc("subsample along the task")
            .draw()
            .map_err(PlotError::draw)?;
        for &(k, action) in &layout.bounds {
            let x = k as f64 - 0.5;
            chart
                .draw_series(LineSeries::new([(x, -half_h), (x, half_h)], BLACK.mix(0.4)))
                .map_err(PlotError::draw)?;
            if labelled {
                chart
                    .draw_series([Text::new(
                        action.code().to_string(),
                        (x + 0.3, half_h * 0.95),
                        ("sans-serif", 14).into_font(),
                    )])
                    .map_err(PlotError::draw)?;
            }
        }
        let stats = self.analysis.stats.iter().enumerate();
        for (k, s) in stats.step_by(self.stride.max(1)) {
            let pts: Vec<(f64, f64)> = projected_ellipse(&s.mean, i, j, 48)
                .into_iter()
                .map(|(x, y)| (k as f64 + layout.scale * x, layout.scale * y))
                .collect();
            chart
                .draw_series(LineSeries::new(pts, BLUE.mix(0.6)))
                .map_err(PlotError::draw)?;
            let e = layout.std_scale * s.std_vertical * half_h / 3.5;
            chart
                .draw_series(LineSeries::new(
                    [(k as f64, -e), (k as f64, e)],
                    RED.mix(0.7),
                ))
                .map_err(PlotError::draw)?;
        }
        Ok(())
    }
}

/// One row of a quantity's `(mean, standard deviation)` per subsample (`name`: det or
/// cond): the mean as a line over its one-standard-deviation band, with the action
/// boundaries.
fn draw_band_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    name: &str,
    values: &[(f64, f64)],
    layout: &Layout,
) -> Result<(), PlotError> {
    let lo = values
        .iter()
        .map(|(m, s)| m - s)
        .fold(f64::INFINITY, f64::min);
    let hi = values
        .iter()
        .map(|(m, s)| m + s)
        .fold(f64::NEG_INFINITY, f64::max);
    let pad = 0.05 * (hi - lo).abs().max(1e-12);
    let mut chart = ChartBuilder::on(area)
        .margin(5)
        .x_label_area_size(20)
        .y_label_area_size(60)
        .caption(
            format!("{name}: mean and one standard deviation"),
            ("sans-serif", 14),
        )
        .build_cartesian_2d(-1.0..layout.x_max, (lo - pad)..(hi + pad))
        .map_err(PlotError::draw)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .y_labels(4)
        .draw()
        .map_err(PlotError::draw)?;
    let mut band: Vec<(f64, f64)> = values
        .iter()
        .enumerate()
        .map(|(k, (m, s))| (k as f64, m + s))
        .collect();
    band.extend(
        values
            .iter()
            .enumerate()
            .rev()
            .map(|(k, (m, s))| (k as f64, m - s)),
    );
    chart
        .draw_series([Polygon::new(band, BLUE.mix(0.2).filled())])
        .map_err(PlotError::draw)?;
    chart
        .draw_series(LineSeries::new(
            values.iter().enumerate().map(|(k, (m, _))| (k as f64, *m)),
            BLUE.stroke_width(2),
        ))
        .map_err(PlotError::draw)?;
    for &(k, _) in &layout.bounds {
        let x = k as f64 - 0.5;
        chart
            .draw_series(LineSeries::new(
                [(x, lo - pad), (x, hi + pad)],
                BLACK.mix(0.4),
            ))
            .map_err(PlotError::draw)?;
    }
    Ok(())
}
