//! `mantra check`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mantra check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The run directory to check.
    pub run: PathBuf,
    /// The golden directory to compare against.
    #[arg(long)]
    pub against: PathBuf,
}

/// Runs `mantra check`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("check"))
}
