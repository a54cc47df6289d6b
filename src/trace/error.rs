//! The errors of the trace module: every one names the file, and where it applies the
//! row (1-based data row, the header not counted) and the column.

use std::path::{Path, PathBuf};

use crate::io::write_atomic;

/// An error reading, writing or building a trace or a summary.
#[derive(Debug, thiserror::Error)]
pub enum TraceError {
    /// The file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The CSV layer failed (malformed quoting, invalid UTF-8, ...).
    #[error("{}: row {row}: {message}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The data row (1-based), 0 for the header.
        row: usize,
        /// What the CSV reader said.
        message: String,
    },
    /// The header is not a valid trace header.
    #[error("{}: header: {message}", path.display())]
    Header {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// A row has the wrong number of fields.
    #[error("{}: row {row}: {found} fields, the header has {expected}", path.display())]
    RowLength {
        /// The file.
        path: PathBuf,
        /// The data row (1-based).
        row: usize,
        /// Number of columns in the header.
        expected: usize,
        /// Number of fields in the row.
        found: usize,
    },
    /// A cell could not be parsed, or holds a value its column does not allow.
    #[error("{}: row {row}, column `{column}`: {message}", path.display())]
    Cell {
        /// The file.
        path: PathBuf,
        /// The data row (1-based).
        row: usize,
        /// The column name.
        column: String,
        /// What is wrong with the cell.
        message: String,
    },
    /// A row pushed into a trace in memory does not fit its columns.
    #[error("trace row {row}, column `{column}`: {message}")]
    Push {
        /// The row that was being pushed (1-based).
        row: usize,
        /// The offending column (or the first one missing).
        column: String,
        /// What is wrong.
        message: String,
    },
    /// A trace built in memory has an invalid set of columns.
    #[error("trace columns: {0}")]
    Columns(String),
    /// A column asked for by name does not exist.
    #[error("trace has no column `{0}`")]
    MissingColumn(String),
    /// A summary file could not be parsed.
    #[error("{}: {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The JSON error with its line and column.
        message: String,
    },
    /// Statistics of an empty series, or of series of different lengths.
    #[error("error statistics: {0}")]
    Statistics(String),
}

/// The text of the file at `path`; [`TraceError::Io`] naming it when it cannot be read.
pub(crate) fn read_text(path: &Path) -> Result<String, TraceError> {
    std::fs::read_to_string(path).map_err(|source| TraceError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `text` to `path` atomically ([`write_atomic`]); [`TraceError::Io`] naming the
/// file when it cannot be written.
pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), TraceError> {
    write_atomic(path, text.as_bytes()).map_err(|source| TraceError::Io {
        path: path.to_path_buf(),
        source,
    })
}
