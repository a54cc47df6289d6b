//! Conservation of momentum: with zero gravity and no ground nothing acts on the robot from
//! outside, so whatever its joints do, its linear momentum and its angular momentum about
//! the centre of mass must stay what they were (zero), and the centre of mass must not move.
//! Momentum is computed from the read-back state by the project's kinematics
//! (`h_G = A_G nu`), independently of the simulator.

use std::path::PathBuf;

use mantra::kinematics::{
    BaseKind, Data, Model, center_of_mass, centroidal_momentum_matrix, forward_kinematics,
};
use mantra::robot::RobotDescription;
use mantra::sim::{Actuation, MultibodySplit, RobotState, SimConfig, World};
use nalgebra::{Matrix6xX, Vector3, Vector6};

fn robot_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots/centauro")
}

/// The robot in `home`, floating: zero gravity, no ground; motors mode cut into
/// multibodies as `split` says.
fn floating(actuation: Actuation, split: MultibodySplit) -> World {
    let config = SimConfig {
        actuation,
        multibody_split: split,
        gravity: [0.0; 3],
        ground: false,
        ..SimConfig::for_robot(
            &RobotDescription::beside(&robot_dir().join("centauro.urdf")).unwrap(),
        )
    };
    let dir = robot_dir();
    World::from_posture(
        &dir.join("centauro.urdf"),
        &dir.join("postures.yaml"),
        "home",
        config,
    )
    .expect("the floating world builds")
}

/// The centroidal momentum of a state, the part carried by the joint rates alone
/// (`A_j qdot`, the momentum the motion would have with the base held), and the CoM.
fn momentum(model: &Model, state: &RobotState) -> (Vector6<f64>, Vector6<f64>, Vector3<f64>) {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &state.configuration()).unwrap();
    let mut a_g = Matrix6xX::zeros(model.nv());
    centroidal_momentum_matrix(model, &mut data, &mut a_g);
    let n = model.n_joints();
    let nu = state.generalized_velocity();
    let joints_only = a_g.columns(6, n) * &state.qdot;
    (&a_g * &nu, joints_only, center_of_mass(&data))
}

/// What a motion did to the floating robot.
struct Conservation {
    /// Largest |p| and |k_G| over the run.
    drift: (f64, f64),
    /// Largest |A_j qdot| (linear, angular) over the run: the momentum the swing carries.
    carried: (f64, f64),
    /// Largest CoM displacement, m.
    com_motion: f64,
    /// Final base yaw, rad.
    base_yaw: f64,
}

/// Runs `command(t)` (joint name, rate) for `seconds` and measures momentum at every control
/// step.
fn swing(
    actuation: Actuation,
    split: MultibodySplit,
    seconds: f64,
    command: impl Fn(f64) -> Vec<(&'static str, f64)>,
) -> Conservation {
    let mut world = floating(actuation, split);
    let model =
        Model::from_urdf_file(&robot_dir().join("centauro.urdf"), BaseKind::Floating).unwrap();
    let names: Vec<String> = world.joint_names().iter().map(|s| s.to_string()).collect();
    let (_, _, c0) = momentum(&model, &world.read_state());
    let period = world.config().control_period;
    let mut out = Conservation {
        drift: (0.0, 0.0),
        carried: (0.0, 0.0),
        com_motion: 0.0,
        base_yaw: 0.0,
    };
    let steps = (seconds / period).round() as usize;
    for k in 0..steps {
        let t = k as f64 * period;
        let mut qdot = vec![0.0; names.len()];
        for (joint, rate) in command(t) {
            let i = names.iter().position(|n| n == joint).expect("known joint");
            qdot[i] = rate;
        }
        world.send_command(&qdot).unwrap();
        world.step().expect("the floating robot must not fail");
        let state = world.read_state();
        let (h, carried, c) = momentum(&model, &state);
        let lin = |v: &Vector6<f64>| v.fixed_rows::<3>(0).norm();
        let ang = |v: &Vector6<f64>| v.fixed_rows::<3>(3).norm();
        out.drift = (out.drift.0.max(lin(&h)), out.drift.1.max(ang(&h)));
        out.carried = (
            out.carried.0.max(lin(&carried)),
            out.carried.1.max(ang(&carried)),
        );
        out.com_motion = out.com_motion.max((c - c0).norm());
        out.base_yaw = state.base_pose.rotation.euler_angles().2;
    }
    out
}

/// Asserts that the swing carried momentum and that the robot's momentum stayed within
/// `share` of what it carried, the CoM within 1 mm.
fn assert_conserved(what: &str, share: f64, r: &Conservation) {
    eprintln!(
        "{what}: |p| max {:.2e} of {:.3} kg m/s carried, |k_G| max {:.2e} of {:.3} kg m^2/s, \
         CoM moved {:.3} mm, base yaw {:.4} rad",
        r.drift.0,
        r.carried.0,
        r.drift.1,
        r.carried.1,
        r.com_motion * 1e3,
        r.base_yaw
    );
    assert!(
        r.carried.0 > 0.1 && r.carried.1 > 0.1,
        "{what}: the swing must carry momentum"
    );
    assert!(
        r.drift.0 < share * r.carried.0,
        "{what}: linear momentum {:.3e}",
        r.drift.0
    );
    assert!(
        r.drift.1 < share * r.carried.1,
        "{what}: angular momentum {:.3e}",
        r.drift.1
    );
    assert!(
        r.com_motion < 1e-3,
        "{what}: CoM moved {:.3e} m",
        r.com_motion
    );
}

/// The share of the carried momentum kinematic mode's one rigid body keeps the robot's
/// within (3e-5 measured, 2026-12-25).
const KINEMATIC: f64 = 1e-4;

/// The same for the motors' one multibody (0.5 % measured).
const MOTORS: f64 = 1e-2;

/// The same for the robot cut at the hips (`MultibodySplit::Legs`): 0.9-4.5 % measured
/// (2026-12-25), while the CoM stays within 0.04 mm as with the whole robot. The physics
/// conserves momentum; the read-back state does not quite: the kinematics' tree carries
/// the legs from the base through the hips' read-back rates, while each leg moves with a
/// free root of its own, held to the base by the impulse joint only up to the solver's
/// residual.
const SPLIT: f64 = 0.06;

/// Both arms swung back and forth at the shoulder and the elbow for 1 s, the rates changing
/// at every control step.
fn arm_swing(t: f64) -> Vec<(&'static str, f64)> {
    let s = (2.0 * std::f64::consts::PI * t).sin();
    vec![
        ("j_arm1_1", 1.2 * s),
        ("j_arm1_4", -0.8 * s),
        ("j_arm2_1", -0.6 * s),
        ("j_arm2_2", 0.9 * s),
    ]
}

/// The torso turned at 1 rad/s for 0.3 s, then stopped.
fn torso_turn(t: f64) -> Vec<(&'static str, f64)> {
    vec![("torso_yaw", if t < 0.3 { 1.0 } else { 0.0 })]
}

#[test]
fn kinematic_mode_conserves_momentum() {
    let a = swing(Actuation::Kinematic, MultibodySplit::Whole, 1.0, arm_swing);
    assert_conserved("arm swing (kinematic)", KINEMATIC, &a);
    let t = swing(Actuation::Kinematic, MultibodySplit::Whole, 0.6, torso_turn);
    assert_conserved("torso turn (kinematic)", KINEMATIC, &t);
    // The legs turn against the torso.
    assert!(t.base_yaw < -0.01, "base yaw {}", t.base_yaw);
}

#[test]
fn motors_mode_conserves_momentum() {
    let a = swing(Actuation::Motors, MultibodySplit::Whole, 1.0, arm_swing);
    assert_conserved("arm swing (motors)", MOTORS, &a);
    let t = swing(Actuation::Motors, MultibodySplit::Whole, 0.6, torso_turn);
    assert_conserved("torso turn (motors)", MOTORS, &t);
    assert!(t.base_yaw < -0.01, "base yaw {}", t.base_yaw);
}

/// The hip yaws of two legs swung back and forth for 1 s: the joints the split robot
/// carries by impulse joints.
fn hip_swing(t: f64) -> Vec<(&'static str, f64)> {
    let s = (2.0 * std::f64::consts::PI * t).sin();
    vec![("hip_yaw_1", 0.8 * s), ("hip_yaw_3", -0.8 * s)]
}

#[test]
fn the_split_robot_conserves_momentum() {
    let split = MultibodySplit::Legs;
    let a = swing(Actuation::Motors, split, 1.0, arm_swing);
    assert_conserved("arm swing, legs split", SPLIT, &a);
    let t = swing(Actuation::Motors, split, 0.6, torso_turn);
    assert_conserved("torso turn, legs split", SPLIT, &t);
    assert!(t.base_yaw < -0.01, "base yaw {}", t.base_yaw);
    let h = swing(Actuation::Motors, split, 1.0, hip_swing);
    assert_conserved("hip swing, legs split", SPLIT, &h);
}

/// A cut hip's motor realizes a commanded rate as the multibody's motors do (within 5 %),
/// read back from the poses and velocities of the two multibodies it joins.
#[test]
fn the_motor_of_a_cut_hip_realizes_the_commanded_velocity() {
    let mut world = floating(Actuation::Motors, MultibodySplit::Legs);
    let names: Vec<String> = world.joint_names().iter().map(|s| s.to_string()).collect();
    let k = names.iter().position(|n| n == "hip_yaw_2").unwrap();
    let mut command = vec![0.0; names.len()];
    command[k] = -0.4;
    world.send_command(&command).unwrap();
    let period = world.config().control_period;
    let steps = |world: &mut World, n: usize| {
        for _ in 0..n {
            world.step().unwrap();
        }
    };
    steps(&mut world, (0.3 / period).round() as usize);
    let before = world.read_state();
    steps(&mut world, (0.2 / period).round() as usize);
    let after = world.read_state();
    let mean = (after.q[k] - before.q[k]) / 0.2;
    eprintln!(
        "hip_yaw_2: read-back {:.5} rad/s, mean {mean:.5} rad/s of -0.4",
        after.qdot[k]
    );
    for value in [after.qdot[k], mean] {
        assert!(
            (value + 0.4).abs() < 0.02,
            "hip_yaw_2 at {value} rad/s for -0.4"
        );
    }
}
