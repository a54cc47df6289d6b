//! `mantra sweep`, `sweep collect`, then `compare` and `plot` on the sweep's real runs
//! (the robot in Rapier, shortened runs), and the sweep's bad inputs.

use std::path::Path;
use std::process::Command;

fn mantra(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mantra"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn write_sweep(dir: &Path, body: &str) -> std::path::PathBuf {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sm_prescrewing.yaml");
    let path = dir.join("sweep.yaml");
    std::fs::write(&path, format!("base: {}\n{body}", base.display())).unwrap();
    path
}

#[test]
fn a_small_real_sweep_runs_shards_collect_compare_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = write_sweep(
        dir.path(),
        "set: {control.duration: 0.3}\ngrid:\n  control.switch_time: [0.1, 0.2]\n\
         variants:\n  - {control.hierarchy: switching}\n  - {control.hierarchy: position_first}\n",
    );
    let out = dir.path().join("out");
    let (code, stdout, err) = mantra(&["sweep", s(&sweep), "-j", "2", "--out", s(&out)]);
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(
        stdout.starts_with("4 runs (0 resumed, 0 failed)"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 5, "{csv}");
    assert!(
        lines[0].starts_with("index,run,status,error,control.switch_time,control.hierarchy,steps,")
    );
    assert!(
        lines[1]
            .starts_with("0,000_switch_time-0.1_hierarchy-switching,completed,,0.1,switching,31,"),
        "{}",
        lines[1]
    );
    for run in [
        "000_switch_time-0.1_hierarchy-switching",
        "003_switch_time-0.2_hierarchy-position_first",
    ] {
        for file in ["trace.csv", "summary.json", "scenario.yaml", "params.json"] {
            assert!(out.join(run).join(file).is_file(), "{run}/{file}");
        }
    }
    // Resume skips all four; the summary is the same (the resumed rows come from the
    // runs' summary.json files).
    let (code, stdout, _) = mantra(&["sweep", s(&sweep), "--out", s(&out), "--resume"]);
    assert_eq!(code, 0);
    assert!(
        stdout.starts_with("4 runs (4 resumed, 0 failed)"),
        "{stdout}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("summary.csv")).unwrap(),
        csv
    );
    // Two shards into another folder, collected: the same runs, same figures apart from
    // the wall-clock columns.
    let sharded = dir.path().join("sharded");
    for shard in ["0/2", "1/2"] {
        let (code, _, err) = mantra(&[
            "sweep",
            s(&sweep),
            "-j",
            "1",
            "--out",
            s(&sharded),
            "--shard",
            shard,
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let (code, stdout, err) = mantra(&["sweep", "collect", s(&sharded)]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.starts_with("collected 4 runs"), "{stdout}");
    let strip = |text: &str| -> Vec<Vec<String>> {
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let header = reader.headers().unwrap().clone();
        reader
            .records()
            .map(|r| {
                r.unwrap()
                    .iter()
                    .zip(header.iter())
                    .filter(|(_, h)| *h != "wall_time_s" && *h != "realtime_factor")
                    .map(|(v, _)| v.to_string())
                    .collect()
            })
            .collect()
    };
    let collected = std::fs::read_to_string(sharded.join("summary.csv")).unwrap();
    assert_eq!(strip(&collected), strip(&csv));
    // Compare accepts the sweep folder; plot draws one of its runs.
    let cmp = dir.path().join("cmp");
    let (code, stdout, err) = mantra(&["compare", s(&out), "--out", s(&cmp)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(stdout.lines().count(), 6, "{stdout}");
    assert!(cmp.join("comparison.svg").is_file());
    let png = dir.path().join("run.png");
    let run0 = out.join("000_switch_time-0.1_hierarchy-switching");
    let (code, _, err) = mantra(&["plot", s(&run0), "-o", s(&png)]);
    assert_eq!(code, 0, "{err}");
    // A run checked against itself passes.
    let (code, _, _) = mantra(&["check", s(&run0), "--against", s(&run0)]);
    assert_eq!(code, 0);
}

#[test]
fn bad_sweep_inputs_give_their_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let sweep = write_sweep(dir.path(), "grid:\n  control.gains.manipulabilty: [1, 2]\n");
    let (code, _, err) = mantra(&["sweep", s(&sweep), "--out", s(&out)]);
    assert_eq!(code, 1);
    assert!(
        err.contains("grid key `control.gains.manipulabilty`"),
        "{err}"
    );
    let sweep = write_sweep(dir.path(), "grid:\n  control.switch_time: []\n");
    let (code, _, err) = mantra(&["sweep", s(&sweep), "--out", s(&out)]);
    assert_eq!(code, 1);
    assert!(
        err.contains("empty grid: grid key `control.switch_time` has no values"),
        "{err}"
    );
    let sweep = write_sweep(dir.path(), "grid:\n  control.switch_time: [0.5]\n");
    let (code, _, err) = mantra(&["sweep", s(&sweep), "--out", s(&out), "--shard", "3/2"]);
    assert_eq!(code, 1);
    assert!(err.contains("shard `3/2`: expected I/N"), "{err}");
    assert!(!out.exists(), "nothing may run on bad input");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("summary.shard-1-of-3.csv"), "index\n").unwrap();
    let (code, _, err) = mantra(&["sweep", "collect", s(&out)]);
    assert_eq!(code, 1);
    assert!(
        err.contains("missing shard summaries: summary.shard-0-of-3.csv, summary.shard-2-of-3.csv"),
        "{err}"
    );
}
