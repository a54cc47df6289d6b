//! Helpers shared by the integration tests of `tests/suite`: running the `mantra` binary,
//! running a shipped scenario through the library, and comparing sweep summaries.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The public Centauro description in `../shared/reference/centauro` (beside the
/// repository), when it is there. When it is absent the test that asked is skipped with a
/// line on standard error saying so, unless `MANTRA_REQUIRE_REFERENCE=1`, under which the
/// test fails (a clean clone has no `../shared`, so `CI` alone does not require it).
pub fn reference_dir(test: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/centauro");
    if dir.join("centauro.urdf").is_file() {
        return Some(dir);
    }
    assert!(
        std::env::var("MANTRA_REQUIRE_REFERENCE").as_deref() != Ok("1"),
        "{test}: MANTRA_REQUIRE_REFERENCE=1 but the reference description {} is absent",
        dir.display()
    );
    eprintln!(
        "{test}: skipped, the reference description {} is absent (set \
         MANTRA_REQUIRE_REFERENCE=1 to make this a failure)",
        dir.display()
    );
    None
}

/// `mantra ARGS` run from the crate folder: exit code (-1 when killed), standard output,
/// standard error.
pub fn mantra(args: &[&str]) -> (i32, String, String) {
    mantra_with_env(args, &[])
}

/// [`mantra`] with environment variables set (for instance `PATH`).
pub fn mantra_with_env(args: &[&str], env: &[(&str, &str)]) -> (i32, String, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mantra"));
    cmd.args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
    for (key, value) in env {
        cmd.env(key, value);
    }
    let out = cmd.output().expect("the mantra binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The rows of a `summary.csv` text without its wall-clock columns (`wall_time_s`,
/// `realtime_factor`): what two sweeps of the same file must agree on, run for run.
pub fn deterministic_rows(summary_csv: &str) -> Vec<Vec<String>> {
    let mut reader = csv::Reader::from_reader(summary_csv.as_bytes());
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
}

/// The largest value of a trace column of run `r` (0 for a column of negative values).
pub fn column_max(r: &mantra::experiment::RunReport, column: &str) -> f64 {
    r.trace
        .numbers(column)
        .unwrap()
        .iter()
        .copied()
        .fold(0.0, f64::max)
}

/// The last value of a trace column of run `r`.
pub fn column_last(r: &mantra::experiment::RunReport, column: &str) -> f64 {
    *r.trace.numbers(column).unwrap().last().unwrap()
}

/// The shipped scenarios folder.
pub fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// Runs the scenario file `path` through the library with some keys changed (dotted keys, as
/// `--set` takes them), into a temporary folder with its own model cache; the run must
/// complete. The folder lives as long as the returned handle.
pub fn run_scenario(
    path: &Path,
    keys: &[(&str, serde_json::Value)],
) -> (mantra::experiment::RunReport, tempfile::TempDir) {
    run_scenario_traced(path, keys, false)
}

/// [`run_scenario`], with the joint positions in the trace (`q_<joint>` columns) when
/// `joints`.
pub fn run_scenario_traced(
    path: &Path,
    keys: &[(&str, serde_json::Value)],
    joints: bool,
) -> (mantra::experiment::RunReport, tempfile::TempDir) {
    use mantra::{experiment, scenario};
    let mut value = scenario::load_value(path).unwrap();
    for (k, v) in keys {
        scenario::set_key(&mut value, k, v.clone()).unwrap();
    }
    let s = scenario::Scenario::from_value(value, path).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let options = experiment::RunOptions {
        out: dir.path().join("run"),
        joints,
        progress: false,
        cache_dir: Some(dir.path().join("cache")),
        observers: Default::default(),
    };
    let report =
        experiment::run(&s, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        report.summary.status,
        mantra::trace::summary::RunStatus::Completed,
        "{} {keys:?}: {:?}",
        path.display(),
        report.summary.error
    );
    (report, dir)
}
