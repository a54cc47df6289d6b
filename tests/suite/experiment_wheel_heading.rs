//! Wheels that do not steer by accident (docs/method.md 6.18): the steering joints of
//! `robot.yaml` keep every wheel's heading, and a steering joint whose axis misses the
//! wheel's centre is refused with the file, the key and the line.

use mantra::{experiment, scenario};
use serde_json::json;

use crate::common::{run_scenario as run, scenarios};

fn max_turn(actuation: &str, hold: bool) -> f64 {
    let (r, _dir) = run(
        &scenarios().join("sm_prescrewing.yaml"),
        &[
            ("physics.actuation", json!(actuation)),
            ("control.hold_wheel_heading", json!(hold)),
        ],
    );
    let heading = r
        .summary
        .wheel_heading
        .expect("the run measures the wheels");
    assert_eq!(heading.unheld_steps, 0, "{heading:?}");
    heading.max_turn
}

/// 2026-12-25, the shipped SM run: without the hold the hip yaws turn the wheels by 0.116
/// rad (kinematic) and 0.157 rad (motors); with it by 0.0008 and 0.0018 rad.
#[test]
fn the_steering_joints_keep_the_wheels_headings() {
    let kinematic = (max_turn("kinematic", true), max_turn("kinematic", false));
    let motors = max_turn("motors", true);
    eprintln!("max wheel turn: kinematic {kinematic:?} rad (held, free), motors {motors} rad");
    assert!(
        kinematic.0 < 0.003 && motors < 0.005,
        "{kinematic:?} {motors}"
    );
    assert!(kinematic.1 > 0.05, "{kinematic:?}");
}

/// Centauro's hip yaw turns the wheel about an axis 10 cm from its centre: named as a
/// steering joint, the run stops before its first step and says why.
#[test]
fn a_steering_joint_off_the_wheel_centre_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let robot = scenarios().join("../robots/centauro");
    for file in ["centauro.urdf", "postures.yaml"] {
        std::fs::copy(robot.join(file), dir.path().join(file)).unwrap();
    }
    let yaml = std::fs::read_to_string(robot.join("robot.yaml"))
        .unwrap()
        .replace("steering: [ankle_yaw_1,", "steering:\n  [hip_yaw_1,");
    std::fs::write(dir.path().join("robot.yaml"), &yaml).unwrap();
    let line = yaml
        .lines()
        .position(|l| l.contains("[hip_yaw_1,"))
        .unwrap()
        + 1;
    let path = scenarios().join("sm_prescrewing.yaml");
    let mut value = scenario::load_value(&path).unwrap();
    let urdf = dir.path().join("centauro.urdf");
    scenario::set_key(&mut value, "robot.urdf", json!(urdf)).unwrap();
    let s = scenario::Scenario::from_value(value, &path).unwrap();
    let options = experiment::RunOptions {
        out: dir.path().join("run"),
        joints: false,
        progress: false,
        cache_dir: Some(dir.path().join("cache")),
        observers: Default::default(),
    };
    let message = experiment::run(&s, &options).unwrap_err().to_string();
    let expected = format!(
        "{}:{line}: key `steering[0]`: steering joint `hip_yaw_1` moves the centre of foot `wheel_1` by ",
        dir.path().join("robot.yaml").display()
    );
    assert!(message.starts_with(&expected), "{message}");
    assert!(
        message.ends_with(" m/rad: its axis must pass within 1 cm of the wheel's centre"),
        "{message}"
    );
}
