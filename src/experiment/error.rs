//! Errors of a run that stop it before its control loop (a failure inside the loop is
//! recorded in the outputs instead, see [`super::RunReport`]).

use std::path::PathBuf;

/// An error that prevents a run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// The robot model could not be built or evaluated.
    #[error("kinematics: {message}")]
    Kinematics {
        /// What went wrong.
        message: String,
    },
    /// The demonstrations could not be produced or read.
    #[error("demonstrations: {message}")]
    Demonstrations {
        /// What went wrong.
        message: String,
    },
    /// Learning or the desired profile failed.
    #[error("learning: {message}")]
    Learning {
        /// What went wrong.
        message: String,
    },
    /// The simulated world could not be built.
    #[error("simulation: {message}")]
    Simulation {
        /// What went wrong.
        message: String,
    },
    /// An output could not be written.
    #[error("{}: {message}", path.display())]
    Output {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}
