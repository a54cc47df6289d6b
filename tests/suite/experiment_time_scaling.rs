//! The time scaling of the hand reference (docs/method.md 6.16) at the reach map's worst
//! cell before it: the right hand to (0.246, -0.835, 1.476) from `home`, to the side and up
//! at 0.95 of the arm's reach, switching at 1 s, kinematic mode (method.md 8.17).

use mantra::experiment::RunReport;
use serde_json::json;

use crate::common::{column_last as last, column_max as max, run_scenario as run, scenarios};

fn side_reach_up(scaling: bool) -> RunReport {
    let (r, _dir) = run(
        &scenarios().join("sm_prescrewing.yaml"),
        &[
            ("control.target", json!([0.246, -0.835, 1.476])),
            ("control.time_scaling.enabled", json!(scaling)),
            // The clock is measured on the controller without the yield of method.md
            // 6.17, which keeps this reach in balance on the run's own time too.
            ("control.manipulability_yield.enabled", json!(false)),
        ],
    );
    r
}

/// 2026-12-25: with the clock slowed (down to a rate of 0.11, 0.64 s behind at the end)
/// the feet drift 0.86 mm and the hand ends 8.0 mm from the target; on the run's own time a
/// one-step jump of the command (the left arm to 11.6 rad/s) slips the robot about the
/// vertical: feet 98 mm, hand 111 mm.
#[test]
fn the_slowed_reference_keeps_the_side_reach_in_balance_and_on_target() {
    let (scaled, timed) = (side_reach_up(true), side_reach_up(false));
    let feet = (max(&scaled, "feet_drift"), max(&timed, "feet_drift"));
    let hand = (last(&scaled, "pos_err"), last(&timed, "pos_err"));
    eprintln!("feet {feet:?} m, hand {hand:?} m (scaled, on time)");
    assert!(
        feet.0 < 0.005 && hand.0 < 0.01,
        "feet {feet:?}, hand {hand:?}"
    );
    assert!(
        feet.1 > 0.05 && hand.1 > 0.05,
        "feet {feet:?}, hand {hand:?}"
    );
    let slowed = scaled.summary.slowed_reference.expect("the clock slowed");
    assert!(
        slowed.first_t > 1.0,
        "{slowed:?}: the reach starts at the switch"
    );
    assert!(
        slowed.min_rate < 0.5 && slowed.final_lag > 0.1,
        "{slowed:?}"
    );
    assert!(timed.summary.slowed_reference.is_none());
}

/// A reach the arm follows within 0.7 of its velocity limits is not slowed: the shipped
/// position-first run (without the yield of method.md 6.17, under which its command comes
/// nearer the limits) is the same, row for row, with the time scaling on or off.
#[test]
fn a_reach_within_the_share_runs_on_time() {
    let runs: Vec<RunReport> = [true, false]
        .into_iter()
        .map(|scaling| {
            run(
                &scenarios().join("sm_position_first.yaml"),
                &[
                    ("control.time_scaling.enabled", json!(scaling)),
                    ("control.manipulability_yield.enabled", json!(false)),
                ],
            )
            .0
        })
        .collect();
    assert!(runs[0].summary.slowed_reference.is_none());
    assert_eq!(runs[0].trace, runs[1].trace);
}
