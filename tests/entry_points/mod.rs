//! The entry points of mantra that read untrusted bytes, shared by the stable property test
//! (`tests/suite/input_fuzz.rs`) and the cargo-fuzz targets (`fuzz/`): each feeds the bytes to one
//! reader and panics unless the outcome is a success or an error that names the input's
//! file (a located error). A panic inside a reader is a failure too.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use mantra::experiment::sweep::Sweep;
use mantra::human::Demonstrations;
use mantra::human::motion::ArmSelection;
use mantra::human::mvnx::read_capture;
use mantra::kinematics::{BaseKind, Model};
use mantra::scenario::Scenario;

/// The most runs a fuzzed sweep may expand to (each run's scenario is validated).
const FUZZ_MAX_RUNS: usize = 64;

/// Panics unless `outcome` is a success or an error whose message starts with `file`.
fn located<T, E: std::fmt::Display>(file: &Path, outcome: Result<T, E>) {
    if let Err(e) = outcome {
        let message = e.to_string();
        let name = file.display().to_string();
        assert!(
            message.starts_with(&name),
            "an error that does not name {name} first: {message}"
        );
    }
}

/// A scenario file's text, read from `root/scenarios/fuzz.yaml` (its relative paths reach
/// the shipped robot).
pub fn scenario(root: &Path, bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let file = root.join("scenarios/fuzz.yaml");
    located(&file, Scenario::from_yaml(text, &file));
}

/// `--set` overrides: the first line of `bytes` is one `KEY=VALUE` override (a second one
/// after a tab), the rest the scenario text.
pub fn scenario_set(root: &Path, bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let (sets, body) = text.split_once('\n').unwrap_or((text, ""));
    let overrides: Vec<String> = sets.split('\t').map(str::to_string).collect();
    let file = root.join("scenarios/fuzz.yaml");
    located(
        &file,
        Scenario::from_yaml_with_overrides(body, &file, &overrides),
    );
}

/// A sweep file's text, read from `root/scenarios/sweeps/fuzz.yaml`.
pub fn sweep(root: &Path, bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let file = root.join("scenarios/sweeps/fuzz.yaml");
    located(&file, Sweep::from_yaml(text, &file, FUZZ_MAX_RUNS));
}

/// A demonstrations file (CSV with `# key: value` comments).
pub fn demonstrations(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let file = PathBuf::from("fuzz/demonstrations.csv");
    located(&file, Demonstrations::parse(text, &file));
}

/// An MVNX recording, frames 0 to 40 decoded for the right arm.
pub fn mvnx(bytes: &[u8]) {
    let file = PathBuf::from("fuzz/recording.mvnx");
    let wanted: BTreeSet<usize> = (0..=40).collect();
    located(
        &file,
        read_capture(bytes, &file, &wanted, ArmSelection::Right),
    );
}

/// A URDF, built into the kinematic model with a floating base.
pub fn urdf(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let file = PathBuf::from("fuzz/robot.urdf");
    located(&file, Model::from_urdf_str(text, &file, BaseKind::Floating));
}
