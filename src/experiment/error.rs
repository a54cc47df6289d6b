//! Errors of a run that stop it before its control loop (a failure inside the loop is
//! recorded in the outputs instead, see [`super::RunReport`]). Every variant keeps the error
//! it comes from as its source.

use std::path::PathBuf;

use crate::human::DemonstrationsError;
use crate::human::synthetic::SyntheticError;
use crate::kinematics::KinematicsError;
use crate::learning::LearnError;
use crate::robot::RobotError;
use crate::scenario::ScenarioError;
use crate::sim::SimError;
use crate::trace::TraceError;

/// An error that prevents a run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The robot model could not be built or evaluated.
    #[error("kinematics: {0}")]
    Kinematics(#[from] KinematicsError),
    /// A joint group named by the scenario does not exist.
    #[error("kinematics: unknown joint group `{0}`")]
    UnknownJointGroup(String),
    /// Task c5 needs the robot's right and left hands as its end-effectors.
    #[error(
        "task c5 holds the load with the right and the left hand, but no end-effector is the {side} hand (`hands.{side}` of {})",
        file.display()
    )]
    MissingHand {
        /// The side without an end-effector.
        side: &'static str,
        /// The robot description.
        file: PathBuf,
    },
    /// The robot description could not be read or does not fit its URDF.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// The start posture cannot be moved into the robot's operational ranges.
    #[error("robot.posture `{posture}`: {source}")]
    StartPosture {
        /// The posture's name.
        posture: String,
        /// What failed.
        source: super::StartPostureError,
    },
    /// The demonstrations file could not be read or used.
    #[error("demonstrations: {0}")]
    Demonstrations(#[from] DemonstrationsError),
    /// The synthetic participant could not produce its demonstrations.
    #[error("demonstrations: {0}")]
    Synthetic(#[from] SyntheticError),
    /// The demonstrations could not be turned into training data (an action they lack).
    #[error("learning: {0}")]
    TrainingData(#[source] DemonstrationsError),
    /// Learning or the desired profile failed.
    #[error("learning: {0}")]
    Learning(#[from] LearnError),
    /// The simulated world could not be built.
    #[error("simulation: {0}")]
    Simulation(#[from] SimError),
    /// An output could not be written.
    #[error("{}: {source}", path.display())]
    Output {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An output of an earlier run could not be removed.
    #[error(
        "{}: cannot remove this output of an earlier run ({source}): remove it, or give another output folder",
        path.display()
    )]
    StaleOutput {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A summary file could not be written (the trace module's error names the file).
    #[error(transparent)]
    SummaryFile(TraceError),
    /// The trace or the summary of a run could not be built.
    #[error("{}: {source}", path.display())]
    Trace {
        /// The file it was meant for.
        path: PathBuf,
        /// The trace module's error.
        source: TraceError,
    },
    /// An observer of the run failed (its file, and its own error).
    #[error("{}: {source}", path.display())]
    Observer {
        /// The file the observer writes.
        path: PathBuf,
        /// The observer's error.
        source: crate::observe::ObserverError,
    },
}
