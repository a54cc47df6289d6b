//! `mantra check`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

use crate::io::write_atomic;
use crate::trace::Trace;
use crate::trace::compare::{SUMMARY_FILE, TRACE_FILE};
use crate::trace::golden::{GoldenSettings, Tolerance, check_traces};

/// Arguments of `mantra check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The run directory to check (its `trace.csv`).
    pub run: PathBuf,
    /// The golden directory to compare against (its `trace.csv`, and the tolerances of
    /// its `golden.yaml` when present).
    #[arg(long)]
    pub against: PathBuf,
    /// Relative tolerance (default: the golden directory's, else 1e-3).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance (default: the golden directory's, else 1e-4).
    #[arg(long)]
    pub atol: Option<f64>,
    /// Rewrite the golden trace (and summary) with the run's, deliberately.
    #[arg(long)]
    pub update: bool,
}

/// Runs `mantra check`: exit code 0 when every column is within tolerance, 1 otherwise.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    for (flag, value) in [("--rtol", args.rtol), ("--atol", args.atol)] {
        if let Some(x) = value
            && !Tolerance::is_valid(x)
        {
            anyhow::bail!("{flag} must be finite and non-negative, got {x}");
        }
    }
    let run_trace = args.run.join(TRACE_FILE);
    let golden_trace = args.against.join(TRACE_FILE);
    if args.update {
        let trace = Trace::read_csv(&run_trace)?;
        trace.write_csv(&golden_trace)?;
        let summary = args.run.join(SUMMARY_FILE);
        if summary.is_file() {
            let bytes = std::fs::read(&summary)
                .with_context(|| format!("reading {}", summary.display()))?;
            write_atomic(&args.against.join(SUMMARY_FILE), &bytes)
                .with_context(|| format!("writing {}", args.against.display()))?;
        }
        println!(
            "updated {} from {} ({} rows)",
            golden_trace.display(),
            run_trace.display(),
            trace.len()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let settings_tolerance = GoldenSettings::read_if_present(&args.against)?
        .map(|s| s.tolerance)
        .unwrap_or_default();
    let tolerance = Tolerance {
        rtol: args.rtol.unwrap_or(settings_tolerance.rtol),
        atol: args.atol.unwrap_or(settings_tolerance.atol),
    };
    let run = Trace::read_csv(&run_trace)?;
    let golden = Trace::read_csv(&golden_trace)?;
    let report = check_traces(&run, &golden, tolerance).with_context(|| {
        format!(
            "checking {} against {}",
            run_trace.display(),
            golden_trace.display()
        )
    })?;
    println!("{report}");
    Ok(if report.passed() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
