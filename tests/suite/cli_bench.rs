//! `mantra bench sim`: the table it prints for the standing robot and its errors.

use crate::common;

/// `mantra bench ARGS`: success, standard output, standard error.
fn bench(args: &[&str]) -> (bool, String, String) {
    let (code, out, err) = common::mantra(&[&["bench"], args].concat());
    (code == 0, out, err)
}

#[test]
fn bench_sim_prints_one_consistent_row_per_actuation_mode() {
    let (ok, out, err) = bench(&["sim", "--seconds", "0.02", "--repeat", "2"]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 3, "{out}");
    assert!(lines[0].starts_with("setting"), "{out}");
    // Kinematic: one rigid body of 6 DoF, the joints being prescribed. Motors: 36 bodies
    // (fixed links merged), 6 + 35 DoF (neck, velodyne, F/T and wheels frozen).
    for ((line, label), bodies_dofs) in lines[1..]
        .iter()
        .zip(["kinematic (default)", "motors"])
        .zip([[1.0, 6.0], [36.0, 41.0]])
    {
        assert!(line.starts_with(label), "{line}");
        let fields: Vec<f64> = line[label.len()..]
            .split_whitespace()
            .map(|f| f.parse().unwrap())
            .collect();
        assert_eq!(fields[..2], bodies_dofs, "{line}");
        let (step_ms, rtf) = (fields[2], fields[3]);
        assert!(step_ms > 0.0 && rtf > 0.0, "{line}");
        // The real-time factor is the 2 ms physics step over its wall time. Both are printed
        // rounded (step to 3 decimals, factor to 2), so their product is 2 within the bound the
        // two rounding errors put on it.
        let rounding = 0.0005 * rtf + 0.005 * step_ms + 0.0005 * 0.005;
        assert!((rtf * step_ms - 2.0).abs() <= rounding * 1.001, "{line}");
    }
}

#[test]
fn bench_rejects_unknown_targets_and_bad_counts() {
    for (args, want) in [
        (
            &["gpu"][..],
            "WHAT: unknown benchmark `gpu` (available: sim, run)",
        ),
        (&["sim", "--repeat", "0"][..], "--repeat must be at least 1"),
        (
            &["sim", "--seconds=-1"][..],
            "--seconds must be > 0, got -1",
        ),
    ] {
        let (ok, _, err) = bench(args);
        assert!(!ok, "{args:?} accepted");
        assert!(err.contains(want), "{args:?}: want {want} in {err}");
    }
}
