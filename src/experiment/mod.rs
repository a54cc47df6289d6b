//! One experiment run (the desired profile, the simulated world, the control loop - the
//! controller only reads the simulator's state and sends joint velocities - and the
//! outputs) and sweeps of runs, on this machine or on a Slurm cluster.

mod control_loop;
mod desired;
mod error;
mod outputs;
mod robot;
mod run;
pub mod slurm;
mod start_posture;
pub mod sweep;
mod tally;
mod timing;

pub use control_loop::{ControlLoop, LOAD_COLUMNS, RunFailure};
pub use desired::{DesiredProfile, desired_profile};
pub use error::ExperimentError;
pub use outputs::{ATTAINABLE_FILE, RUN_OUTPUTS};
pub use robot::RobotKinematics;
pub use run::{Prepared, RunOptions, RunReport, Simulated, StateLog, collect_states, prepare, run};
pub use start_posture::{StartPostureError, into_operational_ranges};
pub use timing::{LoopTimes, RunTimes};
