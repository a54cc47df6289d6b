//! `mantra sweep`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;

use crate::experiment::slurm::{self, MAX_SHARDS, SlurmJob, SlurmTime, WaitLimit, find_program};
use crate::experiment::sweep::{
    DEFAULT_MAX_RUNS, SUMMARY_CSV, Shard, Sweep, SweepOptions, SweepSummary, collect,
    run_experiments, write_manifest,
};

/// Arguments of `mantra sweep`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    /// `collect DIR`: merge the shard summaries of a sweep folder.
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The sweep file (YAML).
    pub sweep: Option<PathBuf>,
    /// Worker threads, at least 1 (default: all cores).
    #[arg(short = 'j', long, value_parser = super::at_least_one)]
    pub jobs: Option<usize>,
    /// Output folder (default: `results/sweeps/<sweep file name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip runs whose outputs are complete (a `summary.json` in their folder).
    #[arg(long)]
    pub resume: bool,
    /// Run only the I-th of N deterministic slices (0 <= I < N), e.g. `--shard 0/4`.
    #[arg(long)]
    pub shard: Option<String>,
    /// Run the sweep on a Slurm cluster: write an array job (one task per shard) and a
    /// collect job into OUT/slurm/ and submit both with sbatch (tasks always resume).
    #[arg(long, conflicts_with_all = ["shard", "jobs"])]
    pub slurm: bool,
    /// Slurm partition of the jobs (default: the cluster's default partition).
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// Time limit of each array task and of the collect job: HH:MM:SS or D-HH:MM:SS.
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// CPUs of each array task, also its worker threads (default 1).
    #[arg(long, requires = "slurm")]
    pub cpus_per_task: Option<usize>,
    /// Number of shards = array tasks (default: one per run, at most 1000).
    #[arg(long, requires = "slurm")]
    pub shards: Option<usize>,
    /// Write the job scripts and print the sbatch commands, without submitting.
    #[arg(long, requires = "slurm")]
    pub dry_run: bool,
    /// Wait until the jobs have ended, then print the collected summary table (exit code
    /// 1 unless every task and every run completed).
    #[arg(long, requires = "slurm", conflicts_with = "dry_run")]
    pub wait: bool,
    /// With `--wait`: give up waiting after DURATION (90s, 45m, 2h, 1d, HH:MM:SS or
    /// D-HH:MM:SS), exit code 1; the jobs go on.
    #[arg(long, value_name = "DURATION", requires = "wait")]
    pub timeout: Option<String>,
    /// Allow a sweep of up to N runs (default 10000); a larger sweep is refused before
    /// it is expanded.
    #[arg(long, value_name = "N")]
    pub max_runs: Option<usize>,
    /// Write a Rerun recording of every run (`recording.rrd` in its folder; needs mantra
    /// built with the `record` feature).
    #[arg(long, conflicts_with = "slurm")]
    pub record: bool,
}

/// Sub-commands of `mantra sweep`.
#[derive(Debug, clap::Subcommand)]
pub enum SweepCommand {
    /// Merge `summary.shard-I-of-N.csv` of every shard into `summary.csv` (the runs of a
    /// missing shard from their folders or as failed; exit code 1 naming them).
    Collect {
        /// The sweep output folder.
        dir: PathBuf,
    },
}

/// `mantra sweep --slurm`: the scripts, then (unless `--dry-run`) the submission and
/// (with `--wait`) the collected table.
fn run_slurm(args: &Args, sweep: &Sweep, out: &Path) -> anyhow::Result<ExitCode> {
    let path_var = std::env::var_os("PATH");
    let time = args.time.as_deref().map(SlurmTime::parse).transpose()?;
    let timeout = args
        .timeout
        .as_deref()
        .map(slurm::parse_timeout)
        .transpose()?;
    if !args.dry_run {
        find_program("sbatch", path_var.as_deref())?;
    }
    if args.wait {
        find_program("squeue", path_var.as_deref())?;
    }
    let absolute = |p: &Path| -> anyhow::Result<PathBuf> {
        std::path::absolute(p).with_context(|| format!("{}: no absolute path", p.display()))
    };
    let job = SlurmJob {
        mantra: std::env::current_exe().context("the path of the running mantra")?,
        sweep: absolute(&sweep.path)?,
        out: absolute(out)?,
        name: sweep.name(),
        runs: sweep.runs.len(),
        shards: args.shards.unwrap_or(sweep.runs.len().min(MAX_SHARDS)),
        partition: args.partition.clone(),
        time,
        cpus_per_task: args.cpus_per_task.unwrap_or(1),
    };
    job.validate()?;
    write_manifest(sweep, &job.out)?;
    let [array, collect_script, submit_script] = job.write_scripts()?;
    println!(
        "wrote {} (array job: {} tasks for {} runs), {} and {}",
        array.display(),
        job.shards,
        job.runs,
        collect_script.display(),
        submit_script.display()
    );
    if args.dry_run {
        println!(
            "dry run, nothing submitted; submit with {} or",
            submit_script.display()
        );
        println!("  sbatch {}", job.array_submit_args().join(" "));
        println!(
            "  sbatch {}",
            job.collect_submit_args("<array job id>").join(" ")
        );
        return Ok(ExitCode::SUCCESS);
    }
    let submitted = slurm::submit(&job, path_var.as_deref())?;
    println!(
        "submitted array job {} ({} tasks) and collect job {} (afterany:{}); logs in {}",
        submitted.array,
        job.shards,
        submitted.collect,
        submitted.array,
        job.slurm_dir().display()
    );
    if !args.wait {
        return Ok(ExitCode::SUCCESS);
    }
    let limit = timeout.map(|timeout| WaitLimit {
        timeout,
        text: args.timeout.clone().unwrap_or_default(),
        out: job.out.clone(),
    });
    let states = slurm::wait(
        &submitted,
        path_var.as_deref(),
        Duration::from_secs(1),
        limit.as_ref(),
        |line| eprintln!("{line}"),
    )?;
    for s in &states {
        let what = if s.is_array_task() {
            "array task"
        } else {
            "job"
        };
        println!("{what} {}: {} (exit {})", s.id, s.state, s.exit_code);
    }
    let collect_ok = states
        .iter()
        .find(|s| s.id == submitted.collect)
        .is_none_or(|s| s.is_completed());
    let log = job
        .slurm_dir()
        .join(format!("collect-{}.log", submitted.collect));
    if !collect_ok && let Ok(text) = std::fs::read_to_string(&log) {
        eprint!("{}:\n{text}", log.display());
    }
    let summary_path = job.out.join(SUMMARY_CSV);
    std::fs::metadata(&summary_path).with_context(|| {
        format!(
            "the collect job {} wrote no {} (see {})",
            submitted.collect,
            summary_path.display(),
            log.display()
        )
    })?;
    let summary = SweepSummary::read(&summary_path)?;
    print!("{}", summary.terminal_table());
    println!(
        "{} runs ({} failed) in {}",
        summary.rows.len(),
        summary.failed(),
        summary_path.display()
    );
    Ok(
        if summary.failed() == 0 && states.iter().all(|s| s.is_completed()) {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        },
    )
}

/// Runs `mantra sweep` (exit code 1 when a run failed), `mantra sweep --slurm` or
/// `mantra sweep collect` (exit code 1 when shard summaries were missing; `summary.csv`
/// still holds every run the sweep folder tells of).
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if let Some(SweepCommand::Collect { dir }) = &args.command {
        let collected = collect(dir)?;
        println!(
            "collected {} runs into {}",
            collected.rows,
            dir.join(SUMMARY_CSV).display()
        );
        if !collected.is_complete() {
            anyhow::bail!("{}: {}", dir.display(), collected.missing_message());
        }
        return Ok(ExitCode::SUCCESS);
    }
    let path = args
        .sweep
        .clone()
        .context("a sweep file is needed: mantra sweep SWEEP.yaml")?;
    let observers = super::observers(args.record)?;
    let sweep = Sweep::load_with_limit(&path, args.max_runs.unwrap_or(DEFAULT_MAX_RUNS))?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let out = args.out.clone().unwrap_or_else(|| sweep.default_out());
    if args.slurm {
        return run_slurm(&args, &sweep, &out);
    }
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let options = SweepOptions {
        out: out.clone(),
        jobs,
        resume: args.resume,
        shard,
        progress: std::io::stderr().is_terminal(),
    };
    let outcomes = run_experiments(&sweep, &options, &observers)?;
    let failed: Vec<String> = outcomes
        .iter()
        .filter_map(|o| Some(format!("{}: {}", o.spec.name, o.failure()?)))
        .collect();
    let resumed = outcomes.iter().filter(|o| o.resumed).count();
    println!(
        "{} runs ({} resumed, {} failed) in {}",
        outcomes.len(),
        resumed,
        failed.len(),
        out.display()
    );
    for f in &failed {
        println!("  failed {f}");
    }
    Ok(if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
