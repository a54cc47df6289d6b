//! The controller's own f64 kinematic model built from URDF (Pinocchio style): an immutable
//! [`Model`] built once, a reusable [`Data`] workspace, one file per algorithm.
//!
//! A control step calls [`forward_kinematics`] once, then reads poses ([`link_pose`]),
//! point Jacobians ([`point_jacobian`]), the centre of mass and its Jacobian
//! ([`center_of_mass`], [`com_jacobian`]), the centroidal momentum matrix
//! ([`centroidal_momentum_matrix`]), the Jacobians of the manipulability ellipsoids of
//! [`crate::ellipsoid`] ([`manipulability_jacobian`], ...). None of them allocates
//! once the output matrices have their shape.
//!
//! Conventions (method.md section 1): configuration = base position, base unit quaternion,
//! n joint positions in depth-first order from the root (children in URDF file order);
//! velocity = base linear velocity (world, of the base origin), base angular velocity
//! (world), joint rates; Jacobians are 6 x (6 + n) (floating base) or 6 x n (fixed base),
//! linear rows first, world axes.

mod center_of_mass;
mod centroidal_momentum;
mod configuration;
mod data;
mod error;
mod forward_kinematics;
mod jacobian;
mod joint_motion;
mod kinematics_derivatives;
mod manipulability;
mod model;
mod postures;
mod tree;

pub use center_of_mass::{center_of_mass, com_jacobian};
pub use centroidal_momentum::{base_velocity_for_momentum, centroidal_momentum_matrix};
pub use configuration::{Configuration, integrate};
pub use data::Data;
pub use error::KinematicsError;
pub use forward_kinematics::{forward_kinematics, link_pose, point_position};
pub use jacobian::{point_jacobian, world_point_jacobian};
pub use joint_motion::{BodyMotion, joint_motion};
pub use kinematics_derivatives::jacobian_derivative;
pub use manipulability::{
    dual_manipulability_jacobian, force_manipulability_jacobian, manipulability_jacobian,
};
pub use model::{BaseKind, Joint, JointKind, Link, LinkId, Model};
pub use postures::{JointChange, POSTURES_FILE, Postures, read_configuration};
