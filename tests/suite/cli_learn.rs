//! `mantra learn` and `mantra reproduce` end to end on a synthetic participant's
//! demonstrations.

use crate::common;

use common::mantra;
use mantra::learning::{Gmm, Profile};
use mantra::spd;
use nalgebra::U3;

#[test]
fn learn_then_reproduce_a_profile() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).display().to_string();
    let (demos, model, profile) = (path("sm.csv"), path("sm.yaml"), path("sm_profile.csv"));
    let (code, _, err) = mantra(&[
        "demos",
        "synth",
        "--task",
        "SM",
        "--trials",
        "4",
        "--seed",
        "3",
        "--samples-per-action",
        "8",
        "-o",
        &demos,
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = mantra(&[
        "learn",
        &demos,
        "--states",
        "4",
        "--actions",
        "Ca,Pl,Fm",
        "--iterations",
        "5",
        "-o",
        &model,
    ]);
    assert_eq!(code, 0, "{err}");
    let gmm = Gmm::<U3>::load(std::path::Path::new(&model)).unwrap();
    assert_eq!(gmm.components.len(), 4);
    assert_eq!(gmm.actions, vec!["Ca", "Pl", "Fm"]);
    assert_eq!(gmm.log_likelihood.len(), 5);
    assert_eq!((gmm.demonstrations, gmm.samples), (4, 4 * 3 * 8));
    let (code, _, err) = mantra(&["reproduce", &model, "--samples", "21", "-o", &profile]);
    assert_eq!(code, 0, "{err}");
    let p = Profile::load(std::path::Path::new(&profile)).unwrap();
    assert_eq!(p.points.len(), 21);
    assert_eq!((p.points[0].t, p.points[20].t), (0.0, 1.0));
    for point in &p.points {
        spd::check_spd(&point.mean).unwrap();
    }
    // More states than samples per demonstration: a clear error, non-zero exit.
    let (code, _, err) = mantra(&[
        "learn",
        &demos,
        "--states",
        "30",
        "--actions",
        "Ca",
        "-o",
        &path("x.yaml"),
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("30 states need at least 30 samples in every demonstration")
            && err.contains("demonstration 0 has 8 samples"),
        "{err}"
    );
    assert!(!dir.path().join("x.yaml").exists());
}
