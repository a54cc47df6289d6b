//! `mantra bench run`: the split of a run's wall time it prints, its counts, and its errors.
//! No assertion is on a measured time: only on what the figures must satisfy whatever the
//! machine.

use crate::common;

/// The parts `mantra bench run` prints, in order.
const PARTS: [&str; 10] = [
    "setup",
    "physics",
    "kinematics",
    "desired profile",
    "control tasks",
    "control solve",
    "saturation",
    "trace",
    "I/O",
    "other",
];

/// `mantra bench run ARGS` on a 0.2 s pre-screwing: success, standard output, standard error.
fn bench_run(extra: &[&str]) -> (bool, String, String) {
    let args = [
        &[
            "bench",
            "run",
            "scenarios/sm_prescrewing.yaml",
            "--set",
            "control.duration=0.2",
            "--set",
            "control.switch_time=0.1",
        ][..],
        extra,
    ]
    .concat();
    let (code, out, err) = common::mantra(&args);
    (code == 0, out, err)
}

/// The numbers of a line after its label.
fn numbers(rest: &str) -> Vec<f64> {
    rest.split(|c: char| c.is_whitespace() || c == '-' || c == '%')
        .filter(|f| !f.is_empty())
        .map(|f| f.parse().unwrap_or_else(|_| panic!("`{f}` in `{rest}`")))
        .collect()
}

#[test]
fn bench_run_prints_every_part_with_shares_summing_to_100_percent() {
    let (ok, out, err) = bench_run(&["--repeat", "2"]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    let mut shares = 0.0;
    for part in PARTS {
        let line = lines
            .iter()
            .find(|l| l.starts_with(part) && l[part.len()..].starts_with(' '))
            .unwrap_or_else(|| panic!("no `{part}` line in\n{out}"));
        let f = numbers(&line[part.len()..]);
        assert_eq!(f.len(), 4, "{line}");
        let (median, min, max, share) = (f[0], f[1], f[2], f[3]);
        assert!(min <= median && median <= max, "{line}");
        assert!((0.0..=100.0).contains(&share), "{line}");
        shares += share;
    }
    // Ten shares, each rounded to 0.1 %.
    assert!(
        (shares - 100.0).abs() <= 10.0 * 0.05 + 1e-9,
        "{shares}\n{out}"
    );
    let wall = lines.iter().find(|l| l.starts_with("wall ")).unwrap();
    assert!(wall.ends_with("100.0 %"), "{wall}");
    assert!(out.contains("real time: "), "{out}");
}

#[test]
fn bench_run_counts_steps_solves_and_re_solves_consistently() {
    let (ok, out, err) = bench_run(&["--repeat", "1"]);
    assert!(ok, "{err}");
    // "sm_prescrewing: 1 run(s), 21 control steps, S solves per step (R re-solves per step)"
    let head = out.lines().next().unwrap();
    let words: Vec<&str> = head.split([' ', '(', ')', ',']).collect();
    let before = |word: &str| -> f64 {
        let i = words.iter().position(|w| *w == word).unwrap();
        words[i - 1].parse().unwrap_or_else(|_| panic!("{head}"))
    };
    assert!(head.starts_with("sm_prescrewing: 1 run(s), "), "{head}");
    let steps = before("control");
    let solves = before("solves");
    let resolves = before("re-solves");
    // 0.2 s at 10 ms: the states 0..=20.
    assert_eq!(steps, 21.0, "{head}");
    assert!(resolves >= 0.0 && solves >= 1.0, "{head}");
    // Every step solves once first; the rest are re-solves (both rounded to 0.01).
    assert!((solves - resolves - 1.0).abs() <= 0.01 + 1e-9, "{head}");
    assert!(out.contains("desired model: learned in 1 run(s)"), "{out}");
}

#[test]
fn bench_run_keeps_its_outputs_in_out() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let (ok, _, err) = bench_run(&["--repeat", "1", "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    for file in ["trace.csv", "summary.json", "scenario.yaml"] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
}

#[test]
fn bench_run_rejects_bad_repeats_and_unknown_benchmarks_naming_the_flag() {
    for (args, wants) in [
        (
            &["--repeat", "0"][..],
            &["--repeat", "must be at least 1"][..],
        ),
        (&["--repeat", "two"][..], &["--repeat", "invalid digit"][..]),
    ] {
        let (ok, _, err) = bench_run(args);
        assert!(!ok, "{args:?} accepted");
        for want in wants {
            assert!(err.contains(want), "{args:?}: want {want} in {err}");
        }
    }
    let (code, _, err) = common::mantra(&["bench", "walltime", "scenarios/sm_prescrewing.yaml"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("WHAT: unknown benchmark `walltime` (available: sim, run)"),
        "{err}"
    );
    let (code, _, err) = common::mantra(&["bench", "run"]);
    assert_ne!(code, 0);
    assert!(err.contains("<SCENARIO>"), "{err}");
}
