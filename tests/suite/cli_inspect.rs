//! Integration tests of `mantra inspect`: the JSON report against the library, the readable
//! summary, and the error messages of bad inputs.

use crate::common;

use std::path::{Path, PathBuf};

use mantra::kinematics::{
    BaseKind, Data, Model, Postures, center_of_mass, forward_kinematics, link_pose,
};
use serde_json::Value;

fn urdf() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/centauro/centauro.urdf")
}

/// `mantra inspect ARGS`: success, standard output, standard error.
fn inspect(args: &[&str]) -> (bool, String, String) {
    let (code, out, err) = common::mantra(&[&["inspect"], args].concat());
    (code == 0, out, err)
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn json_report_of_the_home_posture_with_a_floating_base() {
    let path = urdf();
    let (ok, out, err) = inspect(&[
        path.to_str().unwrap(),
        "--posture",
        "home",
        "--floating",
        "--json",
    ]);
    assert!(ok, "{err}");
    let report: Value = serde_json::from_str(&out).unwrap();

    let model = Model::from_urdf_file(&path, BaseKind::Floating).unwrap();
    let postures = Postures::read(&path.with_file_name("postures.yaml")).unwrap();
    let q = postures.configuration(&model, "home").unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q).unwrap();

    let order: Vec<&str> = report["joint_order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(order, model.joint_names());
    // (serde_json parses floats to within an ulp or so, not always exactly)
    let values = numbers(&report["q"]);
    assert_eq!(values.len(), 44);
    for (a, b) in values.iter().zip(q.joints.iter()) {
        assert!((a - b).abs() < 1e-12);
    }
    assert!((report["mass"].as_f64().unwrap() - model.total_mass()).abs() < 1e-9);
    let com = numbers(&report["com"]);
    assert!((com[2] - center_of_mass(&data).z).abs() < 1e-12);
    assert_eq!(
        numbers(&report["base"]["position"]),
        vec![0.0, 0.0, 0.71885]
    );

    let links = report["links"].as_object().unwrap();
    assert_eq!(links.len(), 54);
    let hand = &links["arm2_8"];
    let p = numbers(&hand["position"]);
    let expected = link_pose(&data, model.link_id("arm2_8").unwrap())
        .translation
        .vector;
    assert!((p[0] - expected.x).abs() < 1e-12 && (p[2] - expected.z).abs() < 1e-12);
    // The rotation is a proper rotation matrix, row-major.
    let r: Vec<Vec<f64>> = hand["rotation"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    for a in 0..3 {
        for b in 0..3 {
            let dot: f64 = (0..3).map(|k| r[a][k] * r[b][k]).sum();
            assert!((dot - if a == b { 1.0 } else { 0.0 }).abs() < 1e-12);
        }
    }
    let rot = link_pose(&data, model.link_id("arm2_8").unwrap())
        .rotation
        .to_rotation_matrix();
    assert!((r[0][1] - rot.matrix()[(0, 1)]).abs() < 1e-12);

    // Jacobians: 6 rows of 6 + n numbers; the pelvis origin moves with the base only.
    let jac = report["jacobians"].as_object().unwrap();
    assert_eq!(jac.len(), 54);
    let pelvis: Vec<Vec<f64>> = jac["pelvis"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    assert_eq!(pelvis.len(), 6);
    for (row, values) in pelvis.iter().enumerate() {
        assert_eq!(values.len(), 50);
        for (col, v) in values.iter().enumerate() {
            assert_eq!(
                *v,
                if row == col { 1.0 } else { 0.0 },
                "pelvis ({row}, {col})"
            );
        }
    }
    let cj: Vec<Vec<f64>> = report["com_jacobian"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    assert_eq!((cj.len(), cj[0].len()), (3, 50));
    assert_eq!((cj[0][0], cj[1][1], cj[2][2]), (1.0, 1.0, 1.0));
}

#[test]
fn q_file_with_a_base_and_a_fixed_base_model() {
    let dir = tempfile::tempdir().unwrap();
    let q = dir.path().join("q.yaml");
    std::fs::write(
        &q,
        "torso_yaw: 0.5\nbase: {position: [1.0, 2.0, 3.0], quaternion: [0.0, 0.0, 0.0, 1.0]}\n",
    )
    .unwrap();
    let path = urdf();
    let (ok, out, err) = inspect(&[path.to_str().unwrap(), "--q", q.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let report: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(report["floating_base"], Value::Bool(false));
    assert_eq!(
        numbers(&report["links"]["pelvis"]["position"]),
        vec![1.0, 2.0, 3.0]
    );
    // Yaw by pi about z: the pelvis x axis points along -x.
    let r0 = numbers(&report["links"]["pelvis"]["rotation"][0]);
    assert!((r0[0] + 1.0).abs() < 1e-12);
    let q = numbers(&report["q"]);
    assert_eq!(q[0], 0.5);
    assert!(q[1..].iter().all(|v| *v == 0.0));
    let row: Vec<f64> = numbers(&report["jacobians"]["arm2_8"][0]);
    assert_eq!(row.len(), 44, "a fixed base has n columns");
}

#[test]
fn readable_summary_lists_joints_mass_and_chains() {
    let path = urdf();
    let (ok, out, err) = inspect(&[path.to_str().unwrap(), "--posture", "home"]);
    assert!(ok, "{err}");
    assert!(
        out.contains("54 links, 44 actuated joints, root `pelvis`, fixed base"),
        "{out}"
    );
    assert!(out.contains("total mass: 93.2540 kg"), "{out}");
    let row = out.lines().find(|l| l.contains(" j_arm2_4 ")).unwrap();
    assert!(
        row.contains("-0.2796") && row.contains("2.4564") && row.contains("2.1110"),
        "{row}"
    );
    let chain = out
        .lines()
        .find(|l| l.trim_start().starts_with("arm2_8"))
        .unwrap();
    assert!(chain.contains("9 joints: torso_yaw j_arm2_1"), "{chain}");
}

#[test]
fn bad_inputs_fail_with_messages_naming_file_and_element() {
    let path = urdf();
    let u = path.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();

    let (ok, _, err) = inspect(&[u, "--posture", "crouch"]);
    assert!(!ok);
    assert!(
        err.contains(
            "postures.yaml: no posture named `crouch` (the file defines: home, straight_legs)"
        ),
        "{err}"
    );

    let q = dir.path().join("q.yaml");
    std::fs::write(&q, "j_arm2_4: 1.0\nwrist: 0.2\n").unwrap();
    let (ok, _, err) = inspect(&[u, "--q", q.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains(&format!(
            "{}: configuration: unknown joint `wrist`",
            q.display()
        )),
        "{err}"
    );

    std::fs::write(&q, "base: {quaternion: [2.0, 0.0, 0.0, 0.0]}\n").unwrap();
    let (ok, _, err) = inspect(&[u, "--q", q.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains("base.quaternion [2 0 0 0] has norm 2"),
        "{err}"
    );

    let bad = dir.path().join("bad.urdf");
    std::fs::write(
        &bad,
        "<robot name=\"b\"><link name=\"a\"/><link name=\"b\"/></robot>",
    )
    .unwrap();
    let (ok, _, err) = inspect(&[bad.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains(&format!(
            "{}: the URDF has 2 root links (a, b)",
            bad.display()
        )),
        "{err}"
    );

    let (ok, _, err) = inspect(&[u, "--posture", "home", "--q", q.to_str().unwrap()]);
    assert!(!ok);
    assert!(err.contains("cannot be used with"), "{err}");
}
