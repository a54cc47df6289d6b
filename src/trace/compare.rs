//! Runs side by side: the comparison table (text, CSV, Markdown) and a figure of their
//! error traces over time on shared axes.

use std::path::{Path, PathBuf};

use super::error::TraceError;
use super::summary::{RunStatus, Summary};
use super::table::{ERROR_COLUMNS, Trace};

/// The file names of a run directory.
pub const TRACE_FILE: &str = "trace.csv";
/// The summary file of a run directory.
pub const SUMMARY_FILE: &str = "summary.json";

/// One run loaded from its directory.
#[derive(Debug, Clone)]
pub struct LoadedRun {
    /// Display name: the directory's name.
    pub name: String,
    /// The run directory.
    pub dir: PathBuf,
    /// Its `summary.json`.
    pub summary: Summary,
    /// Its `trace.csv`, when present (a run that failed before its first step has none).
    pub trace: Option<Trace>,
}

/// An error loading runs to compare.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// A path is neither a run directory nor a sweep directory of runs.
    #[error(
        "{}: not a run directory (no summary.json) nor a sweep directory (no sub-directory with one)",
        .0.display()
    )]
    NotARun(PathBuf),
    /// A run file could not be read.
    #[error(transparent)]
    Trace(#[from] TraceError),
    /// Nothing to compare.
    #[error("no runs to compare")]
    Empty,
}

fn dir_name(dir: &Path) -> String {
    dir.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| dir.display().to_string())
}

/// Loads one run directory (its `summary.json`, and its `trace.csv` when it exists).
pub fn load_run(dir: &Path) -> Result<LoadedRun, CompareError> {
    let summary = Summary::read(&dir.join(SUMMARY_FILE))?;
    let trace_path = dir.join(TRACE_FILE);
    let trace = if trace_path.exists() {
        Some(Trace::read_csv(&trace_path)?)
    } else {
        None
    };
    Ok(LoadedRun {
        name: dir_name(dir),
        dir: dir.to_path_buf(),
        summary,
        trace,
    })
}

/// The run directories that `paths` name: a run directory (with `summary.json`) stands
/// for itself, a sweep directory for its sub-directories that are runs, in name order.
pub fn expand_run_dirs(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CompareError> {
    let mut dirs = Vec::new();
    for path in paths {
        if path.join(SUMMARY_FILE).is_file() {
            dirs.push(path.clone());
            continue;
        }
        let entries = std::fs::read_dir(path).map_err(|_| CompareError::NotARun(path.clone()))?;
        let mut runs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.join(SUMMARY_FILE).is_file())
            .collect();
        if runs.is_empty() {
            return Err(CompareError::NotARun(path.clone()));
        }
        runs.sort();
        dirs.extend(runs);
    }
    if dirs.is_empty() {
        return Err(CompareError::Empty);
    }
    Ok(dirs)
}

/// Loads every run that `paths` name (see [`expand_run_dirs`]).
pub fn load_runs(paths: &[PathBuf]) -> Result<Vec<LoadedRun>, CompareError> {
    expand_run_dirs(paths)?
        .iter()
        .map(|d| load_run(d))
        .collect()
}

/// The comparison table: one row per run.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonTable {
    /// Column names.
    pub header: Vec<String>,
    /// One row per run; numbers in full precision, empty where unknown.
    pub rows: Vec<Vec<String>>,
}

/// The figures of each error the table shows.
const TABLE_FIGURES: [&str; 3] = ["final", "mean", "max"];

impl ComparisonTable {
    /// Builds the table: run, status, hierarchy, switch time, final / mean / max of each
    /// error column, real-time factor, and each run's mean regret against the attainable
    /// optimum when any run has one (`mantra attainable`; empty for the others).
    pub fn new(runs: &[LoadedRun]) -> ComparisonTable {
        let regret = runs.iter().any(|r| r.summary.attainable.is_some());
        let mut header: Vec<String> = ["run", "status", "hierarchy", "switch_time"]
            .map(String::from)
            .to_vec();
        for name in ERROR_COLUMNS {
            for figure in TABLE_FIGURES {
                header.push(format!("{name}_{figure}"));
            }
        }
        header.push("realtime_factor".to_string());
        if regret {
            header.push("mean_regret".to_string());
        }
        let rows = runs
            .iter()
            .map(|run| {
                let s = &run.summary;
                let mut row = vec![
                    run.name.clone(),
                    match s.status {
                        RunStatus::Completed => "completed".to_string(),
                        RunStatus::Failed => "failed".to_string(),
                    },
                    s.hierarchy.clone(),
                    s.switch_time.to_string(),
                ];
                for (_, stats) in s.errors() {
                    match stats {
                        Some(e) => {
                            row.extend([e.final_value, e.mean, e.max].map(|x| x.to_string()))
                        }
                        None => row.extend(std::iter::repeat_n(String::new(), 3)),
                    }
                }
                row.push(s.realtime_factor.to_string());
                if regret {
                    let mean = s.attainable.as_ref().and_then(|a| a.mean_regret);
                    row.push(mean.map_or_else(String::new, |m| m.to_string()));
                }
                row
            })
            .collect();
        ComparisonTable { header, rows }
    }

    /// The table as CSV (full precision).
    pub fn to_csv(&self) -> String {
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer.write_record(&self.header).expect("in memory");
        for row in &self.rows {
            writer.write_record(row).expect("in memory");
        }
        String::from_utf8(writer.into_inner().expect("in memory")).expect("UTF-8 cells")
    }

    fn display_rows(&self) -> Vec<Vec<String>> {
        self.rows
            .iter()
            .map(|row| {
                row.iter()
                    .enumerate()
                    .map(|(k, cell)| match cell.parse::<f64>() {
                        Ok(x) if k >= 3 => format_significant(x),
                        _ => cell.clone(),
                    })
                    .collect()
            })
            .collect()
    }

    /// The table as Markdown (4 significant digits).
    pub fn to_markdown(&self) -> String {
        let mut out = format!("| {} |\n", self.header.join(" | "));
        out.push_str(&format!(
            "|{}\n",
            self.header
                .iter()
                .enumerate()
                .map(|(k, _)| if k < 3 { " --- |" } else { " ---: |" })
                .collect::<String>()
        ));
        for row in self.display_rows() {
            out.push_str(&format!("| {} |\n", row.join(" | ")));
        }
        out
    }

    /// The table as aligned plain text for a terminal (4 significant digits).
    pub fn to_text(&self) -> String {
        let rows = self.display_rows();
        let widths: Vec<usize> = (0..self.header.len())
            .map(|k| {
                rows.iter()
                    .map(|r| r[k].len())
                    .chain([self.header[k].len()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String]| {
            cells
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(k, (c, w))| {
                    if k < 3 {
                        format!("{c:<w$}")
                    } else {
                        format!("{c:>w$}")
                    }
                })
                .collect::<Vec<_>>()
                .join("  ")
                .trim_end()
                .to_string()
        };
        let mut out = line(&self.header);
        out.push('\n');
        for row in &rows {
            out.push_str(&line(row));
            out.push('\n');
        }
        out
    }
}

/// `x` with 4 significant digits (exponent form outside [1e-3, 1e5)).
pub fn format_significant(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(format_significant(0.0), "0");
        assert_eq!(format_significant(1.23456), "1.235");
        assert_eq!(format_significant(0.0123456), "0.01235");
        assert_eq!(format_significant(123.456), "123.5");
        assert_eq!(format_significant(-4567.8), "-4568");
        assert_eq!(format_significant(1.5e-5), "1.500e-5");
        assert_eq!(format_significant(2.0e6), "2.000e6");
    }
}
