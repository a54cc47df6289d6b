//! The control-loop unit: replaying the states of a recorded run (the benchmark's setup)
//! through [`ControlLoop`] gives the run's own trace and the golden traces of the old loop,
//! and a step at a singular posture stays finite and within the joint bounds.

use std::path::{Path, PathBuf};

use nalgebra::{DVector, Isometry3, Matrix3, Matrix6, Translation3, UnitQuaternion, Vector3};

use mantra::experiment::{self, ControlLoop, RunOptions};
use mantra::kinematics::{BaseKind, Model};
use mantra::learning::{Profile, ProfilePoint};
use mantra::scenario::{self, Scenario};
use mantra::sim::RobotState;
use mantra::trace::Trace;
use mantra::trace::golden::{GoldenSettings, check_traces};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn golden_scenario(dir: &Path) -> (Scenario, GoldenSettings) {
    let settings = GoldenSettings::read(dir).unwrap();
    let path = root().join(&settings.scenario);
    let mut value = scenario::load_value(&path).unwrap();
    for (key, v) in &settings.set {
        scenario::set_key(&mut value, key, v.clone()).unwrap();
    }
    (Scenario::from_value(value, &path).unwrap(), settings)
}

#[test]
fn replaying_a_recorded_run_gives_the_runs_trace_and_the_old_loops_golden() {
    let tmp = tempfile::tempdir().unwrap();
    let mut off_golden = Vec::new();
    let names = [
        "c5_carrying",
        "sm_manipulability_first",
        "sm_position_first",
        "sm_prescrewing",
    ];
    for name in names {
        let dir = root().join("tests/golden").join(name);
        let (s, settings) = golden_scenario(&dir);
        let out = tmp.path().join(name);
        let cache = tmp.path().join(".cache");
        let report = experiment::run(
            &s,
            &RunOptions {
                out,
                joints: false,
                progress: false,
                cache_dir: Some(cache.clone()),
                observers: Default::default(),
            },
        )
        .unwrap();
        assert_eq!(report.summary.error, None, "{name}");
        assert!(report.summary.control_time_s.is_some(), "{name}");

        let mut recording = experiment::collect_states(&s, &cache).unwrap();
        assert!(recording.failure.is_none(), "{name}");
        assert_eq!(recording.states.len(), report.trace.len(), "{name}");
        let mut replayed = Trace::standard(&recording.control.extra_columns()).unwrap();
        for (t, state) in &recording.states {
            let step = recording.control.step(*t, state).unwrap();
            assert!(step.qdot.iter().all(|v| v.is_finite()), "{name} at {t}");
            replayed.push_step(&step.row).unwrap();
        }
        // The benchmark's setup is the run's code path: the same rows, bit for bit.
        assert_eq!(replayed, report.trace, "{name}");
        // And the unit behaves like the loop that wrote the golden traces.
        let golden = Trace::read_csv(&dir.join("trace.csv")).unwrap();
        let check = check_traces(&replayed, &golden, settings.tolerance).unwrap();
        if !check.passed() {
            off_golden.push(format!("{name}: {check}"));
        }
    }
    assert!(off_golden.is_empty(), "{}", off_golden.join("\n"));
}

/// A posture next to a singularity: every joint at 0 (legs straight, the left arm
/// stretched) but the right elbow, 0.02 rad from straight.
fn stretched(model: &Model, elbow: f64) -> RobotState {
    let names = model.joint_names();
    let q = DVector::from_iterator(
        names.len(),
        names
            .iter()
            .map(|n| if *n == "j_arm2_4" { elbow } else { 0.0 }),
    );
    RobotState {
        time: 0.0,
        base_pose: Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 1.0),
            UnitQuaternion::identity(),
        ),
        base_linear_velocity: Vector3::zeros(),
        base_angular_velocity: Vector3::zeros(),
        qdot: DVector::zeros(q.len()),
        q,
        hands: None,
        load_pose: None,
        foot_forces: vec![Vector3::zeros(); 4],
        feet_in_contact: vec![true; 4],
    }
}

#[test]
fn a_step_at_a_singular_posture_stays_finite_and_within_the_joint_bounds() {
    let path = root().join("scenarios/sm_prescrewing.yaml");
    let s = Scenario::load(&path).unwrap();
    let model = Model::from_urdf_file(&s.robot.urdf, BaseKind::Floating).unwrap();
    let joints: Vec<(f64, f64, f64)> = model
        .joints()
        .iter()
        .map(|j| {
            let v = if j.velocity > 0.0 { j.velocity } else { 1.0 };
            (j.lower, j.upper, v)
        })
        .collect();
    let first = stretched(&model, 0.02);
    // At the first state before and after the switch, and closer to the singularity.
    let cases = [
        (0.0, first.clone()),
        (2.0, first.clone()),
        (2.0, stretched(&model, 0.005)),
    ];
    let point = |t: f64| ProfilePoint {
        t,
        mean: Matrix3::from_diagonal(&Vector3::new(0.2, 0.05, 0.1)),
        covariance: Matrix6::identity() * 1e-3,
    };
    let profile = Profile {
        points: vec![point(0.0), point(1.0)],
    };
    let n = joints.len();
    let mut control = ControlLoop::new(&s, model, &first, profile, vec![false; n], false).unwrap();
    let dt = s.control.period;
    for (t, state) in &cases {
        let t = *t;
        let step = control.step(t, state).unwrap();
        assert!(step.row.manip_dist.is_finite());
        assert!(step.command.nu.iter().all(|v| v.is_finite()), "t = {t}");
        for (j, (&v, &(lower, upper, vmax))) in step.qdot.iter().zip(&joints).enumerate() {
            // The bounds of method.md section 6, computed here independently: the speed
            // limit, and q + v dt inside the limits less the 0.02 margin (or moving back).
            let q = state.q[j];
            let lo = ((lower + 0.02 - q) / dt).max(-vmax).min(vmax);
            let hi = ((upper - 0.02 - q) / dt).min(vmax).max(-vmax);
            let (lo, hi) = if lo > hi {
                let mid = 0.5 * (lo + hi);
                (mid, mid)
            } else {
                (lo, hi)
            };
            assert!(
                v >= lo - 1e-9 && v <= hi + 1e-9,
                "t = {t}, joint {j}: {v} outside [{lo}, {hi}]"
            );
        }
    }
}
