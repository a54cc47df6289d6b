//! `mantra plot`.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::plot::save_figure;
use crate::trace::Trace;
use crate::trace::compare::{SUMMARY_FILE, TRACE_FILE};
use crate::trace::summary::Summary;
use crate::trace::transfer_figure::TransferFigure;

/// Arguments of `mantra plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The run directory.
    pub run: PathBuf,
    /// The figure file, `.svg` or `.png` (default: RUN/figure6.svg).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Number of ellipsoid pairs drawn along time.
    #[arg(long, default_value_t = 8)]
    pub ellipses: usize,
}

/// Runs `mantra plot`: the desired and reproduced ellipsoids (xy, xz, yz projections),
/// and the manipulability distance and position error over time.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let trace = Trace::read_csv(&args.run.join(TRACE_FILE))?;
    let summary_path = args.run.join(SUMMARY_FILE);
    let (title, switch_time) = if summary_path.is_file() {
        let s = Summary::read(&summary_path)?;
        let switch = (s.hierarchy == "switching").then_some(s.switch_time);
        (
            format!("{} ({}, {})", s.scenario, s.task, s.hierarchy),
            switch,
        )
    } else {
        (args.run.display().to_string(), None)
    };
    let figure = TransferFigure::new(&trace, args.ellipses, switch_time, title)?;
    let output = args.output.unwrap_or_else(|| args.run.join("figure6.svg"));
    save_figure(&figure, &output)?;
    println!("wrote {}", output.display());
    Ok(ExitCode::SUCCESS)
}
