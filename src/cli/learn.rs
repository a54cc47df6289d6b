//! `mantra learn`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mantra learn`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The demonstration file (CSV).
    pub demos: PathBuf,
}

/// Runs `mantra learn`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("learn"))
}
