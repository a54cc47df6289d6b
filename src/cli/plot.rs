//! `mantra plot`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::plot::save_figure;
use anyhow::Context;

use crate::figures::{Snapshots, TransferFigure};
use crate::kinematics::{BaseKind, Model};
use crate::scene::{POSTURES_FILE, RobotShapes, ellipsoid_scale, read_postures};
use crate::trace::Trace;
use crate::trace::compare::{SUMMARY_FILE, TRACE_FILE};
use crate::trace::summary::Summary;

/// Arguments of `mantra plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The run directory.
    pub run: PathBuf,
    /// The figure file, `.svg` or `.png` (default: RUN/figure6.svg).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Number of ellipsoid pairs drawn along time.
    #[arg(long, default_value_t = 8)]
    pub ellipses: usize,
}

/// The robot description and the end-effector links of the run in `run` (from its
/// `scenario.yaml`, whose paths are absolute).
fn run_robot(run: &Path) -> anyhow::Result<(PathBuf, Vec<String>)> {
    let file = run.join("scenario.yaml");
    let value = crate::scenario::load_value(&file)?;
    let urdf = value
        .pointer("/robot/urdf")
        .and_then(|v| v.as_str())
        .with_context(|| format!("{}: no key `robot.urdf`", file.display()))?;
    let urdf = PathBuf::from(urdf);
    if !urdf.is_file() {
        anyhow::bail!(
            "{}: key `robot.urdf`: the run's robot description {} is gone (moved or deleted): put it back, or plot without posture snapshots by removing {}",
            file.display(),
            urdf.display(),
            run.join(POSTURES_FILE).display()
        );
    }
    let hands = value
        .pointer("/control/end_effectors")
        .and_then(|v| v.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|h| h.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    Ok((urdf, hands))
}

/// The posture snapshots of the run in `run` (start, switch or middle, end) with its
/// reproduced and desired ellipsoids, drawn at the scale of its recording.
fn snapshots(run: &Path, trace: &Trace, switching: bool) -> anyhow::Result<Snapshots> {
    let (urdf, hands) = run_robot(run)?;
    let model = Model::from_urdf_file(&urdf, BaseKind::Floating)?;
    let shapes = RobotShapes::from_urdf_file(&urdf, &model)?;
    let postures = read_postures(&run.join(POSTURES_FILE), &model)?;
    let hand_ids = hands
        .iter()
        .map(|h| model.link_id(h))
        .collect::<Result<Vec<_>, _>>()?;
    let desired: Vec<_> = (0..trace.len())
        .map(|r| trace.matrix("md", r))
        .collect::<Result<_, _>>()?;
    let first = trace.matrix("m", 0)?;
    let scale = ellipsoid_scale(desired.iter().chain([&first]));
    let times = trace.times();
    let last = postures.len().saturating_sub(1);
    let panels = postures
        .into_iter()
        .enumerate()
        .map(|(i, posture)| {
            let row = times
                .iter()
                .position(|&t| (t - posture.t).abs() <= 1e-9)
                .map(|r| Ok::<_, anyhow::Error>((trace.matrix("m", r)?, desired[r], scale)))
                .transpose()?;
            let name = match i {
                0 => "start",
                i if i == last => "end",
                _ if switching => "switch",
                _ => "middle",
            };
            Ok((format!("{name}, t = {:.2} s", posture.t), posture, row))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(Snapshots::new(&model, &shapes, &panels, &hand_ids)?)
}

/// Runs `mantra plot`: the desired and reproduced ellipsoids (xy, xz, yz projections),
/// the manipulability distance and position error over time, and the posture snapshots
/// when the run kept its postures (`postures.csv`).
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let trace = Trace::read_csv(&args.run.join(TRACE_FILE))?;
    let summary_path = args.run.join(SUMMARY_FILE);
    let (title, switch_time) = if summary_path.is_file() {
        let s = Summary::read(&summary_path)?;
        let switch = (s.hierarchy == "switching").then_some(s.switch_time);
        (
            format!("{} ({}, {})", s.scenario, s.task, s.hierarchy),
            switch,
        )
    } else {
        (args.run.display().to_string(), None)
    };
    let mut figure = TransferFigure::new(&trace, args.ellipses, switch_time, title)?;
    if args.run.join(POSTURES_FILE).is_file() {
        figure = figure.with_snapshots(snapshots(&args.run, &trace, switch_time.is_some())?);
    } else {
        eprintln!(
            "note: {} is missing (a run of an older mantra): no posture snapshots",
            args.run.join(POSTURES_FILE).display()
        );
    }
    let output = args.output.unwrap_or_else(|| args.run.join("figure6.svg"));
    save_figure(&figure, &output)?;
    println!("wrote {}", output.display());
    Ok(ExitCode::SUCCESS)
}
