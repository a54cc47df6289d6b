//! `summary.csv`, one row per run, as typed rows: built from the runs' outcomes, written,
//! read back (the shard summaries that collect merges) and shown as a table for a terminal.
//!
//! The columns are `index, run, status, error`, the sweep's parameters (the value each run
//! gives them, empty when it gives none), `steps, wall_time_s, realtime_factor`, then for
//! each error column of the trace (`manip_dist, pos_err, com_err, feet_drift`) its
//! `_initial, _at_switch, _final, _mean, _max`. A run without a summary has empty figures.

use std::path::Path;

use super::{RunOutcome, SweepError, value_text};
use crate::io::write_atomic;
use crate::trace::ERROR_COLUMNS;
use crate::trace::compare::format_significant;
use crate::trace::summary::{ErrorStats, RunStatus};

/// The columns before the parameters.
const LEADING_COLUMNS: [&str; 4] = ["index", "run", "status", "error"];
/// The run's own figures, the first columns after the parameters.
const RUN_COLUMNS: [&str; 3] = ["steps", "wall_time_s", "realtime_factor"];
/// The figures of each error column, in [`ErrorStats::fields`] order.
const STATISTICS: [&str; 5] = ["initial", "at_switch", "final", "mean", "max"];

/// The figures of a run that produced a summary.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFigures {
    /// Control steps run.
    pub steps: usize,
    /// Wall time of the run, s.
    pub wall_time_s: f64,
    /// Simulated time over wall time.
    pub realtime_factor: f64,
    /// The statistics of each error column, in [`ERROR_COLUMNS`] order (`None`: the trace
    /// has no such column).
    pub errors: [Option<ErrorStats>; 4],
}

/// One row of `summary.csv`: one run.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// The run's 0-based index in the sweep order.
    pub index: usize,
    /// The run's folder name.
    pub run: String,
    /// Completed, or failed (inside the control loop or before it).
    pub status: RunStatus,
    /// The error of a failed run.
    pub error: Option<String>,
    /// The run's value of each parameter, as text, in [`SweepSummary::param_names`] order
    /// (empty when the run does not set it).
    pub params: Vec<String>,
    /// The figures, when the run produced a summary.
    pub figures: Option<RunFigures>,
}

impl SummaryRow {
    /// The row of one outcome under the parameters `param_names`.
    pub fn of(param_names: &[String], outcome: &RunOutcome) -> SummaryRow {
        let params = param_names
            .iter()
            .map(|name| {
                outcome
                    .spec
                    .params
                    .iter()
                    .find(|(k, _)| k == name)
                    .map(|(_, v)| value_text(v))
                    .unwrap_or_default()
            })
            .collect();
        let (status, error, figures) = match &outcome.summary {
            Some(s) => (
                s.status,
                s.error.clone(),
                Some(RunFigures {
                    steps: s.steps,
                    wall_time_s: s.wall_time_s,
                    realtime_factor: s.realtime_factor,
                    errors: s.errors().map(|(_, stats)| stats.copied()),
                }),
            ),
            None => (RunStatus::Failed, outcome.error.clone(), None),
        };
        SummaryRow {
            index: outcome.spec.index,
            run: outcome.spec.name.clone(),
            status,
            error: error.filter(|e| !e.is_empty()),
            params,
            figures,
        }
    }

    /// The row's cells, in column order.
    fn cells(&self) -> Vec<String> {
        let mut cells = vec![
            self.index.to_string(),
            self.run.clone(),
            status_text(self.status).to_string(),
            self.error.clone().unwrap_or_default(),
        ];
        cells.extend(self.params.iter().cloned());
        match &self.figures {
            Some(f) => {
                cells.extend([
                    f.steps.to_string(),
                    f.wall_time_s.to_string(),
                    f.realtime_factor.to_string(),
                ]);
                for stats in &f.errors {
                    match stats {
                        Some(e) => cells.extend(e.fields().map(|(_, x)| x.to_string())),
                        None => cells.extend(std::iter::repeat_n(String::new(), STATISTICS.len())),
                    }
                }
            }
            None => cells.extend(std::iter::repeat_n(String::new(), figure_columns().len())),
        }
        cells
    }

    /// Whether the run completed.
    pub fn is_completed(&self) -> bool {
        self.status == RunStatus::Completed
    }
}

fn status_text(status: RunStatus) -> &'static str {
    match status {
        RunStatus::Completed => "completed",
        RunStatus::Failed => "failed",
    }
}

/// The columns after the parameters.
fn figure_columns() -> Vec<String> {
    let mut columns: Vec<String> = RUN_COLUMNS.map(String::from).to_vec();
    for name in ERROR_COLUMNS {
        for figure in STATISTICS {
            columns.push(format!("{name}_{figure}"));
        }
    }
    columns
}

/// A sweep's `summary.csv` (or one shard's): the parameter names and one row per run.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSummary {
    /// The parameter columns, in order.
    pub param_names: Vec<String>,
    /// The rows, one per run.
    pub rows: Vec<SummaryRow>,
}

impl SweepSummary {
    /// The summary of `outcomes` (in their order) under the parameters `param_names`.
    pub fn of(param_names: &[String], outcomes: &[RunOutcome]) -> SweepSummary {
        SweepSummary {
            param_names: param_names.to_vec(),
            rows: outcomes
                .iter()
                .map(|o| SummaryRow::of(param_names, o))
                .collect(),
        }
    }

    /// The header: `index, run, status, error`, the parameters, the figures.
    pub fn header(&self) -> Vec<String> {
        let mut header: Vec<String> = LEADING_COLUMNS.map(String::from).to_vec();
        header.extend(self.param_names.iter().cloned());
        header.extend(figure_columns());
        header
    }

    /// The CSV text.
    pub fn to_csv(&self) -> String {
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer.write_record(self.header()).expect("in memory");
        for row in &self.rows {
            writer.write_record(row.cells()).expect("in memory");
        }
        String::from_utf8(writer.into_inner().expect("in memory")).expect("UTF-8")
    }

    /// Writes the CSV text to `path` atomically.
    pub fn write(&self, path: &Path) -> Result<(), SweepError> {
        write_atomic(path, self.to_csv().as_bytes()).map_err(|e| SweepError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Reads a `summary.csv` written by [`SweepSummary::write`]; errors name the file and
    /// the row (1-based, after the header) or the column.
    pub fn read(path: &Path) -> Result<SweepSummary, SweepError> {
        let io = |message: String| SweepError::Io {
            path: path.to_path_buf(),
            message,
        };
        let mut reader = csv::Reader::from_path(path).map_err(|e| io(e.to_string()))?;
        let header = reader.headers().map_err(|e| io(e.to_string()))?.clone();
        let figures = figure_columns();
        let n = header.len();
        let leading = header.iter().take(LEADING_COLUMNS.len());
        let trailing = header.iter().skip(n.saturating_sub(figures.len()));
        if n < LEADING_COLUMNS.len() + figures.len()
            || !leading.eq(LEADING_COLUMNS)
            || !trailing.eq(figures.iter().map(String::as_str))
        {
            return Err(io(format!(
                "not a sweep summary: expected the columns {}, the parameters, then {}",
                LEADING_COLUMNS.join(","),
                figures.join(",")
            )));
        }
        let param_names: Vec<String> = header
            .iter()
            .skip(LEADING_COLUMNS.len())
            .take(n - LEADING_COLUMNS.len() - figures.len())
            .map(String::from)
            .collect();
        let mut rows = Vec::new();
        for (k, record) in reader.records().enumerate() {
            let line = k + 1;
            let record = record.map_err(|e| io(format!("row {line}: {e}")))?;
            rows.push(
                parse_row(&record, &header, param_names.len())
                    .map_err(|m| io(format!("row {line}: {m}")))?,
            );
        }
        Ok(SweepSummary { param_names, rows })
    }

    /// Rows whose run did not complete.
    pub fn failed(&self) -> usize {
        self.rows.iter().filter(|r| !r.is_completed()).count()
    }

    /// An aligned table for a terminal: index, run, status, the parameters, steps and the
    /// final value of each error (4 significant digits), then the errors of failed runs.
    pub fn terminal_table(&self) -> String {
        let mut header: Vec<String> = ["index", "run", "status"].map(String::from).to_vec();
        header.extend(self.param_names.iter().cloned());
        header.push("steps".into());
        header.extend(ERROR_COLUMNS.iter().map(|c| format!("{c}_final")));
        let mut table = vec![header];
        let mut errors = Vec::new();
        for row in &self.rows {
            let mut cells = vec![
                row.index.to_string(),
                row.run.clone(),
                status_text(row.status).to_string(),
            ];
            cells.extend(row.params.iter().cloned());
            if let Some(f) = &row.figures {
                cells.push(f.steps.to_string());
                cells.extend(f.errors.iter().map(|stats| {
                    stats
                        .as_ref()
                        .map(|e| format_significant(e.final_value))
                        .unwrap_or_default()
                }));
            }
            table.push(cells);
            if let Some(e) = &row.error {
                errors.push(format!("  {}: {e}", row.run));
            }
        }
        let columns = table[0].len();
        let widths: Vec<usize> = (0..columns)
            .map(|k| {
                table
                    .iter()
                    .filter_map(|r| r.get(k))
                    .map(String::len)
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let mut out = String::new();
        for row in &table {
            let line: Vec<String> = row
                .iter()
                .zip(&widths)
                .map(|(cell, w)| format!("{cell:<w$}"))
                .collect();
            out.push_str(line.join("  ").trim_end());
            out.push('\n');
        }
        if !errors.is_empty() {
            out.push_str("errors:\n");
            for e in errors {
                out.push_str(&e);
                out.push('\n');
            }
        }
        out
    }
}

/// One record of a summary with `params` parameter columns.
fn parse_row(
    record: &csv::StringRecord,
    header: &csv::StringRecord,
    params: usize,
) -> Result<SummaryRow, String> {
    if record.len() != header.len() {
        return Err(format!("{} cells, expected {}", record.len(), header.len()));
    }
    let cell = |k: usize| record.get(k).unwrap_or("");
    let index = cell(0)
        .parse::<usize>()
        .map_err(|_| "no run index".to_string())?;
    let status = match cell(2) {
        "completed" => RunStatus::Completed,
        "failed" => RunStatus::Failed,
        other => return Err(format!("status `{other}`: expected completed or failed")),
    };
    let first = LEADING_COLUMNS.len() + params;
    let figures: Vec<&str> = (first..record.len()).map(cell).collect();
    let number = |k: usize| -> Result<f64, String> {
        figures[k].parse::<f64>().map_err(|_| {
            format!(
                "column `{}`: `{}` is not a number",
                &header[first + k],
                figures[k]
            )
        })
    };
    let figures = if figures.iter().all(|c| c.is_empty()) {
        None
    } else {
        let steps = figures[0]
            .parse::<usize>()
            .map_err(|_| format!("column `steps`: `{}` is not a step count", figures[0]))?;
        let mut errors: [Option<ErrorStats>; 4] = Default::default();
        for (e, stats) in errors.iter_mut().enumerate() {
            let at = RUN_COLUMNS.len() + e * STATISTICS.len();
            if figures[at..at + STATISTICS.len()]
                .iter()
                .all(|c| c.is_empty())
            {
                continue;
            }
            *stats = Some(ErrorStats {
                initial: number(at)?,
                at_switch: number(at + 1)?,
                final_value: number(at + 2)?,
                mean: number(at + 3)?,
                max: number(at + 4)?,
            });
        }
        Some(RunFigures {
            steps,
            wall_time_s: number(1)?,
            realtime_factor: number(2)?,
            errors,
        })
    };
    Ok(SummaryRow {
        index,
        run: cell(1).to_string(),
        status,
        error: Some(cell(3).to_string()).filter(|e| !e.is_empty()),
        params: (LEADING_COLUMNS.len()..first)
            .map(|k| cell(k).to_string())
            .collect(),
        figures,
    })
}
