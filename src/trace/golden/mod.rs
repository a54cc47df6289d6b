//! Checks of a run against a stored (golden) trace: column by column, value by value, and
//! the settings of a golden directory ([`settings`]).
//!
//! A value `a` of the run matches the golden value `b` when `|a - b| <= atol + rtol |b|`
//! (the test of `numpy.isclose`); the `priority` column must match exactly. For every
//! column with a value out of tolerance the report gives the first time it happens and
//! the largest deviation (with its time and both values).

use std::fmt;

use serde::{Deserialize, Serialize};

pub mod settings;

pub use settings::{GOLDEN_SETTINGS_FILE, GoldenSettings};

use super::table::{PRIORITY_COLUMN, Trace};

/// Tolerances of a check: `|a - b| <= atol + rtol |b|`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

impl Tolerance {
    /// The default tolerances of `mantra check`. The physics runs in `f32` (Rapier), so
    /// two machines that round differently agree to about 1e-6 relative on one step; over
    /// a short golden run the difference grows, but stays far below the effect of a
    /// changed gain or hierarchy (the golden tests show both sides).
    pub const DEFAULT: Tolerance = Tolerance {
        rtol: 1e-3,
        atol: 1e-4,
    };

    /// Whether `value` matches `golden`.
    pub fn matches(&self, value: f64, golden: f64) -> bool {
        (value - golden).abs() <= self.atol + self.rtol * golden.abs()
    }

    /// Whether `x` can be a tolerance: finite and non-negative.
    pub fn is_valid(x: f64) -> bool {
        x.is_finite() && x >= 0.0
    }

    /// Checks that both tolerances are finite and non-negative.
    pub fn validate(&self) -> Result<(), CheckError> {
        for (name, x) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !Tolerance::is_valid(x) {
                return Err(CheckError::Tolerance(format!(
                    "{name} = {x} must be finite and non-negative"
                )));
            }
        }
        Ok(())
    }
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance::DEFAULT
    }
}

/// Why two traces cannot be compared at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckError {
    /// The traces do not have the same columns.
    #[error("the run and the golden trace have different columns: {0}")]
    Columns(String),
    /// The traces do not have the same number of rows.
    #[error("the run has {run} rows, the golden trace {golden}")]
    Rows {
        /// Rows of the run.
        run: usize,
        /// Rows of the golden trace.
        golden: usize,
    },
    /// Invalid tolerances.
    #[error("tolerance: {0}")]
    Tolerance(String),
}

/// A column out of tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnDeviation {
    /// The column name.
    pub column: String,
    /// Number of rows out of tolerance.
    pub rows_out: usize,
    /// Time of the first row out of tolerance.
    pub first_time: f64,
    /// The largest absolute deviation `|a - b|` (1 for a priority mismatch).
    pub max_deviation: f64,
    /// Time of the largest deviation.
    pub max_time: f64,
    /// The run's value at the largest deviation (as text, to cover `priority`).
    pub run_value: String,
    /// The golden value at the largest deviation.
    pub golden_value: String,
}

/// The result of a check.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// Rows compared.
    pub rows: usize,
    /// Columns compared.
    pub columns: usize,
    /// The tolerances used.
    pub tolerance: Tolerance,
    /// Columns out of tolerance, in trace order.
    pub deviations: Vec<ColumnDeviation>,
}

impl CheckReport {
    /// Whether every column is within tolerance.
    pub fn passed(&self) -> bool {
        self.deviations.is_empty()
    }
}

impl fmt::Display for CheckReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.passed() {
            return write!(
                f,
                "ok: {} columns x {} rows within rtol {} atol {}",
                self.columns, self.rows, self.tolerance.rtol, self.tolerance.atol
            );
        }
        writeln!(
            f,
            "FAILED: {} of {} columns out of tolerance (rtol {} atol {}, {} rows)",
            self.deviations.len(),
            self.columns,
            self.tolerance.rtol,
            self.tolerance.atol,
            self.rows
        )?;
        for d in &self.deviations {
            writeln!(
                f,
                "  {}: {} rows out, first at t = {}, largest deviation {:.6e} at t = {} \
                 (run {}, golden {})",
                d.column,
                d.rows_out,
                d.first_time,
                d.max_deviation,
                d.max_time,
                d.run_value,
                d.golden_value
            )?;
        }
        Ok(())
    }
}

/// Compares `run` to `golden` column by column (same columns in the same order, same
/// number of rows; times are compared like any column).
pub fn check_traces(
    run: &Trace,
    golden: &Trace,
    tolerance: Tolerance,
) -> Result<CheckReport, CheckError> {
    tolerance.validate()?;
    let run_names: Vec<&str> = run.column_names().collect();
    let golden_names: Vec<&str> = golden.column_names().collect();
    if run_names != golden_names {
        let missing: Vec<&str> = golden_names
            .iter()
            .filter(|n| !run_names.contains(n))
            .copied()
            .collect();
        let extra: Vec<&str> = run_names
            .iter()
            .filter(|n| !golden_names.contains(n))
            .copied()
            .collect();
        let message = if missing.is_empty() && extra.is_empty() {
            format!(
                "same names in another order (run: {}; golden: {})",
                run_names.join(","),
                golden_names.join(",")
            )
        } else {
            let mut parts = Vec::new();
            if !missing.is_empty() {
                parts.push(format!("missing in the run: {}", missing.join(", ")));
            }
            if !extra.is_empty() {
                parts.push(format!("not in the golden trace: {}", extra.join(", ")));
            }
            parts.join("; ")
        };
        return Err(CheckError::Columns(message));
    }
    if run.len() != golden.len() {
        return Err(CheckError::Rows {
            run: run.len(),
            golden: golden.len(),
        });
    }
    let times = golden.times();
    let mut deviations = Vec::new();
    for name in &run_names {
        let deviation = if *name == PRIORITY_COLUMN {
            let (a, b) = (
                run.priorities().expect("same columns"),
                golden.priorities().expect("same columns"),
            );
            let out: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i]).collect();
            out.first().map(|&i| ColumnDeviation {
                column: name.to_string(),
                rows_out: out.len(),
                first_time: times[i],
                max_deviation: 1.0,
                max_time: times[i],
                run_value: a[i].as_str().to_string(),
                golden_value: b[i].as_str().to_string(),
            })
        } else {
            let (a, b) = (
                run.numbers(name).expect("same columns"),
                golden.numbers(name).expect("same columns"),
            );
            let mut first = None;
            let mut rows_out = 0;
            let mut worst: Option<(usize, f64)> = None;
            for i in 0..a.len() {
                if !tolerance.matches(a[i], b[i]) {
                    rows_out += 1;
                    first.get_or_insert(i);
                    let d = (a[i] - b[i]).abs();
                    if worst.is_none_or(|(_, w)| d > w) {
                        worst = Some((i, d));
                    }
                }
            }
            match (first, worst) {
                (Some(f), Some((w, d))) => Some(ColumnDeviation {
                    column: name.to_string(),
                    rows_out,
                    first_time: times[f],
                    max_deviation: d,
                    max_time: times[w],
                    run_value: a[w].to_string(),
                    golden_value: b[w].to_string(),
                }),
                _ => None,
            }
        };
        deviations.extend(deviation);
    }
    Ok(CheckReport {
        rows: run.len(),
        columns: run_names.len(),
        tolerance,
        deviations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::table::{Cell, Priority};

    fn trace(values: &[(f64, Priority, f64, f64)]) -> Trace {
        let mut t = Trace::new(&["t", "priority", "a", "b"]).unwrap();
        for &(time, p, a, b) in values {
            t.push_row(&[
                Cell::Number(time),
                Cell::Priority(p),
                Cell::Number(a),
                Cell::Number(b),
            ])
            .unwrap();
        }
        t
    }

    const M: Priority = Priority::Manipulability;
    const P: Priority = Priority::Position;

    #[test]
    fn within_tolerance_passes_and_the_boundary_is_atol_plus_rtol() {
        let tol = Tolerance {
            rtol: 0.01,
            atol: 0.001,
        };
        assert!(tol.matches(1.0105, 1.0)); // 0.0105 <= 0.001 + 0.01
        assert!(!tol.matches(1.0115, 1.0));
        assert!(tol.matches(-0.0009, 0.0));
        let golden = trace(&[(0.0, M, 1.0, 0.0), (0.1, P, 2.0, 0.5)]);
        let run = trace(&[(0.0, M, 1.005, 0.0005), (0.1, P, 2.01, 0.5)]);
        let report = check_traces(&run, &golden, tol).unwrap();
        assert!(report.passed(), "{report}");
        assert_eq!((report.rows, report.columns), (2, 4));
    }

    #[test]
    fn reports_first_time_and_largest_deviation_per_column() {
        let golden = trace(&[
            (0.0, M, 1.0, 0.0),
            (0.1, M, 1.0, 0.0),
            (0.2, P, 1.0, 0.0),
            (0.3, P, 1.0, 0.0),
        ]);
        let run = trace(&[
            (0.0, M, 1.0, 0.0),
            (0.1, M, 1.5, 0.0),
            (0.2, M, 3.0, 0.0),
            (0.3, P, 1.2, 0.0),
        ]);
        let report = check_traces(&run, &golden, Tolerance::DEFAULT).unwrap();
        assert!(!report.passed());
        assert_eq!(report.deviations.len(), 2);
        let p = &report.deviations[0];
        assert_eq!(
            (p.column.as_str(), p.rows_out, p.first_time),
            ("priority", 1, 0.2)
        );
        assert_eq!(
            (p.run_value.as_str(), p.golden_value.as_str()),
            ("manipulability", "position")
        );
        let a = &report.deviations[1];
        assert_eq!(a.column, "a");
        assert_eq!(a.rows_out, 3);
        assert_eq!(a.first_time, 0.1);
        assert_eq!(a.max_deviation, 2.0);
        assert_eq!(a.max_time, 0.2);
        assert_eq!((a.run_value.as_str(), a.golden_value.as_str()), ("3", "1"));
        let text = report.to_string();
        assert!(
            text.starts_with("FAILED: 2 of 4 columns out of tolerance"),
            "{text}"
        );
        assert!(
            text.contains(
                "  a: 3 rows out, first at t = 0.1, largest deviation 2.000000e0 at t = 0.2"
            ),
            "{text}"
        );
    }

    #[test]
    fn different_columns_or_rows_cannot_be_compared() {
        let golden = trace(&[(0.0, M, 1.0, 0.0)]);
        let mut other = Trace::new(&["t", "priority", "a", "c"]).unwrap();
        other
            .push_row(&[
                Cell::Number(0.0),
                Cell::Priority(M),
                Cell::Number(1.0),
                Cell::Number(0.0),
            ])
            .unwrap();
        let e = check_traces(&other, &golden, Tolerance::DEFAULT).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the run and the golden trace have different columns: missing in the run: b; \
             not in the golden trace: c"
        );
        let longer = trace(&[(0.0, M, 1.0, 0.0), (0.1, M, 1.0, 0.0)]);
        let e = check_traces(&longer, &golden, Tolerance::DEFAULT).unwrap_err();
        assert_eq!(e.to_string(), "the run has 2 rows, the golden trace 1");
        let bad = Tolerance {
            rtol: -1.0,
            atol: 0.0,
        };
        let e = check_traces(&golden, &golden, bad).unwrap_err();
        assert_eq!(
            e.to_string(),
            "tolerance: rtol = -1 must be finite and non-negative"
        );
    }
}
