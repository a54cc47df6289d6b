//! `mantra demos`.

use std::process::ExitCode;

/// Arguments of `mantra demos`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to produce.
    pub what: String,
}

/// Runs `mantra demos`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("demos"))
}
