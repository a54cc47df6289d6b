//! `mantra sweep` as a user meets it: a sweep of real runs (the robot in Rapier, shortened
//! runs), resumed, sharded and collected, and its folder read by `compare`, `plot` and
//! `check`; the sweep's bad inputs; `--slurm` with its scripts, a stand-in `sbatch` and
//! bad options (the real cluster is `cli_sweep_slurm_cluster.rs`); collect over missing
//! shards.

use crate::common;

use common::{mantra, mantra_with_env};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn write_sweep(dir: &Path, body: &str) -> PathBuf {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sm_prescrewing.yaml");
    let path = dir.join("sweep.yaml");
    std::fs::write(&path, format!("base: {}\n{body}", base.display())).unwrap();
    path
}

/// A sweep of four real runs (two switch times x two hierarchies), run once for the tests
/// that read it: its file, its output folder, `mantra sweep`'s standard output and the
/// `summary.csv` it wrote.
struct FourRuns {
    sweep: PathBuf,
    out: PathBuf,
    stdout: String,
    summary: String,
}

/// The four runs, run on first use (with 2 worker threads) into a folder of their own under
/// cargo's temporary folder for integration tests.
fn four_real_runs() -> &'static FourRuns {
    static RUNS: OnceLock<FourRuns> = OnceLock::new();
    RUNS.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_sweep_four_real_runs");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let sweep = write_sweep(
            &dir,
            "set: {control.duration: 0.3}\ngrid:\n  control.switch_time: [0.1, 0.2]\n\
             variants:\n  - {control.hierarchy: switching}\n  - {control.hierarchy: position_first}\n",
        );
        let out = dir.join("out");
        let (code, stdout, err) = mantra(&["sweep", s(&sweep), "-j", "2", "--out", s(&out)]);
        assert_eq!(code, 0, "{stdout}{err}");
        let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
        FourRuns {
            sweep,
            out,
            stdout,
            summary,
        }
    })
}

const FIRST_RUN: &str = "000_switch_time-0.1_hierarchy-switching";

#[test]
fn a_sweep_runs_every_run_into_its_folder_and_one_summary_row_each() {
    let runs = four_real_runs();
    assert!(
        runs.stdout.starts_with("4 runs (0 resumed, 0 failed)"),
        "{}",
        runs.stdout
    );
    let lines: Vec<&str> = runs.summary.lines().collect();
    assert_eq!(lines.len(), 5, "{}", runs.summary);
    assert!(
        lines[0].starts_with("index,run,status,error,control.switch_time,control.hierarchy,steps,")
    );
    assert!(
        lines[1]
            .starts_with("0,000_switch_time-0.1_hierarchy-switching,completed,,0.1,switching,31,"),
        "{}",
        lines[1]
    );
    for run in [FIRST_RUN, "003_switch_time-0.2_hierarchy-position_first"] {
        for file in ["trace.csv", "summary.json", "scenario.yaml", "params.json"] {
            assert!(runs.out.join(run).join(file).is_file(), "{run}/{file}");
        }
    }
}

#[test]
fn resume_skips_the_completed_runs_and_writes_the_same_summary() {
    let runs = four_real_runs();
    // The resumed rows come from the runs' summary.json files.
    let (code, stdout, _) = mantra(&["sweep", s(&runs.sweep), "--out", s(&runs.out), "--resume"]);
    assert_eq!(code, 0);
    assert!(
        stdout.starts_with("4 runs (4 resumed, 0 failed)"),
        "{stdout}"
    );
    assert_eq!(
        std::fs::read_to_string(runs.out.join("summary.csv")).unwrap(),
        runs.summary
    );
}

#[test]
fn two_shards_collected_give_the_summary_of_the_whole_sweep() {
    let runs = four_real_runs();
    let dir = tempfile::tempdir().unwrap();
    let sharded = dir.path().join("sharded");
    for shard in ["0/2", "1/2"] {
        let (code, _, err) = mantra(&[
            "sweep",
            s(&runs.sweep),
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
    // The same runs, the same figures apart from the wall-clock columns.
    let collected = std::fs::read_to_string(sharded.join("summary.csv")).unwrap();
    assert_eq!(
        common::deterministic_rows(&collected),
        common::deterministic_rows(&runs.summary)
    );
}

#[test]
fn compare_takes_a_sweep_folder_as_its_runs() {
    let runs = four_real_runs();
    let dir = tempfile::tempdir().unwrap();
    let cmp = dir.path().join("cmp");
    let (code, stdout, err) = mantra(&["compare", s(&runs.out), "--out", s(&cmp)]);
    assert_eq!(code, 0, "{err}");
    // The table (a header and one line per run), then the line naming the files written.
    assert_eq!(stdout.lines().count(), 6, "{stdout}");
    assert!(cmp.join("comparison.svg").is_file());
}

#[test]
fn plot_draws_a_run_of_a_sweep() {
    let runs = four_real_runs();
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("run.png");
    let (code, _, err) = mantra(&["plot", s(&runs.out.join(FIRST_RUN)), "-o", s(&png)]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
}

#[test]
fn a_run_of_a_sweep_checked_against_itself_passes() {
    let run = four_real_runs().out.join(FIRST_RUN);
    let (code, _, err) = mantra(&["check", s(&run), "--against", s(&run)]);
    assert_eq!(code, 0, "{err}");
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
    assert!(err.contains("--shard `3/2`: expected I/N"), "{err}");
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

/// `mantra` with `PATH` set to `path`.
fn mantra_with_path(args: &[&str], path: &str) -> (i32, String, String) {
    mantra_with_env(args, &[("PATH", path)])
}

fn four_runs(dir: &Path) -> PathBuf {
    write_sweep(
        dir,
        "set: {control.duration: 0.2}\ngrid:\n  control.switch_time: [0.05, 0.1]\n\
         variants:\n  - {control.hierarchy: switching}\n  - {control.hierarchy: position_first}\n",
    )
}

#[test]
fn slurm_dry_run_writes_the_array_and_collect_scripts_without_sbatch() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = four_runs(dir.path());
    let out = dir.path().join("out");
    let empty = dir.path().join("no-slurm");
    std::fs::create_dir_all(&empty).unwrap();
    let (code, stdout, err) = mantra_with_path(
        &[
            "sweep",
            s(&sweep),
            "--slurm",
            "--shards",
            "3",
            "--partition",
            "short",
            "--time",
            "1-00:00:00",
            "--cpus-per-task",
            "2",
            "--out",
            s(&out),
            "--dry-run",
        ],
        s(&empty),
    );
    assert_eq!(code, 0, "{stdout}{err}");
    let slurm = out.join("slurm");
    let array = std::fs::read_to_string(slurm.join("array.sbatch")).unwrap();
    let mantra = std::fs::canonicalize(env!("CARGO_BIN_EXE_mantra")).unwrap();
    for line in [
        "#SBATCH --array=0-2\n".to_string(),
        "#SBATCH --cpus-per-task=2\n".into(),
        "#SBATCH --partition=short\n".into(),
        "#SBATCH --time=1-00:00:00\n".into(),
        format!("#SBATCH --output={}/array-%A_%a.log\n", slurm.display()),
        format!(
            "exec {} sweep {} \\\n    --shard \"$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\" \\\n    \
             --out {} --resume -j 2\n",
            mantra.display(),
            sweep.display(),
            out.display()
        ),
    ] {
        assert!(array.contains(&line), "no `{line}` in:\n{array}");
    }
    let collect = std::fs::read_to_string(slurm.join("collect.sbatch")).unwrap();
    assert!(collect.ends_with(&format!(
        "exec {} sweep collect {}\n",
        mantra.display(),
        out.display()
    )));
    assert!(collect.contains(&format!(
        "#SBATCH --output={}/collect-%j.log\n",
        slurm.display()
    )));
    assert!(stdout.contains(&format!(
        "  sbatch --parsable {}/array.sbatch\n  sbatch --parsable \
         --dependency=afterany:<array job id> {}/collect.sbatch\n",
        slurm.display(),
        slurm.display()
    )));
    // The runs are listed for collect; nothing ran.
    assert!(out.join("runs.json").is_file());
    let folders = std::fs::read_dir(&out).unwrap().count();
    assert_eq!(folders, 2, "only runs.json and slurm/");
}

#[test]
fn slurm_submits_the_collect_job_after_the_array_with_a_stand_in_sbatch() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = four_runs(dir.path());
    let out = dir.path().join("out");
    // A previous submission's summaries: removed before submitting (runs stay).
    std::fs::create_dir_all(out.join("000_kept")).unwrap();
    std::fs::write(out.join("summary.csv"), "old").unwrap();
    std::fs::write(out.join("summary.shard-0-of-3.csv"), "old").unwrap();
    let bin = dir.path().join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let calls = dir.path().join("calls.txt");
    let sbatch = bin.join("sbatch");
    std::fs::write(
        &sbatch,
        format!(
            "#!/bin/sh\necho \"$@\" >> {calls}\nn=$(wc -l < {calls})\necho \"$((4710 + n));lab\"\n",
            calls = calls.display()
        ),
    )
    .unwrap();
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&sbatch, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let path = format!("{}:/usr/bin:/bin", bin.display());
    let (code, stdout, err) = mantra_with_path(
        &[
            "sweep",
            s(&sweep),
            "--slurm",
            "--shards",
            "2",
            "--out",
            s(&out),
        ],
        &path,
    );
    assert_eq!(code, 0, "{stdout}{err}");
    let slurm = out.join("slurm");
    assert_eq!(
        std::fs::read_to_string(&calls).unwrap(),
        format!(
            "--parsable {0}/array.sbatch\n--parsable --dependency=afterany:4711 {0}/collect.sbatch\n",
            slurm.display()
        )
    );
    assert!(
        stdout.contains("submitted array job 4711 (2 tasks) and collect job 4712 (afterany:4711)"),
        "{stdout}"
    );
    assert_eq!(
        std::fs::read_to_string(slurm.join("jobs.txt")).unwrap(),
        "array 4711\ncollect 4712\n"
    );
    assert!(!out.join("summary.csv").exists() && !out.join("summary.shard-0-of-3.csv").exists());
    assert!(out.join("000_kept").is_dir());
    // An sbatch that refuses: its message is passed on.
    std::fs::write(
        &sbatch,
        "#!/bin/sh\necho 'sbatch: error: invalid partition' >&2\nexit 1\n",
    )
    .unwrap();
    let (code, _, err) =
        mantra_with_path(&["sweep", s(&sweep), "--slurm", "--out", s(&out)], &path);
    assert_eq!(code, 1);
    assert!(
        err.contains("failed (exit status: 1): sbatch: error: invalid partition"),
        "{err}"
    );
}

#[test]
fn bad_slurm_and_shard_inputs_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = four_runs(dir.path());
    let out = dir.path().join("out");
    let empty = dir.path().join("no-slurm");
    std::fs::create_dir_all(&empty).unwrap();
    let run = |args: &[&str]| {
        let mut all = vec!["sweep", s(&sweep), "--out", s(&out)];
        all.extend_from_slice(args);
        mantra_with_path(&all, s(&empty))
    };
    let (code, _, err) = run(&["--slurm"]);
    assert_eq!(code, 1);
    assert!(
        err.contains(&format!(
            "`sbatch` is not on the PATH ({}): --slurm submits through Slurm's client commands",
            empty.display()
        )),
        "{err}"
    );
    assert!(!out.exists(), "nothing is written when sbatch is missing");
    let (code, _, err) = run(&["--slurm", "--dry-run", "--time", "90"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("--time `90`: expected HH:MM:SS or D-HH:MM:SS"),
        "{err}"
    );
    let (code, _, err) = run(&["--slurm", "--dry-run", "--shards", "5"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("--shards 5: expected 1 to 4 for a sweep of 4 runs"),
        "{err}"
    );
    let (code, _, err) = run(&["--slurm", "--shard", "0/2"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("the argument '--slurm' cannot be used with '--shard <SHARD>'"),
        "{err}"
    );
    let (code, _, err) = run(&["--dry-run"]);
    assert_eq!(code, 2);
    assert!(err.contains("--slurm"), "{err}");
    let (code, _, err) = run(&["--slurm", "--dry-run", "--wait"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot be used with"), "{err}");
    for shard in ["1-2", "a/2", "2", "0/0", "2/2"] {
        let (code, _, err) = run(&["--shard", shard]);
        assert_eq!(code, 1);
        assert!(
            err.contains(&format!(
                "--shard `{shard}`: expected I/N with 0 <= I < N (for example 0/4)"
            )),
            "{err}"
        );
    }
    assert!(!out.exists(), "nothing may run on bad input");
}

#[test]
fn collect_over_missing_shards_names_them_and_their_runs_and_reports_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = four_runs(dir.path());
    let out = dir.path().join("out");
    let (code, stdout, err) = mantra(&[
        "sweep",
        s(&sweep),
        "-j",
        "2",
        "--out",
        s(&out),
        "--shard",
        "1/3",
    ]);
    assert_eq!(code, 0, "{stdout}{err}");
    assert!(
        stdout.starts_with("1 runs (0 resumed, 0 failed)"),
        "{stdout}"
    );
    let (code, stdout, err) = mantra(&["sweep", "collect", s(&out)]);
    assert_eq!(code, 1);
    assert!(stdout.starts_with("collected 4 runs"), "{stdout}");
    assert!(
        err.contains(
            "missing shard summaries: summary.shard-0-of-3.csv, summary.shard-2-of-3.csv; \
             runs without a summary (marked failed in summary.csv): \
             000_switch_time-0.05_hierarchy-switching, 002_switch_time-0.1_hierarchy-switching, \
             003_switch_time-0.1_hierarchy-position_first"
        ),
        "{err}"
    );
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let status: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(status, ["failed", "completed", "failed", "failed"], "{csv}");
}
