//! `mantra demos`: produce demonstration files (synthetic participant).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

use crate::human::demonstrations::Kind;
use crate::human::motion::ArmSelection;
use crate::human::synthetic::{Output, Participant, demonstrate_with};
use crate::human::task::Task;

/// Arguments of `mantra demos`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to produce.
    #[command(subcommand)]
    pub command: Command,
}

/// The ways of producing demonstrations.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Demonstrations of a synthetic participant (key poses, minimum-jerk motion, arm model).
    Synth(SynthArgs),
}

/// Arguments of `mantra demos synth`.
#[derive(Debug, clap::Args)]
pub struct SynthArgs {
    /// Task: SL, SM, SH (screwing) or C5, C10 (carrying).
    #[arg(long)]
    pub task: Task,
    /// Number of trials.
    #[arg(long, default_value_t = 15)]
    pub trials: usize,
    /// Seed of the trial-to-trial variability.
    #[arg(long, default_value_t = 541)]
    pub seed: u64,
    /// Ellipsoids kept per action (equally spaced).
    #[arg(long, default_value_t = 20)]
    pub samples_per_action: usize,
    /// Stature of the participant (m).
    #[arg(long, default_value_t = 1.75)]
    pub stature: f64,
    /// Ellipsoid kind: velocity or force (default: velocity for screwing, force for carrying).
    #[arg(long)]
    pub kind: Option<KindArg>,
    /// Arm(s): right, left or both (default: right for screwing, both for carrying).
    #[arg(long)]
    pub arm: Option<ArmArg>,
    /// Output demonstration file (CSV).
    #[arg(short = 'o', long)]
    pub output: PathBuf,
}

/// `--kind`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum KindArg {
    /// Velocity manipulability J J^T.
    Velocity,
    /// Force manipulability (J J^T)^-1.
    Force,
}

/// `--arm`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum ArmArg {
    /// The right arm (shoulder frame).
    Right,
    /// The left arm (shoulder frame).
    Left,
    /// Both arms holding one object (neck frame).
    Both,
}

impl From<ArmArg> for ArmSelection {
    fn from(a: ArmArg) -> Self {
        match a {
            ArmArg::Right => ArmSelection::Right,
            ArmArg::Left => ArmSelection::Left,
            ArmArg::Both => ArmSelection::Both,
        }
    }
}

/// Runs `mantra demos`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    match args.command {
        Command::Synth(a) => synth(a),
    }
}

fn synth(a: SynthArgs) -> anyhow::Result<ExitCode> {
    let mut output = Output::for_task(a.task);
    if let Some(k) = a.kind {
        output.kind = match k {
            KindArg::Velocity => Kind::Velocity,
            KindArg::Force => Kind::Force,
        };
    }
    if let Some(arm) = a.arm {
        output.arms = arm.into();
    }
    let participant = Participant {
        task: a.task,
        stature: a.stature,
        trials: a.trials,
        seed: a.seed,
    };
    let demos = demonstrate_with(&participant, a.samples_per_action, output)
        .context("cannot produce the synthetic demonstrations")?;
    demos
        .write(&a.output)
        .with_context(|| format!("cannot write {}", a.output.display()))?;
    println!(
        "{}: {} samples ({} trials x {} actions x {}), {} {} arm, {} frame",
        a.output.display(),
        demos.samples.len(),
        a.trials,
        demos.actions().len(),
        a.samples_per_action,
        demos.kind,
        demos.arms,
        demos.frame
    );
    Ok(ExitCode::SUCCESS)
}
