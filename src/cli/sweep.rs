//! `mantra sweep`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mantra sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sweep file (YAML).
    pub sweep: PathBuf,
}

/// Runs `mantra sweep`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("sweep"))
}
