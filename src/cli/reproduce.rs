//! `mantra reproduce`: the desired manipulability profile of a learned model by GMR.

use std::path::PathBuf;
use std::process::ExitCode;

use nalgebra::U3;

use crate::learning::{Gmm, Profile};

/// Arguments of `mantra reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The learned model (YAML).
    pub model: PathBuf,
    /// Number of profile samples, equally spaced over [0, 1] with both ends included.
    #[arg(long, default_value_t = 100)]
    pub samples: usize,
    /// Output profile (CSV: t, m_xx..m_zz, c_11..c_66).
    #[arg(short = 'o', long)]
    pub output: PathBuf,
}

/// Runs `mantra reproduce`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.samples < 2 {
        anyhow::bail!(
            "--samples: a profile needs at least 2 samples, got {}",
            args.samples
        );
    }
    let gmm = Gmm::<U3>::load(&args.model)?;
    let profile = Profile::from_gmm(&gmm, args.samples)?;
    profile.save(&args.output)?;
    println!(
        "wrote {} profile samples of {} to {}",
        profile.points.len(),
        args.model.display(),
        args.output.display()
    );
    Ok(ExitCode::SUCCESS)
}
