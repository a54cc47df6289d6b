//! The final states of a sweep's jobs, as Slurm reports them (`scontrol -o show job`, or
//! `sacct` once the controller has forgotten them).

use std::fmt;

/// A Slurm job state (`JobState=` of `scontrol`, `State` of `sacct`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SlurmState {
    /// `PENDING`: waiting for resources.
    Pending,
    /// `RUNNING`.
    Running,
    /// `COMPLETING`: ended, its processes being cleaned up.
    Completing,
    /// `COMPLETED`: ended with exit code 0.
    Completed,
    /// `FAILED`: ended with a non-zero exit code.
    Failed,
    /// `CANCELLED`: cancelled by a user or an administrator.
    Cancelled,
    /// `TIMEOUT`: ended by its time limit.
    Timeout,
    /// `NODE_FAIL`: ended by the failure of its node.
    NodeFail,
    /// `OUT_OF_MEMORY`: ended by its memory limit.
    OutOfMemory,
    /// `PREEMPTED`: ended by preemption.
    Preempted,
    /// Any other state, by its Slurm name.
    Other(String),
}

impl SlurmState {
    /// The state of a Slurm name (`CANCELLED by 0`, as `sacct` writes it, is `Cancelled`).
    pub fn parse(text: &str) -> SlurmState {
        match text.split_whitespace().next().unwrap_or("") {
            "PENDING" => SlurmState::Pending,
            "RUNNING" => SlurmState::Running,
            "COMPLETING" => SlurmState::Completing,
            "COMPLETED" => SlurmState::Completed,
            "FAILED" => SlurmState::Failed,
            "CANCELLED" => SlurmState::Cancelled,
            "TIMEOUT" => SlurmState::Timeout,
            "NODE_FAIL" => SlurmState::NodeFail,
            "OUT_OF_MEMORY" => SlurmState::OutOfMemory,
            "PREEMPTED" => SlurmState::Preempted,
            other => SlurmState::Other(other.to_string()),
        }
    }

    /// Slurm's name of the state.
    pub fn name(&self) -> &str {
        match self {
            SlurmState::Pending => "PENDING",
            SlurmState::Running => "RUNNING",
            SlurmState::Completing => "COMPLETING",
            SlurmState::Completed => "COMPLETED",
            SlurmState::Failed => "FAILED",
            SlurmState::Cancelled => "CANCELLED",
            SlurmState::Timeout => "TIMEOUT",
            SlurmState::NodeFail => "NODE_FAIL",
            SlurmState::OutOfMemory => "OUT_OF_MEMORY",
            SlurmState::Preempted => "PREEMPTED",
            SlurmState::Other(name) => name,
        }
    }
}

impl fmt::Display for SlurmState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The final state of one job or array task.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JobState {
    /// `ID` of a job, `ID_TASK` of an array task.
    pub id: String,
    /// Its state.
    pub state: SlurmState,
    /// `EXIT:SIGNAL`.
    pub exit_code: String,
}

impl JobState {
    /// Whether the job (or task) completed (exit code 0).
    pub fn is_completed(&self) -> bool {
        self.state == SlurmState::Completed
    }

    /// Whether this is an array task (`ID_TASK`) rather than a job.
    pub fn is_array_task(&self) -> bool {
        self.id.contains('_')
    }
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
            let state = SlurmState::parse(field("JobState")?);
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
                state: SlurmState::parse(state),
                exit_code: exit_code.to_string(),
            })
        })
        .collect()
}

/// Sort key of `ID` / `ID_TASK`: numerically by job, then task.
pub(super) fn natural_key(id: &str) -> (u64, u64) {
    let (job, task) = id.split_once('_').unwrap_or((id, ""));
    (job.parse().unwrap_or(u64::MAX), task.parse().unwrap_or(0))
}
