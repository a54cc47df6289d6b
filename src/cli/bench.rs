//! `mantra bench`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};

use crate::robot::RobotDescription;
use crate::sim::{SimConfig, World, measure_step_cost, step_cost_settings};

/// Arguments of `mantra bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to measure: `sim` (the physics step of the standing robot in each actuation mode
    /// and the real-time factor at the default settings).
    pub what: String,
    /// The robot description.
    #[arg(long, default_value = "robots/centauro/centauro.urdf")]
    pub urdf: PathBuf,
    /// The postures file.
    #[arg(long, default_value = "robots/centauro/postures.yaml")]
    pub postures: PathBuf,
    /// The starting posture.
    #[arg(long, default_value = "home")]
    pub posture: String,
    /// Simulated seconds per measurement.
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
    /// Measurements per setting (consecutive stretches of `--seconds` of the same run); the
    /// fastest is reported, so that other work on a shared machine inflates the figure less.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Also measure the levers, each changed alone from the defaults: fixed links not merged,
    /// only the wheels frozen, 2 and 4 solver iterations (substeps), 1 and 8 PGS iterations,
    /// no stabilization pass, friction only in the stabilization pass, a 4 ms physics step.
    #[arg(long)]
    pub levers: bool,
}

/// Runs `mantra bench`: prints one line per setting with the number of robot bodies and
/// degrees of freedom, the wall time of one physics step and the real-time factor
/// (physics step / its wall time) of the standing robot under a zero command, from the
/// fastest of `--repeat` measurements.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.what != "sim" {
        bail!("WHAT: unknown benchmark `{}` (available: sim)", args.what);
    }
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        bail!("--seconds must be > 0, got {}", args.seconds);
    }
    if args.repeat == 0 {
        bail!("--repeat must be at least 1");
    }
    let robot = RobotDescription::beside(&args.urdf)?;
    let base = SimConfig::for_robot(&robot);
    println!(
        "{:<40} {:>7} {:>5} {:>12} {:>10}",
        "setting", "bodies", "dofs", "step (ms)", "x realtime"
    );
    for (label, config) in step_cost_settings(&base, args.levers) {
        let mut world = World::from_posture(&args.urdf, &args.postures, &args.posture, config)
            .with_context(|| format!("building the world for `{label}`"))?;
        let cost = measure_step_cost(&mut world, args.seconds, args.repeat)
            .with_context(|| format!("standing still in `{label}`"))?;
        println!(
            "{:<40} {:>7} {:>5} {:>12.3} {:>10.2}",
            label,
            cost.bodies,
            cost.dofs,
            cost.step_s * 1e3,
            cost.real_time_factor
        );
    }
    Ok(ExitCode::SUCCESS)
}
