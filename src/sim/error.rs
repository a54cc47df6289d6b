//! Typed errors of the simulator: bad input when the world is built or commanded, and the
//! failures that stop a run (each naming the physics step at which it was detected).

use std::path::PathBuf;

use thiserror::Error;

/// Why a run stopped. The world keeps everything simulated up to (and including) the
/// physics step that failed; the caller keeps its own trace.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PhysicsFailure {
    /// A non-finite number appeared in the state.
    #[error("non-finite {what} at physics step {step} (t = {time:.4} s)")]
    NonFinite {
        /// Physics step index (1 for the first step).
        step: u64,
        /// Simulated time at the end of that step, s.
        time: f64,
        /// Which quantity, e.g. `base pose` or `joint j_arm1_4 position`.
        what: String,
    },
    /// The base height left the allowed band or the base tilted too far.
    #[error(
        "base fell at physics step {step} (t = {time:.4} s): height {height:.4} m (start {initial_height:.4} m), tilt {tilt_deg:.2} deg"
    )]
    Fall {
        /// Physics step index.
        step: u64,
        /// Simulated time, s.
        time: f64,
        /// Base origin height, m.
        height: f64,
        /// Initial base origin height, m.
        initial_height: f64,
        /// Angle between the base z axis and the world z axis, degrees.
        tilt_deg: f64,
    },
    /// A joint left its URDF range by more than the tolerance.
    #[error(
        "joint {joint} beyond its limit at physics step {step} (t = {time:.4} s): q = {q:.5}, range [{lower:.5}, {upper:.5}]"
    )]
    JointLimit {
        /// Physics step index.
        step: u64,
        /// Simulated time, s.
        time: f64,
        /// Joint name.
        joint: String,
        /// Joint position.
        q: f64,
        /// Lower URDF limit.
        lower: f64,
        /// Upper URDF limit.
        upper: f64,
    },
}

/// A `<mesh>` collision of a link that cannot be used: missing, unreadable, in a format
/// that is not read, or without volume. The simulator and the scene read meshes alike and
/// share it.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("link `{link}`: collision mesh {}: {message}", path.display())]
pub struct MeshError {
    /// The link whose `<collision>` names the mesh.
    pub link: String,
    /// The mesh file, resolved.
    pub path: PathBuf,
    /// What is wrong, and what to do.
    pub message: String,
}

/// Errors of the simulator.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// The URDF file could not be read or parsed.
    #[error("cannot read URDF {path}: {message}")]
    Urdf {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A `<mesh>` collision of a link cannot be loaded.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The URDF's structure is not usable (no single root, a loop, a missing link, ...).
    #[error("invalid robot description: {0}")]
    Robot(String),
    /// The initial posture could not be read (the kinematics' message).
    #[error("cannot set the initial posture: {0}")]
    Posture(String),
    /// A configuration value is out of range.
    #[error("invalid simulation setting `{key}`: {message}")]
    InvalidConfig {
        /// The offending key, e.g. `load.mass`.
        key: String,
        /// Why.
        message: String,
    },
    /// A link named in the configuration does not exist in the URDF.
    #[error("`{key}` names link `{link}`, which the URDF does not have")]
    UnknownLink {
        /// The configuration key, e.g. `links.feet[2]`.
        key: String,
        /// The link name.
        link: String,
    },
    /// A joint named in the configuration is not an actuated joint of the URDF.
    #[error("`{key}` names joint `{joint}`, which is not an actuated joint of the URDF")]
    UnknownJoint {
        /// The configuration key.
        key: String,
        /// The joint name.
        joint: String,
    },
    /// A load was asked for on a robot without hands.
    #[error("a load needs two hands to hold it, but {0}")]
    LoadWithoutHands(String),
    /// A joint vector has the wrong length.
    #[error("{what} has {got} entries, expected {expected} (one per actuated joint)")]
    Length {
        /// Which vector.
        what: String,
        /// Its length.
        got: usize,
        /// The number of actuated joints.
        expected: usize,
    },
    /// A joint vector holds a non-finite value.
    #[error("{what}: entry {index} (joint {joint}) is not finite: {value}")]
    NonFiniteInput {
        /// Which vector.
        what: String,
        /// Index in the kinematics coordinate order.
        index: usize,
        /// Joint name.
        joint: String,
        /// The value.
        value: f64,
    },
    /// An initial joint position lies outside the joint's URDF range.
    #[error("initial position of joint {joint} is {q}, outside its range [{lower}, {upper}]")]
    InitialOutOfRange {
        /// Joint name.
        joint: String,
        /// The value.
        q: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// The run stopped.
    #[error(transparent)]
    Failed(#[from] PhysicsFailure),
}
