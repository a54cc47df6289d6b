//! `mantra plot`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mantra plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The run directory.
    pub run: PathBuf,
}

/// Runs `mantra plot`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("plot"))
}
