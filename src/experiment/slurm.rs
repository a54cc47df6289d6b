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
//! `submit.sh` submits both by hand, as [`submit`] does. The rendering functions are pure
//! functions of a [`SlurmJob`]; [`submit`] and [`wait`] run `sbatch`, `squeue` and
//! `scontrol` (or `sacct`).

use std::ffi::OsStr;
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::experiment::sweep::{DEFAULT_MAX_RUNS, SUMMARY_CSV};
use crate::io::write_atomic;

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

/// A Slurm time limit, `D-HH:MM:SS`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SlurmTime {
    /// Days.
    pub days: u32,
    /// Hours (any number when there are no days, below 24 after `D-`).
    pub hours: u32,
    /// Minutes, below 60.
    pub minutes: u32,
    /// Seconds, below 60.
    pub seconds: u32,
}

impl SlurmTime {
    /// Parses `HH:MM:SS` or `D-HH:MM:SS` (minutes and seconds two digits each).
    pub fn parse(text: &str) -> Result<SlurmTime, SlurmError> {
        let bad = || SlurmError::Time(text.to_string());
        let number = |s: &str, max_len: usize| -> Result<u32, SlurmError> {
            if s.is_empty() || s.len() > max_len || !s.bytes().all(|b| b.is_ascii_digit()) {
                return Err(bad());
            }
            s.parse().map_err(|_| bad())
        };
        let (days, clock) = match text.split_once('-') {
            Some((d, c)) => (Some(number(d, 3)?), c),
            None => (None, text),
        };
        let parts: Vec<&str> = clock.split(':').collect();
        let [h, m, s] = parts.as_slice() else {
            return Err(bad());
        };
        let hours = number(h, if days.is_some() { 2 } else { 4 })?;
        let (minutes, seconds) = (number(m, 2)?, number(s, 2)?);
        if m.len() != 2 || s.len() != 2 || minutes >= 60 || seconds >= 60 {
            return Err(bad());
        }
        if days.is_some() && hours >= 24 {
            return Err(bad());
        }
        let time = SlurmTime {
            days: days.unwrap_or(0),
            hours,
            minutes,
            seconds,
        };
        if time.days == 0 && hours == 0 && minutes == 0 && seconds == 0 {
            return Err(bad());
        }
        Ok(time)
    }
}

impl SlurmTime {
    /// The time limit as a duration.
    pub fn duration(&self) -> Duration {
        Duration::from_secs(
            ((u64::from(self.days) * 24 + u64::from(self.hours)) * 60 + u64::from(self.minutes))
                * 60
                + u64::from(self.seconds),
        )
    }
}

/// Parses the `--timeout` of `--wait`: `N` followed by `s`, `m`, `h` or `d` (`90s`, `45m`,
/// `2h`, `1d`), or a Slurm time `HH:MM:SS` / `D-HH:MM:SS`; more than zero.
pub fn parse_timeout(text: &str) -> Result<Duration, SlurmError> {
    let bad = || SlurmError::Timeout(text.to_string());
    if let Ok(time) = SlurmTime::parse(text) {
        return Ok(time.duration());
    }
    let unit = match text.chars().last() {
        Some('s') => 1,
        Some('m') => 60,
        Some('h') => 3600,
        Some('d') => 86_400,
        _ => return Err(bad()),
    };
    let number = &text[..text.len() - 1];
    if number.is_empty() || number.len() > 9 || !number.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    let n: u64 = number.parse().map_err(|_| bad())?;
    if n == 0 {
        return Err(bad());
    }
    Ok(Duration::from_secs(n * unit))
}

impl fmt::Display for SlurmTime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.days > 0 {
            write!(f, "{}-", self.days)?;
        }
        write!(
            f,
            "{:02}:{:02}:{:02}",
            self.hours, self.minutes, self.seconds
        )
    }
}

/// Everything the two job scripts need: absolute paths and the resources of a task.
#[derive(Debug, Clone, PartialEq)]
pub struct SlurmJob {
    /// The `mantra` executable the tasks run (absolute; every node must see it).
    pub mantra: PathBuf,
    /// The sweep file (absolute).
    pub sweep: PathBuf,
    /// The sweep's output folder (absolute, on a filesystem every node sees).
    pub out: PathBuf,
    /// Job name (`mantra-<name>` and `mantra-<name>-collect`, characters other than
    /// letters, digits, `_`, `-` and `.` replaced by `-`).
    pub name: String,
    /// Number of runs of the sweep.
    pub runs: usize,
    /// Number of shards = array tasks.
    pub shards: usize,
    /// `--partition`, or Slurm's default partition.
    pub partition: Option<String>,
    /// `--time` of every task and of the collect job, or the partition's default.
    pub time: Option<SlurmTime>,
    /// CPUs of a task; also the task's worker threads (`mantra sweep -j`).
    pub cpus_per_task: usize,
}

/// Whether a path can stand as it is on an `#SBATCH` line (Slurm splits those lines at
/// white space and expands `%` patterns in file names).
fn check_sbatch_path(path: &Path) -> Result<(), SlurmError> {
    let bad = |message: &str| SlurmError::Path {
        path: path.to_path_buf(),
        message: message.to_string(),
    };
    if !path.is_absolute() {
        return Err(bad("expected an absolute path"));
    }
    let text = path
        .to_str()
        .ok_or_else(|| bad("the path is not UTF-8, which #SBATCH lines need"))?;
    if text
        .chars()
        .any(|c| c.is_whitespace() || matches!(c, '%' | '"' | '\'' | '\\'))
    {
        return Err(bad(
            "an #SBATCH line cannot hold white space, quotes, `\\` or `%` in the output \
             folder; choose another --out",
        ));
    }
    Ok(())
}

/// `text` quoted for a POSIX shell (as it is when it only holds safe characters).
pub fn shell_quote(text: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "_-./:=,+@".contains(c);
    if !text.is_empty() && text.chars().all(safe) {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', r"'\''"))
    }
}

fn quote_path(path: &Path) -> String {
    shell_quote(&path.to_string_lossy())
}

impl SlurmJob {
    /// Checks the options: at least one shard and at most one per run (and at most
    /// [`MAX_SHARDS`]), at least one CPU, a plain partition name, absolute paths and an
    /// output folder that `#SBATCH` lines can hold.
    pub fn validate(&self) -> Result<(), SlurmError> {
        if self.shards == 0 || self.shards > self.runs.min(MAX_SHARDS) {
            return Err(SlurmError::Shards {
                shards: self.shards,
                runs: self.runs,
                max: self.runs.min(MAX_SHARDS),
            });
        }
        if self.cpus_per_task == 0 {
            return Err(SlurmError::Cpus);
        }
        if let Some(p) = &self.partition
            && (p.is_empty()
                || !p
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-.,".contains(c)))
        {
            return Err(SlurmError::Partition(p.clone()));
        }
        check_sbatch_path(&self.out)?;
        for path in [&self.mantra, &self.sweep] {
            if !path.is_absolute() {
                return Err(SlurmError::Path {
                    path: path.clone(),
                    message: "expected an absolute path".into(),
                });
            }
        }
        Ok(())
    }

    /// The folder of the scripts and logs, `OUT/slurm`.
    pub fn slurm_dir(&self) -> PathBuf {
        self.out.join(SLURM_DIR)
    }

    /// The array script's path.
    pub fn array_script_path(&self) -> PathBuf {
        self.slurm_dir().join(ARRAY_SCRIPT)
    }

    /// The collect script's path.
    pub fn collect_script_path(&self) -> PathBuf {
        self.slurm_dir().join(COLLECT_SCRIPT)
    }

    /// The `--array` value, `0-(N-1)`: task `I` is shard `I`.
    pub fn array_range(&self) -> String {
        format!("0-{}", self.shards - 1)
    }

    /// The `#SBATCH` lines of the array job (`array`) or of the collect job.
    fn resource_lines(&self, array: bool) -> String {
        let name: String = self
            .name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "_-.".contains(c) {
                    c
                } else {
                    '-'
                }
            })
            .collect();
        let (job_name, log) = if array {
            (format!("mantra-{name}"), "array-%A_%a.log")
        } else {
            (format!("mantra-{name}-collect"), "collect-%j.log")
        };
        let mut lines = format!("#SBATCH --job-name={job_name}\n");
        if !array {
            lines.push_str("#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n");
        } else {
            lines.push_str(&format!("#SBATCH --array={}\n", self.array_range()));
            lines.push_str(&format!(
                "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task={}\n",
                self.cpus_per_task
            ));
        }
        if let Some(p) = &self.partition {
            lines.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        if let Some(t) = &self.time {
            lines.push_str(&format!("#SBATCH --time={t}\n"));
        }
        lines.push_str(&format!(
            "#SBATCH --output={}\n",
            self.slurm_dir().join(log).display()
        ));
        lines
    }

    /// The array job's script: one task per shard, each
    /// `mantra sweep SWEEP --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT --out DIR
    /// --resume -j C`, its log in `DIR/slurm/array-<job id>_<task>.log`.
    pub fn array_script(&self) -> String {
        let n = self.shards;
        let out = self.out.display();
        format!(
            "#!/bin/bash\n\
             # mantra sweep on a Slurm cluster: the array job, one task per shard.\n\
             #\n\
             #   sweep:       {sweep} ({runs} runs)\n\
             #   output OUT:  {out}\n\
             #                (on a filesystem that every node sees)\n\
             #   shards:      {n}; run k (0-based, in sweep order) belongs to shard k mod {n}\n\
             #   collect job: {collect},\n\
             #                submitted with --dependency=afterany:<this array's job id>\n\
             #\n\
             # Array task I runs shard I/{n} with --resume: every run of the shard that has no\n\
             # summary.json yet (completed runs are skipped, so submitting again resumes), each\n\
             # into its own folder OUT/<run>/, then it writes OUT/summary.shard-I-of-{n}.csv.\n\
             # A failed run is recorded there and in its folder (error.txt), the other runs go\n\
             # on, and the task ends with status 1. Shards never write the same file. Once\n\
             # every task has ended, whatever the outcome, the collect job merges the shard\n\
             # summaries into OUT/summary.csv.\n\
             #\n\
             # Written by `mantra sweep --slurm`, which submits this script and the collect\n\
             # job; OUT/slurm/{submit} does the same by hand. Logs: OUT/slurm/.\n\
             {resources}\
             set -euo pipefail\n\
             \n\
             # Shard I of {n} is task I of the whole array 0-{last}: refuse a partial array.\n\
             if [ \"${{SLURM_ARRAY_TASK_COUNT:-}}\" != {n} ]; then\n\
             \x20   echo \"mantra: expected the whole array 0-{last} ({n} tasks), got\" \
             \"SLURM_ARRAY_TASK_COUNT=${{SLURM_ARRAY_TASK_COUNT:-unset}}\" >&2\n\
             \x20   exit 2\n\
             fi\n\
             \n\
             exec {mantra} sweep {sweep_q} \\\n\
             \x20   --shard \"$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\" \\\n\
             \x20   --out {out_q} --resume -j {cpus}{max_runs}\n",
            max_runs = if self.runs > DEFAULT_MAX_RUNS {
                format!(" --max-runs {}", self.runs)
            } else {
                String::new()
            },
            sweep = self.sweep.display(),
            runs = self.runs,
            collect = self.collect_script_path().display(),
            submit = SUBMIT_SCRIPT,
            resources = self.resource_lines(true),
            last = n - 1,
            mantra = quote_path(&self.mantra),
            sweep_q = quote_path(&self.sweep),
            out_q = quote_path(&self.out),
            cpus = self.cpus_per_task,
        )
    }

    /// The collect job's script: `mantra sweep collect DIR`, its log in
    /// `DIR/slurm/collect-<job id>.log`.
    pub fn collect_script(&self) -> String {
        let out = self.out.display();
        let n = self.shards;
        format!(
            "#!/bin/bash\n\
             # mantra sweep on a Slurm cluster: the collect job.\n\
             #\n\
             #   output OUT:  {out}\n\
             #   array job:   {array}\n\
             #\n\
             # Submitted with --dependency=afterany:<array job id>, it runs once every task of\n\
             # the array has ended, whatever the outcome, and merges the shard summaries\n\
             # OUT/summary.shard-I-of-{n}.csv (I = 0..{last}) into OUT/summary.csv.\n\
             # The runs of a shard that wrote no summary (its task was cancelled, timed out or\n\
             # died) are read from their folders or marked failed; the job then ends with\n\
             # status 1 and its log names the missing shards and runs.\n\
             {resources}\
             set -euo pipefail\n\
             \n\
             exec {mantra} sweep collect {out_q}\n",
            array = self.array_script_path().display(),
            last = n - 1,
            resources = self.resource_lines(false),
            mantra = quote_path(&self.mantra),
            out_q = quote_path(&self.out),
        )
    }

    /// A script that submits both jobs by hand, as [`submit`] does.
    pub fn submit_script(&self) -> String {
        format!(
            "#!/bin/bash\n\
             # Submits the sweep's two jobs by hand, as `mantra sweep --slurm` does: the array,\n\
             # then the collect job, which starts once the whole array has ended (afterany).\n\
             # The previous summaries are removed first; the runs' folders stay, so runs that\n\
             # completed are skipped.\n\
             set -euo pipefail\n\
             \n\
             rm -f {out}/summary.shard-*-of-*.csv {out}/{summary}\n\
             array=$(sbatch --parsable {array})\n\
             array=${{array%%;*}}  # --parsable prints ID or ID;CLUSTER\n\
             collect=$(sbatch --parsable --dependency=afterany:\"$array\" {collect})\n\
             echo \"array job $array, collect job ${{collect%%;*}}\"\n",
            out = quote_path(&self.out),
            summary = SUMMARY_CSV,
            array = quote_path(&self.array_script_path()),
            collect = quote_path(&self.collect_script_path()),
        )
    }

    /// `sbatch` arguments of the array job.
    pub fn array_submit_args(&self) -> Vec<String> {
        vec![
            "--parsable".into(),
            self.array_script_path().display().to_string(),
        ]
    }

    /// `sbatch` arguments of the collect job, after the array job `array_id`.
    pub fn collect_submit_args(&self, array_id: &str) -> Vec<String> {
        vec![
            "--parsable".into(),
            format!("--dependency=afterany:{array_id}"),
            self.collect_script_path().display().to_string(),
        ]
    }

    /// Writes the three scripts into `OUT/slurm/` (created, also for the logs) and returns
    /// their paths (array, collect, submit).
    pub fn write_scripts(&self) -> Result<[PathBuf; 3], SlurmError> {
        let paths = [
            self.array_script_path(),
            self.collect_script_path(),
            self.slurm_dir().join(SUBMIT_SCRIPT),
        ];
        let texts = [
            self.array_script(),
            self.collect_script(),
            self.submit_script(),
        ];
        for (path, text) in paths.iter().zip(texts) {
            write_atomic(path, text.as_bytes()).map_err(|e| SlurmError::Io {
                path: path.clone(),
                message: e.to_string(),
            })?;
            set_executable(path)?;
        }
        Ok(paths)
    }
}

#[cfg(unix)]
fn set_executable(path: &Path) -> Result<(), SlurmError> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).map_err(|e| {
        SlurmError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    })
}

#[cfg(not(unix))]
fn set_executable(_: &Path) -> Result<(), SlurmError> {
    Ok(())
}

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

/// The final state of one job or array task.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JobState {
    /// `ID` of a job, `ID_TASK` of an array task.
    pub id: String,
    /// `COMPLETED`, `FAILED`, `CANCELLED`, `TIMEOUT`, ...
    pub state: String,
    /// `EXIT:SIGNAL`.
    pub exit_code: String,
}

/// The jobs in the output of `scontrol -o show job` (one line per job or array task).
pub fn parse_scontrol_jobs(text: &str) -> Vec<JobState> {
    text.lines()
        .filter_map(|line| {
            let field = |key: &str| {
                line.split_whitespace()
                    .find_map(|w| w.strip_prefix(key)?.strip_prefix('='))
                    .filter(|v| *v != "N/A" && *v != "(null)")
            };
            let state = field("JobState")?.to_string();
            let id = match (field("ArrayJobId"), field("ArrayTaskId")) {
                (Some(a), Some(t)) => format!("{a}_{t}"),
                _ => field("JobId")?.to_string(),
            };
            Some(JobState {
                id,
                state,
                exit_code: field("ExitCode").unwrap_or("?").to_string(),
            })
        })
        .collect()
}

/// The jobs in the output of `sacct -n -P -X -o JobID,State,ExitCode`.
pub fn parse_sacct_jobs(text: &str) -> Vec<JobState> {
    text.lines()
        .filter_map(|line| {
            let mut parts = line.split('|');
            let (id, state, exit_code) = (parts.next()?, parts.next()?, parts.next()?);
            (!id.is_empty()).then(|| JobState {
                id: id.to_string(),
                // `CANCELLED by 0` -> `CANCELLED`.
                state: state.split_whitespace().next().unwrap_or("").to_string(),
                exit_code: exit_code.to_string(),
            })
        })
        .collect()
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

/// Sort key of `ID` / `ID_TASK`: numerically by job, then task.
fn natural_key(id: &str) -> (u64, u64) {
    let (job, task) = id.split_once('_').unwrap_or((id, ""));
    (job.parse().unwrap_or(u64::MAX), task.parse().unwrap_or(0))
}

/// A collected `summary.csv` for a terminal.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SummaryTable {
    /// The aligned table, then the errors of failed runs.
    pub text: String,
    /// Rows (runs).
    pub runs: usize,
    /// Rows whose status is not `completed`.
    pub failed: usize,
}

/// The collected `summary.csv` as an aligned table for a terminal: index, run, status,
/// the parameters, steps, the final value of each error, and the error of failed runs.
pub fn summary_table(summary_csv: &str) -> Result<SummaryTable, csv::Error> {
    let mut reader = csv::Reader::from_reader(summary_csv.as_bytes());
    let header = reader.headers()?.clone();
    let keep: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(k, h)| {
            let parameter = header
                .iter()
                .position(|x| x == "steps")
                .is_some_and(|s| *k < s);
            (parameter && *h != "error") || *h == "steps" || h.ends_with("_final")
        })
        .map(|(k, _)| k)
        .collect();
    let error_column = header.iter().position(|h| h == "error");
    let status_column = header.iter().position(|h| h == "status");
    let mut failed = 0;
    let mut rows: Vec<Vec<String>> = vec![keep.iter().map(|&k| header[k].to_string()).collect()];
    let mut errors = Vec::new();
    for record in reader.records() {
        let record = record?;
        if status_column.and_then(|c| record.get(c)) != Some("completed") {
            failed += 1;
        }
        rows.push(
            keep.iter()
                .map(|&k| {
                    let cell = record.get(k).unwrap_or("");
                    match cell.parse::<f64>() {
                        Ok(x) if header[k].ends_with("_final") => {
                            crate::trace::compare::format_significant(x)
                        }
                        _ => cell.to_string(),
                    }
                })
                .collect(),
        );
        if let Some(e) = error_column
            .and_then(|c| record.get(c))
            .filter(|e| !e.is_empty())
        {
            errors.push(format!("  {}: {e}", record.get(1).unwrap_or("")));
        }
    }
    let widths: Vec<usize> = (0..keep.len())
        .map(|k| rows.iter().map(|r| r[k].len()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for row in &rows {
        let line: Vec<String> = row
            .iter()
            .zip(&widths)
            .map(|(cell, w)| format!("{cell:<w$}"))
            .collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
    }
    if !errors.is_empty() {
        out.push_str("errors:\n");
        for e in errors {
            out.push_str(&e);
            out.push('\n');
        }
    }
    Ok(SummaryTable {
        text: out,
        runs: rows.len() - 1,
        failed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job() -> SlurmJob {
        SlurmJob {
            mantra: PathBuf::from("/opt/mantra/bin/mantra"),
            sweep: PathBuf::from("/home/ana/sweeps/switch time.yaml"),
            out: PathBuf::from("/scratch/ana/switch_time"),
            name: "switch time".into(),
            runs: 10,
            shards: 4,
            partition: Some("short".into()),
            time: Some(SlurmTime::parse("01:30:00").unwrap()),
            cpus_per_task: 2,
        }
    }

    #[test]
    fn the_array_script_has_one_task_per_shard_and_runs_its_shard() {
        let job = job();
        job.validate().unwrap();
        let script = job.array_script();
        let lines: Vec<&str> = script.lines().collect();
        assert_eq!(lines[0], "#!/bin/bash");
        let sbatch: Vec<&str> = lines
            .iter()
            .copied()
            .filter(|l| l.starts_with("#SBATCH"))
            .collect();
        assert_eq!(
            sbatch,
            [
                "#SBATCH --job-name=mantra-switch-time",
                "#SBATCH --array=0-3",
                "#SBATCH --ntasks=1",
                "#SBATCH --cpus-per-task=2",
                "#SBATCH --partition=short",
                "#SBATCH --time=01:30:00",
                "#SBATCH --output=/scratch/ana/switch_time/slurm/array-%A_%a.log",
            ]
        );
        // sbatch reads #SBATCH lines only before the first command: nothing but comments
        // and blank lines before the last of them.
        let last = lines
            .iter()
            .rposition(|l| l.starts_with("#SBATCH"))
            .unwrap();
        assert!(lines[1..last].iter().all(|l| l.starts_with('#')));
        assert!(script.contains("if [ \"${SLURM_ARRAY_TASK_COUNT:-}\" != 4 ]; then"));
        assert!(script.ends_with(
            "exec /opt/mantra/bin/mantra sweep '/home/ana/sweeps/switch time.yaml' \\\n    \
             --shard \"$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\" \\\n    \
             --out /scratch/ana/switch_time --resume -j 2\n"
        ));
    }

    #[test]
    fn the_collect_script_merges_the_output_folder() {
        let mut job = job();
        job.time = None;
        job.partition = None;
        let script = job.collect_script();
        let sbatch: Vec<&str> = script
            .lines()
            .filter(|l| l.starts_with("#SBATCH"))
            .collect();
        assert_eq!(
            sbatch,
            [
                "#SBATCH --job-name=mantra-switch-time-collect",
                "#SBATCH --ntasks=1",
                "#SBATCH --cpus-per-task=1",
                "#SBATCH --output=/scratch/ana/switch_time/slurm/collect-%j.log",
            ]
        );
        assert!(
            script
                .ends_with("exec /opt/mantra/bin/mantra sweep collect /scratch/ana/switch_time\n")
        );
        assert_eq!(
            job.collect_submit_args("4711"),
            [
                "--parsable",
                "--dependency=afterany:4711",
                "/scratch/ana/switch_time/slurm/collect.sbatch"
            ]
        );
        let submit = job.submit_script();
        assert!(submit.contains(
            "collect=$(sbatch --parsable --dependency=afterany:\"$array\" \
             /scratch/ana/switch_time/slurm/collect.sbatch)"
        ));
        assert!(submit.contains(
            "rm -f /scratch/ana/switch_time/summary.shard-*-of-*.csv \
             /scratch/ana/switch_time/summary.csv"
        ));
    }

    #[test]
    fn bad_options_are_named() {
        let with = |f: &dyn Fn(&mut SlurmJob)| {
            let mut j = job();
            f(&mut j);
            j.validate().unwrap_err().to_string()
        };
        assert_eq!(
            with(&|j| j.shards = 11),
            "--shards 11: expected 1 to 10 for a sweep of 10 runs"
        );
        assert_eq!(
            with(&|j| j.shards = 0),
            "--shards 0: expected 1 to 10 for a sweep of 10 runs"
        );
        assert_eq!(
            with(&|j| j.cpus_per_task = 0),
            "--cpus-per-task 0: a task needs at least one CPU"
        );
        assert!(with(&|j| j.partition = Some("a b".into())).starts_with("--partition `a b`"));
        let e = with(&|j| j.out = PathBuf::from("/scratch/my sweep"));
        assert!(
            e.starts_with("/scratch/my sweep: an #SBATCH line cannot hold white space"),
            "{e}"
        );
        let e = with(&|j| j.out = PathBuf::from("/scratch/100%"));
        assert!(e.contains("`%`"), "{e}");
        let e = with(&|j| j.out = PathBuf::from("relative"));
        assert_eq!(e, "relative: expected an absolute path");
    }

    #[test]
    fn times_parse_in_slurm_formats_only() {
        let t = |s: &str| SlurmTime::parse(s).map(|t| t.to_string());
        assert_eq!(t("01:30:00").unwrap(), "01:30:00");
        assert_eq!(t("100:00:00").unwrap(), "100:00:00");
        assert_eq!(t("2-04:00:09").unwrap(), "2-04:00:09");
        assert_eq!(t("0-00:00:30").unwrap(), "00:00:30");
        for bad in [
            "90",
            "1:30",
            "01:60:00",
            "01:00:60",
            "1-24:00:00",
            "00:00:00",
            "1h",
            "01:3:00",
            "-01:00:00",
            "01:00:00:00",
            " 01:00:00",
            "",
        ] {
            let e = SlurmTime::parse(bad).unwrap_err().to_string();
            assert!(
                e.starts_with(&format!("--time `{bad}`: expected HH:MM:SS or D-HH:MM:SS")),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn shell_quoting_keeps_plain_paths_and_quotes_the_rest() {
        assert_eq!(shell_quote("/a/b-c_d.yaml"), "/a/b-c_d.yaml");
        assert_eq!(shell_quote("/a b/c"), "'/a b/c'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote("$HOME"), "'$HOME'");
        assert_eq!(shell_quote(""), "''");
    }

    #[test]
    fn job_ids_and_states_parse() {
        assert_eq!(parse_job_id("123\n").as_deref(), Some("123"));
        assert_eq!(parse_job_id("123;cluster\n").as_deref(), Some("123"));
        assert_eq!(parse_job_id("Submitted batch job 123"), None);
        assert_eq!(parse_job_id(""), None);
        let scontrol = "JobId=8 ArrayJobId=7 ArrayTaskId=1 JobName=x JobState=FAILED \
                        Reason=NonZeroExitCode ExitCode=1:0 RunTime=00:00:03\n\
                        JobId=7 ArrayJobId=7 ArrayTaskId=0 JobName=x JobState=COMPLETED \
                        ExitCode=0:0\n\
                        JobId=9 JobName=x-collect ArrayJobId=N/A JobState=COMPLETED ExitCode=0:0\n";
        let states = parse_scontrol_jobs(scontrol);
        let ids: Vec<(&str, &str, &str)> = states
            .iter()
            .map(|s| (s.id.as_str(), s.state.as_str(), s.exit_code.as_str()))
            .collect();
        assert_eq!(
            ids,
            [
                ("7_1", "FAILED", "1:0"),
                ("7_0", "COMPLETED", "0:0"),
                ("9", "COMPLETED", "0:0")
            ]
        );
        let sacct = "7_0|COMPLETED|0:0\n7_1|CANCELLED by 0|0:15\n9|COMPLETED|0:0\n";
        let states = parse_sacct_jobs(sacct);
        assert_eq!(states[1].state, "CANCELLED");
        assert_eq!(states[1].exit_code, "0:15");
        assert!(natural_key("7_10") > natural_key("7_9"));
    }

    #[test]
    fn programs_are_found_on_the_path_only() {
        let dir = tempfile::tempdir().unwrap();
        let path = std::env::join_paths([dir.path()]).unwrap();
        let e = find_program("sbatch", Some(&path)).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!(
                "`sbatch` is not on the PATH ({}): --slurm submits",
                dir.path().display()
            )),
            "{e}"
        );
        let sbatch = dir.path().join("sbatch");
        std::fs::write(&sbatch, "#!/bin/sh\n").unwrap();
        // Not executable yet.
        assert!(find_program("sbatch", Some(&path)).is_err());
        set_executable(&sbatch).unwrap();
        assert_eq!(find_program("sbatch", Some(&path)).unwrap(), sbatch);
        assert!(find_program("sbatch", None).is_err());
    }

    #[test]
    fn the_summary_table_shows_parameters_final_errors_and_failures() {
        let csv = "index,run,status,error,control.switch_time,steps,wall_time_s,\
                   manip_dist_initial,manip_dist_final\n\
                   0,000_a,completed,,0.5,31,1.25,0.9,0.123456\n\
                   1,001_b,failed,step 3: the robot fell,1.0,,,,\n";
        let table = summary_table(csv).unwrap();
        assert_eq!((table.runs, table.failed), (2, 1));
        assert_eq!(
            table.text,
            "index  run    status     control.switch_time  steps  manip_dist_final\n\
             0      000_a  completed  0.5                  31     0.1235\n\
             1      001_b  failed     1.0\n\
             errors:\n  001_b: step 3: the robot fell\n"
        );
    }
}
