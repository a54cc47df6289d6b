//! `mantra compare`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mantra compare`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Run directories (or a sweep directory).
    #[arg(required = true)]
    pub runs: Vec<PathBuf>,
}

/// Runs `mantra compare`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("compare"))
}
