//! Golden checks of the shipped scenarios: every `tests/golden/NAME/golden.yaml` names a
//! shipped scenario and the keys set for a short run; the run must match the stored
//! `trace.csv` within the stored tolerances, and a run with a perturbed gain must not.
//! Set `MANTRA_UPDATE_GOLDEN=1` to rewrite the stored traces deliberately.

use std::path::{Path, PathBuf};

use mantra::experiment::{self, RunOptions};
use mantra::scenario::{self, Scenario};
use mantra::trace::golden::{GoldenSettings, check_traces};
use mantra::trace::{Summary, Trace};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn golden_dirs() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root().join("tests/golden"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("golden.yaml").is_file())
        .collect();
    dirs.sort();
    dirs
}

/// Runs the golden settings, with extra keys set, into `out`.
fn run(
    settings: &GoldenSettings,
    extra: &[(&str, serde_json::Value)],
    out: &Path,
) -> (Trace, Summary) {
    let path = root().join(&settings.scenario);
    let mut value = scenario::load_value(&path).unwrap();
    for (key, v) in &settings.set {
        scenario::set_key(&mut value, key, v.clone()).unwrap();
    }
    for (key, v) in extra {
        scenario::set_key(&mut value, key, v.clone()).unwrap();
    }
    let s = Scenario::from_value(value, &path).unwrap();
    let options = RunOptions {
        out: out.to_path_buf(),
        joints: false,
        progress: false,
        cache_dir: Some(out.join(".cache")),
        observers: Default::default(),
    };
    let report = experiment::run(&s, &options).unwrap();
    (report.trace, report.summary)
}

#[test]
fn every_shipped_scenario_matches_its_golden_trace_and_a_perturbed_gain_does_not() {
    let dirs = golden_dirs();
    assert!(!dirs.is_empty(), "no golden directories under tests/golden");
    let update = std::env::var_os("MANTRA_UPDATE_GOLDEN").is_some();
    let tmp = tempfile::tempdir().unwrap();
    for dir in &dirs {
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let settings = GoldenSettings::read(dir).unwrap();
        assert_eq!(
            settings.scenario,
            PathBuf::from(format!("scenarios/{name}.yaml")),
            "tests/golden/{name} must be the golden of scenarios/{name}.yaml"
        );
        let (trace, summary) = run(&settings, &[], &tmp.path().join(&name));
        if update {
            trace.write_csv(&dir.join("trace.csv")).unwrap();
            summary.write(&dir.join("summary.json")).unwrap();
            eprintln!("updated tests/golden/{name}");
            continue;
        }
        let golden = Trace::read_csv(&dir.join("trace.csv")).unwrap();
        let report = check_traces(&trace, &golden, settings.tolerance).unwrap();
        assert!(report.passed(), "tests/golden/{name}: {report}");
    }
    if update {
        return;
    }
    // A 10 % change of the manipulability gain must show in the SM switching scenario.
    let dir = &root().join("tests/golden/sm_prescrewing");
    let settings = GoldenSettings::read(dir).unwrap();
    let path = root().join(&settings.scenario);
    let mut value = scenario::load_value(&path).unwrap();
    for (key, v) in &settings.set {
        scenario::set_key(&mut value, key, v.clone()).unwrap();
    }
    let gain = Scenario::from_value(value, &path)
        .unwrap()
        .control
        .gains
        .manipulability;
    let (perturbed, _) = run(
        &settings,
        &[(
            "control.gains.manipulability",
            serde_json::json!(gain * 1.1),
        )],
        &tmp.path().join("perturbed"),
    );
    let golden = Trace::read_csv(&dir.join("trace.csv")).unwrap();
    let report = check_traces(&perturbed, &golden, settings.tolerance).unwrap();
    assert!(
        !report.passed(),
        "a 10 % gain change passed the golden check"
    );
    assert!(
        report.deviations.iter().any(|d| d.column == "manip_dist"),
        "{report}"
    );
}
