//! The oscillation guard (docs/method.md 6.14) and the error clamp (6.15) on a reach at the
//! edge of the workspace: the side target (0.3, -0.8, 1.1) from `home`, position first,
//! kinematic mode, where the manipulability task's command alternates from step to step
//! without either.

use mantra::experiment::RunReport;
use serde_json::json;

use crate::common::{column_max as max, run_scenario as run, scenarios};

/// The side reach with the guard on or off and the error clamp at `clamp` (100: off, the
/// distance never comes near it).
fn side_reach(guard: bool, clamp: f64) -> RunReport {
    let (r, _dir) = run(
        &scenarios().join("sm_position_first.yaml"),
        &[
            ("control.target", json!([0.3, -0.8, 1.1])),
            ("control.oscillation_guard.enabled", json!(guard)),
            ("control.manipulability_error_clamp", json!(clamp)),
            // The guard and the clamp are measured on the controller without the yield of
            // method.md 6.17, which keeps this reach within 3 mm on its own.
            ("control.manipulability_yield.enabled", json!(false)),
        ],
    );
    r
}

#[test]
fn the_guard_keeps_the_feet_where_the_oscillating_task_moved_them_by_centimetres() {
    let (with, without) = (side_reach(true, 100.0), side_reach(false, 100.0));
    let (feet_with, feet_without) = (max(&with, "feet_drift"), max(&without, "feet_drift"));
    eprintln!("feet: guard {feet_with:.4} m, no guard {feet_without:.4} m");
    // 2026-12-24: 3.4 mm with the guard, 115 mm without (both without the error clamp).
    assert!(feet_with < 0.005, "with the guard: feet {feet_with} m");
    assert!(
        feet_without > 0.05,
        "without the guard: feet {feet_without} m"
    );
    let raised = with.summary.raised_damping.expect("the guard acted");
    assert!(raised.steps > 0 && raised.full_steps > 0, "{raised:?}");
    // The guard acts only once the reach has begun to oscillate (from 1.5 s on).
    assert!(raised.first_t > 1.0, "{raised:?}");
    assert!(without.summary.raised_damping.is_none());
}

/// The error clamp alone (guard off) stops the same oscillation before it starts: the
/// side target's distance reaches 3.6, twice the clamp's 1.8 (2026-12-24: feet 5.5 mm and
/// hand 24.6 mm with the clamp, 115 mm and 387 mm without).
#[test]
fn the_error_clamp_keeps_the_side_reach_from_oscillating() {
    let (clamped, free) = (side_reach(false, 1.8), side_reach(false, 100.0));
    let feet = (max(&clamped, "feet_drift"), max(&free, "feet_drift"));
    let end = |r: &RunReport| *r.trace.numbers("pos_err").unwrap().last().unwrap();
    let hand = (end(&clamped), end(&free));
    eprintln!("feet {feet:?} m, hand {hand:?} m (clamped, free)");
    assert!(feet.0 < 0.01 && feet.1 > 0.05, "feet {feet:?}");
    assert!(hand.0 < 0.05 && hand.1 > 0.2, "hand {hand:?}");
}

#[test]
fn the_guard_leaves_the_shipped_sm_run_as_it_is() {
    let runs: Vec<RunReport> = [true, false]
        .into_iter()
        .map(|guard| {
            run(
                &scenarios().join("sm_prescrewing.yaml"),
                &[("control.oscillation_guard.enabled", json!(guard))],
            )
            .0
        })
        .collect();
    assert!(runs[0].summary.raised_damping.is_none());
    for column in ["manip_dist", "pos_err", "feet_drift"] {
        assert_eq!(
            runs[0].trace.numbers(column).unwrap(),
            runs[1].trace.numbers(column).unwrap(),
            "{column}"
        );
    }
}
