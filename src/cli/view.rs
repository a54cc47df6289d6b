//! `mantra view`.

use std::path::PathBuf;
use std::process::{Command, ExitCode};

use crate::experiment::slurm::find_program;
use crate::record::{RECORDING_FILE, RERUN_VERSION};

/// Arguments of `mantra view`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The run directory (holding `recording.rrd`, written by `mantra run --record`), or
    /// the `.rrd` file itself.
    pub run: PathBuf,
}

/// The commands that install the Rerun viewer matching the recordings.
pub fn install_commands() -> [String; 2] {
    [
        format!("pip install rerun-sdk=={RERUN_VERSION}"),
        format!("cargo install rerun-cli --version {RERUN_VERSION} --locked"),
    ]
}

/// Runs `mantra view`: opens the run's recording in the Rerun viewer (`rerun` on the
/// `PATH`, of the version the recording was written with), or says how to install it.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let file = if args.run.extension().is_some_and(|e| e == "rrd") {
        args.run.clone()
    } else {
        args.run.join(RECORDING_FILE)
    };
    if !file.is_file() {
        anyhow::bail!(
            "{}: no recording here: record the run with `mantra run SCENARIO --record` (mantra built with `--features record`)",
            file.display()
        );
    }
    let [pip, cargo] = install_commands();
    let Ok(viewer) = find_program("rerun", std::env::var_os("PATH").as_deref()) else {
        eprintln!(
            "no Rerun viewer (`rerun`) on the PATH. Install the one matching the recording (Rerun {RERUN_VERSION}):\n  {pip}\nor\n  {cargo}\nthen run `mantra view {}` again.",
            args.run.display()
        );
        return Ok(ExitCode::FAILURE);
    };
    let version = Command::new(&viewer)
        .arg("--version")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
        .unwrap_or_default();
    if !version.split_whitespace().any(|w| w == RERUN_VERSION) {
        eprintln!(
            "{} reports `{}`, but the recording needs Rerun {RERUN_VERSION}; install it with\n  {pip}\nor\n  {cargo}",
            viewer.display(),
            version.trim()
        );
        return Ok(ExitCode::FAILURE);
    }
    println!("opening {} in {}", file.display(), viewer.display());
    let status = Command::new(&viewer).arg(&file).status()?;
    Ok(if status.success() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
