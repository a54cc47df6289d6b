//! `mantra analyze`: manipulability statistics per action (stats.csv, terminal summary)
//! and the paper's figure layout.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

use crate::figures::AnalysisFigure;
use crate::human::analysis::{analyze, summary_table};
use crate::human::demonstrations::Demonstrations;
use crate::io::write_atomic;
use crate::plot::save_figure;

/// Arguments of `mantra analyze`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The demonstration file (CSV).
    pub demos: PathBuf,
    /// Folder for stats.csv (default: the current folder).
    #[arg(short = 'o', long, default_value = ".")]
    pub output: PathBuf,
    /// Also draw the figures 4/5 layout to this SVG (or PNG) file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Draw one ellipse every STRIDE subsamples in the figure.
    #[arg(long, default_value_t = 2)]
    pub stride: usize,
}

/// Runs `mantra analyze`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let demos = Demonstrations::read(&args.demos)?;
    let analysis = analyze(&demos)?;
    let stats = args.output.join("stats.csv");
    write_atomic(&stats, analysis.stats_csv().as_bytes())
        .with_context(|| format!("cannot write {}", stats.display()))?;
    print!("{}", summary_table(&analysis));
    println!("wrote {}", stats.display());
    if let Some(plot) = &args.plot {
        let figure = AnalysisFigure {
            analysis: &analysis,
            stride: args.stride,
        };
        save_figure(&figure, plot).with_context(|| format!("cannot draw {}", plot.display()))?;
        println!("wrote {}", plot.display());
    }
    Ok(ExitCode::SUCCESS)
}
