//! `mantra run`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mantra run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The scenario file (YAML).
    pub scenario: PathBuf,
    /// Output directory (default: the scenario's `output.directory`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `mantra run`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("run"))
}
