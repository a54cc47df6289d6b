//! One experiment run (profile, world, control loop, outputs) and sweeps of runs.

pub mod sweep;
