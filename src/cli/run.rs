//! `mantra run`.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

use crate::experiment::{self, RunOptions};
use crate::scenario::Scenario;
use crate::trace::summary::RunStatus;

/// Arguments of `mantra run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scenario file (YAML).
    pub scenario: PathBuf,
    /// Output directory (default: the scenario's `output.directory`, else `results/NAME`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Add the joint positions to the trace (`q_<joint>` columns).
    #[arg(long)]
    pub joints: bool,
    /// Override a scenario key before the run, as a dotted path and a YAML value, for
    /// example `--set control.gains.manipulability=5` or `--set control.target=[0.8,-0.3,1.1]`
    /// (repeatable; the edited scenario is validated like the file).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Write a Rerun recording of the run, `recording.rrd` in the output folder (open it
    /// with `mantra view`; needs mantra built with the `record` feature).
    #[arg(long)]
    pub record: bool,
}

/// Runs `mantra run`: learns (or reuses the cached model), simulates, writes the outputs;
/// a run that fails inside the simulation exits non-zero after writing what it has.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let observers = super::observers(args.record)?;
    let scenario = Scenario::load_with_overrides(&args.scenario, &args.set)?;
    let out = args.out.unwrap_or_else(|| scenario.output_directory());
    let options = RunOptions {
        out: out.clone(),
        joints: args.joints,
        progress: std::io::stderr().is_terminal(),
        cache_dir: None,
        observers,
    };
    let report = experiment::run(&scenario, &options)
        .with_context(|| format!("running {}", args.scenario.display()))?;
    let s = &report.summary;
    println!(
        "{}: {} steps in {:.2} s wall ({:.2}x real time), outputs in {}",
        s.scenario,
        s.steps,
        s.wall_time_s,
        s.realtime_factor,
        out.display()
    );
    if let (Some(physics), Some(control)) = (s.physics_time_s, s.control_time_s) {
        let share = |x: f64| 100.0 * x / s.wall_time_s.max(1e-9);
        println!(
            "  time: physics {physics:.2} s ({:.0} %), control {control:.2} s ({:.0} %)",
            share(physics),
            share(control)
        );
    }
    if let Some(gap) = &s.joint_gap {
        println!(
            "  joints between multibodies: gap max {:.3} mm, mean {:.3} mm",
            gap.max_m * 1e3,
            gap.mean_m * 1e3
        );
    }
    if !s.start_posture_changes.is_empty() {
        let moved: Vec<String> = s
            .start_posture_changes
            .iter()
            .map(|c| format!("{} {:.3} -> {:.3}", c.joint, c.from, c.to))
            .collect();
        println!(
            "  start posture `{}` moved into the robot's operational ranges: {}",
            scenario.robot.posture,
            moved.join(", ")
        );
    }
    for (name, stats) in s.errors() {
        if let Some(e) = stats {
            println!(
                "  {name:<10} initial {:.4}  at switch {:.4}  final {:.4}  mean {:.4}  max {:.4}",
                e.initial, e.at_switch, e.final_value, e.mean, e.max
            );
        }
    }
    match s.status {
        RunStatus::Completed => Ok(ExitCode::SUCCESS),
        RunStatus::Failed => {
            eprintln!(
                "error: the run failed at control step {}: {}",
                s.failed_step.map_or("?".to_string(), |k| k.to_string()),
                s.error.as_deref().unwrap_or("unknown error")
            );
            Ok(ExitCode::FAILURE)
        }
    }
}
