//! `mantra bench`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, bail};

use crate::robot::RobotDescription;
use crate::sim::{Actuation, SimConfig, World};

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

/// One measured setting.
struct Row {
    label: String,
    bodies: usize,
    dofs: usize,
    step_ms: f64,
    real_time_factor: f64,
}

fn measure(args: &Args, label: &str, config: SimConfig) -> anyhow::Result<Row> {
    let mut world = World::from_posture(&args.urdf, &args.postures, &args.posture, config)
        .with_context(|| format!("building the world for `{label}`"))?;
    let periods = (args.seconds / world.config().control_period)
        .round()
        .max(1.0) as usize;
    let steps = (periods * world.config().substeps()) as f64;
    let mut fastest = f64::INFINITY;
    for _ in 0..args.repeat {
        let start = Instant::now();
        for _ in 0..periods {
            world
                .step()
                .with_context(|| format!("standing still in `{label}`"))?;
        }
        fastest = fastest.min(start.elapsed().as_secs_f64());
    }
    let step = fastest / steps;
    Ok(Row {
        label: label.to_string(),
        bodies: world.robot_body_count(),
        dofs: world.robot_dof_count(),
        step_ms: step * 1e3,
        real_time_factor: world.config().physics_step / step,
    })
}

/// Runs `mantra bench`: prints one line per setting with the number of robot bodies and
/// degrees of freedom, the wall time of one physics step and the real-time factor
/// (physics step / its wall time) of the standing robot under a zero command, from the
/// fastest of `--repeat` measurements.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.what != "sim" {
        bail!("unknown benchmark `{}` (available: sim)", args.what);
    }
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        bail!("--seconds must be > 0, got {}", args.seconds);
    }
    if args.repeat == 0 {
        bail!("--repeat must be at least 1");
    }
    let robot = RobotDescription::beside(&args.urdf)?;
    let base = SimConfig::for_robot(&robot);
    let mut settings = vec![
        ("kinematic (default)".to_string(), base.clone()),
        (
            "motors".to_string(),
            SimConfig {
                actuation: Actuation::Motors,
                ..base.clone()
            },
        ),
    ];
    if args.levers {
        for actuation in [Actuation::Kinematic, Actuation::Motors] {
            let name = format!("{actuation:?}").to_lowercase();
            let with = |config: SimConfig| SimConfig {
                actuation,
                ..config
            };
            settings.push((
                format!("{name}, fixed links not merged"),
                with(SimConfig {
                    merge_fixed_links: false,
                    ..base.clone()
                }),
            ));
            settings.push((
                format!("{name}, only the wheels frozen"),
                with(SimConfig {
                    frozen_joints: Vec::new(),
                    ..base.clone()
                }),
            ));
            for iterations in [2, 4] {
                settings.push((
                    format!("{name}, {iterations} solver iterations"),
                    with(SimConfig {
                        solver_iterations: iterations,
                        ..base.clone()
                    }),
                ));
            }
            for sweeps in [1, 8] {
                settings.push((
                    format!("{name}, {sweeps} PGS iteration(s)"),
                    with(SimConfig {
                        pgs_iterations: sweeps,
                        ..base.clone()
                    }),
                ));
            }
            settings.push((
                format!("{name}, no stabilization pass"),
                with(SimConfig {
                    stabilization_iterations: 0,
                    ..base.clone()
                }),
            ));
            settings.push((
                format!("{name}, friction not in bias pass"),
                with(SimConfig {
                    friction_in_bias_pass: false,
                    ..base.clone()
                }),
            ));
            settings.push((
                format!("{name}, 4 ms physics step"),
                with(SimConfig {
                    physics_step: 0.004,
                    control_period: 0.012,
                    ..base.clone()
                }),
            ));
        }
    }
    println!(
        "{:<40} {:>7} {:>5} {:>12} {:>10}",
        "setting", "bodies", "dofs", "step (ms)", "x realtime"
    );
    for (label, config) in settings {
        let row = measure(&args, &label, config)?;
        println!(
            "{:<40} {:>7} {:>5} {:>12.3} {:>10.2}",
            row.label, row.bodies, row.dofs, row.step_ms, row.real_time_factor
        );
    }
    Ok(ExitCode::SUCCESS)
}
