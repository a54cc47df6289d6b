//! The integration tests of mantra, one test binary with a module per area and concern (one
//! binary links rapier and plotters once instead of once per file).
//!
//! The modules are named `<area>_<concern>`: the area is `cli` for the tests that run the
//! `mantra` binary (`cli_<command>[_<concern>]`), the library module a test exercises
//! (`experiment_`, `kinematics_`, `robot_`, `sim_`, `scene_`, `human_`), or `input` for the
//! readers of untrusted input across modules; the concern says in a few words what is
//! checked.
//!
//! Two tiers. `cargo test --release` runs the fast tests (minutes on two cores). The
//! studies (ensembles, convergence, the paper folder, a Slurm cluster) are `#[ignore]`d
//! with the reason `study`: `cargo test --release -- --ignored` runs them, and CI does as
//! a step of its own.

#[path = "../common/mod.rs"]
mod common;
#[path = "../entry_points/mod.rs"]
mod entry_points;

mod architecture_layering;
mod cli_attainable;
mod cli_bench;
mod cli_bench_run;
mod cli_inspect;
mod cli_learn;
mod cli_paper;
mod cli_reach_map;
mod cli_sweep;
mod cli_sweep_slurm_cluster;
mod cli_trace_commands;
mod docs_references;
mod experiment_control_loop;
mod experiment_golden_traces;
mod experiment_manipulability_yield;
mod experiment_observers;
mod experiment_operational_ranges;
mod experiment_oscillation_guard;
mod experiment_relative_grasp;
mod experiment_time_scaling;
mod experiment_transfer;
mod experiment_upstream_urdf;
mod experiment_wheel_heading;
mod human_synthetic_claims;
mod input_errors;
mod input_fuzz;
mod kinematics_against_references;
mod robot_small_robot;
mod scene_snapshots;
mod sim_actuation_modes;
mod sim_momentum;
mod sim_world;
