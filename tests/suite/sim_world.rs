//! The Rapier world on the project's Centauro: standing, carrying, readout against the
//! kinematics, command realization, failures and bad input.

use std::path::PathBuf;

use mantra::kinematics::{BaseKind, Configuration, Data, Model, forward_kinematics, link_pose};
use mantra::robot::RobotDescription;
use mantra::sides::Sides;
use mantra::sim::{
    Actuation, LoadConfig, MultibodySplit, PhysicsFailure, SimConfig, SimError, World,
};
use nalgebra::Vector3;

fn robot_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots/centauro")
}

fn urdf() -> PathBuf {
    robot_dir().join("centauro.urdf")
}

/// The simulator's defaults for Centauro (its feet, hands and frozen joints).
fn centauro_config() -> SimConfig {
    SimConfig::for_robot(&RobotDescription::beside(&urdf()).unwrap())
}

fn home(config: SimConfig) -> Result<World, SimError> {
    World::from_posture(&urdf(), &robot_dir().join("postures.yaml"), "home", config)
}

fn config(actuation: Actuation) -> SimConfig {
    SimConfig {
        actuation,
        ..centauro_config()
    }
}

fn run(world: &mut World, seconds: f64) {
    let periods = (seconds / world.config().control_period).round() as usize;
    for _ in 0..periods {
        world.step().expect("the run must not fail");
    }
}

/// Standing still for 10 s under a zero command: base drift < 5 mm, tilt < 0.5 deg, four
/// wheels in contact carrying the robot's weight. Then, settled, a commanded joint velocity
/// is realized: exactly by kinematic joints, within 5 % by the motors. Returns the world.
fn stand(config: SimConfig) -> World {
    let actuation = config.actuation;
    let mut world = home(config).unwrap();
    let start = world.read_state();
    run(&mut world, 10.0);
    let end = world.read_state();
    let drift = (end.base_pose.translation.vector - start.base_pose.translation.vector).norm();
    let tilt = (end.base_pose.rotation * Vector3::z())
        .z
        .acos()
        .to_degrees();
    assert!(drift < 5e-3, "{actuation:?}: base drift {drift} m");
    assert!(tilt < 0.5, "{actuation:?}: tilt {tilt} deg");
    assert_eq!(end.feet_in_contact, vec![true; 4], "{actuation:?}");
    let model = Model::from_urdf_file(&urdf(), BaseKind::Floating).unwrap();
    let weight = model.total_mass() * 9.81;
    let support: f64 = end.foot_forces.iter().map(|f| f.z).sum();
    assert!(
        (support - weight).abs() < 0.02 * weight,
        "{actuation:?}: feet carry {support} N of {weight} N"
    );
    assert!((end.time - 10.0).abs() < 1e-9);

    let names: Vec<String> = world.joint_names().iter().map(|s| s.to_string()).collect();
    // Joints outside the closed chain of the legs on the ground (a single leg joint would
    // fight the other legs' motors through the ground).
    let moved = [("torso_yaw", 0.2), ("j_arm1_2", -0.3), ("j_arm2_6", 0.5)];
    let mut command = vec![0.0; names.len()];
    for (joint, v) in moved {
        command[names.iter().position(|n| *n == joint).unwrap()] = v;
    }
    world.send_command(&command).unwrap();
    run(&mut world, 0.3);
    let before = world.read_state();
    run(&mut world, 0.2);
    let after = world.read_state();
    // Kinematic: exact up to f32 rounding of the positions; motors: within 5 %.
    let tolerance = |v: f64| match actuation {
        Actuation::Kinematic => 1e-4,
        Actuation::Motors => 0.05 * v.abs(),
    };
    for (joint, v) in moved {
        let k = names.iter().position(|n| *n == joint).unwrap();
        let read = after.qdot[k];
        let travelled = (after.q[k] - before.q[k]) / 0.2;
        for (what, value) in [("read-back velocity", read), ("mean velocity", travelled)] {
            assert!(
                (value - v).abs() < tolerance(v),
                "{actuation:?}: {joint} {what} {value} for {v}"
            );
        }
    }
    eprintln!(
        "{actuation:?}: base drift {:.3} mm, tilt {tilt:.4} deg",
        drift * 1e3
    );
    world
}

#[test]
fn stands_still_with_kinematic_joints() {
    let world = stand(config(Actuation::Kinematic));
    assert_eq!(world.robot_dof_count(), 6);
}

#[test]
fn stands_still_with_joint_motors() {
    let world = stand(config(Actuation::Motors));
    assert_eq!(world.robot_dof_count(), 41);
    assert_eq!(world.joint_gap_stats(), None);
}

/// The robot cut at the hips into five multibodies (`MultibodySplit::Legs`) stands within
/// the whole one's bounds (2026-12-25: base drift 3.1 mm, tilt 0.16 deg; whole 0.55 mm,
/// 0.022 deg: its legs' motors sag more, method.md 8.2), and the impulse joints at the hips
/// stay closed within 0.1 mm (0.042 mm).
#[test]
fn stands_still_with_the_legs_as_multibodies_of_their_own() {
    let world = stand(SimConfig {
        multibody_split: MultibodySplit::Legs,
        ..config(Actuation::Motors)
    });
    // The trunk's 21 (free root, torso, arms) and every leg's 10 (free root, 4 joints).
    assert_eq!(world.robot_dof_count(), 21 + 4 * 10);
    let (max, mean) = world.joint_gap_stats().expect("the hips are cut");
    eprintln!(
        "hip gap: max {:.4} mm, mean {:.4} mm",
        max * 1e3,
        mean * 1e3
    );
    assert!(max < 1e-4, "hip gap {max} m");
    assert!(world.joint_gap().unwrap() <= max);
}

#[test]
fn starts_with_the_wheels_on_the_ground_at_rest() {
    let world = home(centauro_config()).unwrap();
    let radius = world.wheel_radius();
    assert_eq!(radius, 0.078);
    for i in 1..=4 {
        let z = world
            .link_pose(&format!("wheel_{i}"))
            .unwrap()
            .translation
            .z;
        assert!((z - radius).abs() < 1e-5, "wheel_{i} centre at {z}");
    }
    let state = world.read_state();
    assert_eq!(state.base_linear_velocity, Vector3::zeros());
    assert_eq!(state.qdot.amax(), 0.0);
}

#[test]
fn carries_the_load_between_the_hands() {
    let mut world = home(SimConfig {
        load: Some(LoadConfig::default()),
        ..centauro_config()
    })
    .unwrap();
    let in_hands = |s: &mantra::sim::RobotState| {
        let load = s.load_pose.unwrap();
        s.hands
            .unwrap()
            .map(|h| (h.inverse() * load).translation.vector)
    };
    let start = world.read_state();
    let grip = in_hands(&start);
    run(&mut world, 5.0);
    let end = world.read_state();
    let held = in_hands(&end);
    for (a, b) in [(grip.right, held.right), (grip.left, held.left)] {
        assert!(
            (a - b).norm() < 1e-3,
            "load moved {} m in a hand",
            (a - b).norm()
        );
    }
    // The load's weight reaches the ground through the feet.
    let model = Model::from_urdf_file(&urdf(), BaseKind::Floating).unwrap();
    let weight = (model.total_mass() + 5.0) * 9.81;
    let support: f64 = end.foot_forces.iter().map(|f| f.z).sum();
    assert!(
        (support - weight).abs() < 0.02 * weight,
        "{support} N of {weight} N"
    );
}

#[test]
fn link_poses_agree_with_the_kinematics() {
    let mut world = home(centauro_config()).unwrap();
    let names: Vec<String> = world.joint_names().iter().map(|s| s.to_string()).collect();
    let mut command = vec![0.0; names.len()];
    for (joint, v) in [
        ("torso_yaw", 0.3),
        ("j_arm1_4", 0.5),
        ("j_arm2_2", -0.4),
        ("knee_pitch_1", 0.05),
    ] {
        command[names.iter().position(|n| *n == joint).unwrap()] = v;
    }
    world.send_command(&command).unwrap();
    run(&mut world, 0.3);
    let state = world.read_state();
    let model = Model::from_urdf_file(&urdf(), BaseKind::Floating).unwrap();
    let mut data = Data::new(&model);
    let q = Configuration {
        base_position: state.base_pose.translation.vector,
        base_orientation: state.base_pose.rotation,
        joints: state.q.clone(),
    };
    forward_kinematics(&model, &mut data, &q).unwrap();
    for link in model.links() {
        let expected = link_pose(&data, model.link_id(&link.name).unwrap());
        let actual = world.link_pose(&link.name).unwrap();
        let dp = (actual.translation.vector - expected.translation.vector).norm();
        let dr = (actual.rotation.inverse() * expected.rotation).angle();
        assert!(dp < 1e-4 && dr < 1e-4, "{}: {dp} m, {dr} rad", link.name);
    }
    let hands = state.hands.unwrap();
    assert_eq!(hands.left, world.link_pose("arm1_8").unwrap());
    assert_eq!(hands.right, world.link_pose("arm2_8").unwrap());
}

#[test]
fn kinematic_joints_follow_the_command_exactly() {
    let mut world = home(centauro_config()).unwrap();
    let names: Vec<String> = world.joint_names().iter().map(|s| s.to_string()).collect();
    let q0 = world.read_state().q;
    let mut command = vec![0.0; names.len()];
    let moved = [("torso_yaw", 0.2), ("j_arm1_1", -0.3), ("hip_yaw_2", 0.05)];
    for (joint, v) in moved {
        command[names.iter().position(|n| *n == joint).unwrap()] = v;
    }
    // A frozen joint's command is ignored.
    command[names.iter().position(|n| *n == "j_wheel_1").unwrap()] = 1.0;
    world.send_command(&command).unwrap();
    run(&mut world, 0.5);
    let state = world.read_state();
    for (k, name) in names.iter().enumerate() {
        let expected = if name.starts_with("j_wheel") {
            0.0
        } else {
            command[k]
        };
        assert!(
            (state.qdot[k] - expected).abs() < 1e-5,
            "{name}: qdot {}",
            state.qdot[k]
        );
        let dq = state.q[k] - q0[k];
        assert!((dq - 0.5 * expected).abs() < 1e-4, "{name}: moved {dq}");
    }
}

#[test]
fn kinematic_command_stops_at_the_joint_limit() {
    let mut world = home(centauro_config()).unwrap();
    let names: Vec<String> = world.joint_names().iter().map(|s| s.to_string()).collect();
    let k = names.iter().position(|n| *n == "j_arm1_4").unwrap();
    let (_, upper) = world.joint_limits()[k];
    let mut command = vec![0.0; names.len()];
    command[k] = 5.0;
    world.send_command(&command).unwrap();
    run(&mut world, 1.0);
    let q = world.read_state().q[k];
    assert!((q - upper).abs() < 1e-4, "q = {q}, upper = {upper}");
}

#[test]
fn motors_realize_the_commanded_velocity() {
    let mut world = home(config(Actuation::Motors)).unwrap();
    let names: Vec<String> = world.joint_names().iter().map(|s| s.to_string()).collect();
    let mut command = vec![0.0; names.len()];
    let moved = [("torso_yaw", 0.2), ("j_arm2_4", 0.4)];
    for (joint, v) in moved {
        command[names.iter().position(|n| *n == joint).unwrap()] = v;
    }
    world.send_command(&command).unwrap();
    run(&mut world, 0.5);
    for (joint, v) in moved {
        let k = names.iter().position(|n| *n == joint).unwrap();
        let qdot = world.read_state().qdot[k];
        assert!((qdot - v).abs() < 0.05 * v.abs(), "{joint}: {qdot} for {v}");
    }
}

#[test]
fn a_fall_stops_the_run_naming_the_step() {
    let mut world = home(SimConfig {
        gravity: [40.0, 0.0, -9.81],
        ..centauro_config()
    })
    .unwrap();
    let error = (0..300)
        .find_map(|_| world.step().err())
        .expect("the robot must fall");
    let SimError::Failed(PhysicsFailure::Fall { step, time, .. }) = error.clone() else {
        panic!("expected a fall, got {error}");
    };
    assert_eq!(step, world.physics_steps());
    assert!((time - world.time()).abs() < 1e-12);
    assert!(
        error
            .to_string()
            .starts_with(&format!("base fell at physics step {step} "))
    );
    assert_eq!(world.step().unwrap_err(), error);
}

fn build_error(config: SimConfig) -> String {
    match home(config) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_props_are_rejected() {
    let load = |mass: f64, size: [f64; 3]| SimConfig {
        load: Some(LoadConfig {
            mass,
            size,
            ..LoadConfig::default()
        }),
        ..centauro_config()
    };
    assert_eq!(
        build_error(load(-5.0, [0.3, 0.3, 0.2])),
        "invalid simulation setting `load.mass`: must be a finite number > 0, got -5"
    );
    assert_eq!(
        build_error(load(5.0, [0.3, 0.0, 0.2])),
        "invalid simulation setting `load.size[1]`: must be a finite number > 0, got 0"
    );
    let mut no_hands = load(5.0, [0.3, 0.3, 0.2]);
    no_hands.links.hands = None;
    assert_eq!(
        build_error(no_hands),
        "a load needs two hands to hold it, but the configuration names no hand links (`links.hands`)"
    );
    let mut missing_hand = load(5.0, [0.3, 0.3, 0.2]);
    missing_hand.links.hands = Some(Sides::new("hand_right".to_string(), "arm1_8".to_string()));
    assert_eq!(
        build_error(missing_hand),
        "a load needs two hands to hold it, but the URDF has no link `hand_right` (`links.hands.right`)"
    );
    let table = SimConfig {
        props: vec![mantra::sim::BoxProp {
            name: "table".to_string(),
            position: [1.0, 0.0, 0.275],
            yaw: 0.0,
            size: [0.6, -1.0, 0.55],
            friction: 0.8,
        }],
        ..centauro_config()
    };
    assert_eq!(
        build_error(table),
        "invalid simulation setting `props[0] (table).size[1]`: must be a finite number > 0, got -1"
    );
    let frozen = SimConfig {
        frozen_joints: vec!["elbow".to_string()],
        ..centauro_config()
    };
    assert_eq!(
        build_error(frozen),
        "`frozen_joints[0]` names joint `elbow`, which is not an actuated joint of the URDF"
    );
}

#[test]
fn bad_commands_are_rejected() {
    let mut world = home(centauro_config()).unwrap();
    assert_eq!(
        world.send_command(&[0.0; 3]).unwrap_err().to_string(),
        "joint velocity command has 3 entries, expected 44 (one per actuated joint)"
    );
    let mut command = vec![0.0; 44];
    command[1] = f64::NAN;
    let name = world.joint_names()[1].to_string();
    assert_eq!(
        world.send_command(&command).unwrap_err().to_string(),
        format!("joint velocity command: entry 1 (joint {name}) is not finite: NaN")
    );
}
