//! Tasks, priorities and hierarchies: the balance task and the manipulability / position
//! controllers (method.md section 6), composed by recursive task priority (default) or by
//! the paper's literal eqs. 10-12, within joint limits.
//!
//! Everything here works on plain matrices: the experiment computes the Jacobians with
//! [`crate::kinematics`] and hands them over.

mod dense;
mod grasp;
mod hierarchy;
mod limits;
mod literal;
mod manipulability_yield;
mod oscillation;
mod pinv;
mod priority;
mod task;
mod tasks;
mod time_scaling;
mod wheel_heading;

pub use grasp::{
    CarriedLoad, RelativeGrasp, TaskBox, carried_angular_momentum, common_pose_box,
    relative_pose_task,
};
pub use hierarchy::{
    Command, Composition, Controller, DampingThresholds, Hierarchy, HierarchyKind, Priority,
};
pub use limits::{Saturation, VelocityBounds, joint_velocity_bounds, scale_into_bounds};
pub use literal::literal_composition;
pub use manipulability_yield::{ManipulabilityYield, YIELD_FRACTIONS, YieldSettings};
pub use oscillation::{OscillationGuard, OscillationSettings};
pub use pinv::{damped_pinv, row_space_projector, smallest_singular_value};
pub use priority::{RecursiveTaskPriority, recursive_task_priority};
pub use task::Task;
pub use tasks::{
    BalanceReference, OrientationHold, balance_task, error_clamp, manipulability_task,
    position_task,
};
pub use time_scaling::{JointMotion, MIN_RATE, TimeScaling, TimeScalingSettings};
pub use wheel_heading::{WheelHeadingHold, heading_turn};
