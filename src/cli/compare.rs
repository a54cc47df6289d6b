//! `mantra compare`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

use crate::figures::ErrorTracesFigure;
use crate::io::write_atomic;
use crate::plot::save_figure;
use crate::trace::compare::{ComparisonTable, load_runs};

/// Arguments of `mantra compare`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Run directories, or sweep directories (every run directory inside).
    #[arg(required = true)]
    pub runs: Vec<PathBuf>,
    /// Where to write `comparison.csv`, `comparison.md` and `comparison.svg`.
    #[arg(long, default_value = "results/comparison")]
    pub out: PathBuf,
}

/// Runs `mantra compare`: prints the table and writes it as CSV and Markdown, with the
/// figure of the error traces.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let runs = load_runs(&args.runs)?;
    let table = ComparisonTable::new(&runs);
    print!("{}", table.to_text());
    let write = |name: &str, text: String| -> anyhow::Result<()> {
        let path = args.out.join(name);
        write_atomic(&path, text.as_bytes()).with_context(|| format!("writing {}", path.display()))
    };
    write("comparison.csv", table.to_csv())?;
    write("comparison.md", table.to_markdown())?;
    let figure_path = args.out.join("comparison.svg");
    match ErrorTracesFigure::new(&runs) {
        Ok(figure) => {
            for run in figure.left_out() {
                eprintln!(
                    "warning: {} leaves out {run} (the table lists it)",
                    figure_path.display()
                );
            }
            save_figure(&figure, &figure_path)?
        }
        Err(e) => eprintln!("warning: no figure: {e}"),
    }
    println!("wrote {}/comparison.{{csv,md,svg}}", args.out.display());
    Ok(ExitCode::SUCCESS)
}
