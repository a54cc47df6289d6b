//! Human arm model, motion-data readers, the synthetic participant and per-action statistics (method.md section 4).

pub mod analysis;
pub mod arm;
pub mod arm_triangle;
pub mod body;
pub mod demonstrations;
pub mod jacobian;
mod key_poses;
pub mod labels;
pub mod manipulability;
pub mod motion;
pub mod mvnx;
pub mod synthetic;
pub mod task;
pub mod training;

pub use arm::{ArmData, ArmJoints, ArmModel, forward_kinematics};
pub use arm_triangle::{ArmError, ArmPoints, ArmTriangle, inverse_kinematics};
pub use body::Body;
pub use demonstrations::{Arms, Demonstrations, DemonstrationsError, EllipsoidKind, Frame, Sample};
pub use task::{Action, DemonstratedTask};
