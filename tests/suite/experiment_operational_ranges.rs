//! Operational ranges (`robot.yaml`): a start posture outside them is moved into them with
//! the feet where they were, and the controller keeps every knee on its side.

use mantra::experiment::into_operational_ranges;
use mantra::kinematics::{BaseKind, Data, Model, Postures, forward_kinematics, link_pose};
use mantra::robot::RobotDescription;
use serde_json::json;

use crate::common;

fn centauro() -> (Model, RobotDescription, Postures) {
    let urdf = common::scenarios().join("../robots/centauro/centauro.urdf");
    let model = Model::from_urdf_file(&urdf, BaseKind::Floating).unwrap();
    let robot = RobotDescription::beside(&urdf).unwrap();
    let postures = Postures::read(&robot.postures).unwrap();
    (model, robot, postures)
}

/// `straight_legs` has its knees 0.05 rad from straight, inside the 1.0 rad that
/// robot.yaml asks: the knees go to 1.02 rad (the controller's 0.02 margin inside the
/// range), the hip and ankle pitches follow, and every wheel keeps its height and its
/// orientation, checked by forward kinematics.
#[test]
fn a_straight_legged_start_is_moved_into_the_knee_ranges_with_the_feet_kept() {
    let (model, robot, postures) = centauro();
    let named = postures.configuration(&model, "straight_legs").unwrap();
    let (moved, changes) = into_operational_ranges(&model, &robot, &named, 0.02).unwrap();
    for (leg, side) in [(1, -1.0), (2, 1.0), (3, 1.0), (4, -1.0)] {
        let knee = model.joint_index(&format!("knee_pitch_{leg}")).unwrap();
        assert!((moved.joints[knee] - side * 1.02).abs() < 1e-12);
    }
    let names: Vec<&str> = changes.iter().map(|c| c.joint.as_str()).collect();
    assert_eq!(names.len(), 12, "{names:?}");
    assert!(names.iter().all(|n| n.contains("pitch")), "{names:?}");
    assert!(moved.base_position.z < named.base_position.z - 0.05);
    let mut before = Data::new(&model);
    let mut after = Data::new(&model);
    forward_kinematics(&model, &mut before, &named).unwrap();
    forward_kinematics(&model, &mut after, &moved).unwrap();
    for foot in &robot.feet {
        let id = model.link_id(foot).unwrap();
        let (a, b) = (link_pose(&before, id), link_pose(&after, id));
        assert!((a.translation.z - b.translation.z).abs() < 1e-9, "{foot}");
        assert!(a.rotation.angle_to(&b.rotation) < 1e-9, "{foot}");
    }
    // `home` bends its knees 1.56 rad: nothing moves.
    let home = postures.configuration(&model, "home").unwrap();
    let (same, none) = into_operational_ranges(&model, &robot, &home, 0.02).unwrap();
    assert!(none.is_empty());
    assert_eq!(same.joints, home.joints);
}

/// The straight-legged reach pulls the knees towards straight (they end at their bound):
/// no knee crosses to the other side or comes closer than 1.0 rad to straight, and the run
/// reports the start posture's changes in its summary.
#[test]
fn knees_keep_their_side_on_a_reach_that_pulls_them_straight() {
    let (r, _dir) = common::run_scenario_traced(
        &common::scenarios().join("sm_position_first.yaml"),
        &[
            ("robot.posture", json!("straight_legs")),
            ("control.target", json!([1.0, -0.05, 1.15])),
            (
                "desired",
                json!({"constant": [[0.3, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.2]]}),
            ),
        ],
        true,
    );
    assert_eq!(r.summary.start_posture_changes.len(), 12);
    for (leg, side) in [(1, -1.0), (2, 1.0), (3, 1.0), (4, -1.0)] {
        let column = r.trace.numbers(&format!("q_knee_pitch_{leg}")).unwrap();
        let closest = column
            .iter()
            .map(|q| side * q)
            .fold(f64::INFINITY, f64::min);
        assert!(closest >= 1.0, "knee {leg} at {closest} rad from straight");
        assert!(
            closest < 1.0201,
            "knee {leg}: the reach no longer pulls it ({closest})"
        );
    }
}

/// With only the knees in the `legs` group nothing can take the knees' bend back: the base
/// height alone cannot keep the wheels' orientation, and the error says which posture
/// joints were outside, names robot.yaml and what remained.
#[test]
fn a_start_posture_that_cannot_be_moved_is_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let robots = common::scenarios().join("../robots/centauro");
    for file in ["centauro.urdf", "postures.yaml"] {
        std::fs::copy(robots.join(file), dir.path().join(file)).unwrap();
    }
    let yaml = "postures: postures.yaml\nfeet: [wheel_1, wheel_2, wheel_3, wheel_4]\n\
                legs: [knee_pitch_1, knee_pitch_2, knee_pitch_3, knee_pitch_4]\n\
                operational_ranges:\n  knee_pitch_1: [-2.4, -1.0]\n";
    std::fs::write(dir.path().join("robot.yaml"), yaml).unwrap();
    let urdf = dir.path().join("centauro.urdf");
    let model = Model::from_urdf_file(&urdf, BaseKind::Floating).unwrap();
    let robot = RobotDescription::beside(&urdf).unwrap();
    let postures = Postures::read(&robot.postures).unwrap();
    let named = postures.configuration(&model, "straight_legs").unwrap();
    let message = into_operational_ranges(&model, &robot, &named, 0.02)
        .unwrap_err()
        .to_string();
    let expected = format!(
        "the start posture puts `knee_pitch_1` at -0.05 outside the operational ranges of {}, and it cannot be moved into them with every foot at its height and orientation: the feet stay",
        dir.path().join("robot.yaml").display()
    );
    assert!(message.starts_with(&expected), "{message}");
    assert!(message.ends_with("after 50 iterations"), "{message}");
}
