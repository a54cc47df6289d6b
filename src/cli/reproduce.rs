//! `mantra reproduce`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mantra reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The learned model (YAML).
    pub model: PathBuf,
}

/// Runs `mantra reproduce`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("reproduce"))
}
