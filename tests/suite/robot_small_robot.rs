//! A robot that is not Centauro needs a folder, not a code change: `tests/robots/small/` holds
//! a small wheeled-legged robot with one arm written for this test (its URDF, its
//! `robot.yaml` and its postures) and two scenarios that point to it. It stands and it
//! reaches through the public path of a user: `Scenario::load`, then `experiment::run` or
//! `experiment::prepare` and the control loop. The figures checked are read from the
//! simulator (Rapier's link poses) where the test can, not from the controller.

use std::path::{Path, PathBuf};

use mantra::experiment::{self, RunOptions};
use mantra::scenario::Scenario;
use mantra::trace::summary::RunStatus;
use nalgebra::Vector3;

fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/robots/small")
}

fn largest(values: &[f64]) -> f64 {
    values.iter().copied().fold(0.0, f64::max)
}

#[test]
fn the_small_robot_stands_on_its_four_wheels() {
    let s = Scenario::load(&folder().join("stand.yaml")).unwrap();
    let robot = s.robot_description().unwrap();
    assert_eq!(robot.feet.len(), 4);
    assert_eq!(s.end_effectors(), vec!["hand".to_string()]);
    let work = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out: work.path().join("out"),
        joints: false,
        progress: false,
        cache_dir: Some(work.path().join("cache")),
        observers: Default::default(),
    };
    let report = experiment::run(&s, &options).unwrap();
    assert_eq!(
        report.summary.status,
        RunStatus::Completed,
        "{:?}",
        report.summary.error
    );
    let trace = &report.trace;
    assert_eq!(trace.len(), 201, "2 s at 100 Hz, both ends");
    let feet = largest(trace.numbers("feet_drift").unwrap());
    let com = largest(trace.numbers("com_err").unwrap());
    let hand = largest(trace.numbers("pos_err").unwrap());
    let z = trace.numbers("base_z").unwrap();
    let sag = z.iter().map(|v| (v - z[0]).abs()).fold(0.0, f64::max);
    println!(
        "small robot standing 2 s: feet drift {:.3} mm, CoM {:.3} mm, base height {:.3} mm, hand {:.3} mm (largest)",
        feet * 1e3,
        com * 1e3,
        sag * 1e3,
        hand * 1e3
    );
    assert!(feet < 1e-3, "a wheel drifted {feet} m");
    assert!(com < 1e-3, "the CoM moved {com} m horizontally");
    assert!(sag < 1e-3, "the base height changed by {sag} m");
    assert!(hand < 5e-3, "the held hand moved {hand} m");
}

#[test]
fn the_small_robot_reaches_a_point_with_its_right_hand() {
    let s = Scenario::load(&folder().join("reach.yaml")).unwrap();
    let target = match s.target() {
        mantra::scenario::Target::Point(p) => Vector3::from(p),
        mantra::scenario::Target::Hold => unreachable!("reach.yaml gives a point"),
    };
    let work = tempfile::tempdir().unwrap();
    let mut prepared = experiment::prepare(&s, work.path(), false).unwrap();
    let robot = s.robot_description().unwrap().clone();
    let pose = |prepared: &experiment::Prepared, link: &str| {
        prepared
            .world
            .link_pose(link)
            .unwrap_or_else(|| panic!("no link {link}"))
            .translation
            .vector
    };
    let hand0 = pose(&prepared, "hand");
    let wheels0: Vec<Vector3<f64>> = robot.feet.iter().map(|f| pose(&prepared, f)).collect();
    let simulated = prepared.simulate(|_, _| Ok(()));
    assert!(simulated.failure.is_none(), "{:?}", simulated.failure);
    let hand = pose(&prepared, "hand");
    let miss = (hand - target).norm();
    let drift = robot
        .feet
        .iter()
        .zip(&wheels0)
        .map(|(f, w0)| (pose(&prepared, f) - w0).norm())
        .fold(0.0, f64::max);
    println!(
        "small robot reach: hand from {:.3?} to {:.3?} ({:.1} mm), {:.3} mm from the target; wheels drifted {:.3} mm",
        hand0.as_slice(),
        hand.as_slice(),
        (hand - hand0).norm() * 1e3,
        miss * 1e3,
        drift * 1e3
    );
    assert!((hand0 - target).norm() > 0.1, "the target is a real reach");
    assert!(miss < 2e-3, "the hand ended {miss} m from the target");
    assert!(drift < 1e-3, "a wheel drifted {drift} m while reaching");
}

#[test]
fn a_robot_folder_without_a_description_or_with_a_wrong_link_is_refused() {
    let work = tempfile::tempdir().unwrap();
    let dir = work.path();
    for file in ["small.urdf", "postures.yaml", "reach.yaml"] {
        std::fs::copy(folder().join(file), dir.join(file)).unwrap();
    }
    let scenario = dir.join("reach.yaml");
    let msg = Scenario::load(&scenario).unwrap_err().to_string();
    assert_eq!(
        msg,
        format!(
            "{}:6: key `robot.urdf`: {}: cannot read it: No such file or directory (os error 2)",
            scenario.display(),
            dir.join("robot.yaml").display()
        )
    );
    let text = std::fs::read_to_string(folder().join("robot.yaml")).unwrap();
    std::fs::write(dir.join("robot.yaml"), text.replace("wheel_3", "wheel_9")).unwrap();
    let msg = Scenario::load(&scenario).unwrap_err().to_string();
    assert_eq!(
        msg,
        format!(
            "{}:6: key `robot.urdf`: {}:3: key `feet[2]`: the URDF {} has no link `wheel_9`",
            scenario.display(),
            dir.join("robot.yaml").display(),
            dir.join("small.urdf").display()
        )
    );
}
