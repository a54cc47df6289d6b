//! Transfer experiments on the shipped scenarios with the real robot and physics (issue 7,
//! item 5): the SM hierarchies, C5 carrying, and bad scenario files.

use std::path::Path;
use std::process::Command;

use mantra::experiment::RunReport;

use crate::common;

use common::scenarios;

/// Runs a shipped scenario with some keys changed, into a temporary folder.
fn run(file: &str, keys: &[(&str, serde_json::Value)]) -> (RunReport, tempfile::TempDir) {
    common::run_scenario(&scenarios().join(file), keys)
}

fn column<'a>(r: &'a RunReport, name: &str) -> &'a [f64] {
    r.trace.numbers(name).unwrap()
}

#[test]
fn sm_switching_tracks_manipulability_then_reaches_the_target_in_balance() {
    let (r, dir) = run("sm_prescrewing.yaml", &[]);
    let s = &r.summary;
    let manip = s.manip_dist.as_ref().unwrap();
    let pos = s.pos_err.as_ref().unwrap();
    assert!(
        manip.at_switch <= 0.5 * manip.initial,
        "manip_dist {} at the switch, {} initially",
        manip.at_switch,
        manip.initial
    );
    assert!(pos.final_value < 0.02, "final pos_err {}", pos.final_value);
    assert!(
        s.com_err.as_ref().unwrap().max < 0.02,
        "com_err {:?}",
        s.com_err
    );
    assert!(
        s.feet_drift.as_ref().unwrap().max < 0.02,
        "feet_drift {:?}",
        s.feet_drift
    );
    // Every output is there.
    for f in [
        "trace.csv",
        "summary.json",
        "scenario.yaml",
        "model.yaml",
        "profile.csv",
    ] {
        assert!(dir.path().join("run").join(f).is_file(), "{f} missing");
    }
    // Priority switches at 1 s.
    let pr = r.trace.priorities().unwrap();
    let t = r.trace.times();
    for (ti, p) in t.iter().zip(pr) {
        let want = if *ti < 1.0 {
            "manipulability"
        } else {
            "position"
        };
        assert_eq!(p.as_str(), want, "t = {ti}");
    }

    // Position first reaches the target too and ends as far from the desired ellipsoid
    // (at the target both hierarchies settle in nearly the same null-space optimum: the
    // final distances differ by less than 1 %, in either order depending on the learned
    // profile), but tracks it clearly worse over the run (mean distance 33 % higher).
    let (p, _) = run("sm_position_first.yaml", &[]);
    let pf = &p.summary;
    let pf_manip = pf.manip_dist.as_ref().unwrap();
    assert!(pf.pos_err.as_ref().unwrap().final_value < 0.02);
    assert!(
        (pf_manip.final_value - manip.final_value).abs() < 0.02 * manip.final_value,
        "final: position first {} vs switching {}",
        pf_manip.final_value,
        manip.final_value
    );
    assert!(
        pf_manip.mean > 1.2 * manip.mean,
        "mean: position first {} vs switching {}",
        pf_manip.mean,
        manip.mean
    );
    let base_z = column(&p, "base_z");
    assert!(base_z.iter().all(|z| (z - base_z[0]).abs() < 0.05));
}

#[test]
fn bad_scenario_files_each_give_their_error() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(scenarios().join("sm_prescrewing.yaml")).unwrap();
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/centauro/centauro.urdf");
    let good = good.replace("../robots/centauro/centauro.urdf", urdf.to_str().unwrap());
    let cases = [
        (
            good.replace("  duration: 3.0", "  duration: 3.0\n  speed: 2"),
            "unknown field `speed`",
        ),
        (
            good.replace("  duration: 3.0", "  duration: three"),
            "key `control.duration`",
        ),
        (
            good.replace("  switch_time: 1.0", "  switch_time: -1.0"),
            "key `control.switch_time`",
        ),
        (
            good.replace("  switch_time: 1.0", "  switch_time: 4.0"),
            "[0, duration = 3]",
        ),
        (
            good.replace("  states: 5", "  states: 0"),
            "key `learning.states`",
        ),
        (
            good.replace("[arm2_8]", "[arm2_80]"),
            "link `arm2_80` is not in the URDF",
        ),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("bad{i}.yaml"));
        std::fs::write(&path, text).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_mantra"))
            .arg("run")
            .arg(&path)
            .arg("--out")
            .arg(dir.path().join("out"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "case {i} accepted");
        assert!(stderr.contains(want), "case {i}: want {want} in {stderr}");
        assert!(
            stderr.contains(&format!("bad{i}.yaml:")),
            "case {i}: {stderr}"
        );
    }
    // Nothing ran.
    assert!(!dir.path().join("out").exists());
}

#[test]
fn c5_carries_the_load_with_the_hands_held_and_stays_balanced() {
    // The run completes (no fall, no NaN, no joint limit: `run` asserts it).
    let (r, _) = run("c5_carrying.yaml", &[]);
    let s = &r.summary;
    // The hands, and with them the load welded to both, move less than 1 cm.
    assert!(
        s.pos_err.as_ref().unwrap().max < 0.01,
        "pos_err {:?}",
        s.pos_err
    );
    assert!(
        s.feet_drift.as_ref().unwrap().max < 0.02,
        "feet_drift {:?}",
        s.feet_drift
    );
    assert!(
        s.com_err.as_ref().unwrap().max < 0.02,
        "com_err {:?}",
        s.com_err
    );
    let base_z = column(&r, "base_z");
    assert!(base_z.iter().all(|z| (z - base_z[0]).abs() < 0.02));
    // The load is never dropped: its centre stays within 1 cm of where it started.
    for c in ["load_x", "load_y", "load_z"] {
        let x = column(&r, c);
        let moved = x.iter().map(|v| (v - x[0]).abs()).fold(0.0, f64::max);
        assert!(moved < 0.01, "{c} moved {moved} m");
    }

    // The posture adapts toward the desired ellipsoids. While the desired profile is
    // nearly constant (the start of Pi) the distance falls by more than 10 %; afterwards
    // the profile turns toward Ca's vertical force ellipsoid faster than the small
    // redundancy left by the held hands can follow, so the tracking is partial (paper sec.
    // V): at every step the distance stays below that of the same run without the
    // manipulability task, and its mean is lower by more than 5 %.
    let dist = column(&r, "manip_dist");
    let t = r.trace.times();
    let early = t.iter().position(|&x| x >= 0.25).unwrap();
    assert!(
        dist[early] < 0.9 * dist[0],
        "manip_dist {} at 0.25 s, {} initially",
        dist[early],
        dist[0]
    );
    let (untracked, _) = run(
        "c5_carrying.yaml",
        &[("control.gains.manipulability", serde_json::json!(0.0))],
    );
    let without = column(&untracked, "manip_dist");
    assert_eq!(without.len(), dist.len());
    for (k, (a, b)) in dist.iter().zip(without).enumerate().skip(1) {
        assert!(a < b, "step {k}: manip_dist {a} tracked, {b} untracked");
    }
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    assert!(
        mean(dist) < 0.95 * mean(without),
        "mean manip_dist {} tracked, {} untracked",
        mean(dist),
        mean(without)
    );
}

#[test]
fn run_set_overrides_keys_and_rejects_bad_ones() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = scenarios().join("sm_position_first.yaml");
    let mantra = |sets: &[&str], out: &Path| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_mantra"));
        cmd.arg("run").arg(&scenario).arg("--out").arg(out);
        for s in sets {
            cmd.arg("--set").arg(s);
        }
        cmd.output().unwrap()
    };
    // A short run: 0.05 s at 10 ms gives 6 trace rows, and the resolved scenario says so.
    let out = dir.path().join("short");
    let o = mantra(
        &[
            "control.duration=0.05",
            "control.switch_time=0.02",
            "control.gains.manipulability=0.5",
        ],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"], 6);
    let physics = summary["physics_time_s"].as_f64().unwrap();
    let control = summary["control_time_s"].as_f64().unwrap();
    let wall = summary["wall_time_s"].as_f64().unwrap();
    // control_time_s is defined as wall minus physics: only the measured part is checked.
    assert!(physics > 0.0 && physics < wall && control > 0.0);
    let resolved = std::fs::read_to_string(out.join("scenario.yaml")).unwrap();
    assert!(resolved.contains("duration: 0.05"), "{resolved}");
    assert!(resolved.contains("manipulability: 0.5"), "{resolved}");

    let cases: [(&[&str], &str); 4] = [
        (&["control.speed=2"], "unknown field `speed`"),
        (
            &["control.duration"],
            "--set `control.duration`: expected KEY=VALUE",
        ),
        (&["control.duration=-1"], "key `control.duration`"),
        (&["control.switch_time=[1"], "the value is not YAML"),
    ];
    for (i, (sets, want)) in cases.iter().enumerate() {
        let o = mantra(sets, &dir.path().join("bad"));
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "case {i} accepted");
        assert!(stderr.contains(want), "case {i}: want {want} in {stderr}");
    }
    assert!(!dir.path().join("bad").exists());
}
