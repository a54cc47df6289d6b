//! The Slurm client: finding Slurm's commands on the `PATH`, submitting the two jobs with
//! `sbatch`, and waiting for them with `squeue`, then reading their final states from
//! `scontrol` (or `sacct`).

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use super::state::natural_key;
use super::{JOBS_FILE, JobState, SlurmError, SlurmJob, parse_sacct_jobs, parse_scontrol_jobs};
use crate::experiment::sweep::SUMMARY_CSV;
use crate::io::write_atomic;

/// The first executable `program` in the directories of `path_var` (a `PATH` value).
pub fn find_program(program: &str, path_var: Option<&OsStr>) -> Result<PathBuf, SlurmError> {
    let not_found = || SlurmError::NotFound {
        program: program.to_string(),
        path: path_var
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_else(|| "PATH is not set".into()),
    };
    let dirs = path_var.ok_or_else(not_found)?;
    std::env::split_paths(dirs)
        .map(|dir| dir.join(program))
        .find(|candidate| is_executable(candidate))
        .ok_or_else(not_found)
}

#[cfg(unix)]
fn is_executable(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    path.metadata()
        .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

#[cfg(not(unix))]
fn is_executable(path: &Path) -> bool {
    path.is_file()
}

/// The job id in the output of `sbatch --parsable` (`ID` or `ID;CLUSTER`).
pub fn parse_job_id(output: &str) -> Option<String> {
    let id = output.trim().split(';').next()?.trim();
    (!id.is_empty() && id.bytes().all(|b| b.is_ascii_digit())).then(|| id.to_string())
}

/// Runs `program args` and returns its standard output, or the failure with its standard
/// error.
fn run_command(program: &Path, args: &[String]) -> Result<String, SlurmError> {
    let command = format!("{} {}", program.display(), args.join(" "));
    let output = Command::new(program)
        .args(args)
        .output()
        .map_err(|e| SlurmError::Command {
            command: command.clone(),
            status: format!("could not start: {e}"),
            stderr: String::new(),
        })?;
    if !output.status.success() {
        return Err(SlurmError::Command {
            command,
            status: output.status.to_string(),
            stderr: String::from_utf8_lossy(&output.stderr).trim().to_string(),
        });
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

/// The ids of a submitted sweep.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Submitted {
    /// The array job.
    pub array: String,
    /// The collect job.
    pub collect: String,
}

/// Removes the summaries of a previous submission (`summary.shard-*-of-*.csv`,
/// `summary.csv`) so that the collect job can never merge a stale shard; the runs'
/// folders stay, so completed runs are skipped.
fn remove_previous_summaries(out: &Path) -> Result<(), SlurmError> {
    let Ok(entries) = std::fs::read_dir(out) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let shard = name.starts_with("summary.shard-") && name.ends_with(".csv");
        if shard || name == SUMMARY_CSV {
            std::fs::remove_file(entry.path()).map_err(|e| SlurmError::Io {
                path: entry.path(),
                message: format!("cannot remove the previous summary: {e}"),
            })?;
        }
    }
    Ok(())
}

/// Submits the scripts written by [`SlurmJob::write_scripts`] with `sbatch` (found on
/// `path_var`): the array job, then the collect job with
/// `--dependency=afterany:<array id>`; records the ids in `OUT/slurm/jobs.txt`.
pub fn submit(job: &SlurmJob, path_var: Option<&OsStr>) -> Result<Submitted, SlurmError> {
    let sbatch = find_program("sbatch", path_var)?;
    remove_previous_summaries(&job.out)?;
    let submit_one = |args: Vec<String>| -> Result<String, SlurmError> {
        let output = run_command(&sbatch, &args)?;
        parse_job_id(&output).ok_or_else(|| SlurmError::JobId {
            command: format!("{} {}", sbatch.display(), args.join(" ")),
            output: output.trim().to_string(),
        })
    };
    let array = submit_one(job.array_submit_args())?;
    let collect = submit_one(job.collect_submit_args(&array))?;
    let path = job.slurm_dir().join(JOBS_FILE);
    write_atomic(
        &path,
        format!("array {array}\ncollect {collect}\n").as_bytes(),
    )
    .map_err(|e| SlurmError::Io {
        path: path.clone(),
        message: e.to_string(),
    })?;
    Ok(Submitted { array, collect })
}

/// How long [`wait`] waits at most: the duration and how the user wrote it.
#[derive(Debug, Clone)]
pub struct WaitLimit {
    /// The longest wait.
    pub timeout: Duration,
    /// As given (`2h`), for the message.
    pub text: String,
    /// The sweep's output folder, for the message of how to collect later.
    pub out: PathBuf,
}

/// Waits until both jobs have left the queue (polling `squeue` every `first_poll`,
/// growing by half each time up to 30 s; 5 failures of `squeue` in a row are an error),
/// calling `progress` with each new queue line,
/// then returns their final states from `scontrol` (or `sacct`; empty when neither knows
/// them any more). With a `limit`, gives up after its timeout with
/// [`SlurmError::WaitTimedOut`] (the jobs are left to run).
pub fn wait(
    submitted: &Submitted,
    path_var: Option<&OsStr>,
    first_poll: Duration,
    limit: Option<&WaitLimit>,
    mut progress: impl FnMut(&str),
) -> Result<Vec<JobState>, SlurmError> {
    let squeue = find_program("squeue", path_var)?;
    let ids = format!("{},{}", submitted.array, submitted.collect);
    let args: Vec<String> = ["-h", "-j", &ids, "-o", "%i %T"].map(String::from).to_vec();
    let mut delay = first_poll;
    let mut last = String::new();
    let started = Instant::now();
    let mut failures = 0;
    loop {
        if let Some(limit) = limit
            && started.elapsed() >= limit.timeout
        {
            return Err(SlurmError::WaitTimedOut {
                waited: limit.text.clone(),
                array: submitted.array.clone(),
                collect: submitted.collect.clone(),
                out: limit.out.clone(),
            });
        }
        let queue = match run_command(&squeue, &args) {
            Ok(text) => text,
            // Jobs already purged from the controller's memory are done.
            Err(SlurmError::Command { stderr, .. }) if stderr.contains("Invalid job id") => {
                String::new()
            }
            // A busy or restarting controller: try again, up to 5 times in a row.
            Err(e) if failures >= 5 => return Err(e),
            Err(e) => {
                failures += 1;
                progress(&format!("squeue failed ({failures} of 5 tries): {e}"));
                std::thread::sleep(delay);
                continue;
            }
        };
        failures = 0;
        let queue = queue.trim().to_string();
        if queue.is_empty() {
            break;
        }
        if queue != last {
            progress(&format!(
                "[{:>4} s] {}",
                started.elapsed().as_secs(),
                queue.replace('\n', ", ")
            ));
            last = queue;
        }
        let left = limit.map_or(delay, |l| l.timeout.saturating_sub(started.elapsed()));
        std::thread::sleep(delay.min(left));
        delay = (delay * 3 / 2).min(Duration::from_secs(30));
    }
    let scontrol = find_program("scontrol", path_var).ok();
    let from_scontrol = scontrol.and_then(|program| {
        let mut states = Vec::new();
        for id in [&submitted.array, &submitted.collect] {
            let args: Vec<String> = ["-o", "show", "job", id.as_str()]
                .map(String::from)
                .to_vec();
            states.extend(parse_scontrol_jobs(&run_command(&program, &args).ok()?));
        }
        Some(states)
    });
    if let Some(mut states) = from_scontrol.filter(|s| !s.is_empty()) {
        states.sort_by_key(|s| natural_key(&s.id));
        return Ok(states);
    }
    let from_sacct = find_program("sacct", path_var).ok().and_then(|program| {
        let args: Vec<String> = ["-n", "-P", "-X", "-j", &ids, "-o", "JobID,State,ExitCode"]
            .map(String::from)
            .to_vec();
        run_command(&program, &args)
            .ok()
            .map(|t| parse_sacct_jobs(&t))
    });
    Ok(from_sacct.unwrap_or_default())
}
