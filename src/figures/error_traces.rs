//! The error traces of several runs side by side (`mantra compare --figure`, the paper's
//! hierarchy comparisons).

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::{FONT_FAMILY, Figure, PlotError};
use crate::trace::compare::{LoadedRun, TRACE_FILE, format_significant};
use crate::trace::{ERROR_COLUMNS, Trace};

/// A colour per series, from plotters' palette.
pub fn series_color(k: usize) -> RGBColor {
    let c = Palette99::pick(k).to_rgba();
    RGBColor(c.0, c.1, c.2)
}

/// The error traces of several runs: one panel per error column (2 x 2), every run in
/// each panel, the same time axis in every panel, and a legend naming the runs.
pub struct ErrorTracesFigure<'a> {
    runs: Vec<(&'a LoadedRun, &'a Trace)>,
    t_range: (f64, f64),
    left_out: Vec<String>,
}

impl<'a> ErrorTracesFigure<'a> {
    /// The figure of the runs that have a non-empty trace (see [`Self::left_out`] for the
    /// others); an error naming every run when none has.
    pub fn new(runs: &'a [LoadedRun]) -> Result<ErrorTracesFigure<'a>, PlotError> {
        let mut left_out = Vec::new();
        let runs: Vec<(&LoadedRun, &Trace)> = runs
            .iter()
            .filter_map(|r| {
                let path = r.dir.join(TRACE_FILE);
                match &r.trace {
                    None => left_out.push(format!("run {}: no {}", r.name, path.display())),
                    Some(t) if t.is_empty() => {
                        left_out.push(format!("run {}: {} has no rows", r.name, path.display()))
                    }
                    Some(t) => return Some((r, t)),
                }
                None
            })
            .collect();
        if runs.is_empty() {
            return Err(PlotError::Data(format!(
                "no run has a trace to draw ({})",
                left_out.join("; ")
            )));
        }
        for (run, t) in &runs {
            for name in ERROR_COLUMNS {
                t.numbers(name).map_err(|e| {
                    PlotError::Data(format!("{}: {e}", run.dir.join(TRACE_FILE).display()))
                })?;
            }
        }
        let t_min = runs
            .iter()
            .map(|(_, t)| t.times()[0])
            .fold(f64::INFINITY, f64::min);
        let t_max = runs
            .iter()
            .map(|(_, t)| *t.times().last().expect("not empty"))
            .fold(f64::NEG_INFINITY, f64::max);
        let t_max = if t_max > t_min { t_max } else { t_min + 1.0 };
        Ok(ErrorTracesFigure {
            runs,
            t_range: (t_min, t_max),
            left_out,
        })
    }

    /// The runs left out of the figure, each with why (`run NAME: no DIR/trace.csv`).
    pub fn left_out(&self) -> &[String] {
        &self.left_out
    }
}

impl Figure for ErrorTracesFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let legend_rows = self.runs.len().div_ceil(3) as u32;
        (1200, 780 + 24 * legend_rows)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (t_min, t_max) = self.t_range;
        let (plots, legend) = root.split_vertically(770);
        let panels = plots.split_evenly((2, 2));
        for (panel, name) in panels.iter().zip(ERROR_COLUMNS) {
            let y_max = self
                .runs
                .iter()
                .flat_map(|(_, t)| t.numbers(name).expect("checked").iter().copied())
                .fold(0.0, f64::max);
            let y_max = if y_max > 0.0 { y_max * 1.05 } else { 1.0 };
            let mut chart = ChartBuilder::on(panel)
                .caption(name, (FONT_FAMILY, 20))
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(64)
                .build_cartesian_2d(t_min..t_max, 0.0..y_max)
                .map_err(PlotError::draw)?;
            chart
                .configure_mesh()
                .x_desc("t (s)")
                .label_style((FONT_FAMILY, 13))
                .y_label_formatter(&|y| format_significant(*y))
                .draw()
                .map_err(PlotError::draw)?;
            for (k, (_, t)) in self.runs.iter().enumerate() {
                let v = t.numbers(name).expect("checked");
                chart
                    .draw_series(LineSeries::new(
                        t.times().iter().copied().zip(v.iter().copied()),
                        series_color(k).stroke_width(2),
                    ))
                    .map_err(PlotError::draw)?;
            }
        }
        for (k, (run, _)) in self.runs.iter().enumerate() {
            let x = 20 + (k % 3) as i32 * 390;
            let y = 6 + (k / 3) as i32 * 24;
            legend
                .draw(&PathElement::new(
                    vec![(x, y + 8), (x + 30, y + 8)],
                    series_color(k).stroke_width(3),
                ))
                .map_err(PlotError::draw)?;
            let label = format!("{} ({})", run.name, run.summary.hierarchy);
            legend
                .draw(&Text::new(
                    label,
                    (x + 38, y),
                    (FONT_FAMILY, 15).into_font(),
                ))
                .map_err(PlotError::draw)?;
        }
        Ok(())
    }
}
