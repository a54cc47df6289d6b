//! `mantra attainable` on the shipped SM run: the optimum is a real posture (its distance
//! and hand position recomputed independently from the kinematics), at or above the
//! fixed-column bound, not beaten by 1000 starts, deterministic; bad input gives the exact
//! errors.

use std::path::Path;

use mantra::attainable::{AttainableOptions, attainable};
use mantra::ellipsoid::velocity_manipulability;
use mantra::kinematics::{
    BaseKind, Configuration, Data, Model, forward_kinematics, link_pose, point_jacobian,
};
use mantra::spd::distance;
use mantra::trace::{Summary, Trace};
use nalgebra::{DVector, Matrix6xX, Quaternion, UnitQuaternion, Vector3};

use crate::common::{mantra, scenarios};

/// Runs the shipped SM switching scenario with its joints into `dir/run`.
fn sm_run(dir: &Path) -> std::path::PathBuf {
    let run = dir.join("run");
    let scenario = scenarios().join("sm_prescrewing.yaml");
    let (code, _, err) = mantra(&[
        "run",
        scenario.to_str().unwrap(),
        "--joints",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    run
}

/// The distance and the hand position at the last row of `trace` with the joints of the
/// attainable row `row` put in, computed from the kinematics alone.
fn recomputed(trace: &Trace, best: &Trace, row: usize) -> (f64, Vector3<f64>) {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/centauro/centauro.urdf");
    let model = Model::from_urdf_file(&urdf, BaseKind::Floating).unwrap();
    let k = trace.len() - 1;
    let at = |name: &str| trace.numbers(name).unwrap()[k];
    let mut q = DVector::zeros(model.n_joints());
    for (i, j) in model.joints().iter().enumerate() {
        let column = format!("q_{}", j.name);
        q[i] = match best.numbers(&column) {
            Ok(values) => values[row],
            Err(_) => at(&column),
        };
    }
    let configuration = Configuration {
        base_position: Vector3::new(at("base_x"), at("base_y"), at("base_z")),
        base_orientation: UnitQuaternion::from_quaternion(Quaternion::new(
            at("base_qw"),
            at("base_qx"),
            at("base_qy"),
            at("base_qz"),
        )),
        joints: q,
    };
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &configuration).unwrap();
    let hand = model.link_id("arm2_8").unwrap();
    let mut j = Matrix6xX::zeros(model.nv());
    point_jacobian(&model, &data, hand, &Vector3::zeros(), &mut j);
    let columns: Vec<usize> = ["torso_yaw", "j_arm2_1", "j_arm2_2", "j_arm2_3"]
        .into_iter()
        .chain(["j_arm2_4", "j_arm2_5", "j_arm2_6", "j_arm2_7"])
        .map(|n| model.joint_column(model.joint_index(n).unwrap()))
        .collect();
    let m = velocity_manipulability(&j, &columns);
    let d = distance(&m, &trace.matrix("md", k).unwrap()).unwrap();
    (d, link_pose(&data, hand).translation.vector)
}

#[test]
fn the_sm_optimum_is_a_real_posture_above_the_bound_and_not_beaten_by_1000_starts() {
    let dir = tempfile::tempdir().unwrap();
    let run = sm_run(dir.path());
    let run_dir = run.to_str().unwrap();
    let attainable_cli = || mantra(&["attainable", run_dir, "--times", "4", "--starts", "8"]);
    let (code, out, err) = attainable_cli();
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("4 times x 8 starts"), "{out}");
    let trace = Trace::read_csv(&run.join("trace.csv")).unwrap();
    let table = Trace::read_csv(&run.join("attainable.csv")).unwrap();
    // Rows 0, 100 (the switch), 200 and 300 of the trace.
    assert_eq!(table.times(), &[0.0, 1.0, 2.0, 3.0]);
    let (best, run_d, regret, bound) = (
        table.numbers("best_d").unwrap(),
        table.numbers("run_d").unwrap(),
        table.numbers("regret").unwrap(),
        table.numbers("bound").unwrap(),
    );
    let traced = trace.numbers("manip_dist").unwrap();
    for (i, row) in [0, 100, 200, 300].into_iter().enumerate() {
        assert_eq!(run_d[i].to_bits(), traced[row].to_bits());
        assert_eq!(regret[i], run_d[i] - best[i]);
        assert!(
            best[i] >= bound[i] - 1e-9,
            "row {i}: {} < {}",
            best[i],
            bound[i]
        );
    }
    // Manipulability first at 0 s: the hand is free and the desired ellipsoid is reached.
    assert!(best[0] < 1e-6, "{}", best[0]);
    // At the end the hand is held at the target: the bound of the torso column is
    // positive, and the optimum is a posture with the hand there and that distance.
    assert!(bound[3] > 0.5, "{}", bound[3]);
    let (d, hand) = recomputed(&trace, &table, 3);
    assert!((d - best[3]).abs() < 1e-9, "{d} vs {}", best[3]);
    assert!(
        (hand - Vector3::new(0.75, -0.25, 1.15)).norm() < 1e-6,
        "{hand}"
    );
    let summary = Summary::read(&run.join("summary.json")).unwrap();
    let a = summary.attainable.expect("the attainable block");
    assert_eq!(a.best_at_end, Some(best[3]));
    assert_eq!(a.best_at_switch, Some(best[1]));
    assert_eq!(a.free_joints.len(), 8);

    // 1000 starts at the end find nothing lower than 8 did (to the solver's tolerance).
    let options = AttainableOptions {
        times: 2,
        starts: 1000,
        ..AttainableOptions::default()
    };
    let many = attainable(&run, &options).unwrap().summary();
    let best_many = many.best_at_end.unwrap();
    assert!(best_many >= best[3] - 1e-7, "{best_many} < {}", best[3]);
    assert!(best_many <= best[3] + 1e-7, "{best_many} > {}", best[3]);

    // Deterministic: the same command gives the same file.
    let first = std::fs::read(run.join("attainable.csv")).unwrap();
    let (code, _, err) = attainable_cli();
    assert_eq!(code, 0, "{err}");
    assert_eq!(first, std::fs::read(run.join("attainable.csv")).unwrap());
}

#[test]
fn bad_input_gives_the_exact_errors() {
    let dir = tempfile::tempdir().unwrap();
    let run = sm_run(dir.path());
    let folder = run.to_str().unwrap();
    let (code, _, err) = mantra(&["attainable", folder, "--times", "1"]);
    assert_ne!(code, 0);
    assert!(err.contains("--times must be at least 2, got 1"), "{err}");
    let (code, _, err) = mantra(&["attainable", folder, "--starts", "0"]);
    assert_ne!(code, 0);
    assert!(err.contains("--starts must be at least 1, got 0"), "{err}");
    let missing = dir.path().join("nowhere");
    let (code, _, err) = mantra(&["attainable", missing.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("nowhere/scenario.yaml"), "{err}");

    // A trace that this build does not reproduce is refused with its first differing row.
    let path = run.join("trace.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    let column = header.iter().position(|c| *c == "manip_dist").unwrap();
    let mut cells: Vec<String> = lines[51].split(',').map(String::from).collect();
    cells[column] = "0.5".into();
    lines[51] = cells.join(",");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let (code, _, err) = mantra(&["attainable", folder, "--times", "2", "--starts", "1"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("row 51 (t = 0.5 s): manip_dist is 0.5 in the trace but"),
        "{err}"
    );
    assert!(err.contains("run it again with `mantra run"), "{err}");
    assert!(!run.join("attainable.csv").exists());
}
