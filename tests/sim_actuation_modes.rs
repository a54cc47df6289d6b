//! The two actuation modes against each other on the shipped transfer tasks, and a reach at
//! the edge of the workspace from a straight-legged stance: the kinematic mode (joints follow
//! the command exactly, the base gets the reaction of their motion) and the motors mode
//! (Rapier's joint motors, every joint dynamic) must tell the same story about balance.

use std::path::{Path, PathBuf};

use mantra::experiment::{self, RunOptions, RunReport};
use mantra::scenario::{self, Scenario};
use mantra::trace::summary::RunStatus;
use serde_json::json;

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// Runs the scenario file `path` with some keys changed, into a temporary folder; it must
/// complete.
fn run(path: &Path, keys: &[(&str, serde_json::Value)]) -> (RunReport, tempfile::TempDir) {
    let mut value = scenario::load_value(path).unwrap();
    for (k, v) in keys {
        scenario::set_key(&mut value, k, v.clone()).unwrap();
    }
    let s = Scenario::from_value(value, path).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out: dir.path().join("run"),
        joints: false,
        progress: false,
        cache_dir: Some(dir.path().join("cache")),
        record: false,
    };
    let report =
        experiment::run(&s, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        report.summary.status,
        RunStatus::Completed,
        "{} {keys:?}: {:?}",
        path.display(),
        report.summary.error
    );
    (report, dir)
}

fn max(r: &RunReport, column: &str) -> f64 {
    r.trace
        .numbers(column)
        .unwrap()
        .iter()
        .copied()
        .fold(0.0, f64::max)
}

fn last(r: &RunReport, column: &str) -> f64 {
    *r.trace.numbers(column).unwrap().last().unwrap()
}

/// Both modes complete; their largest feet drift and CoM error agree within a factor 3 or
/// within 3 mm, whichever is looser; the hand ends within `pos_tolerance` in both.
fn modes_agree(file: &str, pos_tolerance: f64) {
    let path = scenarios().join(file);
    let (kinematic, _k) = run(&path, &[("physics.actuation", json!("kinematic"))]);
    let (motors, _m) = run(&path, &[("physics.actuation", json!("motors"))]);
    for column in ["feet_drift", "com_err"] {
        let (a, b) = (max(&kinematic, column), max(&motors, column));
        eprintln!(
            "{file} max {column}: kinematic {:.2} mm, motors {:.2} mm",
            a * 1e3,
            b * 1e3
        );
        let ratio = a.max(b) / a.min(b).max(1e-12);
        assert!(
            ratio <= 3.0 || (a - b).abs() <= 3e-3,
            "{file}: max {column} kinematic {a} m, motors {b} m"
        );
    }
    for (mode, r) in [("kinematic", &kinematic), ("motors", &motors)] {
        let e = if file.starts_with("c5") {
            max(r, "pos_err")
        } else {
            last(r, "pos_err")
        };
        eprintln!("{file} {mode}: pos_err {:.2} mm", e * 1e3);
        assert!(e < pos_tolerance, "{file} {mode}: pos_err {e} m");
    }
}

#[test]
fn sm_kinematic_and_motors_agree() {
    // SM: the right hand reaches its target within 2 cm at the end.
    modes_agree("sm_prescrewing.yaml", 0.02);
}

#[test]
fn c5_kinematic_and_motors_agree() {
    // C5: both hands stay within 1 cm of where they gripped the load, all along.
    modes_agree("c5_carrying.yaml", 0.01);
}

/// From the straight-legged stance, the right hand to (1.0, -0.05, 1.15) under position
/// first with a constant desired ellipsoid: a lowest-priority task must not move the feet.
/// Before the base received the reaction of the joint motion, the feet drifted 21-38 mm on
/// this reach in kinematic mode.
#[test]
fn straight_legged_reach_keeps_the_feet() {
    let path = scenarios().join("sm_position_first.yaml");
    let (r, _dir) = run(
        &path,
        &[
            ("robot.posture", json!("straight_legs")),
            ("control.target", json!([1.0, -0.05, 1.15])),
            (
                "desired",
                json!({"constant": [[0.3, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.2]]}),
            ),
        ],
    );
    let feet = max(&r, "feet_drift");
    let com = max(&r, "com_err");
    eprintln!(
        "reach: feet {:.2} mm, CoM {:.2} mm, pos_err {:.2} mm",
        feet * 1e3,
        com * 1e3,
        last(&r, "pos_err") * 1e3
    );
    assert!(feet < 0.01, "feet drift {feet} m");
    assert!(last(&r, "pos_err") < 0.02);
}

/// The physics step by convergence: the SM run at 2 ms (the default) stays within 1 mm
/// (hand error, feet drift, CoM error) and 2 % (manip_dist) of the same run at 0.5 ms, in
/// kinematic mode, and its base within 2 mm: the base position is not a converged
/// quantity (it wanders within the balance task's freedom, not monotonically in the step:
/// README, "Physics you can trust"). The figures at 1 and 5 ms are printed for the README.
#[test]
fn the_default_physics_step_is_converged() {
    let path = scenarios().join("sm_prescrewing.yaml");
    let runs: Vec<(f64, RunReport, tempfile::TempDir)> = [0.0005, 0.001, 0.002, 0.005]
        .into_iter()
        .map(|h| {
            let (r, dir) = run(&path, &[("physics.step", json!(h))]);
            (h, r, dir)
        })
        .collect();
    let reference = &runs[0].1;
    let column = |r: &RunReport, c: &str| r.trace.numbers(c).unwrap().to_vec();
    for (h, r, _) in &runs[1..] {
        let largest = |c: &str| {
            column(r, c)
                .iter()
                .zip(column(reference, c))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let base = (0..r.trace.len())
            .map(|k| {
                ["base_x", "base_y", "base_z"]
                    .iter()
                    .map(|c| (column(r, c)[k] - column(reference, c)[k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0, f64::max);
        let manip = column(r, "manip_dist")
            .iter()
            .zip(column(reference, "manip_dist"))
            .map(|(a, b)| (a - b).abs() / b)
            .fold(0.0, f64::max);
        let worst = ["pos_err", "feet_drift", "com_err"]
            .map(largest)
            .into_iter()
            .fold(0.0, f64::max);
        eprintln!(
            "h = {} ms: pos_err {:.3} mm, feet {:.3} mm, CoM {:.3} mm, base {:.3} mm, manip_dist {:.2} % from 0.5 ms",
            h * 1e3,
            largest("pos_err") * 1e3,
            largest("feet_drift") * 1e3,
            largest("com_err") * 1e3,
            base * 1e3,
            manip * 100.0
        );
        if *h == 0.002 {
            assert!(worst < 1e-3, "2 ms: {worst} m from the 0.5 ms run");
            assert!(base < 2e-3, "2 ms: base {base} m from the 0.5 ms run");
            assert!(manip < 0.02, "2 ms: manip_dist {manip} from the 0.5 ms run");
        }
    }
}
