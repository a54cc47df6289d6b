//! The typed errors of the kinematics: every one names the file and the element at fault.

use std::path::PathBuf;

use crate::ellipsoid::EllipsoidError;

/// An error of building a [`Model`](super::Model), reading a configuration or posture file,
/// or evaluating a quantity that does not exist (a singular ellipsoid, an unknown link).
#[derive(Debug, thiserror::Error)]
pub enum KinematicsError {
    /// A file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The URDF is not well-formed XML or misses a required element or attribute.
    #[error("{file}: not a valid URDF: {message}")]
    UrdfParse {
        /// The file.
        file: PathBuf,
        /// What the URDF reader reported.
        message: String,
    },
    /// Two links of the URDF have the same name.
    #[error("{file}: link `{link}` is defined twice")]
    DuplicateLink {
        /// The file.
        file: PathBuf,
        /// The link.
        link: String,
    },
    /// Two joints of the URDF have the same name.
    #[error("{file}: joint `{joint}` is defined twice")]
    DuplicateJoint {
        /// The file.
        file: PathBuf,
        /// The joint.
        joint: String,
    },
    /// A joint names a parent or child link that the URDF does not define.
    #[error("{file}: joint `{joint}` refers to link `{link}`, which is not defined")]
    MissingLink {
        /// The file.
        file: PathBuf,
        /// The joint.
        joint: String,
        /// The undefined link.
        link: String,
    },
    /// A link is the child of two joints, so that the links do not form a tree.
    #[error("{file}: link `{link}` is the child of two joints, `{first}` and `{second}`")]
    TwoParents {
        /// The file.
        file: PathBuf,
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second joint naming it as child.
        second: String,
    },
    /// The joints form a cycle through the named link.
    #[error("{file}: the joints form a cycle through link `{link}`")]
    Cycle {
        /// The file.
        file: PathBuf,
        /// A link on the cycle.
        link: String,
    },
    /// The URDF has more than one root link (links that are no joint's child).
    #[error("{file}: the URDF has {} root links ({}), a tree has exactly one", roots.len(), roots.join(", "))]
    SeveralRoots {
        /// The file.
        file: PathBuf,
        /// The root links.
        roots: Vec<String>,
    },
    /// A joint type the model does not support (floating, planar, spherical).
    #[error(
        "{file}: joint `{joint}` has type {kind}, only revolute, continuous, prismatic and fixed joints are supported"
    )]
    UnsupportedJoint {
        /// The file.
        file: PathBuf,
        /// The joint.
        joint: String,
        /// The joint type as written in the URDF.
        kind: String,
    },
    /// A movable joint with a zero or non-finite axis.
    #[error("{file}: joint `{joint}` has the axis [{} {} {}], which has no direction", axis[0], axis[1], axis[2])]
    BadAxis {
        /// The file.
        file: PathBuf,
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A limited joint whose lower position limit is above its upper one, or not a number.
    #[error(
        "{file}: joint `{joint}`: position limits lower = {lower} > upper = {upper}: fix the <limit> of the joint (lower <= upper)"
    )]
    BadLimits {
        /// The file.
        file: PathBuf,
        /// The joint.
        joint: String,
        /// The lower limit as written.
        lower: f64,
        /// The upper limit as written.
        upper: f64,
    },
    /// A number of the URDF is not finite.
    #[error("{file}: {element} is not a finite number")]
    NotFinite {
        /// The file.
        file: PathBuf,
        /// The element, e.g. "joint `knee` origin".
        element: String,
    },
    /// A YAML file (configuration or postures) is malformed.
    #[error("{file}: {message}")]
    Yaml {
        /// The file.
        file: PathBuf,
        /// What the YAML reader reported, with line and column.
        message: String,
    },
    /// A configuration or posture names a joint that the model does not have as an actuated joint.
    #[error("{file}: {context}: unknown joint `{joint}` (not an actuated joint of the model)")]
    UnknownJoint {
        /// The file.
        file: PathBuf,
        /// Where in the file, e.g. "posture `home`".
        context: String,
        /// The joint.
        joint: String,
    },
    /// A joint value of a configuration or posture is not finite.
    #[error("{file}: {context}: joint `{joint}` has the value {value}, which is not finite")]
    NonFiniteValue {
        /// The file.
        file: PathBuf,
        /// Where in the file.
        context: String,
        /// The joint.
        joint: String,
        /// The value.
        value: f64,
    },
    /// A base quaternion whose norm is not 1.
    #[error("{file}: {context}: base.quaternion [{} {} {} {}] has norm {norm}, it must be a unit quaternion [w, x, y, z]", quaternion[0], quaternion[1], quaternion[2], quaternion[3])]
    NonUnitQuaternion {
        /// The file.
        file: PathBuf,
        /// Where in the file.
        context: String,
        /// The quaternion as written, [w, x, y, z].
        quaternion: [f64; 4],
        /// Its Euclidean norm.
        norm: f64,
    },
    /// A base position that is not finite.
    #[error("{file}: {context}: base.position [{} {} {}] is not finite", position[0], position[1], position[2])]
    NonFinitePosition {
        /// The file.
        file: PathBuf,
        /// Where in the file.
        context: String,
        /// The position as written.
        position: [f64; 3],
    },
    /// A posture name that the postures file does not define.
    #[error("{file}: no posture named `{name}` (the file defines: {})", available.join(", "))]
    UnknownPosture {
        /// The postures file.
        file: PathBuf,
        /// The requested name.
        name: String,
        /// The names the file defines.
        available: Vec<String>,
    },
    /// A link name that the model does not have.
    #[error("robot `{robot}` has no link `{link}`")]
    UnknownLink {
        /// The robot's name.
        robot: String,
        /// The link.
        link: String,
    },
    /// A joint group name that is not one of `right_arm`, `left_arm`, `torso`, `legs`, `all`,
    /// or that selects no joint of this model.
    #[error("robot `{robot}`: joint group `{group}` {reason}")]
    JointGroup {
        /// The robot's name.
        robot: String,
        /// The group.
        group: String,
        /// Why it cannot be used.
        reason: String,
    },
    /// A configuration whose joint vector does not have the model's length, or holds a
    /// non-finite number.
    #[error("robot `{robot}`: {message}")]
    BadConfiguration {
        /// The robot's name.
        robot: String,
        /// What is wrong.
        message: String,
    },
    /// A manipulability ellipsoid that cannot be inverted (force manipulability).
    #[error(transparent)]
    Ellipsoid(#[from] EllipsoidError),
}
