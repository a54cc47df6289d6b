//! The SM scenario on the upstream Centauro description (`shared/reference/centauro`, whose
//! collisions are all `<mesh>` convex hulls), next to the shipped primitive model.

use crate::common;

use std::path::{Path, PathBuf};

use mantra::experiment::{self, RunOptions};
use mantra::scenario::Scenario;
use mantra::trace::summary::RunStatus;

fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `scenarios/sm_prescrewing.yaml` with its robot replaced by `urdf`; the real-time
/// factor of the run.
fn sm_on(urdf: &Path, work: &Path) -> f64 {
    let text = std::fs::read_to_string(repository().join("scenarios/sm_prescrewing.yaml"))
        .unwrap()
        .replace(
            "urdf: ../robots/centauro/centauro.urdf",
            &format!("urdf: {}", urdf.display()),
        );
    let file = work.join("sm.yaml");
    std::fs::write(&file, text).unwrap();
    let scenario = Scenario::load(&file).unwrap();
    let options = RunOptions {
        out: work.join("out"),
        joints: false,
        progress: false,
        cache_dir: Some(work.join("cache")),
        observers: Default::default(),
    };
    let report = experiment::run(&scenario, &options).unwrap();
    let s = &report.summary;
    assert_eq!(
        s.status,
        RunStatus::Completed,
        "{}: {:?}",
        urdf.display(),
        s.error
    );
    s.realtime_factor
}

#[test]
fn the_sm_scenario_runs_on_the_upstream_mesh_description() {
    let Some(upstream) =
        common::reference_dir("the_sm_scenario_runs_on_the_upstream_mesh_description")
    else {
        return;
    };
    // The upstream file next to the postures and the description of the shipped model; its relative mesh names
    // resolve against its folder, where `meshes` points at the upstream meshes.
    let work = tempfile::tempdir().unwrap();
    let robot = work.path().join("robot");
    std::fs::create_dir(&robot).unwrap();
    std::fs::copy(upstream.join("centauro.urdf"), robot.join("centauro.urdf")).unwrap();
    std::fs::copy(
        repository().join("robots/centauro/postures.yaml"),
        robot.join("postures.yaml"),
    )
    .unwrap();
    std::fs::copy(
        repository().join("robots/centauro/robot.yaml"),
        robot.join("robot.yaml"),
    )
    .unwrap();
    std::os::unix::fs::symlink(
        std::fs::canonicalize(upstream.join("meshes")).unwrap(),
        robot.join("meshes"),
    )
    .unwrap();
    let primitive_dir = tempfile::tempdir().unwrap();
    let primitive = sm_on(
        &repository().join("robots/centauro/centauro.urdf"),
        primitive_dir.path(),
    );
    let meshes = sm_on(&robot.join("centauro.urdf"), work.path());
    println!(
        "real-time factor of sm_prescrewing: {meshes:.2}x on the upstream mesh description, \
         {primitive:.2}x on the primitive model"
    );
    assert!(meshes > 0.0 && primitive > 0.0);
}
