//! Unit tests of the sweep: expansion, shards, the runner with a stand-in run, collect.

use std::path::{Path, PathBuf};

use super::*;
use crate::experiment::ExperimentError;
use crate::trace::summary::Summary;
use crate::trace::{Cell, Priority, RunInfo, STANDARD_COLUMNS, Trace};

fn write_sweep(dir: &Path, body: &str) -> PathBuf {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sm_prescrewing.yaml");
    let path = dir.join("sweep.yaml");
    std::fs::write(&path, format!("base: {}\n{body}", base.display())).unwrap();
    path
}

/// A stand-in for `experiment::run`: a summary whose final manip_dist is the switch
/// time times the seed, failing for switch time 1.5.
fn fake_run(spec: &RunSpec, dir: &Path) -> Result<Summary, ExperimentError> {
    let switch = spec.scenario["control"]["switch_time"].as_f64().unwrap();
    let seed = spec.scenario["demonstrations"]["synthetic"]["seed"]
        .as_u64()
        .unwrap();
    if switch == 1.5 {
        return Err(ExperimentError::UnknownJointGroup("wings".into()));
    }
    // t, priority and the four error columns.
    let mut trace = Trace::new(&STANDARD_COLUMNS[..6]).unwrap();
    for k in 0..3 {
        let x = switch * seed as f64 * (k + 1) as f64;
        let mut cells = vec![Cell::Number(k as f64), Cell::Priority(Priority::Position)];
        cells.extend([x, 0.0, 0.0, 0.0].map(Cell::Number));
        trace.push_row(&cells).unwrap();
    }
    std::fs::write(dir.join("ran"), "").unwrap();
    let info = RunInfo {
        scenario: "x".into(),
        task: "sm".into(),
        hierarchy: "switching".into(),
        switch_time: switch,
    };
    Summary::from_trace(info, &trace, 1.0, 2.0, None).map_err(|source| ExperimentError::Trace {
        path: dir.join("summary.json"),
        source,
    })
}

fn options(out: &Path, shard: Option<Shard>, resume: bool) -> SweepOptions {
    SweepOptions {
        out: out.to_path_buf(),
        jobs: 2,
        resume,
        shard,
        progress: false,
    }
}

#[test]
fn grid_variants_and_repetitions_expand_in_order_with_names() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_sweep(
        dir.path(),
        "set: {control.duration: 2.0}\ngrid:\n  control.switch_time: [0.5, 1.0]\n\
         variants:\n  - {control.gains.manipulability: 2}\n  - {control.gains.manipulability: 5}\n\
         repetitions: 2\n",
    );
    let sweep = Sweep::load(&path).unwrap();
    assert_eq!(sweep.runs.len(), 8);
    assert_eq!(
        sweep.param_names,
        [
            "control.switch_time",
            "control.gains.manipulability",
            "demonstrations.synthetic.seed"
        ]
    );
    let names: Vec<&str> = sweep.runs.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names[0], "000_switch_time-0.5_manipulability-2_seed-1");
    assert_eq!(names[1], "001_switch_time-0.5_manipulability-2_seed-2");
    assert_eq!(names[2], "002_switch_time-0.5_manipulability-5_seed-1");
    assert_eq!(names[7], "007_switch_time-1.0_manipulability-5_seed-2");
    let r = &sweep.runs[7].scenario;
    assert_eq!(r["control"]["duration"], serde_json::json!(2.0));
    assert_eq!(
        r["control"]["gains"]["manipulability"],
        serde_json::json!(5)
    );
    assert_eq!(
        r["demonstrations"]["synthetic"]["seed"],
        serde_json::json!(2)
    );
}

#[test]
fn shipped_sweeps_expand() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sweeps");
    let switch = Sweep::load(&dir.join("switch_time.yaml")).unwrap();
    assert_eq!(switch.runs.len(), 10);
    assert_eq!(switch.runs[9].name, "009_switch_time-2.0_seed-2");
    let hierarchies = Sweep::load(&dir.join("hierarchies.yaml")).unwrap();
    assert_eq!(hierarchies.runs.len(), 9);
    assert_eq!(
        hierarchies.runs[2].name,
        "002_manipulability-1.5_hierarchy-switching_switch_time-1.0"
    );
}

#[test]
fn bad_sweeps_are_rejected_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let err = |body: &str| {
        Sweep::load(&write_sweep(dir.path(), body))
            .unwrap_err()
            .to_string()
    };
    let e = err("grid:\n  control.swtich_time: [0.5]\n");
    assert!(e.contains("grid key `control.swtich_time`"), "{e}");
    let e = err("grid:\n  control.switch_time: []\n");
    assert!(
        e.ends_with("empty grid: grid key `control.switch_time` has no values"),
        "{e}"
    );
    let e = err("variants: []\n");
    assert!(
        e.ends_with("empty grid: `variants` is an empty list"),
        "{e}"
    );
    let e = err("");
    assert!(e.contains("nothing to sweep"), "{e}");
    let e = err("grid:\n  control.switch_time: [-1.0]\n");
    assert!(e.contains("run 000_switch_time--1.0"), "{e}");
    let e = err("grid:\n  control.switch_time: [0.5]\ncolour: red\n");
    assert!(e.contains("colour"), "{e}");
    assert_eq!(
        Shard::parse("2/2").unwrap_err().to_string(),
        "--shard `2/2`: expected I/N with 0 <= I < N (for example 0/4)"
    );
    assert!(Shard::parse("a/2").is_err() && Shard::parse("1").is_err());
    assert!(Shard::parse("0/0").is_err());
    assert_eq!(Shard::parse("1/3").unwrap(), Shard { index: 1, count: 3 });
}

/// The sweep of the runner tests, written in `dir`: switch times 0.5, 1.0 and 1.5 (whose
/// runs [`fake_run`] fails), each repeated twice; six runs.
fn failing_sweep(dir: &Path) -> Sweep {
    let path = write_sweep(
        dir,
        "grid:\n  control.switch_time: [0.5, 1.0, 1.5]\nrepetitions: 2\n",
    );
    Sweep::load(&path).unwrap()
}

/// Runs all of `sweep` into `out` with [`fake_run`]; its outcomes and its `summary.csv`.
fn run_unsharded(sweep: &Sweep, out: &Path) -> (Vec<RunOutcome>, String) {
    let outcomes = run_sweep(sweep, &options(out, None, false), fake_run).unwrap();
    let csv = std::fs::read_to_string(out.join(SUMMARY_CSV)).unwrap();
    (outcomes, csv)
}

/// Runs the shard `shard` (`I/N`) of `sweep` into `out` with [`fake_run`].
fn run_shard(sweep: &Sweep, out: &Path, shard: &str) -> Vec<RunOutcome> {
    let shard = Some(Shard::parse(shard).unwrap());
    run_sweep(sweep, &options(out, shard, false), fake_run).unwrap()
}

#[test]
fn runs_record_failures_and_resume_reruns_only_the_failed_ones() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = failing_sweep(dir.path());
    let full = dir.path().join("full");
    let (outcomes, csv) = run_unsharded(&sweep, &full);
    assert_eq!(outcomes.len(), 6);
    let failed: Vec<&str> = outcomes
        .iter()
        .filter(|o| o.summary.is_none())
        .map(|o| o.spec.name.as_str())
        .collect();
    assert_eq!(
        failed,
        ["004_switch_time-1.5_seed-1", "005_switch_time-1.5_seed-2"]
    );
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].starts_with(
        "index,run,status,error,control.switch_time,demonstrations.synthetic.seed,steps,"
    ));
    // Run 3: switch 1.0, seed 2: manip_dist 2, 4, 6.
    assert!(
        lines[4].starts_with("3,003_switch_time-1.0_seed-2,completed,,1.0,2,3,1,2,"),
        "{}",
        lines[4]
    );
    assert!(lines[4].contains(",2,4,6,4,6,"), "{}", lines[4]);
    assert!(lines[5].starts_with(
        "4,004_switch_time-1.5_seed-1,failed,kinematics: unknown joint group `wings`,1.5,1,,"
    ));
    assert_eq!(
        std::fs::read_to_string(full.join("004_switch_time-1.5_seed-1").join(ERROR_FILE)).unwrap(),
        "kinematics: unknown joint group `wings`"
    );
    // Resume: completed runs are skipped (their outputs are kept), failed ones rerun.
    std::fs::remove_file(full.join("000_switch_time-0.5_seed-1/ran")).unwrap();
    let again = run_sweep(&sweep, &options(&full, None, true), fake_run).unwrap();
    assert_eq!(again.iter().filter(|o| o.resumed).count(), 4);
    assert!(!full.join("000_switch_time-0.5_seed-1/ran").exists());
    assert_eq!(
        std::fs::read_to_string(full.join(SUMMARY_CSV)).unwrap(),
        csv
    );
    // An unsharded sweep has no shard summaries to collect.
    let e = collect(&full).unwrap_err().to_string();
    assert!(
        e.ends_with("no shard summaries (summary.shard-I-of-N.csv)"),
        "{e}"
    );
}

#[test]
fn shards_are_disjoint_and_collect_to_the_same_summary() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = failing_sweep(dir.path());
    let (_, csv) = run_unsharded(&sweep, &dir.path().join("full"));
    let lines: Vec<&str> = csv.lines().collect();
    // Shards 0/2 and 1/2 are disjoint and collect into the same summary.
    let sharded = dir.path().join("sharded");
    let s0 = run_shard(&sweep, &sharded, "0/2");
    // Shard 1 missing: its runs are named and marked failed, the others reported.
    let partial = collect(&sharded).unwrap();
    assert_eq!(partial.rows, 6);
    assert_eq!(
        partial.missing_message(),
        "missing shard summaries: summary.shard-1-of-2.csv; runs without a summary \
         (marked failed in summary.csv): 001_switch_time-0.5_seed-2, \
         003_switch_time-1.0_seed-2, 005_switch_time-1.5_seed-2"
    );
    let text = std::fs::read_to_string(sharded.join(SUMMARY_CSV)).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], lines[0]);
    for k in [0, 2, 4] {
        assert_eq!(rows[k + 1], lines[k + 1]);
    }
    assert!(rows[2].starts_with(
        "1,001_switch_time-0.5_seed-2,failed,did not finish: its shard wrote no \
         summary.shard-1-of-2.csv,0.5,2,,,"
    ));
    let s1 = run_shard(&sweep, &sharded, "1/2");
    let i0: Vec<usize> = s0.iter().map(|o| o.spec.index).collect();
    let i1: Vec<usize> = s1.iter().map(|o| o.spec.index).collect();
    assert_eq!((i0, i1), (vec![0, 2, 4], vec![1, 3, 5]));
    let complete = collect(&sharded).unwrap();
    assert_eq!((complete.rows, complete.is_complete()), (6, true));
    assert_eq!(complete.missing_message(), "");
    assert_eq!(
        std::fs::read_to_string(sharded.join(SUMMARY_CSV)).unwrap(),
        csv
    );
}

#[test]
fn a_shard_that_died_is_collected_from_its_run_folders() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = failing_sweep(dir.path());
    let (_, csv) = run_unsharded(&sweep, &dir.path().join("full"));
    let lines: Vec<&str> = csv.lines().collect();
    let sharded = dir.path().join("sharded");
    run_shard(&sweep, &sharded, "0/2");
    run_shard(&sweep, &sharded, "1/2");
    // Shard 1's task died while running run 3: run 1 is read from its folder, run 5
    // keeps its error, run 3 did not finish.
    std::fs::remove_file(sharded.join("summary.shard-1-of-2.csv")).unwrap();
    std::fs::remove_file(sharded.join("003_switch_time-1.0_seed-2/summary.json")).unwrap();
    let died = collect(&sharded).unwrap();
    assert_eq!(died.recovered_runs, ["001_switch_time-0.5_seed-2"]);
    assert_eq!(
        died.unfinished_runs,
        ["003_switch_time-1.0_seed-2", "005_switch_time-1.5_seed-2"]
    );
    assert!(died.missing_message().ends_with(
        "; finished runs of those shards, read from their folders: 001_switch_time-0.5_seed-2"
    ));
    let text = std::fs::read_to_string(sharded.join(SUMMARY_CSV)).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    for k in [0, 1, 2, 4, 5] {
        assert_eq!(rows[k + 1], lines[k + 1], "run {k}");
    }
    assert!(rows[4].starts_with("3,003_switch_time-1.0_seed-2,failed,did not finish"));
    // Without runs.json the runs of a missing shard are unknown: an error.
    std::fs::remove_file(sharded.join(RUNS_FILE)).unwrap();
    let e = collect(&sharded).unwrap_err().to_string();
    assert!(
        e.ends_with("missing shard summaries: summary.shard-1-of-2.csv"),
        "{e}"
    );
}

/// Two outcomes: a completed run with figures (one error column absent) and a run that
/// failed before producing a summary.
fn two_outcomes() -> (Vec<String>, Vec<RunOutcome>) {
    let spec = |index: usize, name: &str, switch: f64| RunSpec {
        index,
        name: name.into(),
        params: vec![("control.switch_time".into(), serde_json::json!(switch))],
        scenario: serde_json::Value::Null,
    };
    let stats = |x: f64| crate::trace::summary::ErrorStats {
        initial: 0.9,
        at_switch: 0.5,
        final_value: x,
        mean: 0.3,
        max: 1.0 / 3.0,
    };
    let summary = Summary {
        scenario: "x".into(),
        task: "sm".into(),
        hierarchy: "switching".into(),
        switch_time: 0.5,
        steps: 31,
        wall_time_s: 1.25,
        realtime_factor: 0.1 + 0.2,
        physics_time_s: None,
        control_time_s: None,
        status: crate::trace::summary::RunStatus::Completed,
        error: None,
        failed_step: None,
        manip_dist: Some(stats(0.123456)),
        pos_err: Some(stats(2e-7)),
        com_err: None,
        feet_drift: Some(stats(0.0)),
        top_level: None,
        raised_damping: None,
        slowed_reference: None,
        yielded_manipulability: None,
        wheel_heading: None,
        joint_gap: None,
        start_posture_changes: Vec::new(),
        attainable: None,
    };
    let outcomes = vec![
        RunOutcome {
            spec: spec(0, "000_a", 0.5),
            summary: Some(summary),
            error: None,
            resumed: false,
        },
        RunOutcome {
            spec: spec(1, "001_b", 1.0),
            summary: None,
            error: Some("step 3: the robot fell, \"badly\"".into()),
            resumed: false,
        },
    ];
    (
        vec!["control.switch_time".into(), "control.hierarchy".into()],
        outcomes,
    )
}

#[test]
fn summaries_read_back_to_the_same_rows_and_the_same_text() {
    let (params, outcomes) = two_outcomes();
    let summary = SweepSummary::of(&params, &outcomes);
    let row = &summary.rows[0];
    assert_eq!(row.params, ["0.5", ""]);
    let figures = row.figures.as_ref().unwrap();
    assert_eq!((figures.steps, figures.errors[2]), (31, None));
    assert_eq!(summary.rows[1].figures, None);
    assert_eq!(summary.failed(), 1);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(SUMMARY_CSV);
    summary.write(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with(
        "index,run,status,error,control.switch_time,control.hierarchy,steps,wall_time_s,\
         realtime_factor,manip_dist_initial,manip_dist_at_switch,manip_dist_final,"
    ));
    assert!(lines[0].ends_with(",feet_drift_mean,feet_drift_max"));
    // Every f64 is written in its shortest form that reads back to the same number.
    assert!(
        lines[1].starts_with(
            "0,000_a,completed,,0.5,,31,1.25,0.30000000000000004,0.9,0.5,0.123456,0.3,\
             0.3333333333333333,0.9,0.5,0.0000002,0.3,"
        ),
        "{}",
        lines[1]
    );
    assert!(
        lines[1].contains("0.3333333333333333,,,,,,0.9,0.5,0,0.3,"),
        "{}",
        lines[1]
    );
    assert_eq!(
        lines[2],
        format!(
            "1,001_b,failed,\"step 3: the robot fell, \"\"badly\"\"\",1.0,{}",
            ",".repeat(23)
        )
    );
    let back = SweepSummary::read(&path).unwrap();
    assert_eq!(back, summary);
    assert_eq!(back.to_csv(), text);
}

#[test]
fn summaries_that_are_not_sweep_summaries_are_refused_with_file_and_row() {
    let dir = tempfile::tempdir().unwrap();
    let (params, outcomes) = two_outcomes();
    let text = SweepSummary::of(&params, &outcomes).to_csv();
    let path = dir.path().join("summary.shard-0-of-2.csv");
    let read = |body: &str| {
        std::fs::write(&path, body).unwrap();
        SweepSummary::read(&path).unwrap_err().to_string()
    };
    let e = read("index\n");
    assert!(
        e.starts_with(&format!(
            "{}: not a sweep summary: expected the columns index,run,status,error, the \
             parameters, then steps,wall_time_s,",
            path.display()
        )),
        "{e}"
    );
    let e = read(&text.replacen("\n0,", "\nzero,", 1));
    assert!(e.ends_with(": row 1: no run index"), "{e}");
    let e = read(&text.replacen(",completed,", ",done,", 1));
    assert!(
        e.ends_with(": row 1: status `done`: expected completed or failed"),
        "{e}"
    );
    let e = read(&text.replacen(",1.25,", ",fast,", 1));
    assert!(
        e.ends_with(": row 1: column `wall_time_s`: `fast` is not a number"),
        "{e}"
    );
}

#[test]
fn the_terminal_table_shows_parameters_final_errors_and_failures() {
    let (params, outcomes) = two_outcomes();
    let table = SweepSummary::of(&params[..1], &outcomes).terminal_table();
    assert_eq!(
        table,
        "index  run    status     control.switch_time  steps  manip_dist_final  pos_err_final  \
         com_err_final  feet_drift_final\n\
         0      000_a  completed  0.5                  31     0.1235            2.000e-7       \
         \x20              0\n\
         1      001_b  failed     1.0\n\
         errors:\n  001_b: step 3: the robot fell, \"badly\"\n"
    );
}
