//! Argument parsing and commands only: every command parses its arguments, calls the
//! library and prints or writes the result. Each command lives in its own file.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::observe::Observers;

mod analyze;
mod attainable;
mod bench;
mod check;
mod compare;
mod demos;
mod inspect;
mod learn;
mod paper;
mod plot;
mod reach_map;
mod reproduce;
mod run;
mod sweep;
mod view;

/// Human-to-robot manipulability transfer experiments on the Centauro robot.
#[derive(Debug, Parser)]
#[command(name = "mantra", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run one transfer experiment described by a scenario file.
    Run(run::Args),
    /// Run a grid or list of scenario variants in parallel (or on a Slurm cluster).
    Sweep(sweep::Args),
    /// Compare runs side by side: table, CSV, Markdown and an SVG of their error traces.
    Compare(compare::Args),
    /// Check a run's trace against a stored (golden) trace, column by column.
    Check(check::Args),
    /// Plot a run: desired and reproduced ellipsoids, manipulability distance and position error.
    Plot(plot::Args),
    /// Inspect a robot description: joints, link poses, centre of mass, Jacobians.
    Inspect(inspect::Args),
    /// Produce demonstrations: a synthetic participant, or motion-capture recordings.
    Demos(demos::Args),
    /// Learn a GMM on R x S++ from demonstrations.
    Learn(learn::Args),
    /// Reproduce the desired manipulability profile of a learned model by GMR.
    Reproduce(reproduce::Args),
    /// Human manipulability statistics per action, and the paper's figures.
    Analyze(analyze::Args),
    /// The attainable manipulability of a finished run: the best distance any posture of
    /// the ellipsoid's joints gives at sampled times, against the run's (attainable.csv).
    Attainable(attainable::Args),
    /// The reach map of a sweep over right-hand targets: reachability, balance figures per
    /// cell, the summary per posture, mode and hierarchy, and the map figure.
    ReachMap(reach_map::Args),
    /// Measure the cost of the physics step and of the control step.
    Bench(bench::Args),
    /// Regenerate every result of the paper that mantra covers into one folder with an index.
    Paper(paper::Args),
    /// Open a run's Rerun recording (`mantra run --record`) in the Rerun viewer.
    View(view::Args),
}

/// Parses the process arguments, runs the command and turns its error into a message on
/// standard error and a non-zero exit code.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Check(args) => check::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Inspect(args) => inspect::run(args),
        Command::Demos(args) => demos::run(args),
        Command::Learn(args) => learn::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Analyze(args) => analyze::run(args),
        Command::Attainable(args) => attainable::run(args),
        Command::ReachMap(args) => reach_map::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Paper(args) => paper::run(args),
        Command::View(args) => view::run(args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {}", error_line(&err));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes on one line, `: `-separated, each said once: a cause whose
/// text the message before it already holds (an error that quotes its source) is left out.
fn error_line(err: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in err.chain() {
        let text = cause.to_string();
        if line.contains(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    line
}

/// A count flag's value that must be at least 1 (clap names the flag in its error).
/// The observers of the runs `--record` asks for: the Rerun recorder, or (in a build without
/// the `record` feature) an error that says how to get it.
fn observers(record: bool) -> anyhow::Result<Observers> {
    if record {
        with_recorder(Observers::default())
    } else {
        Ok(Observers::default())
    }
}

#[cfg(feature = "record")]
fn with_recorder(observers: Observers) -> anyhow::Result<Observers> {
    Ok(observers.with(|| Box::new(crate::record::Recorder::default())))
}

#[cfg(not(feature = "record"))]
fn with_recorder(_: Observers) -> anyhow::Result<Observers> {
    anyhow::bail!(
        "--record needs mantra built with the `record` feature (Rerun recording): install it with `{}`",
        crate::record::RECORD_INSTALL_COMMAND
    )
}

fn at_least_one(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(0) => Err("must be at least 1".to_string()),
        Ok(n) => Ok(n),
        Err(e) => Err(e.to_string()),
    }
}

/// A flag's value that must be a finite number (clap names the flag in its error).
fn finite(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(x) => Err(format!("must be a finite number, got {x}")),
        Err(e) => Err(e.to_string()),
    }
}
