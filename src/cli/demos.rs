//! `mantra demos`: produce demonstration files (synthetic participant, MVNX recordings).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

use crate::human::demonstrations::EllipsoidKind;
use crate::human::labels::read_labels;
use crate::human::motion::ArmSelection;
use crate::human::mvnx::demonstrations_from_mvnx;
use crate::human::synthetic::{
    EllipsoidChoice, Participant, STATURE_RANGE, demonstrate_with, stature_is_covered,
};
use crate::human::task::DemonstratedTask;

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
    /// Demonstrations from Xsens MVNX recordings (one trial each) and action labels.
    FromMvnx(FromMvnxArgs),
}

/// Arguments of `mantra demos from-mvnx`.
#[derive(Debug, clap::Args)]
pub struct FromMvnxArgs {
    /// The recordings (MVNX), one trial each, in order.
    #[arg(required = true)]
    pub recordings: Vec<PathBuf>,
    /// Action labels (CSV `start_frame,end_frame,action`): one file for every recording,
    /// in the same order (or a single file used for all).
    #[arg(long, required = true, num_args = 1..)]
    pub labels: Vec<PathBuf>,
    /// Task: SL, SM, SH, C5, C10.
    #[arg(long)]
    pub task: DemonstratedTask,
    /// Arm(s): right, left or both (default: right for screwing, both for carrying).
    #[arg(long)]
    pub arm: Option<ArmArg>,
    /// Ellipsoid kind (default: velocity for screwing, force for carrying).
    #[arg(long)]
    pub kind: Option<KindArg>,
    /// Ellipsoids kept per action (equally spaced frames).
    #[arg(long, default_value_t = 20)]
    pub samples_per_action: usize,
    /// Output demonstration file (CSV).
    #[arg(short = 'o', long)]
    pub output: PathBuf,
}

/// Arguments of `mantra demos synth`.
#[derive(Debug, clap::Args)]
pub struct SynthArgs {
    /// Task: SL, SM, SH (screwing) or C5, C10 (carrying).
    #[arg(long)]
    pub task: DemonstratedTask,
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

/// The task's default ellipsoid output with the `--kind` and `--arm` choices applied.
fn output_for(
    task: DemonstratedTask,
    kind: Option<KindArg>,
    arm: Option<ArmArg>,
) -> EllipsoidChoice {
    let mut output = EllipsoidChoice::for_task(task);
    if let Some(k) = kind {
        output.kind = match k {
            KindArg::Velocity => EllipsoidKind::Velocity,
            KindArg::Force => EllipsoidKind::Force,
        };
    }
    if let Some(arm) = arm {
        output.arms = arm.into();
    }
    output
}

/// Runs `mantra demos`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let samples = match &args.command {
        Command::Synth(a) => a.samples_per_action,
        Command::FromMvnx(a) => a.samples_per_action,
    };
    if samples == 0 {
        anyhow::bail!("--samples-per-action must be at least 1, got 0");
    }
    match args.command {
        Command::Synth(a) => synth(a),
        Command::FromMvnx(a) => from_mvnx(a),
    }
}

fn from_mvnx(a: FromMvnxArgs) -> anyhow::Result<ExitCode> {
    if a.labels.len() != 1 && a.labels.len() != a.recordings.len() {
        anyhow::bail!(
            "--labels: {} recordings but {} label files: give one label file per recording, or one for all",
            a.recordings.len(),
            a.labels.len()
        );
    }
    let output = output_for(a.task, a.kind, a.arm);
    let mut recordings = Vec::new();
    for (i, rec) in a.recordings.iter().enumerate() {
        let label_path = &a.labels[if a.labels.len() == 1 { 0 } else { i }];
        let labels = read_labels(label_path, a.task)?;
        recordings.push((rec.clone(), label_path.clone(), labels));
    }
    let demos = demonstrations_from_mvnx(
        &recordings,
        a.task,
        output.kind,
        output.arms,
        a.samples_per_action,
    )?;
    demos
        .write(&a.output)
        .with_context(|| format!("cannot write {}", a.output.display()))?;
    println!(
        "{}: {} samples ({} recordings), {} {} arm, {} frame",
        a.output.display(),
        demos.samples.len(),
        a.recordings.len(),
        demos.kind,
        demos.arms,
        demos.frame
    );
    Ok(ExitCode::SUCCESS)
}

fn synth(a: SynthArgs) -> anyhow::Result<ExitCode> {
    if a.trials == 0 {
        anyhow::bail!("--trials must be at least 1, got 0");
    }
    let (low, high) = STATURE_RANGE;
    if !stature_is_covered(a.stature) {
        anyhow::bail!(
            "--stature {} m is outside the synthetic participant's {low}..{high} m",
            a.stature
        );
    }
    let output = output_for(a.task, a.kind, a.arm);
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
