//! `mantra reach-map`: the reach map of a sweep over right-hand targets.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

use crate::attainable::reach::reach_map;
use crate::figures::ReachMapFigure;
use crate::io::write_atomic;
use crate::plot::save_figure;
use crate::trace::reach_map::{cells_csv, summary_markdown};

/// Arguments of `mantra reach-map`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sweep folder (`mantra sweep scenarios/sweeps/reach_map.yaml`).
    pub sweep: PathBuf,
    /// Starts per target of the reachability search (the start posture first).
    #[arg(long, default_value_t = 16, value_parser = super::at_least_one)]
    pub starts: usize,
    /// The height of the right shoulder (m), which separates targets above and below it in
    /// the figure.
    #[arg(long, default_value_t = 1.091, value_parser = super::finite)]
    pub shoulder_height: f64,
    /// The figure's file, `.svg` or `.png` (default `SWEEP/reach_map.svg`).
    #[arg(short = 'o', long)]
    pub figure: Option<PathBuf>,
}

/// Runs `mantra reach-map`: writes `reach_map.csv` and `reach_map.md` into the sweep folder,
/// the figure (`reach_map.svg` there by default) and prints the summary.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let cells = reach_map(&args.sweep, args.starts)?;
    let summary = summary_markdown(&cells);
    print!("{summary}");
    let write = |name: &str, text: &str| -> anyhow::Result<()> {
        let path = args.sweep.join(name);
        write_atomic(&path, text.as_bytes()).with_context(|| format!("writing {}", path.display()))
    };
    write("reach_map.csv", &cells_csv(&cells))?;
    write("reach_map.md", &summary)?;
    let figure = ReachMapFigure::new(&cells, args.shoulder_height)?;
    let figure_path = args
        .figure
        .unwrap_or_else(|| args.sweep.join("reach_map.svg"));
    save_figure(&figure, &figure_path)?;
    println!(
        "wrote {}/reach_map.{{csv,md}} and {}",
        args.sweep.display(),
        figure_path.display()
    );
    Ok(ExitCode::SUCCESS)
}
