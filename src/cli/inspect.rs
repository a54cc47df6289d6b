//! `mantra inspect`.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mantra inspect`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The robot description (URDF).
    pub urdf: PathBuf,
}

/// Runs `mantra inspect`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    Err(super::not_yet_available("inspect"))
}
