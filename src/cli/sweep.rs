//! `mantra sweep`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;

use crate::experiment::sweep::{
    RunSpec, SUMMARY_CSV, Shard, Sweep, SweepOptions, collect, run_sweep,
};
use crate::experiment::{self, RunOptions};
use crate::scenario::Scenario;
use crate::trace::summary::{RunStatus, Summary};

/// Arguments of `mantra sweep`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    /// `collect DIR`: merge the shard summaries of a sweep folder.
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The sweep file (YAML).
    pub sweep: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(short = 'j', long)]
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
}

/// Sub-commands of `mantra sweep`.
#[derive(Debug, clap::Subcommand)]
pub enum SweepCommand {
    /// Merge `summary.shard-I-of-N.csv` of every shard into `summary.csv`.
    Collect {
        /// The sweep output folder.
        dir: PathBuf,
    },
}

/// One real run of a sweep: the scenario from its value, `experiment::run` into `dir`.
fn run_one(base: &Path, cache: &Path, spec: &RunSpec, dir: &Path) -> Result<Summary, String> {
    let scenario = Scenario::from_value(spec.scenario.clone(), base).map_err(|e| e.to_string())?;
    let options = RunOptions {
        out: dir.to_path_buf(),
        joints: false,
        progress: false,
        cache_dir: Some(cache.to_path_buf()),
    };
    experiment::run(&scenario, &options)
        .map(|report| report.summary)
        .map_err(|e| e.to_string())
}

/// Runs `mantra sweep` (exit code 1 when a run failed) or `mantra sweep collect`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if let Some(SweepCommand::Collect { dir }) = args.command {
        let rows = collect(&dir)?;
        println!(
            "collected {rows} runs into {}",
            dir.join(SUMMARY_CSV).display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    let path = args
        .sweep
        .context("a sweep file is needed: mantra sweep SWEEP.yaml")?;
    let sweep = Sweep::load(&path)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let out = args.out.unwrap_or_else(|| {
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into());
        PathBuf::from("results/sweeps").join(stem)
    });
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
    let cache = out.join(".cache");
    let outcomes = run_sweep(&sweep, &options, |spec, dir| {
        run_one(&sweep.base, &cache, spec, dir)
    })?;
    let failed: Vec<String> = outcomes
        .iter()
        .filter_map(|o| match (&o.summary, &o.error) {
            (Some(s), _) if s.status == RunStatus::Failed => Some(format!(
                "{}: {}",
                o.spec.name,
                s.error.clone().unwrap_or_default()
            )),
            (None, Some(e)) => Some(format!("{}: {e}", o.spec.name)),
            _ => None,
        })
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
