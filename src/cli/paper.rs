//! `mantra paper`.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::paper::{PaperOptions, run_paper};

/// The time scale of `--quick`.
const QUICK_TIME_SCALE: f64 = 0.2;

/// Arguments of `mantra paper`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "results/paper")]
    pub out: PathBuf,
    /// Worker threads, at least 1 (default: all cores).
    #[arg(short = 'j', long, value_parser = super::at_least_one)]
    pub jobs: Option<usize>,
    /// The repository whose `scenarios/` are run.
    #[arg(long, default_value = ".")]
    pub repo: PathBuf,
    /// A shortened setting for a quick check: every duration, switch time and reach time
    /// scaled by 0.2 (the index says so).
    #[arg(long)]
    pub quick: bool,
}

/// Runs `mantra paper`: prints the claims and where the index is (exit code 1 when a run
/// failed).
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let options = PaperOptions {
        repo: args.repo,
        out: args.out,
        jobs: args
            .jobs
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
        progress: std::io::stderr().is_terminal(),
        time_scale: if args.quick { QUICK_TIME_SCALE } else { 1.0 },
    };
    let report = run_paper(&options)?;
    for c in &report.claims {
        println!(
            "{:<3} {:<4} {}",
            c.id,
            if c.holds { "yes" } else { "no" },
            c.measured
        );
    }
    for f in &report.failed {
        println!("  failed {f}");
    }
    println!(
        "{} runs in {:.1} s; wrote {}",
        report.runs,
        report.wall_time_s,
        report.index.display()
    );
    Ok(if report.failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
