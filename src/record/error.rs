//! The errors of writing or reading a recording.

use std::path::PathBuf;

use crate::scene;

/// A recording could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The Rerun SDK refused data or the file.
    #[error("rerun: {0}")]
    Rerun(String),
    /// The robot's shapes could not be built.
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    /// The file could not be written, renamed or read.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

pub(super) fn rerun_error(e: impl std::fmt::Display) -> RecordError {
    RecordError::Rerun(e.to_string())
}
