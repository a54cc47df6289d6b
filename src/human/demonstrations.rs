//! The demonstration file format, read and written by every command that handles human
//! manipulability (`demos`, `analyze`, `learn`).
//!
//! A demonstration file is CSV with one row per manipulability sample. It starts with
//! comment lines `# key: value`; four keys are required:
//!
//! ```text
//! # kind: velocity          (velocity | force: M = J J^T or M_F = M^-1, method.md section 3)
//! # arms: single            (single | dual: one arm, or both arms holding one object, eq. 9)
//! # frame: shoulder         (shoulder | neck: the frame of the ellipsoid, x forward, y left, z up)
//! # task: SM                (SL | SM | SH | C5 | C10)
//! ```
//!
//! Any other `# key: value` line (seed, stature, source, ...) is provenance, kept in order.
//! Then the header and the rows:
//!
//! ```text
//! trial,action,t,m_xx,m_xy,m_xz,m_yy,m_yz,m_zz
//! 0,Re,0,0.061,0.002,-0.010,0.052,0.004,0.013
//! ```
//!
//! `trial` is a non-negative integer, `action` one of the task's action codes, `t` the time
//! normalized to [0, 1] over the trial *after* per-action equal subsampling (sample i of the
//! N samples of a trial has `t = i / (N - 1)`, see [`normalized_times`]), and the six unique
//! entries of the symmetric 3 x 3 ellipsoid matrix, which must be positive definite. Within a
//! trial, rows follow the task's action order and `t` never decreases. Columns may come in
//! any order; extra columns are ignored.

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use nalgebra::Matrix3;

use super::task::{Action, CodeError, DemonstratedTask};

/// Which ellipsoid the samples are (method.md section 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EllipsoidKind {
    /// Velocity manipulability `M = J J^T`.
    Velocity,
    /// Force manipulability `M_F = M^-1`.
    Force,
}

/// One arm, or both arms holding one rigid object (paper eq. 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Arms {
    /// A single arm's hand.
    Single,
    /// The two hands in a tight grasp of one object: `M_d = G^+T J_d J_d^T G^+`.
    Dual,
}

/// The frame the ellipsoids are expressed in (x forward, y left, z up).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Frame {
    /// Centred at the shoulder joint of the arm (single-arm ellipsoids).
    Shoulder,
    /// Centred at the neck, between the shoulders (dual-arm ellipsoids).
    Neck,
}

macro_rules! header_enum {
    ($ty:ident, $key:literal, $($variant:ident => $code:literal),+) => {
        impl $ty {
            /// The header value (`# key: value`).
            pub fn code(self) -> &'static str {
                match self { $($ty::$variant => $code),+ }
            }
        }
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.code())
            }
        }
        impl FromStr for $ty {
            type Err = String;
            /// Parses the header value, any case.
            fn from_str(s: &str) -> Result<Self, String> {
                $(if s.trim().eq_ignore_ascii_case($code) { return Ok($ty::$variant); })+
                Err(concat!($($code, " | "),+).trim_end_matches(" | ").to_string())
            }
        }
    };
}

header_enum!(EllipsoidKind, "kind", Velocity => "velocity", Force => "force");
header_enum!(Arms, "arms", Single => "single", Dual => "dual");
header_enum!(Frame, "frame", Shoulder => "shoulder", Neck => "neck");

/// One manipulability sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Trial (demonstration) number.
    pub trial: usize,
    /// The action the sample belongs to.
    pub action: Action,
    /// Normalized time in [0, 1] over the trial.
    pub t: f64,
    /// The ellipsoid, symmetric positive definite.
    pub m: Matrix3<f64>,
}

/// Where a set of demonstrations was read from: used to name the file and line in errors
/// found after reading (alignment checks).
#[derive(Debug, Clone, PartialEq)]
pub struct Origin {
    /// The file.
    pub path: PathBuf,
    /// `lines[i]` is the 1-based line of the file that holds `samples[i]`.
    pub lines: Vec<usize>,
}

/// A set of demonstrations of one task: the header and the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstrations {
    /// Velocity or force ellipsoids.
    pub kind: EllipsoidKind,
    /// Single or dual arm.
    pub arms: Arms,
    /// The frame of the ellipsoids.
    pub frame: Frame,
    /// The task demonstrated.
    pub task: DemonstratedTask,
    /// Further `# key: value` header lines (seed, stature, source, ...), in file order.
    pub provenance: Vec<(String, String)>,
    /// The samples, in file order.
    pub samples: Vec<Sample>,
    /// The file they were read from, `None` when built in memory.
    pub origin: Option<Origin>,
}

/// How the samples of every trial line up: the same actions with the same number of
/// samples each, in the same order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Alignment {
    /// The trial numbers, in order of first appearance.
    pub trials: Vec<usize>,
    /// Every action with its number of samples per trial, in task order.
    pub actions: Vec<(Action, usize)>,
    /// `indices[k]` are the indices into `samples` of trial `trials[k]`, in order.
    pub indices: Vec<Vec<usize>>,
}

impl Alignment {
    /// Number of samples of one trial.
    pub fn samples_per_trial(&self) -> usize {
        self.actions.iter().map(|(_, n)| n).sum()
    }
}

/// The columns of a demonstration file, in the order mantra writes them.
pub const COLUMNS: [&str; 9] = [
    "trial", "action", "t", "m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz",
];

/// What can be wrong with a demonstration file. Every variant names the file; those about
/// a sample name its line (1-based, counting the comment lines).
#[derive(Debug, thiserror::Error)]
pub enum DemonstrationsError {
    /// The file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A required header comment (`# kind: ...`) is absent.
    #[error("{}: missing header comment `# {key}: ...`", path.display())]
    MissingHeader {
        /// The file.
        path: PathBuf,
        /// kind, arms, frame or task.
        key: &'static str,
    },
    /// A header comment has a value mantra does not know.
    #[error("{}: line {line}: `# {key}: {value}` is not one of {expected}", path.display())]
    BadHeader {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// The key.
        key: &'static str,
        /// The value found.
        value: String,
        /// The accepted values.
        expected: String,
    },
    /// The header row lacks a column.
    #[error("{}: missing column `{column}` (the header row must name {})", path.display(), COLUMNS.join(", "))]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The column.
        column: &'static str,
    },
    /// A row the CSV reader rejects (wrong number of fields, invalid UTF-8).
    #[error("{}: line {line}: {message}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// What the CSV reader said.
        message: String,
    },
    /// A field that should be a number is not one (or is not finite).
    #[error("{}: line {line}: {column} = {value:?} is not a finite number", path.display())]
    NotNumeric {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// The column.
        column: &'static str,
        /// The field.
        value: String,
    },
    /// An action code that mantra does not know.
    #[error("{}: line {line}: {source}", path.display())]
    UnknownAction {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// The unknown code.
        source: CodeError,
    },
    /// An action that the task does not have.
    #[error("{}: line {line}: action {action} is not part of task {task}", path.display())]
    ActionNotInTask {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// The action.
        action: Action,
        /// The task.
        task: DemonstratedTask,
    },
    /// A row out of order within its trial (action order or time going backwards).
    #[error("{}: line {line}: trial {trial}: {message}", path.display())]
    OutOfOrder {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// The trial.
        trial: usize,
        /// What is out of order.
        message: String,
    },
    /// A time outside [0, 1].
    #[error("{}: line {line}: t = {t} is outside [0, 1]", path.display())]
    TimeOutOfRange {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// The time.
        t: f64,
    },
    /// A sample that is not symmetric positive definite.
    #[error("{}: line {line}: the ellipsoid is not positive definite ({detail})", path.display())]
    NotSpd {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// Why.
        detail: String,
    },
    /// The file has a header but no sample.
    #[error("{}: no samples", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// Trials that do not line up sample by sample, where alignment is needed.
    #[error(
        "{}: line {line}: trial {trial} has {found} samples of action {action}, \
         trial {first_trial} has {expected}: trials must have equal length per action", path.display()
    )]
    UnequalTrials {
        /// The file.
        path: PathBuf,
        /// The first line of the offending trial's action (0 when built in memory).
        line: usize,
        /// The offending trial.
        trial: usize,
        /// The first trial, the reference.
        first_trial: usize,
        /// The action.
        action: Action,
        /// Samples of the action in the first trial.
        expected: usize,
        /// Samples in the offending trial.
        found: usize,
    },
    /// A requested action absent from the demonstrations.
    #[error("{}: action {action} requested but no sample of it in the demonstrations", path.display())]
    ActionAbsent {
        /// The file.
        path: PathBuf,
        /// The action.
        action: Action,
    },
}

/// The normalized times of `n` equally spaced samples of one trial: `t_i = i / (n - 1)`
/// (a single sample gets `t = 0`).
pub fn normalized_times(n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![0.0; n];
    }
    let last = (n - 1) as f64;
    (0..n).map(|i| i as f64 / last).collect()
}

/// Checks that a matrix read from a file is a usable ellipsoid ([`crate::spd::check_spd`]:
/// finite, symmetric, positive definite); the detail names what is wrong.
fn spd_check(m: &Matrix3<f64>) -> Result<(), String> {
    crate::spd::check_spd(m).map_err(|e| match e {
        crate::spd::SpdError::NotPositiveDefinite { eigenvalue } => {
            format!("smallest eigenvalue {eigenvalue:e}")
        }
        other => other.to_string(),
    })
}

/// The header comments of a demonstration file: the four required keys and the
/// provenance.
struct Header {
    kind: EllipsoidKind,
    arms: Arms,
    frame: Frame,
    task: DemonstratedTask,
    provenance: Vec<(String, String)>,
}

impl Header {
    /// Reads the `# key: value` lines before the first row (blank lines and comments
    /// without a colon are skipped). A known key with an unknown value is refused at its
    /// line; then a required key that is absent, in the order kind, arms, frame, task.
    fn read(text: &str, path: &Path) -> Result<Header, DemonstrationsError> {
        let mut kind = None;
        let mut arms = None;
        let mut frame = None;
        let mut task = None;
        let mut provenance = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            let Some(comment) = line.strip_prefix('#') else {
                if line.is_empty() {
                    continue;
                }
                break;
            };
            let Some((key, value)) = comment.split_once(':') else {
                continue;
            };
            let (key, value) = (key.trim(), value.trim());
            let bad = |key: &'static str, expected: String| DemonstrationsError::BadHeader {
                path: path.to_path_buf(),
                line: i + 1,
                key,
                value: value.to_string(),
                expected,
            };
            match key {
                "kind" => kind = Some(value.parse::<EllipsoidKind>().map_err(|e| bad("kind", e))?),
                "arms" => arms = Some(value.parse::<Arms>().map_err(|e| bad("arms", e))?),
                "frame" => frame = Some(value.parse::<Frame>().map_err(|e| bad("frame", e))?),
                "task" => {
                    task = Some(
                        value
                            .parse::<DemonstratedTask>()
                            .map_err(|_| bad("task", "SL | SM | SH | C5 | C10".to_string()))?,
                    )
                }
                _ => provenance.push((key.to_string(), value.to_string())),
            }
        }
        let missing = |key| DemonstrationsError::MissingHeader {
            path: path.to_path_buf(),
            key,
        };
        Ok(Header {
            kind: kind.ok_or_else(|| missing("kind"))?,
            arms: arms.ok_or_else(|| missing("arms"))?,
            frame: frame.ok_or_else(|| missing("frame"))?,
            task: task.ok_or_else(|| missing("task"))?,
            provenance,
        })
    }
}

/// A row the CSV reader rejects, at the line it names (0 when it names none).
fn csv_error(path: &Path, e: csv::Error) -> DemonstrationsError {
    DemonstrationsError::Csv {
        path: path.to_path_buf(),
        line: e.position().map(|pos| pos.line() as usize).unwrap_or(0),
        message: e.to_string(),
    }
}

/// The position in the header row of every column of [`COLUMNS`], in that order; the first
/// column absent is refused.
fn column_positions(
    reader: &mut csv::Reader<&[u8]>,
    path: &Path,
) -> Result<[usize; 9], DemonstrationsError> {
    let headers = reader.headers().map_err(|e| csv_error(path, e))?;
    let mut col = [0usize; 9];
    for (k, name) in COLUMNS.iter().enumerate() {
        col[k] =
            headers
                .iter()
                .position(|h| h == *name)
                .ok_or(DemonstrationsError::MissingColumn {
                    path: path.to_path_buf(),
                    column: name,
                })?;
    }
    Ok(col)
}

/// Reads every sample row ([`read_row`]), each checked against the previous row of its
/// trial ([`check_order`]): the samples and the line of each.
fn read_samples(
    reader: &mut csv::Reader<&[u8]>,
    col: &[usize; 9],
    task: DemonstratedTask,
    path: &Path,
) -> Result<(Vec<Sample>, Vec<usize>), DemonstrationsError> {
    let mut samples = Vec::new();
    let mut lines = Vec::new();
    // Per trial: (last action index in the task, last t).
    let mut last: std::collections::HashMap<usize, (usize, f64)> = Default::default();
    for record in reader.records() {
        let record = record.map_err(|e| csv_error(path, e))?;
        let line = record
            .position()
            .map(|pos| pos.line() as usize)
            .unwrap_or(0);
        let (sample, action_index) = read_row(&record, col, task, path, line)?;
        if let Some(&previous) = last.get(&sample.trial) {
            check_order(previous, action_index, &sample, task, path, line)?;
        }
        last.insert(sample.trial, (action_index, sample.t));
        samples.push(sample);
        lines.push(line);
    }
    Ok((samples, lines))
}

/// One sample row, its fields at the positions `col` of [`COLUMNS`]: the sample and the
/// index of its action in the task. Refused, in this order: a trial that is not a
/// non-negative integer, an unknown action, an action not in the task, a time that is not
/// a finite number in [0, 1], a matrix entry that is not a finite number, and an ellipsoid
/// `[[m_xx, m_xy, m_xz], [m_xy, m_yy, m_yz], [m_xz, m_yz, m_zz]]` that is not symmetric
/// positive definite.
fn read_row(
    record: &csv::StringRecord,
    col: &[usize; 9],
    task: DemonstratedTask,
    path: &Path,
    line: usize,
) -> Result<(Sample, usize), DemonstrationsError> {
    let field = |k: usize| record.get(col[k]).unwrap_or("");
    let number = |k: usize| -> Result<f64, DemonstrationsError> {
        let s = field(k);
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(DemonstrationsError::NotNumeric {
                path: path.to_path_buf(),
                line,
                column: COLUMNS[k],
                value: s.to_string(),
            }),
        }
    };
    let trial = field(0)
        .parse::<usize>()
        .map_err(|_| DemonstrationsError::NotNumeric {
            path: path.to_path_buf(),
            line,
            column: "trial",
            value: field(0).to_string(),
        })?;
    let action =
        field(1)
            .parse::<Action>()
            .map_err(|source| DemonstrationsError::UnknownAction {
                path: path.to_path_buf(),
                line,
                source,
            })?;
    let action_index = task
        .action_index(action)
        .ok_or(DemonstrationsError::ActionNotInTask {
            path: path.to_path_buf(),
            line,
            action,
            task,
        })?;
    let t = number(2)?;
    if !(0.0..=1.0).contains(&t) {
        return Err(DemonstrationsError::TimeOutOfRange {
            path: path.to_path_buf(),
            line,
            t,
        });
    }
    let v: Vec<f64> = (3..9).map(number).collect::<Result<_, _>>()?;
    let m = Matrix3::new(v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]);
    spd_check(&m).map_err(|detail| DemonstrationsError::NotSpd {
        path: path.to_path_buf(),
        line,
        detail,
    })?;
    Ok((
        Sample {
            trial,
            action,
            t,
            m,
        },
        action_index,
    ))
}

/// Refuses a sample that goes back within its trial, after the trial's previous sample
/// `(action index, t)`: an action earlier in the task's order, or an earlier time.
fn check_order(
    (prev_action, prev_t): (usize, f64),
    action_index: usize,
    sample: &Sample,
    task: DemonstratedTask,
    path: &Path,
    line: usize,
) -> Result<(), DemonstrationsError> {
    let (action, t) = (sample.action, sample.t);
    let message = if action_index < prev_action {
        format!(
            "action {action} after {} breaks the order of task {task}",
            task.actions()[prev_action]
        )
    } else if t < prev_t {
        format!("t = {t} after t = {prev_t}: time goes backwards")
    } else {
        return Ok(());
    };
    Err(DemonstrationsError::OutOfOrder {
        path: path.to_path_buf(),
        line,
        trial: sample.trial,
        message,
    })
}

impl Demonstrations {
    /// Demonstrations built in memory, without provenance.
    pub fn new(
        kind: EllipsoidKind,
        arms: Arms,
        frame: Frame,
        task: DemonstratedTask,
        samples: Vec<Sample>,
    ) -> Self {
        Demonstrations {
            kind,
            arms,
            frame,
            task,
            provenance: Vec::new(),
            samples,
            origin: None,
        }
    }

    /// The file name used in error messages.
    fn path_label(&self) -> PathBuf {
        match &self.origin {
            Some(o) => o.path.clone(),
            None => PathBuf::from("<demonstrations in memory>"),
        }
    }

    fn line_of(&self, index: usize) -> usize {
        self.origin
            .as_ref()
            .and_then(|o| o.lines.get(index).copied())
            .unwrap_or(0)
    }

    /// Reads and validates a demonstration file.
    pub fn read(path: &Path) -> Result<Self, DemonstrationsError> {
        let text = std::fs::read_to_string(path).map_err(|source| DemonstrationsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates the text of a demonstration file; `path` names it in errors.
    /// The steps: the header comments, the columns of the header row, the sample rows.
    pub fn parse(text: &str, path: &Path) -> Result<Self, DemonstrationsError> {
        let header = Header::read(text, path)?;
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .has_headers(true)
            .from_reader(text.as_bytes());
        let columns = column_positions(&mut reader, path)?;
        let (samples, lines) = read_samples(&mut reader, &columns, header.task, path)?;
        if samples.is_empty() {
            return Err(DemonstrationsError::Empty {
                path: path.to_path_buf(),
            });
        }
        Ok(Demonstrations {
            kind: header.kind,
            arms: header.arms,
            frame: header.frame,
            task: header.task,
            provenance: header.provenance,
            samples,
            origin: Some(Origin {
                path: path.to_path_buf(),
                lines,
            }),
        })
    }

    /// The file's text: header comments, header row, one row per sample. Numbers are
    /// written in Rust's shortest round-trip form, so reading back gives the same values.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        out.push_str(&format!("# kind: {}\n", self.kind));
        out.push_str(&format!("# arms: {}\n", self.arms));
        out.push_str(&format!("# frame: {}\n", self.frame));
        out.push_str(&format!("# task: {}\n", self.task));
        for (k, v) in &self.provenance {
            out.push_str(&format!("# {k}: {v}\n"));
        }
        out.push_str(&COLUMNS.join(","));
        out.push('\n');
        for s in &self.samples {
            let m = &s.m;
            out.push_str(&format!(
                "{},{},{},{},{},{},{},{},{}\n",
                s.trial,
                s.action,
                s.t,
                m[(0, 0)],
                m[(0, 1)],
                m[(0, 2)],
                m[(1, 1)],
                m[(1, 2)],
                m[(2, 2)]
            ));
        }
        out
    }

    /// Writes the file atomically (see [`crate::io::write_atomic`]).
    pub fn write(&self, path: &Path) -> Result<(), DemonstrationsError> {
        crate::io::write_atomic(path, self.to_csv().as_bytes()).map_err(|source| {
            DemonstrationsError::Io {
                path: path.to_path_buf(),
                source,
            }
        })
    }

    /// The trial numbers in order of first appearance.
    pub fn trials(&self) -> Vec<usize> {
        let mut seen = Vec::new();
        for s in &self.samples {
            if !seen.contains(&s.trial) {
                seen.push(s.trial);
            }
        }
        seen
    }

    /// The actions present, in task order.
    pub fn actions(&self) -> Vec<Action> {
        self.task
            .actions()
            .iter()
            .copied()
            .filter(|a| self.samples.iter().any(|s| s.action == *a))
            .collect()
    }

    /// Checks that all trials line up sample by sample (same actions, same number of
    /// samples per action) and returns how; the error names the first offending trial.
    pub fn alignment(&self) -> Result<Alignment, DemonstrationsError> {
        let trials = self.trials();
        let Some(&first_trial) = trials.first() else {
            return Err(DemonstrationsError::Empty {
                path: self.path_label(),
            });
        };
        let indices: Vec<Vec<usize>> = trials
            .iter()
            .map(|&tr| {
                (0..self.samples.len())
                    .filter(|&i| self.samples[i].trial == tr)
                    .collect()
            })
            .collect();
        let count = |k: usize, a: Action| {
            indices[k]
                .iter()
                .filter(|&&i| self.samples[i].action == a)
                .count()
        };
        let all = self.actions();
        let actions: Vec<(Action, usize)> = all.iter().map(|&a| (a, count(0, a))).collect();
        for (k, &trial) in trials.iter().enumerate().skip(1) {
            for &(action, expected) in &actions {
                let found = count(k, action);
                if found != expected {
                    let first = indices[k]
                        .iter()
                        .find(|&&i| self.samples[i].action == action)
                        .or(indices[k].first())
                        .copied()
                        .unwrap_or(0);
                    return Err(DemonstrationsError::UnequalTrials {
                        path: self.path_label(),
                        line: self.line_of(first),
                        trial,
                        first_trial,
                        action,
                        expected,
                        found,
                    });
                }
            }
        }
        if let Some(&(action, _)) = actions.iter().find(|(_, n)| *n == 0) {
            // An action present in some trial but absent from the first one.
            let (k, i) = indices
                .iter()
                .enumerate()
                .find_map(|(k, idx)| {
                    idx.iter()
                        .find(|&&i| self.samples[i].action == action)
                        .map(|&i| (k, i))
                })
                .unwrap_or((0, 0));
            return Err(DemonstrationsError::UnequalTrials {
                path: self.path_label(),
                line: self.line_of(i),
                trial: trials[k],
                first_trial,
                action,
                expected: 0,
                found: count(k, action),
            });
        }
        Ok(Alignment {
            trials,
            actions,
            indices,
        })
    }

    /// The samples of the given actions only (kept in task order), with time renormalized
    /// to [0, 1] over that subset (method.md section 5): sample i of the N kept samples of
    /// a trial gets `t = i / (N - 1)`.
    pub fn select_actions(&self, actions: &[Action]) -> Result<Self, DemonstrationsError> {
        for &action in actions {
            if !self.samples.iter().any(|s| s.action == action) {
                return Err(DemonstrationsError::ActionAbsent {
                    path: self.path_label(),
                    action,
                });
            }
        }
        let keep: Vec<usize> = (0..self.samples.len())
            .filter(|&i| actions.contains(&self.samples[i].action))
            .collect();
        let mut samples: Vec<Sample> = keep.iter().map(|&i| self.samples[i].clone()).collect();
        for trial in self.trials() {
            let idx: Vec<usize> = (0..samples.len())
                .filter(|&i| samples[i].trial == trial)
                .collect();
            for (i, t) in idx.iter().zip(normalized_times(idx.len())) {
                samples[*i].t = t;
            }
        }
        let origin = self.origin.as_ref().map(|o| Origin {
            path: o.path.clone(),
            lines: keep
                .iter()
                .map(|&i| o.lines.get(i).copied().unwrap_or(0))
                .collect(),
        });
        Ok(Demonstrations {
            samples,
            origin,
            ..self.clone()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spd(a: f64, b: f64, c: f64) -> Matrix3<f64> {
        Matrix3::new(a, 0.01, 0.0, 0.01, b, 0.002, 0.0, 0.002, c)
    }

    fn example() -> Demonstrations {
        let mut samples = Vec::new();
        for trial in 0..2 {
            let t = normalized_times(4);
            for (i, action) in [Action::Pi, Action::Pi, Action::Ca, Action::Pl]
                .into_iter()
                .enumerate()
            {
                samples.push(Sample {
                    trial,
                    action,
                    t: t[i],
                    m: spd(0.1 + 0.013 * i as f64, 0.2 / 3.0, 0.3 + trial as f64),
                });
            }
        }
        let mut d = Demonstrations::new(
            EllipsoidKind::Force,
            Arms::Dual,
            Frame::Neck,
            DemonstratedTask::C5,
            samples,
        );
        d.provenance.push(("seed".into(), "541".into()));
        d
    }

    fn parse(text: &str) -> Result<Demonstrations, DemonstrationsError> {
        Demonstrations::parse(text, Path::new("demos.csv"))
    }

    const HEAD: &str = "# kind: velocity\n# arms: single\n# frame: shoulder\n# task: SM\n";

    #[test]
    fn write_then_read_gives_the_same_demonstrations() {
        let d = example();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.csv");
        d.write(&path).unwrap();
        let back = Demonstrations::read(&path).unwrap();
        assert_eq!(back.samples, d.samples);
        assert_eq!(
            (back.kind, back.arms, back.frame, back.task),
            (d.kind, d.arms, d.frame, d.task)
        );
        assert_eq!(back.provenance, d.provenance);
        // Line numbers: 5 comment lines, the header row, then the samples.
        assert_eq!(back.origin.unwrap().lines[0], 7);
        assert!(d.to_csv().starts_with(
            "# kind: force\n# arms: dual\n# frame: neck\n# task: C5\n# seed: 541\n\
             trial,action,t,m_xx,m_xy,m_xz,m_yy,m_yz,m_zz\n0,Pi,0,0.1,0.01,0,"
        ));
    }

    #[test]
    fn columns_may_come_in_any_order() {
        let text = format!(
            "{HEAD}action,trial,m_zz,m_yz,m_yy,m_xz,m_xy,m_xx,t,extra\nRe,3,3,0,2,0,0,1,0.5,x\n"
        );
        let d = parse(&text).unwrap();
        assert_eq!(d.samples[0].trial, 3);
        assert_eq!(d.samples[0].t, 0.5);
        assert_eq!(
            d.samples[0].m,
            Matrix3::from_diagonal(&[1.0, 2.0, 3.0].into())
        );
    }

    fn err(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn bad_files_give_errors_naming_file_and_line() {
        let cols = "trial,action,t,m_xx,m_xy,m_xz,m_yy,m_yz,m_zz\n";
        assert_eq!(
            err("# kind: velocity\n# arms: single\n# frame: shoulder\ntrial\n"),
            "demos.csv: missing header comment `# task: ...`"
        );
        assert_eq!(
            err("# kind: speed\n"),
            "demos.csv: line 1: `# kind: speed` is not one of velocity | force"
        );
        assert_eq!(
            err(&format!("{HEAD}trial,action,t,m_xx,m_xy,m_xz,m_yy,m_yz\n")),
            "demos.csv: missing column `m_zz` (the header row must name trial, action, t, \
             m_xx, m_xy, m_xz, m_yy, m_yz, m_zz)"
        );
        assert_eq!(
            err(&format!(
                "{HEAD}{cols}0,Re,0,1,0,0,1,0,1\n0,Re,0.5,1,0,abc,1,0,1\n"
            )),
            "demos.csv: line 7: m_xz = \"abc\" is not a finite number"
        );
        assert_eq!(
            err(&format!("{HEAD}{cols}0,Re,0,1,0,0,1,0,NaN\n")),
            "demos.csv: line 6: m_zz = \"NaN\" is not a finite number"
        );
        assert_eq!(
            err(&format!("{HEAD}{cols}0,Xy,0,1,0,0,1,0,1\n")),
            "demos.csv: line 6: unknown action code \"Xy\" (expected one of Re, Pi, Ca, Pl, \
             Fm, Sc, Rl)"
        );
        let c5 = HEAD.replace("SM", "C5");
        assert_eq!(
            err(&format!("{c5}{cols}0,Sc,0,1,0,0,1,0,1\n")),
            "demos.csv: line 6: action Sc is not part of task C5"
        );
        assert_eq!(
            err(&format!(
                "{HEAD}{cols}0,Re,0,1,0,0,1,0,1\n0,Pi,0.5,1,2,0,1,0,1\n"
            )),
            "demos.csv: line 7: the ellipsoid is not positive definite (smallest eigenvalue -1e0)"
        );
        assert_eq!(
            err(&format!("{HEAD}{cols}0,Re,1.5,1,0,0,1,0,1\n")),
            "demos.csv: line 6: t = 1.5 is outside [0, 1]"
        );
        assert_eq!(
            err(&format!(
                "{HEAD}{cols}0,Pi,0,1,0,0,1,0,1\n0,Re,0.5,1,0,0,1,0,1\n"
            )),
            "demos.csv: line 7: trial 0: action Re after Pi breaks the order of task SM"
        );
        assert_eq!(
            err(&format!(
                "{HEAD}{cols}0,Re,0.5,1,0,0,1,0,1\n0,Re,0.2,1,0,0,1,0,1\n"
            )),
            "demos.csv: line 7: trial 0: t = 0.2 after t = 0.5: time goes backwards"
        );
        assert!(
            err(&format!("{HEAD}{cols}0,Re,0.5,1,0,0,1,0\n")).starts_with("demos.csv: line 6: ")
        );
        assert_eq!(err(&format!("{HEAD}{cols}")), "demos.csv: no samples");
    }

    #[test]
    fn alignment_reports_the_offending_trial() {
        let d = example();
        let a = d.alignment().unwrap();
        assert_eq!(a.trials, vec![0, 1]);
        assert_eq!(
            a.actions,
            vec![(Action::Pi, 2), (Action::Ca, 1), (Action::Pl, 1)]
        );
        assert_eq!(a.indices[1], vec![4, 5, 6, 7]);
        assert_eq!(a.samples_per_trial(), 4);

        let mut short = d.clone();
        short.samples.remove(5);
        let text = short.to_csv();
        let read = parse(&text).unwrap();
        assert_eq!(
            read.alignment().unwrap_err().to_string(),
            "demos.csv: line 11: trial 1 has 1 samples of action Pi, trial 0 has 2: trials \
             must have equal length per action"
        );
        let mut missing = d.clone();
        missing
            .samples
            .retain(|s| !(s.trial == 0 && s.action == Action::Ca));
        assert!(matches!(
            missing.alignment().unwrap_err(),
            DemonstrationsError::UnequalTrials {
                trial: 1,
                action: Action::Ca,
                expected: 0,
                found: 1,
                ..
            }
        ));
    }

    #[test]
    fn selecting_actions_renormalizes_time_over_the_subset() {
        let d = example();
        let s = d.select_actions(&[Action::Ca, Action::Pi]).unwrap();
        assert_eq!(s.samples.len(), 6);
        let t: Vec<f64> = s.samples[..3].iter().map(|x| x.t).collect();
        assert_eq!(t, vec![0.0, 0.5, 1.0]);
        assert_eq!(s.samples[2].action, Action::Ca);
        assert_eq!(s.samples[2].m, d.samples[2].m);
        assert!(matches!(
            d.select_actions(&[Action::Fm]),
            Err(DemonstrationsError::ActionAbsent {
                action: Action::Fm,
                ..
            })
        ));
        assert_eq!(normalized_times(1), vec![0.0]);
        assert_eq!(normalized_times(3), vec![0.0, 0.5, 1.0]);
    }
}
