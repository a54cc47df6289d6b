//! `mantra check`, `mantra compare` and `mantra plot` on run directories written with the
//! trace API (the golden tests run them on real runs).

use crate::common;

use common::mantra;
use std::path::Path;

use mantra::trace::{Priority, RunInfo, Summary, Trace, TraceRow};
use nalgebra::Matrix3;

/// Writes a run directory whose errors decay at `rate`.
fn write_run(dir: &Path, hierarchy: &str, rate: f64) {
    let mut trace = Trace::standard::<&str>(&[]).unwrap();
    for k in 0..101 {
        let t = k as f64 * 0.02;
        let decay = (-rate * t).exp();
        let m = Matrix3::new(0.3, 0.02, 0.0, 0.02, 0.2 + 0.1 * t, 0.01, 0.0, 0.01, 0.1);
        trace
            .push_step(&TraceRow {
                t,
                priority: if t < 1.0 {
                    Priority::Manipulability
                } else {
                    Priority::Position
                },
                manip_dist: decay,
                pos_err: 0.3 * decay,
                com_err: 0.004 * (1.0 - decay),
                feet_drift: 0.002 * t,
                base_pose: nalgebra::Isometry3::translation(0.0, 0.0, 0.9),
                m,
                md: Matrix3::from_diagonal(&nalgebra::Vector3::new(0.4, 0.3, 0.15)),
                extra: &[],
            })
            .unwrap();
    }
    trace.write_csv(&dir.join("trace.csv")).unwrap();
    let info = RunInfo {
        scenario: "synthetic".into(),
        task: "sm".into(),
        hierarchy: hierarchy.into(),
        switch_time: 1.0,
    };
    Summary::from_trace(info, &trace, 0.5, 2.0, None)
        .unwrap()
        .write(&dir.join("summary.json"))
        .unwrap();
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn check_passes_on_itself_fails_on_a_change_and_update_rewrites() {
    let dir = tempfile::tempdir().unwrap();
    let (run, golden, other) = (
        dir.path().join("run"),
        dir.path().join("golden"),
        dir.path().join("other"),
    );
    write_run(&run, "switching", 2.0);
    write_run(&golden, "switching", 2.0);
    write_run(&other, "switching", 2.1);
    let (code, out, _) = mantra(&["check", s(&run), "--against", s(&golden)]);
    assert_eq!(code, 0, "{out}");
    assert!(out.starts_with("ok: 25 columns x 101 rows"), "{out}");
    let (code, out, _) = mantra(&["check", s(&other), "--against", s(&golden)]);
    assert_eq!(code, 1, "{out}");
    // com_err = 0.004 (1 - exp(-r t)) moves by less than atol: only two columns fail.
    assert!(out.contains("FAILED: 2 of 25 columns"), "{out}");
    // manip_dist = exp(-r t): the largest deviation of exp(-2.1 t) - exp(-2 t) is at
    // t = ln(2.1/2)/0.1 = 0.488 s, the closest sample 0.48 s.
    assert!(
        out.contains("  manip_dist: 100 rows out, first at t = 0.02, largest deviation"),
        "{out}"
    );
    assert!(out.contains("at t = 0.48 "), "{out}");
    // A wide tolerance accepts the change.
    let (code, _, _) = mantra(&[
        "check",
        s(&other),
        "--against",
        s(&golden),
        "--atol",
        "0.02",
    ]);
    assert_eq!(code, 0);
    // --update rewrites the golden trace, then the check passes.
    let (code, out, _) = mantra(&["check", s(&other), "--against", s(&golden), "--update"]);
    assert_eq!(code, 0, "{out}");
    let (code, _, _) = mantra(&["check", s(&other), "--against", s(&golden)]);
    assert_eq!(code, 0);
}

#[test]
fn check_refuses_a_golden_trace_with_other_columns() {
    let dir = tempfile::tempdir().unwrap();
    let (run, golden) = (dir.path().join("run"), dir.path().join("golden"));
    write_run(&run, "switching", 2.0);
    std::fs::create_dir_all(&golden).unwrap();
    let text = std::fs::read_to_string(run.join("trace.csv"))
        .unwrap()
        .replacen("base_z", "base_height", 1);
    std::fs::write(golden.join("trace.csv"), text).unwrap();
    let (code, _, err) = mantra(&["check", s(&run), "--against", s(&golden)]);
    assert_eq!(code, 1);
    assert!(
        err.contains(
            "different columns: missing in the run: base_height; not in the golden trace: base_z"
        ),
        "{err}"
    );
    let (code, _, err) = mantra(&["check", s(&run), "--against", s(&dir.path().join("nope"))]);
    assert_eq!(code, 1);
    assert!(err.contains("nope/trace.csv"), "{err}");
}

#[test]
fn compare_writes_table_markdown_and_figure_for_runs_and_sweep_dirs() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("sweep");
    write_run(&sweep.join("a_switching"), "switching", 2.0);
    write_run(&sweep.join("b_position_first"), "position_first", 1.0);
    let out = dir.path().join("cmp");
    let (code, stdout, err) = mantra(&["compare", s(&sweep), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("a_switching"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("comparison.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "run,status,hierarchy,switch_time,manip_dist_final,manip_dist_mean,manip_dist_max,\
         pos_err_final,pos_err_mean,pos_err_max,com_err_final,com_err_mean,com_err_max,\
         feet_drift_final,feet_drift_mean,feet_drift_max,realtime_factor"
    );
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&row[..4], &["a_switching", "completed", "switching", "1"]);
    let final_dist: f64 = row[4].parse().unwrap();
    assert!((final_dist - (-2.0f64 * 2.0).exp()).abs() < 1e-12);
    assert_eq!(row[16], "4");
    let md = std::fs::read_to_string(out.join("comparison.md")).unwrap();
    assert!(
        md.lines()
            .nth(2)
            .unwrap()
            .starts_with("| a_switching | completed | switching | 1.000 | 0.01832 |"),
        "{md}"
    );
    let svg = std::fs::read_to_string(out.join("comparison.svg")).unwrap();
    assert!(svg.contains("b_position_first (position_first)") && svg.contains("<polyline"));
    // Run directories named one by one give the same table.
    let out2 = dir.path().join("cmp2");
    let a = sweep.join("a_switching");
    let b = sweep.join("b_position_first");
    let (code, _, _) = mantra(&["compare", s(&a), s(&b), "--out", s(&out2)]);
    assert_eq!(code, 0);
    assert_eq!(
        std::fs::read_to_string(out2.join("comparison.csv")).unwrap(),
        csv
    );
    let (code, _, err) = mantra(&["compare", s(dir.path()), "--out", s(&out2)]);
    assert_eq!(code, 1);
    assert!(err.contains("not a run directory"), "{err}");
}

#[test]
fn plot_writes_svg_and_png_and_refuses_other_formats() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    write_run(&run, "switching", 2.0);
    let (code, _, err) = mantra(&["plot", s(&run)]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(run.join("figure6.svg")).unwrap();
    assert!(svg.contains("synthetic (sm, switching)") && svg.contains("position error (m)"));
    // 8 desired ellipses (filled polygons) per projection.
    assert_eq!(svg.matches("<polygon").count(), 24, "{svg}");
    let png = dir.path().join("f.png");
    let (code, _, err) = mantra(&["plot", s(&run), "-o", s(&png)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
    let (code, _, err) = mantra(&["plot", s(&run), "-o", s(&dir.path().join("f.pdf"))]);
    assert_eq!(code, 1);
    assert!(err.contains("unsupported figure format"), "{err}");
}
