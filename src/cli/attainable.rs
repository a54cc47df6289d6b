//! `mantra attainable`: the attainable manipulability of a finished run.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use crate::attainable::report::ATTAINABLE_FILE;
use crate::attainable::{AttainableOptions, attainable};

/// Arguments of `mantra attainable`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The run folder (`mantra run --out`): its scenario.yaml and trace.csv.
    pub run: PathBuf,
    /// Sampled times (evenly spaced rows; the first, the switch and the last among them).
    #[arg(long, default_value_t = AttainableOptions::default().times)]
    pub times: usize,
    /// Optimizer starts per time, the run's own posture first.
    #[arg(long, default_value_t = AttainableOptions::default().starts)]
    pub starts: usize,
}

fn figure(x: Option<f64>) -> String {
    x.map_or_else(|| "none".to_string(), |v| format!("{v:.4}"))
}

/// Runs `mantra attainable`: measures, writes attainable.csv and the summary block, prints
/// the figures.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let options = AttainableOptions {
        times: args.times,
        starts: args.starts,
        ..AttainableOptions::default()
    };
    let started = Instant::now();
    let result = attainable(&args.run, &options)?;
    result.write(&args.run)?;
    let s = result.summary();
    println!(
        "{}: {} times x {} starts over [{}] in {:.2} s",
        args.run.display(),
        s.times,
        s.starts,
        s.free_joints.join(", "),
        started.elapsed().as_secs_f64()
    );
    if let Some(run) = s.run_at_switch {
        println!(
            "  at the switch: best d {}  run d {run:.4}  bound {}",
            figure(s.best_at_switch),
            figure(s.bound_at_switch)
        );
    }
    println!(
        "  at the end:    best d {}  run d {:.4}  bound {:.4}",
        figure(s.best_at_end),
        s.run_at_end,
        s.bound_at_end
    );
    println!(
        "  mean over the times: best d {}  run d {}  regret {}",
        figure(s.mean_best),
        figure(s.mean_run),
        figure(s.mean_regret)
    );
    if !s.infeasible_at.is_empty() {
        eprintln!(
            "warning: no posture holds the hands at their references at t = {:?} s: those times have no best d",
            s.infeasible_at
        );
    }
    println!(
        "wrote {} and the summary's `attainable`",
        args.run.join(ATTAINABLE_FILE).display()
    );
    Ok(ExitCode::SUCCESS)
}
