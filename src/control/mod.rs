//! Tasks, priorities and hierarchies: the balance task and the manipulability / position
//! controllers (method.md section 6), composed by recursive task priority (default) or by
//! the paper's literal eqs. 10-12, within joint limits.
//!
//! Everything here works on plain matrices: the experiment computes the Jacobians with
//! [`crate::kinematics`] and hands them over.

mod dense;
mod evaluation;
mod grasp;
mod hand_reference;
mod hierarchy;
mod levels;
mod limits;
mod literal;
mod manipulability_yield;
mod oscillation;
mod pinv;
mod rtp;
mod task;
mod tasks;
mod time_scaling;
mod transfer;
mod wheel_heading;

pub use evaluation::Evaluation;
pub use grasp::{
    CarriedLoad, RelativeGrasp, TaskBox, carried_angular_momentum, common_pose_box,
    relative_pose_task,
};
pub use hand_reference::{HandGoal, HandReferences};
pub use hierarchy::{
    Command, Composition, Controller, DampingThresholds, Hierarchy, HierarchyKind, Priority,
    SolveTimes,
};
pub use limits::{Saturation, VelocityBounds, joint_velocity_bounds, scale_into_bounds};
pub use literal::literal_composition;
pub use manipulability_yield::{ManipulabilityYield, YIELD_FRACTIONS, YieldSettings};
pub use oscillation::{OscillationGuard, OscillationSettings};
pub use pinv::{damped_pinv, row_space_projector, smallest_singular_value};
pub use rtp::{RecursiveTaskPriority, recursive_task_priority};
pub use task::Task;
pub use tasks::{
    BalanceReference, OrientationHold, balance_task, error_clamp, manipulability_task,
    position_task,
};
pub use time_scaling::{JointMotion, MIN_RATE, TimeScaling, TimeScalingSettings};
pub use transfer::{
    BalanceSettings, Grasp, JointLimits, LIMIT_MARGIN, StepFigures, TransferController,
    TransferSettings,
};
pub use wheel_heading::{WheelHeadingHold, heading_turn};
