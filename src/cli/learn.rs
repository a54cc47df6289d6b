//! `mantra learn`: fit a GMM on R x S++ to demonstrations and write the model (YAML).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;

use crate::human::{Action, Demonstrations};
use crate::learning::{Gmm, GmmSettings};

/// Arguments of `mantra learn`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The demonstration file (CSV).
    pub demos: PathBuf,
    /// Number of states (Gaussian components).
    #[arg(long)]
    pub states: usize,
    /// Learn from these actions only (comma separated, e.g. Ca,Pl,Fm); they are kept in the
    /// task's order and time is renormalized to [0, 1] over them.
    #[arg(long, value_delimiter = ',')]
    pub actions: Option<Vec<Action>>,
    /// Number of EM iterations.
    #[arg(long, default_value_t = 10)]
    pub iterations: usize,
    /// Output model file (YAML).
    #[arg(short = 'o', long)]
    pub output: PathBuf,
}

/// Runs `mantra learn`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.states == 0 {
        anyhow::bail!("--states must be at least 1, got 0");
    }
    let demos = Demonstrations::read(&args.demos)?;
    let data = demos
        .training_data(args.actions.as_deref())
        .with_context(|| format!("preparing the training data of {}", args.demos.display()))?;
    let settings = GmmSettings {
        iterations: args.iterations,
        ..GmmSettings::new(args.states)
    };
    let gmm = Gmm::fit(&data, &settings)
        .with_context(|| format!("learning from {}", args.demos.display()))?;
    gmm.save(&args.output)?;
    let last = gmm
        .log_likelihood
        .last()
        .copied()
        .unwrap_or(gmm.initial_log_likelihood);
    println!(
        "learned {} states from {} demonstrations ({} samples, actions {}): log-likelihood {:.3} -> {:.3}; wrote {}",
        gmm.components.len(),
        gmm.demonstrations,
        gmm.samples,
        if gmm.actions.is_empty() {
            "all".to_string()
        } else {
            gmm.actions.join(",")
        },
        gmm.initial_log_likelihood,
        last,
        args.output.display()
    );
    Ok(ExitCode::SUCCESS)
}
