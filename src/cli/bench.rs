//! `mantra bench`: `sim`, the cost of the physics step of the standing robot; `run`, where
//! the wall time of one scenario's run goes.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};

use crate::experiment::{self, RunOptions, RunTimes};
use crate::robot::RobotDescription;
use crate::scenario::{Desired, Scenario};
use crate::sim::{SimConfig, World, measure_step_cost, step_cost_settings};
use crate::trace::summary::RunStatus;

/// Arguments of `mantra bench`.
#[derive(Debug, clap::Args)]
#[command(subcommand_value_name = "WHAT", allow_external_subcommands = true)]
pub struct Args {
    /// What to measure.
    #[command(subcommand)]
    pub what: What,
}

/// The benchmarks of `mantra bench`.
#[derive(Debug, clap::Subcommand)]
pub enum What {
    /// The physics step of the standing robot in each actuation mode and the real-time
    /// factor at the default settings.
    Sim(SimArgs),
    /// Where the wall time of a scenario's run goes: physics, kinematics, desired profile,
    /// control (tasks, first solve, saturation re-solves), trace, I/O, the rest.
    Run(RunArgs),
    /// A name that is no benchmark (an error).
    #[command(external_subcommand)]
    Unknown(Vec<String>),
}

/// Arguments of `mantra bench sim`.
#[derive(Debug, clap::Args)]
pub struct SimArgs {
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

/// Arguments of `mantra bench run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scenario file (YAML).
    pub scenario: PathBuf,
    /// Override a scenario key before the runs, as for `mantra run` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Runs of the scenario; each part is reported as the median over them, with the
    /// smallest and the largest.
    #[arg(long, default_value_t = 3, value_parser = super::at_least_one)]
    pub repeat: usize,
    /// Output folder of the runs (each run replaces the last's outputs; default: a
    /// temporary folder, removed afterwards). The model cache is beside it, as for
    /// `mantra run`.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `mantra bench`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    match args.what {
        What::Sim(args) => sim(args),
        What::Run(args) => bench_run(args),
        What::Unknown(words) => bail!(
            "WHAT: unknown benchmark `{}` (available: sim, run)",
            words.first().map_or("", String::as_str)
        ),
    }
}

/// Runs `mantra bench sim`: prints one line per setting with the number of robot bodies and
/// degrees of freedom, the wall time of one physics step and the real-time factor
/// (physics step / its wall time) of the standing robot under a zero command, from the
/// fastest of `--repeat` measurements.
fn sim(args: SimArgs) -> anyhow::Result<ExitCode> {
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

/// What one run of `mantra bench run` measured.
struct Measured {
    times: RunTimes,
    /// Simulated time over the control loop's wall time (`summary.json`).
    loop_factor: f64,
    /// Simulated time over the whole run's wall time.
    run_factor: f64,
    cached_model: bool,
}

/// Runs `mantra bench run`: runs the scenario `--repeat` times (outputs into `--out`, or a
/// temporary folder removed afterwards) and prints per part of the wall time its seconds
/// and its share, the median over the runs with the smallest and the largest, then the
/// control steps, the solves and re-solves per step and the real-time factor. A run that
/// fails inside the simulation is measured as far as it went; the command then exits
/// non-zero.
fn bench_run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let scenario = Scenario::load_with_overrides(&args.scenario, &args.set)?;
    let temporary = match &args.out {
        Some(_) => None,
        None => Some(temporary_folder()?),
    };
    let out = match (&args.out, &temporary) {
        (Some(out), _) => out.clone(),
        (None, Some(dir)) => dir.join("run"),
        (None, None) => unreachable!("a temporary folder is made when --out is absent"),
    };
    let mut measured = Vec::with_capacity(args.repeat);
    let mut failure = None;
    for _ in 0..args.repeat {
        match measure(&scenario, &out) {
            Ok((m, failed)) => {
                measured.push(m);
                failure = failure.or(failed);
            }
            Err(e) => {
                failure = Some(format!("{e:#}"));
                break;
            }
        }
    }
    if let Some(dir) = &temporary {
        let _ = std::fs::remove_dir_all(dir);
    }
    if measured.is_empty() {
        bail!(
            "running {}: {}",
            args.scenario.display(),
            failure.unwrap_or_default()
        );
    }
    print_split(&scenario.name, &measured);
    if scenario.desired == Desired::Learned {
        let learned = measured.iter().filter(|m| !m.cached_model).count();
        println!(
            "desired model: learned in {learned} run(s), read from the cache in {}",
            measured.len() - learned
        );
    }
    match failure {
        None => Ok(ExitCode::SUCCESS),
        Some(error) => {
            eprintln!("error: {error}");
            Ok(ExitCode::FAILURE)
        }
    }
}

/// A fresh folder under the system's temporary folder.
fn temporary_folder() -> anyhow::Result<PathBuf> {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let dir = std::env::temp_dir().join(format!("mantra-bench-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("creating the temporary folder {}", dir.display()))?;
    Ok(dir)
}

/// One run of `scenario` into `out`, and the failure that ended it early, if any.
fn measure(scenario: &Scenario, out: &Path) -> anyhow::Result<(Measured, Option<String>)> {
    let options = RunOptions {
        out: out.to_path_buf(),
        joints: false,
        progress: false,
        cache_dir: None,
        observers: Default::default(),
    };
    let report = experiment::run(scenario, &options)?;
    let s = &report.summary;
    let simulated = s.realtime_factor * s.wall_time_s;
    let failed = (s.status == RunStatus::Failed).then(|| {
        format!(
            "a run failed at control step {}: {}",
            s.failed_step.map_or("?".to_string(), |k| k.to_string()),
            s.error.as_deref().unwrap_or("unknown error")
        )
    });
    let measured = Measured {
        times: report.times,
        loop_factor: s.realtime_factor,
        run_factor: simulated / report.times.wall_s.max(1e-9),
        cached_model: report.cached_model,
    };
    Ok((measured, failed))
}

/// The median (the mean of the two middle values for an even count), the smallest and the
/// largest of `values` (not empty).
fn spread(mut values: Vec<f64>) -> (f64, f64, f64) {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let median = if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    };
    (median, values[0], values[n - 1])
}

/// Prints the split of the runs `measured` (not empty) of scenario `name`.
fn print_split(name: &str, measured: &[Measured]) {
    let first = &measured[0].times;
    let steps = first.steps.max(1) as f64;
    println!(
        "{name}: {} run(s), {} control steps, {:.2} solves per step ({:.2} re-solves per step)",
        measured.len(),
        first.steps,
        first.solves as f64 / steps,
        first.resolves as f64 / steps
    );
    let parts: Vec<(&str, (f64, f64, f64))> = (0..first.parts().len())
        .map(|i| {
            let label = first.parts()[i].0;
            (
                label,
                spread(measured.iter().map(|m| m.times.parts()[i].1).collect()),
            )
        })
        .collect();
    let total: f64 = parts.iter().map(|(_, (median, _, _))| median).sum();
    println!(
        "{:<16} {:>10} {:>19} {:>8}",
        "part", "s (median)", "min-max", "share"
    );
    for (label, (median, min, max)) in &parts {
        println!(
            "{label:<16} {median:>10.4} {:>19} {:>6.1} %",
            format!("{min:.4}-{max:.4}"),
            100.0 * median / total.max(1e-12)
        );
    }
    let (wall, min, max) = spread(measured.iter().map(|m| m.times.wall_s).collect());
    println!(
        "{:<16} {wall:>10.4} {:>19} {:>6.1} %",
        "wall",
        format!("{min:.4}-{max:.4}"),
        100.0
    );
    println!("(shares: each part's median over the sum of the medians, {total:.4} s)");
    let (loop_factor, lo, hi) = spread(measured.iter().map(|m| m.loop_factor).collect());
    let (run_factor, run_lo, run_hi) = spread(measured.iter().map(|m| m.run_factor).collect());
    println!(
        "real time: {loop_factor:.2}x ({lo:.2}-{hi:.2}) over the control loop (as `mantra run` prints), {run_factor:.2}x ({run_lo:.2}-{run_hi:.2}) over the whole run"
    );
}
