//! The trace table: one row per control step, ordered named columns, `t` first.
//!
//! Every column holds numbers (`f64`) except `priority`, which holds the secondary task
//! that has priority at that step (`manipulability` or `position`). The CSV form is a
//! header line with the column names and one line per row; numbers are written in Rust's
//! shortest round-trip form, so that reading a written trace gives back the same bits.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3};

use super::error::{TraceError, read_text, write_text};

pub use crate::control::Priority;

/// The name of the time column, always the first one.
pub const TIME_COLUMN: &str = "t";
/// The name of the only text column.
pub const PRIORITY_COLUMN: &str = "priority";
/// The columns of every trace `mantra run` writes, in this order; the ellipsoid columns hold
/// the upper triangle of the current (`m_*`) and desired (`md_*`) 3 x 3 manipulability
/// matrices; `base_z` with `base_x`, `base_y` and the unit quaternion `base_qw .. base_qz`
/// (world frame) is the pose of the floating base.
pub const STANDARD_COLUMNS: [&str; 25] = [
    "t",
    "priority",
    "manip_dist",
    "pos_err",
    "com_err",
    "feet_drift",
    "base_z",
    "m_xx",
    "m_xy",
    "m_xz",
    "m_yy",
    "m_yz",
    "m_zz",
    "md_xx",
    "md_xy",
    "md_xz",
    "md_yy",
    "md_yz",
    "md_zz",
    "base_x",
    "base_y",
    "base_qw",
    "base_qx",
    "base_qy",
    "base_qz",
];
/// The error columns that a summary reports statistics of.
pub const ERROR_COLUMNS: [&str; 4] = ["manip_dist", "pos_err", "com_err", "feet_drift"];
/// Suffixes of the six ellipsoid columns, upper triangle row by row.
pub const ELLIPSOID_SUFFIXES: [&str; 6] = ["xx", "xy", "xz", "yy", "yz", "zz"];

/// One cell of a row pushed into a trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// A number, for every column but `priority`.
    Number(f64),
    /// The priority, for the `priority` column.
    Priority(Priority),
}

/// One control step of a run, in the standard columns plus optional extra numbers (in the
/// order of the extra column names given to [`Trace::standard`]).
#[derive(Debug, Clone, Copy)]
pub struct TraceRow<'a> {
    /// Time since the start of the run (s).
    pub t: f64,
    /// The secondary task with priority at this step.
    pub priority: Priority,
    /// Affine-invariant distance between current and desired ellipsoid,
    /// `|| logm(M^-1/2 M_hat M^-1/2) ||_F`.
    pub manip_dist: f64,
    /// Hand position error norm (m), the larger of both hands for two-hand tasks.
    pub pos_err: f64,
    /// Horizontal centre-of-mass error (m).
    pub com_err: f64,
    /// Largest foot displacement since the start (m).
    pub feet_drift: f64,
    /// Pose of the floating base (world frame): `base_x`, `base_y`, `base_z` and the unit
    /// quaternion `base_qw, base_qx, base_qy, base_qz`.
    pub base_pose: Isometry3<f64>,
    /// The current manipulability ellipsoid M.
    pub m: Matrix3<f64>,
    /// The desired manipulability ellipsoid M_hat.
    pub md: Matrix3<f64>,
    /// Extra columns (for instance joint positions).
    pub extra: &'a [f64],
}

#[derive(Debug, Clone, PartialEq)]
enum ColumnData {
    Number(Vec<f64>),
    Priority(Vec<Priority>),
}

#[derive(Debug, Clone, PartialEq)]
struct Column {
    name: String,
    data: ColumnData,
}

/// A trace: ordered named columns of equal length, `t` first and strictly increasing,
/// `priority` (when present) a [`Priority`] column, every other column finite `f64`.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    columns: Vec<Column>,
    rows: usize,
}

fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.' || c == '-')
}

fn check_names<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<(), String> {
    let mut seen: Vec<&str> = Vec::new();
    for (i, name) in names.into_iter().enumerate() {
        if i == 0 && name != TIME_COLUMN {
            return Err(format!(
                "the first column must be `{TIME_COLUMN}`, found `{name}`"
            ));
        }
        if !valid_name(name) {
            return Err(format!(
                "column {} has the invalid name `{name}` (letters, digits, `_`, `.`, `-` only)",
                i + 1
            ));
        }
        if seen.contains(&name) {
            return Err(format!("column `{name}` appears twice"));
        }
        seen.push(name);
    }
    if seen.is_empty() {
        return Err(format!("no columns (at least `{TIME_COLUMN}`)"));
    }
    Ok(())
}

/// Formats a number in its shortest round-trip form (exponent form for very small or very
/// large magnitudes, to keep lines short).
fn format_number(out: &mut String, x: f64) {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        let _ = write!(out, "{x:e}");
    } else {
        let _ = write!(out, "{x}");
    }
}

impl Trace {
    /// An empty trace with the given columns: `t` first, names unique, made of ASCII
    /// letters, digits, `_`, `.` and `-`; `priority` is the text column, every other
    /// column holds numbers.
    pub fn new<S: AsRef<str>>(names: &[S]) -> Result<Trace, TraceError> {
        check_names(names.iter().map(|s| s.as_ref())).map_err(TraceError::Columns)?;
        let columns = names
            .iter()
            .map(|name| {
                let name = name.as_ref().to_string();
                let data = if name == PRIORITY_COLUMN {
                    ColumnData::Priority(Vec::new())
                } else {
                    ColumnData::Number(Vec::new())
                };
                Column { name, data }
            })
            .collect();
        Ok(Trace { columns, rows: 0 })
    }

    /// An empty trace with the [`STANDARD_COLUMNS`] followed by `extra` number columns
    /// (for instance `q.torso_yaw`), which must not repeat a standard name.
    pub fn standard<S: AsRef<str>>(extra: &[S]) -> Result<Trace, TraceError> {
        let names: Vec<&str> = STANDARD_COLUMNS
            .iter()
            .copied()
            .chain(extra.iter().map(|s| s.as_ref()))
            .collect();
        Trace::new(&names)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// Whether the trace has no rows.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// The column names, in order.
    pub fn column_names(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|c| c.name.as_str())
    }

    /// Whether the trace has a column of that name.
    pub fn has_column(&self, name: &str) -> bool {
        self.columns.iter().any(|c| c.name == name)
    }

    /// The values of a number column.
    pub fn numbers(&self, name: &str) -> Result<&[f64], TraceError> {
        match self.columns.iter().find(|c| c.name == name) {
            Some(Column {
                data: ColumnData::Number(v),
                ..
            }) => Ok(v),
            _ => Err(TraceError::MissingColumn(name.to_string())),
        }
    }

    /// The time column.
    pub fn times(&self) -> &[f64] {
        match &self.columns[0].data {
            ColumnData::Number(v) => v,
            ColumnData::Priority(_) => unreachable!("the first column is always `t`"),
        }
    }

    /// The priority column.
    pub fn priorities(&self) -> Result<&[Priority], TraceError> {
        match self.columns.iter().find(|c| c.name == PRIORITY_COLUMN) {
            Some(Column {
                data: ColumnData::Priority(v),
                ..
            }) => Ok(v),
            _ => Err(TraceError::MissingColumn(PRIORITY_COLUMN.to_string())),
        }
    }

    /// The symmetric 3 x 3 matrix stored at `row` in the six columns `PREFIX_xx`,
    /// `PREFIX_xy`, `PREFIX_xz`, `PREFIX_yy`, `PREFIX_yz`, `PREFIX_zz` (prefix `m` for the
    /// current ellipsoid, `md` for the desired one).
    pub fn matrix(&self, prefix: &str, row: usize) -> Result<Matrix3<f64>, TraceError> {
        let mut v = [0.0; 6];
        for (k, suffix) in ELLIPSOID_SUFFIXES.iter().enumerate() {
            let column = self.numbers(&format!("{prefix}_{suffix}"))?;
            v[k] = *column.get(row).ok_or_else(|| {
                TraceError::Statistics(format!("row {row} is past the end ({} rows)", self.rows))
            })?;
        }
        Ok(Matrix3::new(
            v[0], v[1], v[2], //
            v[1], v[3], v[4], //
            v[2], v[4], v[5],
        ))
    }

    /// Appends one row; `cells` follow the column order. Rejected (and the trace left as
    /// it was) when the number of cells or a cell's kind does not match its column, a
    /// number is not finite, or `t` does not increase strictly.
    pub fn push_row(&mut self, cells: &[Cell]) -> Result<(), TraceError> {
        let row = self.rows + 1;
        let err = |column: &str, message: String| TraceError::Push {
            row,
            column: column.to_string(),
            message,
        };
        if cells.len() != self.columns.len() {
            let column = self
                .columns
                .get(cells.len())
                .map_or("(none)", |c| c.name.as_str());
            return Err(err(
                column,
                format!("{} cells for {} columns", cells.len(), self.columns.len()),
            ));
        }
        for (column, cell) in self.columns.iter().zip(cells) {
            match (&column.data, cell) {
                (ColumnData::Number(_), Cell::Number(x)) => {
                    if !x.is_finite() {
                        return Err(err(&column.name, format!("{x} is not finite")));
                    }
                }
                (ColumnData::Priority(_), Cell::Priority(_)) => {}
                (ColumnData::Number(_), Cell::Priority(p)) => {
                    return Err(err(
                        &column.name,
                        format!("a number column got the priority `{}`", p.as_str()),
                    ));
                }
                (ColumnData::Priority(_), Cell::Number(x)) => {
                    return Err(err(
                        &column.name,
                        format!("the priority column got the number {x}"),
                    ));
                }
            }
        }
        if let (Cell::Number(t), Some(&last)) = (cells[0], self.times().last())
            && t <= last
        {
            return Err(err(
                TIME_COLUMN,
                format!("time {t} does not increase (previous row: {last})"),
            ));
        }
        for (column, cell) in self.columns.iter_mut().zip(cells) {
            match (&mut column.data, cell) {
                (ColumnData::Number(v), Cell::Number(x)) => v.push(*x),
                (ColumnData::Priority(v), Cell::Priority(p)) => v.push(*p),
                _ => unreachable!("kinds were checked above"),
            }
        }
        self.rows += 1;
        Ok(())
    }

    /// Appends one control step to a trace made by [`Trace::standard`].
    pub fn push_step(&mut self, step: &TraceRow<'_>) -> Result<(), TraceError> {
        let m = |a: &Matrix3<f64>| {
            [
                a[(0, 0)],
                a[(0, 1)],
                a[(0, 2)],
                a[(1, 1)],
                a[(1, 2)],
                a[(2, 2)],
            ]
        };
        let mut cells = Vec::with_capacity(STANDARD_COLUMNS.len() + step.extra.len());
        cells.push(Cell::Number(step.t));
        cells.push(Cell::Priority(step.priority));
        for x in [
            step.manip_dist,
            step.pos_err,
            step.com_err,
            step.feet_drift,
            step.base_pose.translation.z,
        ] {
            cells.push(Cell::Number(x));
        }
        cells.extend(m(&step.m).map(Cell::Number));
        cells.extend(m(&step.md).map(Cell::Number));
        let p = &step.base_pose.translation;
        let q = step.base_pose.rotation.quaternion();
        cells.extend([p.x, p.y, q.w, q.i, q.j, q.k].map(Cell::Number));
        cells.extend(step.extra.iter().map(|&x| Cell::Number(x)));
        let standard = self
            .columns
            .iter()
            .take(STANDARD_COLUMNS.len())
            .map(|c| c.name.as_str())
            .eq(STANDARD_COLUMNS);
        if !standard {
            return Err(TraceError::Columns(
                "push_step needs a trace made by Trace::standard".to_string(),
            ));
        }
        self.push_row(&cells)
    }

    /// The CSV text of the trace: a header line, then one line per row.
    pub fn to_csv_string(&self) -> String {
        let mut out = String::with_capacity(64 + self.rows * self.columns.len() * 12);
        let header: Vec<&str> = self.column_names().collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for row in 0..self.rows {
            for (k, column) in self.columns.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                match &column.data {
                    ColumnData::Number(v) => format_number(&mut out, v[row]),
                    ColumnData::Priority(v) => out.push_str(v[row].as_str()),
                }
            }
            out.push('\n');
        }
        out
    }

    /// Writes the trace as CSV to `path`, atomically.
    pub fn write_csv(&self, path: &Path) -> Result<(), TraceError> {
        write_text(path, &self.to_csv_string())
    }

    /// Reads a trace CSV file.
    pub fn read_csv(path: &Path) -> Result<Trace, TraceError> {
        let text = read_text(path)?;
        Trace::from_csv_str(&text, path)
    }

    /// Parses trace CSV text; `path` names the source in errors.
    pub fn from_csv_str(text: &str, path: &Path) -> Result<Trace, TraceError> {
        let path_buf = || PathBuf::from(path);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .from_reader(text.as_bytes());
        let header = reader
            .headers()
            .map_err(|e| TraceError::Csv {
                path: path_buf(),
                row: 0,
                message: e.to_string(),
            })?
            .clone();
        if header.is_empty() || (header.len() == 1 && header[0].is_empty()) {
            return Err(TraceError::Header {
                path: path_buf(),
                message: "the file is empty (no header line)".to_string(),
            });
        }
        let names: Vec<&str> = header.iter().collect();
        let mut trace = Trace::new(&names).map_err(|e| TraceError::Header {
            path: path_buf(),
            message: match e {
                TraceError::Columns(m) => m,
                other => other.to_string(),
            },
        })?;
        let mut cells = Vec::with_capacity(names.len());
        for (i, record) in reader.records().enumerate() {
            let row = i + 1;
            let record = record.map_err(|e| TraceError::Csv {
                path: path_buf(),
                row,
                message: e.to_string(),
            })?;
            if record.len() != names.len() {
                return Err(TraceError::RowLength {
                    path: path_buf(),
                    row,
                    expected: names.len(),
                    found: record.len(),
                });
            }
            cells.clear();
            for (field, column) in record.iter().zip(&trace.columns) {
                let cell_err = |message: String| TraceError::Cell {
                    path: path_buf(),
                    row,
                    column: column.name.clone(),
                    message,
                };
                let cell = match column.data {
                    ColumnData::Number(_) => {
                        let x: f64 = field
                            .trim()
                            .parse()
                            .map_err(|_| cell_err(format!("`{field}` is not a number")))?;
                        if !x.is_finite() {
                            return Err(cell_err(format!("`{field}` is not finite")));
                        }
                        Cell::Number(x)
                    }
                    ColumnData::Priority(_) => {
                        Cell::Priority(Priority::parse(field.trim()).ok_or_else(|| {
                            cell_err(format!(
                                "`{field}` is not a priority (manipulability or position)"
                            ))
                        })?)
                    }
                };
                cells.push(cell);
            }
            trace.push_row(&cells).map_err(|e| match e {
                TraceError::Push {
                    row,
                    column,
                    message,
                } => TraceError::Cell {
                    path: path_buf(),
                    row,
                    column,
                    message,
                },
                other => other,
            })?;
        }
        Ok(trace)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(t: f64, priority: Priority, extra: &[f64]) -> TraceRow<'_> {
        TraceRow {
            t,
            priority,
            manip_dist: 1.0 / (1.0 + t),
            pos_err: 0.1 * t + 1e-9,
            com_err: 3e-7,
            feet_drift: 0.002,
            base_pose: Isometry3::translation(0.1, -0.2, 0.8),
            m: Matrix3::new(0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.1),
            md: Matrix3::new(0.25, 0.0, 0.0, 0.0, 0.15, 0.0, 0.0, 0.0, 1e17),
            extra,
        }
    }

    #[test]
    fn csv_round_trip_is_exact() {
        let mut trace = Trace::standard(&["q.torso_yaw", "q.j_arm1_1"]).unwrap();
        for k in 0..50 {
            let t = k as f64 * 0.01;
            let p = if t < 0.2 {
                Priority::Manipulability
            } else {
                Priority::Position
            };
            let extra = [(t * 7.3).sin(), -1.0 / 3.0];
            trace.push_step(&step(t, p, &extra)).unwrap();
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trace.csv");
        trace.write_csv(&path).unwrap();
        let back = Trace::read_csv(&path).unwrap();
        assert_eq!(back, trace);
        assert_eq!(back.len(), 50);
        let header = std::fs::read_to_string(&path).unwrap();
        assert!(header.starts_with(
            "t,priority,manip_dist,pos_err,com_err,feet_drift,base_z,m_xx,m_xy,m_xz,m_yy,m_yz,\
             m_zz,md_xx,md_xy,md_xz,md_yy,md_yz,md_zz,base_x,base_y,base_qw,base_qx,base_qy,\
             base_qz,q.torso_yaw,q.j_arm1_1\n0,manipulability,1,"
        ));
        assert_eq!(back.priorities().unwrap()[25], Priority::Position);
        let m = back.matrix("m", 3).unwrap();
        assert_eq!(m, m.transpose());
        assert_eq!(m[(0, 2)], -0.02);
        assert_eq!(back.matrix("md", 0).unwrap()[(2, 2)], 1e17);
    }

    #[test]
    fn pushing_bad_rows_is_rejected_and_leaves_the_trace_unchanged() {
        let mut trace = Trace::new(&["t", "priority", "x"]).unwrap();
        let p = Cell::Priority(Priority::Position);
        trace
            .push_row(&[Cell::Number(0.0), p, Cell::Number(1.0)])
            .unwrap();
        let before = trace.clone();
        let e = trace
            .push_row(&[Cell::Number(0.1), p, Cell::Number(f64::NAN)])
            .unwrap_err();
        assert_eq!(e.to_string(), "trace row 2, column `x`: NaN is not finite");
        let e = trace
            .push_row(&[Cell::Number(0.0), p, Cell::Number(1.0)])
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "trace row 2, column `t`: time 0 does not increase (previous row: 0)"
        );
        let e = trace.push_row(&[Cell::Number(0.1), p]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "trace row 2, column `x`: 2 cells for 3 columns"
        );
        let e = trace
            .push_row(&[Cell::Number(0.1), Cell::Number(2.0), Cell::Number(1.0)])
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "trace row 2, column `priority`: the priority column got the number 2"
        );
        assert_eq!(trace, before);
    }

    #[test]
    fn invalid_column_sets_are_rejected() {
        let e = Trace::new(&["time", "x"]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "trace columns: the first column must be `t`, found `time`"
        );
        let e = Trace::new(&["t", "x", "x"]).unwrap_err();
        assert_eq!(e.to_string(), "trace columns: column `x` appears twice");
        let e = Trace::standard(&["pos_err"]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "trace columns: column `pos_err` appears twice"
        );
        let e = Trace::new(&["t", "a b"]).unwrap_err();
        assert!(
            e.to_string()
                .contains("column 2 has the invalid name `a b`")
        );
        let mut plain = Trace::new(&["t", "x"]).unwrap();
        let e = plain
            .push_step(&step(0.0, Priority::Position, &[]))
            .unwrap_err();
        assert!(e.to_string().contains("Trace::standard"));
    }

    fn read_err(text: &str) -> String {
        Trace::from_csv_str(text, Path::new("run/trace.csv"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn reader_errors_name_file_row_and_column() {
        assert_eq!(
            read_err("t,priority,x\n0,position,1\n0.1,position,abc\n"),
            "run/trace.csv: row 2, column `x`: `abc` is not a number"
        );
        assert_eq!(
            read_err("t,priority,x\n0,sideways,1\n"),
            "run/trace.csv: row 1, column `priority`: `sideways` is not a priority \
             (manipulability or position)"
        );
        assert_eq!(
            read_err("t,priority,x\n0,position,1\n0.1,position\n"),
            "run/trace.csv: row 2: 2 fields, the header has 3"
        );
        assert_eq!(
            read_err("t,x\n0,1\n0,2\n"),
            "run/trace.csv: row 2, column `t`: time 0 does not increase (previous row: 0)"
        );
        assert_eq!(
            read_err("t,x\n0,inf\n"),
            "run/trace.csv: row 1, column `x`: `inf` is not finite"
        );
        assert_eq!(
            read_err("x,t\n0,1\n"),
            "run/trace.csv: header: the first column must be `t`, found `x`"
        );
        assert_eq!(
            read_err(""),
            "run/trace.csv: header: the file is empty (no header line)"
        );
        let missing = Trace::read_csv(Path::new("/nonexistent/trace.csv")).unwrap_err();
        assert!(missing.to_string().starts_with("/nonexistent/trace.csv: "));
    }

    #[test]
    fn column_lookup_errors() {
        let trace = Trace::new(&["t", "x"]).unwrap();
        assert_eq!(
            trace.numbers("y").unwrap_err().to_string(),
            "trace has no column `y`"
        );
        assert_eq!(
            trace.priorities().unwrap_err().to_string(),
            "trace has no column `priority`"
        );
        assert!(trace.matrix("m", 0).is_err());
        assert!(trace.has_column("x") && !trace.has_column("y"));
    }
}
