//! Errors of reading and validating scenarios: each names the file, and where known the
//! line and the key.

use std::fmt;
use std::path::{Path, PathBuf};

use super::keys::KeyLines;
use crate::robot::RobotError;

/// An error in a scenario file.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{}: cannot read the scenario: {source}", file.display())]
    Read {
        /// The scenario file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The YAML does not fit the schema (syntax, unknown key, wrong type, ...).
    #[error("{}:{line}:{column}: {}{message}", file.display(), KeyPrefix(key))]
    Parse {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line (0 when unknown).
        line: u64,
        /// 1-based column (0 when unknown).
        column: u64,
        /// The dotted key at that place, when one could be located.
        key: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// A value is out of range or inconsistent with the others.
    #[error("{}{}: key `{key}`{}: {message}", file.display(), LinePrefix(*line), SetBy(set_by))]
    Invalid {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line of the key, when the key is written in the file.
        line: Option<u64>,
        /// The dotted key.
        key: String,
        /// The command-line override that gave the key its value (`--set KEY=VALUE`),
        /// when it did not come from the file.
        set_by: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// The robot's description (`robot.yaml` beside the URDF of `robot.urdf`) cannot be read
    /// or does not fit the URDF.
    #[error("{}{}: key `robot.urdf`{}: {source}", file.display(), LinePrefix(*line), SetBy(set_by))]
    Robot {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line of `robot.urdf`, when written in the file.
        line: Option<u64>,
        /// The `--set` override that gave `robot.urdf`, when it did not come from the file.
        set_by: Option<String>,
        /// What is wrong with the description (boxed: a scenario error stays small).
        #[source]
        source: Box<RobotError>,
    },
    /// A `--set KEY=VALUE` override that cannot be applied.
    #[error("{}: --set `{item}`: {message}", file.display())]
    Set {
        /// The scenario file the override applies to.
        file: PathBuf,
        /// The override as given.
        item: String,
        /// What is wrong, and what to give instead.
        message: String,
    },
    /// A dotted key given to [`set_key`](super::set_key) does not fit the schema.
    #[error("scenario key `{key}`: {message}")]
    Key {
        /// The dotted key.
        key: String,
        /// What is wrong.
        message: String,
    },
}

struct KeyPrefix<'a>(&'a Option<String>);

impl fmt::Display for KeyPrefix<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(key) => write!(f, "key `{key}`: "),
            None => Ok(()),
        }
    }
}

struct SetBy<'a>(&'a Option<String>);

impl fmt::Display for SetBy<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(item) => write!(f, " (from `--set {item}`)"),
            None => Ok(()),
        }
    }
}

struct LinePrefix(Option<u64>);

impl fmt::Display for LinePrefix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(line) => write!(f, ":{line}"),
            None => Ok(()),
        }
    }
}

impl ScenarioError {
    /// The error of a non-finite number (`.nan`, `.inf`) at `key` of a scenario file, if
    /// the text holds one: no key of the schema accepts one.
    pub(super) fn non_finite(file: &Path, lines: &KeyLines) -> Option<Self> {
        lines
            .non_finite()
            .map(|(key, line, text)| ScenarioError::Invalid {
                file: file.to_path_buf(),
                line: Some(line),
                key: key.to_string(),
                set_by: None,
                message: format!("must be a finite number, got {text}"),
            })
    }

    /// Turns a serde-saphyr error into a [`ScenarioError::Parse`], locating the key written
    /// on the error's line.
    pub(super) fn from_yaml(file: &Path, lines: &KeyLines, err: &serde_saphyr::Error) -> Self {
        // The location is given once, in front.
        let (line, column, message) = crate::io::yaml_error_parts(err);
        ScenarioError::Parse {
            file: file.to_path_buf(),
            line,
            column,
            key: lines.key_at_line(line),
            message,
        }
    }
}
