//! The job scripts: the array job, the collect job and `submit.sh`, pure functions of a
//! [`SlurmJob`], and the checks of its options.

use std::path::{Path, PathBuf};

use super::{
    ARRAY_SCRIPT, COLLECT_SCRIPT, MAX_SHARDS, SLURM_DIR, SUBMIT_SCRIPT, SlurmError, SlurmTime,
};
use crate::experiment::sweep::{DEFAULT_MAX_RUNS, SUMMARY_CSV};
use crate::io::write_atomic;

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
pub(super) fn set_executable(path: &Path) -> Result<(), SlurmError> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).map_err(|e| {
        SlurmError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    })
}

#[cfg(not(unix))]
pub(super) fn set_executable(_: &Path) -> Result<(), SlurmError> {
    Ok(())
}
