//! The Rapier world: the robot (Centauro, or any robot folder) as one multibody with a free-floating root standing on
//! its (locked) wheels, the ground, an optional carried load and static props; stepping under
//! a joint-velocity command; state readout; failure detection.
//!
//! The controller sees only [`World::read_state`] ([`RobotState`]), [`World::send_command`]
//! and [`World::step`]. Joint vectors follow the kinematics' coordinate order.
//!
//! Modules: [`config`] (the plain, serde-readable settings), `description` (the URDF as the
//! simulator uses it: frozen joints, merged fixed links), `robot` (the multibodies), `split` (the joints between multibodies), `props`
//! (ground, boxes, load), `actuation` (kinematic joints or motors), `contact_motion` (the
//! prescribed joint motion at the contacts, kinematic mode), [`state`] (readout),
//! `failure` (checks), [`error`], [`world`] (the `World` struct and its readout), `building`
//! (building a world from the robot), `stepping` (the command and the control period),
//! `momentum` (kinematic mode: the base's momentum balance) and `step_cost` (the cost of the
//! physics step that `mantra bench sim` measures).

mod actuation;
mod building;
pub mod config;
mod contact_motion;
mod description;
pub(crate) use description::{mesh_vertices, origin_to_iso, resolve_mesh_paths};
pub mod error;
mod failure;
mod momentum;
mod props;
mod rigid_robot;
mod robot;
mod split;
pub mod state;
mod step_cost;
mod stepping;
pub mod world;

pub use config::{
    Actuation, BasePose, BoxProp, FallLimits, LoadConfig, MotorGains, MultibodySplit, RobotLinks,
    SimConfig,
};
pub use error::{MeshError, PhysicsFailure, SimError};
pub use state::RobotState;
pub use step_cost::{StepCost, measure_step_cost, step_cost_settings};
pub use world::World;
