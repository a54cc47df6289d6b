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

pub use control_loop::{ControlLoop, ControlStep, LOAD_COLUMNS, RunFailure};
pub use desired::{DesiredProfile, desired_profile};
pub use error::ExperimentError;
pub use outputs::{ATTAINABLE_FILE, RECORDING_FILE, RERUN_VERSION, RUN_OUTPUTS};
pub use robot::{Evaluation, RobotKinematics};
pub use run::{
    Prepared, RECORD_INSTALL_COMMAND, Recording, RunOptions, RunReport, Simulated, prepare, record,
    run,
};
pub use start_posture::{StartPostureError, into_operational_ranges};
