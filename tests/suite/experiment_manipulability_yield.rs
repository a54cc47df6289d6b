//! The manipulability task's yield (docs/method.md 6.17) at the reach map's worst motors
//! cell before it: the right hand to (0.246, -0.777, 1.091), beside the shoulder at 0.75
//! of the arm's reach, from `straight_legs`, position first, motors mode (method.md 8.19).

use mantra::experiment::RunReport;
use serde_json::json;

use crate::common::{column_last as last, column_max as max, run_scenario as run, scenarios};

fn side_reach(yielding: bool) -> RunReport {
    let (r, _dir) = run(
        &scenarios().join("sm_prescrewing.yaml"),
        &[
            ("control.target", json!([0.246, -0.777, 1.091])),
            ("control.hierarchy", json!("position_first")),
            ("physics.actuation", json!("motors")),
            ("robot.posture", json!("straight_legs")),
            ("control.manipulability_yield.enabled", json!(yielding)),
        ],
    );
    r
}

/// 2026-12-25: with the yield the feet drift 3.0 mm and the hand ends 1.9 mm from the
/// target; without it the task's motion takes the left arm, which holds the CoM, to its
/// bound, and the robot slides: feet 99.7 mm, hand 220 mm.
#[test]
fn the_yielding_task_leaves_the_balance_its_joints() {
    let (yielding, pushing) = (side_reach(true), side_reach(false));
    let feet = (max(&yielding, "feet_drift"), max(&pushing, "feet_drift"));
    let com = (max(&yielding, "com_err"), max(&pushing, "com_err"));
    let hand = (last(&yielding, "pos_err"), last(&pushing, "pos_err"));
    eprintln!("feet {feet:?} m, CoM {com:?} m, hand {hand:?} m (yielding, pushing)");
    assert!(
        feet.0 < 0.005 && com.0 < 0.005 && hand.0 < 0.01,
        "feet {feet:?}, CoM {com:?}, hand {hand:?}"
    );
    assert!(
        feet.1 > 0.05 && hand.1 > 0.05,
        "feet {feet:?}, hand {hand:?}"
    );
    let yielded = yielding
        .summary
        .yielded_manipulability
        .expect("the task yielded");
    assert!(
        yielded.left_out > 0 && yielded.left_out <= yielded.steps,
        "{yielded:?}"
    );
    assert!(pushing.summary.yielded_manipulability.is_none());
}

/// The yield acts only while the manipulability task is the lowest level: the shipped
/// manipulability-first run is the same, row for row, with the yield on or off.
#[test]
fn manipulability_first_never_yields() {
    let runs: Vec<RunReport> = [true, false]
        .into_iter()
        .map(|yielding| {
            run(
                &scenarios().join("sm_manipulability_first.yaml"),
                &[("control.manipulability_yield.enabled", json!(yielding))],
            )
            .0
        })
        .collect();
    assert!(runs[0].summary.yielded_manipulability.is_none());
    assert_eq!(runs[0].trace, runs[1].trace);
}
