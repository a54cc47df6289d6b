//! `mantra bench`.

use std::process::ExitCode;

/// Arguments of `mantra bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to measure.
    pub what: String,
}

/// Runs `mantra bench`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("bench"))
}
