//! Sweeps on a Slurm cluster, through Slurm's own job arrays (no scheduler of mantra's).
//!
//! A sweep of `R` runs split into `N` shards (run `k` in shard `k mod N`) becomes two
//! jobs, written as scripts into `DIR/slurm/`:
//!
//! - `array.sbatch`: an array job `--array=0-(N-1)`; task `I` runs
//!   `mantra sweep SWEEP --shard I/N --out DIR --resume`, which writes one folder per run
//!   and `DIR/summary.shard-I-of-N.csv` (shards never write the same file);
//! - `collect.sbatch`: submitted with `--dependency=afterany:<array job id>`, so it runs
//!   once every task has ended, whatever their outcome; it runs
//!   `mantra sweep collect DIR`, which merges the shard summaries into `DIR/summary.csv`
//!   (the runs of a shard that wrote nothing are read from their folders or marked
//!   failed).
//!
//! `submit.sh` submits both by hand, as [`submit`] does. One concern a file: `script.rs`
//! (the scripts, pure functions of a [`SlurmJob`]), `time.rs` (Slurm's durations),
//! `client.rs` ([`submit`] and [`wait`] run `sbatch`, `squeue` and `scontrol` or `sacct`)
//! and `state.rs` (the jobs' final states). The summary table that `--wait` prints is the
//! sweep's ([`crate::experiment::sweep::SweepSummary::terminal_table`]).

mod client;
mod script;
mod state;
mod time;

pub use client::{Submitted, WaitLimit, find_program, parse_job_id, submit, wait};
pub use script::{SlurmJob, shell_quote};
pub use state::{JobState, SlurmState, parse_sacct_jobs, parse_scontrol_jobs};
pub use time::{SlurmTime, parse_timeout};

use std::path::PathBuf;

/// The folder of the scripts and the logs, inside the sweep's output folder.
pub const SLURM_DIR: &str = "slurm";
/// The array job's script.
pub const ARRAY_SCRIPT: &str = "array.sbatch";
/// The collect job's script.
pub const COLLECT_SCRIPT: &str = "collect.sbatch";
/// A shell script that submits both jobs by hand.
pub const SUBMIT_SCRIPT: &str = "submit.sh";
/// The ids of the last submitted jobs (`array ID`, `collect ID`, one a line).
pub const JOBS_FILE: &str = "jobs.txt";
/// The largest number of shards (Slurm's default `MaxArraySize` is 1001: indices up to
/// 1000).
pub const MAX_SHARDS: usize = 1000;

/// An error of the Slurm back-end: a bad option, a missing command, a failed command.
#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    /// A `--time` that is not `HH:MM:SS` or `D-HH:MM:SS`.
    #[error(
        "--time `{0}`: expected HH:MM:SS or D-HH:MM:SS with minutes and seconds below 60 and \
         more than zero in all (for example 01:30:00)"
    )]
    Time(String),
    /// A `--timeout` that is not a duration.
    #[error(
        "--timeout `{0}`: expected a duration such as 90s, 45m, 2h or 1d, or HH:MM:SS or \
         D-HH:MM:SS, more than zero"
    )]
    Timeout(String),
    /// `--wait` gave up after its `--timeout`; the jobs go on.
    #[error(
        "gave up waiting after {waited} (--timeout): jobs {array} and {collect} are still queued \
         or running and go on; follow them with `squeue -j {array},{collect}`, cancel them with \
         `scancel {array} {collect}`, then `mantra sweep collect {}` merges what they wrote",
        out.display()
    )]
    WaitTimedOut {
        /// How long it waited, as given.
        waited: String,
        /// The array job.
        array: String,
        /// The collect job.
        collect: String,
        /// The sweep's output folder.
        out: PathBuf,
    },
    /// A number of shards that is zero, above the number of runs or above [`MAX_SHARDS`].
    #[error("--shards {shards}: expected 1 to {max} for a sweep of {runs} runs")]
    Shards {
        /// The requested number.
        shards: usize,
        /// The sweep's runs.
        runs: usize,
        /// The largest allowed.
        max: usize,
    },
    /// `--cpus-per-task 0`.
    #[error("--cpus-per-task 0: a task needs at least one CPU")]
    Cpus,
    /// A partition name Slurm cannot take on an `#SBATCH` line.
    #[error("--partition `{0}`: expected letters, digits, `_`, `-`, `.` or `,`")]
    Partition(String),
    /// A path that cannot appear on an `#SBATCH` line or is not absolute.
    #[error("{}: {message}", path.display())]
    Path {
        /// The path.
        path: PathBuf,
        /// Why it cannot be used.
        message: String,
    },
    /// A Slurm command that is not on the `PATH`.
    #[error(
        "`{program}` is not on the PATH ({path}): --slurm submits through Slurm's client \
         commands; install them (Debian: apt-get install slurm-client), load them (for \
         example `module load slurm`), or write the scripts only with --dry-run"
    )]
    NotFound {
        /// The command.
        program: String,
        /// The `PATH` searched.
        path: String,
    },
    /// A Slurm command that could not start or failed.
    #[error("`{command}` failed ({status}): {stderr}")]
    Command {
        /// The command line.
        command: String,
        /// Its exit status, or why it did not start.
        status: String,
        /// Its standard error.
        stderr: String,
    },
    /// `sbatch --parsable` printed something other than a job id.
    #[error("`{command}` printed `{output}`, not a job id")]
    JobId {
        /// The command line.
        command: String,
        /// What it printed.
        output: String,
    },
    /// A file could not be written or removed.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What happened.
        message: String,
    },
}

#[cfg(test)]
mod tests;
