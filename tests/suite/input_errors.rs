//! Regression tests of bad inputs, through the command line and the library: every bad
//! input gives an error naming the file and the line, key, row, frame or joint; no run
//! folder mixes the outputs of two runs.

use crate::common;

use common::mantra;
use std::path::{Path, PathBuf};

use mantra::kinematics::{BaseKind, Model};

fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `scenarios/sm_prescrewing.yaml` (1 s long) with an absolute URDF path, in `dir`.
fn short_scenario(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repository().join("scenarios/sm_prescrewing.yaml"))
        .unwrap()
        .replace(
            "urdf: ../robots/centauro/centauro.urdf",
            &format!(
                "urdf: {}",
                repository().join("robots/centauro/centauro.urdf").display()
            ),
        )
        .replace("duration: 3.0", "duration: 1.0")
        .replace("switch_time: 1.0", "switch_time: 0.5");
    let path = dir.join("sm.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_missing_file_is_reported_once() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("none.yaml");
    let (code, _, err) = mantra(&["run", s(&missing)]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        format!(
            "error: {}: cannot read the scenario: No such file or directory (os error 2)\n",
            missing.display()
        )
    );
    let labels = dir.path().join("labels.csv");
    std::fs::write(&labels, "start_frame,end_frame,action\n0,10,Ca\n").unwrap();
    let rec = dir.path().join("none.mvnx");
    let out = dir.path().join("d.csv");
    // Variants: a missing recording of `demos from-mvnx`, and zero samples per action, which
    // is refused like `demos synth` does.
    for (extra, expected) in [
        (
            &[][..],
            format!(
                "error: {}: No such file or directory (os error 2)\n",
                rec.display()
            ),
        ),
        (
            &["--samples-per-action", "0"][..],
            "error: --samples-per-action must be at least 1, got 0\n".to_string(),
        ),
        (
            &["--labels", s(&labels)][..],
            "error: --labels: 1 recordings but 2 label files: give one label file per recording, or one for all\n".to_string(),
        ),
    ] {
        let mut args = vec![
            "demos",
            "from-mvnx",
            s(&rec),
            "--labels",
            s(&labels),
            "--task",
            "SM",
        ];
        args.extend(extra);
        args.extend(["-o", s(&out)]);
        let (code, _, err) = mantra(&args);
        assert_eq!(code, 1, "{args:?}");
        assert_eq!(err, expected);
    }
    assert!(!out.exists());
}

#[test]
fn set_values_that_are_not_finite_are_named_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let file = short_scenario(dir.path());
    let (code, _, err) = mantra(&["run", s(&file), "--set", "control.duration=.nan"]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        format!(
            "error: {}: --set `control.duration=.nan`: key `control.duration`: must be a finite number, got .nan\n",
            file.display()
        )
    );
    let (code, _, err) = mantra(&["run", s(&file), "--set", "control.gains.com=-.inf"]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        format!(
            "error: {}: --set `control.gains.com=-.inf`: key `control.gains.com`: must be a finite number, got -.inf\n",
            file.display()
        )
    );
}

#[test]
fn a_failed_run_leaves_no_outputs_of_the_run_before_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = short_scenario(dir.path());
    let out = dir.path().join("out");
    let (code, _, err) = mantra(&["run", s(&file), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    for name in ["summary.json", "trace.csv", "profile.csv", "scenario.yaml"] {
        assert!(out.join(name).is_file(), "{name}");
    }
    let (code, _, _) = mantra(&["plot", s(&out)]);
    assert_eq!(code, 0);
    assert!(out.join("figure6.svg").is_file());
    // The issue's example: an unknown posture fails before the control loop.
    let (code, _, err) = mantra(&[
        "run",
        s(&file),
        "--out",
        s(&out),
        "--set",
        "robot.posture=crouch",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("crouch"), "{err}");
    let left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["scenario.yaml"], "{left:?}");
    assert!(
        std::fs::read_to_string(out.join("scenario.yaml"))
            .unwrap()
            .contains("posture: crouch")
    );
    // Variant: demonstrations that cannot be read fail after the scenario, before the loop;
    // a file of the user's own in the folder is kept.
    let (code, _, err) = mantra(&["run", s(&file), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let junk = dir.path().join("junk.csv");
    std::fs::write(&junk, "not,demonstrations\n").unwrap();
    let (code, _, _) = mantra(&[
        "run",
        s(&file),
        "--out",
        s(&out),
        "--set",
        "demonstrations.synthetic=null",
        "--set",
        &format!("demonstrations.file={}", junk.display()),
    ]);
    assert_eq!(code, 1);
    let mut left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["notes.txt", "scenario.yaml"], "{left:?}");
}

#[test]
fn compare_names_the_runs_it_leaves_out_of_the_figure() {
    let dir = tempfile::tempdir().unwrap();
    let file = short_scenario(dir.path());
    let a = dir.path().join("runs/a");
    let (code, _, err) = mantra(&["run", s(&file), "--out", s(&a)]);
    assert_eq!(code, 0, "{err}");
    let b = dir.path().join("runs/b");
    std::fs::create_dir_all(&b).unwrap();
    std::fs::copy(a.join("summary.json"), b.join("summary.json")).unwrap();
    let cmp = dir.path().join("cmp");
    // The issue's example: a run without `trace.csv` was silently left out.
    let (code, stdout, err) = mantra(&["compare", s(&a), s(&b), "--out", s(&cmp)]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.lines().any(|l| l.starts_with("b ")), "{stdout}");
    assert_eq!(
        err,
        format!(
            "warning: {} leaves out run b: no {} (the table lists it)\n",
            cmp.join("comparison.svg").display(),
            b.join("trace.csv").display()
        )
    );
    // Variant: no run has a trace; the table is still written.
    let (code, _, err) = mantra(&["compare", s(&b), "--out", s(&cmp)]);
    assert_eq!(code, 0);
    assert_eq!(
        err,
        format!(
            "warning: no figure: no run has a trace to draw (run b: no {})\n",
            b.join("trace.csv").display()
        )
    );
}

#[test]
fn a_joint_whose_lower_limit_is_above_its_upper_one_is_refused() {
    let urdf = |limit: &str| {
        format!(
            r#"<robot name="l"><link name="a"/><link name="b"/>
            <joint name="elbow" type="revolute"><parent link="a"/><child link="b"/>
            <axis xyz="0 0 1"/>{limit}</joint></robot>"#
        )
    };
    let error = |text: &str| {
        Model::from_urdf_str(text, Path::new("arm.urdf"), BaseKind::Fixed)
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        error(&urdf(
            r#"<limit lower="0.5" upper="-0.5" effort="1" velocity="1"/>"#
        )),
        "arm.urdf: joint `elbow`: position limits lower = 0.5 > upper = -0.5: fix the <limit> of the joint (lower <= upper)"
    );
    // Variant: a prismatic joint and a limit that is not a number.
    let prismatic = urdf(r#"<limit lower="nan" upper="1" effort="1" velocity="1"/>"#)
        .replace("revolute", "prismatic");
    assert_eq!(
        error(&prismatic),
        "arm.urdf: joint `elbow`: position limits lower = NaN > upper = 1: fix the <limit> of the joint (lower <= upper)"
    );
    assert!(
        Model::from_urdf_str(
            &urdf(r#"<limit lower="0" upper="0" effort="1" velocity="1"/>"#),
            Path::new("arm.urdf"),
            BaseKind::Fixed
        )
        .is_ok()
    );
}

/// Writes `dir/name`: a sweep of `scenarios/sm_prescrewing.yaml` whose lines after `base:`
/// are `rest`.
fn sweep_of_sm(dir: &Path, name: &str, rest: &str) -> PathBuf {
    let base = repository().join("scenarios/sm_prescrewing.yaml");
    let path = dir.join(name);
    std::fs::write(&path, format!("base: {}\n{rest}", base.display())).unwrap();
    path
}

#[test]
fn a_sweep_larger_than_the_limit_is_refused_before_it_is_expanded() {
    let dir = tempfile::tempdir().unwrap();
    // The issue's example: 10^6 runs used to be expanded and validated in memory.
    let values: Vec<String> = (0..1000)
        .map(|i| format!("{}", 0.5 + i as f64 * 1e-4))
        .collect();
    let values = values.join(", ");
    let sweep = sweep_of_sm(
        dir.path(),
        "big.yaml",
        &format!(
            "grid:\n  control.switch_time: [{values}]\n  control.gains.position: [{values}]\n"
        ),
    );
    let started = std::time::Instant::now();
    let (code, _, err) = mantra(&["sweep", s(&sweep), "--out", s(&dir.path().join("o"))]);
    assert!(started.elapsed().as_secs_f64() < 10.0);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        format!(
            "error: {}: the sweep has 1000000 runs, more than the limit of 10000: make the grid \
             smaller, or pass `--max-runs 1000000` to run them all\n",
            sweep.display()
        )
    );
    // Variant: a small limit given with `--max-runs`, and a product that overflows.
    let grid = "grid:\n  control.switch_time: [0.5, 1.0]\n";
    let small = sweep_of_sm(dir.path(), "small.yaml", &format!("{grid}repetitions: 2\n"));
    let (code, _, err) = mantra(&[
        "sweep",
        s(&small),
        "--max-runs",
        "3",
        "--slurm",
        "--dry-run",
    ]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        format!(
            "error: {}: the sweep has 4 runs, more than the limit of 3: make the grid smaller, \
             or pass `--max-runs 4` to run them all\n",
            small.display()
        )
    );
    let huge = sweep_of_sm(
        dir.path(),
        "huge.yaml",
        &format!("{grid}repetitions: {}\n", usize::MAX),
    );
    let (code, _, err) = mantra(&["sweep", s(&huge)]);
    assert_eq!(code, 1);
    assert!(
        err.contains(&format!(
            "the sweep has more than {} runs, more than the limit of 10000",
            usize::MAX
        )),
        "{err}"
    );
}

#[test]
fn sweep_wait_gives_up_after_its_timeout_and_says_how_to_go_on() {
    use mantra::experiment::slurm::{self, Submitted, WaitLimit};
    let dir = tempfile::tempdir().unwrap();
    // A queue whose jobs never end.
    let squeue = dir.path().join("squeue");
    std::fs::write(&squeue, "#!/bin/sh\necho '41 RUNNING'\necho '42 PENDING'\n").unwrap();
    let mut perms = std::fs::metadata(&squeue).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o755);
    std::fs::set_permissions(&squeue, perms).unwrap();
    let submitted = Submitted {
        array: "41".into(),
        collect: "42".into(),
    };
    let limit = WaitLimit {
        timeout: slurm::parse_timeout("1s").unwrap(),
        text: "1s".into(),
        out: PathBuf::from("/scratch/sweep"),
    };
    let started = std::time::Instant::now();
    let err = slurm::wait(
        &submitted,
        Some(dir.path().as_os_str()),
        std::time::Duration::from_millis(100),
        Some(&limit),
        |_| {},
    )
    .unwrap_err();
    let waited = started.elapsed().as_secs_f64();
    assert!((1.0..3.0).contains(&waited), "{waited}");
    assert_eq!(
        err.to_string(),
        "gave up waiting after 1s (--timeout): jobs 41 and 42 are still queued or running and \
         go on; follow them with `squeue -j 41,42`, cancel them with `scancel 41 42`, then \
         `mantra sweep collect /scratch/sweep` merges what they wrote"
    );
    // The durations `--timeout` takes, and one it refuses.
    assert_eq!(slurm::parse_timeout("45m").unwrap().as_secs(), 2700);
    assert_eq!(
        slurm::parse_timeout("1-02:00:00").unwrap().as_secs(),
        93_600
    );
    assert_eq!(
        slurm::parse_timeout("0s").unwrap_err().to_string(),
        "--timeout `0s`: expected a duration such as 90s, 45m, 2h or 1d, or HH:MM:SS or \
         D-HH:MM:SS, more than zero"
    );
    // `--timeout` needs `--wait`.
    let (code, _, err) = mantra(&["sweep", "x.yaml", "--slurm", "--timeout", "1h"]);
    assert_eq!(code, 2);
    assert!(err.contains("--wait"), "{err}");
}

/// A refused command-line value is named by its flag, before any file is read.
#[test]
fn refused_values_name_their_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let o = s(&out);
    for (args, expected) in [
        (
            vec!["demos", "synth", "--task", "SM", "--trials", "0", "-o", o],
            "error: --trials must be at least 1, got 0\n",
        ),
        (
            vec!["demos", "synth", "--task", "SM", "--stature", "5", "-o", o],
            "error: --stature 5 m is outside the synthetic participant's 1.2..2.3 m\n",
        ),
        (
            vec!["learn", "missing.csv", "--states", "0", "-o", o],
            "error: --states must be at least 1, got 0\n",
        ),
        (
            vec!["reproduce", "missing.yaml", "--samples", "1", "-o", o],
            "error: --samples: a profile needs at least 2 samples, got 1\n",
        ),
        (
            vec!["check", "a", "--against", "b", "--atol", "NaN"],
            "error: --atol must be finite and non-negative, got NaN\n",
        ),
    ] {
        let (code, _, err) = mantra(&args);
        assert_eq!(code, 1, "{args:?}");
        assert_eq!(err, expected, "{args:?}");
    }
    assert!(!out.exists());
    // Counts that clap parses: its own error, with the flag.
    for command in ["sweep", "paper"] {
        let (code, _, err) = mantra(&[command, "-j", "0"]);
        assert_eq!(code, 2, "{command}");
        assert!(
            err.starts_with("error: invalid value '0' for '--jobs <JOBS>': must be at least 1"),
            "{command}: {err}"
        );
    }
}
