//! `mantra analyze`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mantra analyze`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The demonstration file (CSV).
    pub demos: PathBuf,
}

/// Runs `mantra analyze`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("analyze"))
}
