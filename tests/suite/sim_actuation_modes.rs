//! The two actuation modes against each other on the shipped transfer tasks, and a reach at
//! the edge of the workspace from a straight-legged stance: the kinematic mode (joints follow
//! the command exactly, the base gets the reaction of their motion) and the motors mode
//! (Rapier's joint motors, every joint dynamic) must tell the same story about balance.

use std::path::Path;

use mantra::experiment::RunReport;
use mantra::scenario::PhysicsConfig;
use serde_json::json;

use crate::common;

use common::{column_last as last, column_max as max, run_scenario as run, scenarios};

/// Both modes complete (motors mode with the multibody split `split`); their largest feet
/// drift and CoM error agree within a factor 3 or within 3 mm, whichever is looser; the
/// hand ends within `pos_tolerance` in both. Returns the motors run.
fn modes_agree(file: &str, pos_tolerance: f64, split: &str) -> RunReport {
    let path = scenarios().join(file);
    let (kinematic, _k) = run(&path, &[("physics.actuation", json!("kinematic"))]);
    let (motors, _m) = run(
        &path,
        &[
            ("physics.actuation", json!("motors")),
            ("physics.multibody_split", json!(split)),
        ],
    );
    for column in ["feet_drift", "com_err"] {
        let (a, b) = (max(&kinematic, column), max(&motors, column));
        eprintln!(
            "{file} max {column}: kinematic {:.2} mm, motors ({split}) {:.2} mm",
            a * 1e3,
            b * 1e3
        );
        let ratio = a.max(b) / a.min(b).max(1e-12);
        assert!(
            ratio <= 3.0 || (a - b).abs() <= 3e-3,
            "{file}: max {column} kinematic {a} m, motors ({split}) {b} m"
        );
    }
    for (mode, r) in [("kinematic", &kinematic), ("motors", &motors)] {
        let e = if file.starts_with("c5") {
            max(r, "pos_err")
        } else {
            last(r, "pos_err")
        };
        eprintln!("{file} {mode}: pos_err {:.2} mm", e * 1e3);
        assert!(e < pos_tolerance, "{file} {mode} ({split}): pos_err {e} m");
    }
    motors
}

#[test]
fn sm_kinematic_and_motors_agree() {
    // SM: the right hand reaches its target within 2 cm at the end.
    let motors = modes_agree("sm_prescrewing.yaml", 0.02, "whole");
    assert_eq!(motors.summary.joint_gap, None);
}

#[test]
fn c5_kinematic_and_motors_agree() {
    // C5: both hands stay within 1 cm of where they gripped the load, all along.
    modes_agree("c5_carrying.yaml", 0.01, "whole");
}

/// SM with the legs as multibodies of their own (`physics.multibody_split: legs`) keeps the
/// bounds of the whole robot (2026-12-25: feet 1.17 mm, CoM 2.61 mm, hand 3.1 mm, against
/// 0.46 / 0.47 / 2.0 mm in kinematic mode), the hips' gap below 0.1 mm (0.054 mm).
#[test]
fn sm_kinematic_and_split_motors_agree() {
    let motors = modes_agree("sm_prescrewing.yaml", 0.02, "legs");
    let gap = motors
        .summary
        .joint_gap
        .expect("the split robot has cut joints");
    eprintln!(
        "hip gap: max {:.4} mm, mean {:.4} mm",
        gap.max_m * 1e3,
        gap.mean_m * 1e3
    );
    assert!(gap.max_m < 1e-4, "hip gap {gap:?}");
}

/// C5 with the legs split completes with the hips' gap below 0.1 mm, but its CoM error
/// leaves the bound of [`modes_agree`]: the split legs sag in the first 0.1 s, the load's
/// and the trunk's weight reaching the legs' motors through the impulse joints (2026-12-25: CoM 3.38 mm at 0.1 s against 0.12 mm in
/// kinematic mode and 0.40 mm whole; feet 0.98 mm; hands up to 9.6 mm from their grip,
/// 2.5 mm whole; gap 0.060 mm; method.md 8.2). The bounds here are those figures' with a
/// margin.
#[test]
fn c5_with_split_motors_completes_with_a_larger_com_error() {
    let (motors, _m) = run(
        &scenarios().join("c5_carrying.yaml"),
        &[
            ("physics.actuation", json!("motors")),
            ("physics.multibody_split", json!("legs")),
        ],
    );
    let (com, feet, hand) = (
        max(&motors, "com_err"),
        max(&motors, "feet_drift"),
        max(&motors, "pos_err"),
    );
    let gap = motors
        .summary
        .joint_gap
        .expect("the split robot has cut joints");
    eprintln!(
        "c5 legs: CoM {:.2} mm, feet {:.2} mm, hands {:.2} mm, hip gap {:.4} mm",
        com * 1e3,
        feet * 1e3,
        hand * 1e3,
        gap.max_m * 1e3
    );
    assert!(com < 5e-3, "CoM {com} m");
    assert!(feet < 2e-3, "feet {feet} m");
    assert!(hand < 0.012, "hands {hand} m");
    assert!(gap.max_m < 1e-4, "hip gap {gap:?}");
}

/// The straight-legged reach in the actuation mode `actuation`: from the posture
/// `straight_legs`, the right hand to (1.0, -0.05, 1.15) under position first with a constant
/// desired ellipsoid.
fn straight_legged_reach(actuation: &str) -> (RunReport, tempfile::TempDir) {
    run(
        &scenarios().join("sm_position_first.yaml"),
        &[
            ("physics.actuation", json!(actuation)),
            ("robot.posture", json!("straight_legs")),
            ("control.target", json!([1.0, -0.05, 1.15])),
            (
                "desired",
                json!({"constant": [[0.3, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.2]]}),
            ),
        ],
    )
}

/// From the straight-legged stance (moved into the knee ranges of robot.yaml first, knees at
/// 1.02 rad), the right hand to (1.0, -0.05, 1.15) under position first with a constant
/// desired ellipsoid: a lowest-priority task must not move the feet (4.0 mm, 2026-12-22).
/// Before the base received the reaction of the joint motion, the feet drifted 21-38 mm on
/// this reach in kinematic mode.
#[test]
fn straight_legged_reach_keeps_the_feet() {
    let (r, _dir) = straight_legged_reach("kinematic");
    let feet = max(&r, "feet_drift");
    let com = max(&r, "com_err");
    eprintln!(
        "reach: feet {:.2} mm, CoM {:.2} mm, pos_err {:.2} mm",
        feet * 1e3,
        com * 1e3,
        last(&r, "pos_err") * 1e3
    );
    assert!(feet < 0.01, "feet drift {feet} m");
    assert!(last(&r, "pos_err") < 0.02);
    // What the balance task misses here is its own (damping of the legs' weak directions),
    // not the lower levels': they cause 1.1 % of its residual (2026-12-22; 0.4 % before the
    // knee ranges of robot.yaml moved the start posture out of straight).
    let top = r.summary.top_level.expect("the run measures its top level");
    eprintln!("top level: {top:?}");
    assert!(top.from_lower_share < 0.05, "{top:?}");
    assert!(top.alone_mean > 0.5 * top.mean, "{top:?}");
}

/// The straight-legged reach in motors mode with `overrides`, for five targets 1e-7 m
/// apart: each keeps the feet within 1 cm and ends the hand within 2 cm, and they agree
/// within 5 mm in both, so the outcome is not chaotic.
fn straight_legged_motors_reach_holds(overrides: &[(&str, serde_json::Value)]) {
    let mut feet = Vec::new();
    let mut hand = Vec::new();
    for k in -2..=2 {
        let mut set = vec![
            ("physics.actuation", json!("motors")),
            ("robot.posture", json!("straight_legs")),
            (
                "control.target",
                json!([1.0 + k as f64 * 1e-7, -0.05, 1.15]),
            ),
            (
                "desired",
                json!({"constant": [[0.3, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.2]]}),
            ),
        ];
        set.extend(overrides.iter().cloned());
        let (r, _dir) = run(&scenarios().join("sm_position_first.yaml"), &set);
        feet.push(max(&r, "feet_drift"));
        hand.push(last(&r, "pos_err"));
    }
    eprintln!("feet {feet:?} m, hand {hand:?} m");
    let spread = |v: &[f64]| {
        v.iter().copied().fold(f64::MIN, f64::max) - v.iter().copied().fold(f64::MAX, f64::min)
    };
    assert!(feet.iter().all(|&f| f < 0.01), "feet {feet:?}");
    assert!(hand.iter().all(|&h| h < 0.02), "hand {hand:?}");
    assert!(
        spread(&feet) < 0.005 && spread(&hand) < 0.005,
        "feet {feet:?}, hand {hand:?}"
    );
}

/// The straight-legged reach in motors mode with the default gains (`K_com = K_f = 5`;
/// measured 2026-12-25: feet 2.5-2.8 mm, CoM 3.4-3.7 mm, hand 4.1-4.9 mm; with the
/// reference's time scaling of method.md 6.16, feet 2.4-2.8 mm, hand 3.5-4.1 mm; with the
/// yield of 6.17 and the wheel-heading hold of 6.18, feet 0.87-1.13 mm, hand 0.70-2.19
/// mm). With the
/// balance gains at 10, the defaults before, the feet drifted 16-33 mm, the hand ended
/// 25-70 mm short and the outcome was chaotic (method.md 8.16). A joint motor's overshoot of a limit
/// is a saturation, not a run failure (this reach once aborted with `joint j_arm1_4 beyond
/// its limit`).
#[test]
fn the_straight_legged_reach_holds_in_motors_mode() {
    straight_legged_motors_reach_holds(&[]);
}

/// The same reach with the balance gains at 10 (the defaults before 2026-12-25), the
/// manipulability task damped below 0.1 (`control.task_damping.manipulability`), without
/// the error clamp, on the run's own time, without the yield of 6.17 (with it the hand
/// ends 6.7-11.7 mm short, 5.1 mm apart) and without the wheel-heading hold of 6.18 (with
/// it the feet drift 7.0-15.8 mm), the controller this variant was measured
/// with (2026-12-24: feet 3.3-5.3 mm, hand 5.6-9.3 mm). With the damping and the clamp of
/// 6.15 together the hand ends 4.5-19.5 mm short, 15 mm apart (method.md 8.15); with the
/// reference's time scaling of 6.16 one of the five drifts 16 mm and ends 43 mm short
/// (2026-12-25): these old gains leave the motors-mode stance without margin (8.16).
#[test]
fn a_damped_manipulability_task_keeps_the_motors_reach_in_balance() {
    straight_legged_motors_reach_holds(&[
        ("control.gains.com", json!(10.0)),
        ("control.gains.feet", json!(10.0)),
        ("control.task_damping.manipulability", json!(0.1)),
        ("control.manipulability_error_clamp", json!(100.0)),
        ("control.time_scaling.enabled", json!(false)),
        ("control.manipulability_yield.enabled", json!(false)),
        ("control.hold_wheel_heading", json!(false)),
    ]);
}

/// Members of each ensemble in the convergence study.
const MEMBERS: usize = 5;

/// The SM run's trace at one physics step, over an ensemble whose members differ only by a
/// target displaced by `k * 1e-7` m along x (`k` = -2..=2; `k` = 0 is the shipped run): a
/// displacement at the resolution of an `f32` position near 1 m, far below any figure the
/// trace reports, so the members' differences are the run's own sensitivity to rounding
/// (the same size of difference as two solvers rounding differently would cause).
struct Ensemble {
    step: f64,
    members: Vec<RunReport>,
}

impl Ensemble {
    /// Runs the members on two threads (the study's cost is the members' physics).
    fn run(path: &Path, step: f64) -> Ensemble {
        let member = |k: usize| {
            let dx = (k as f64 - (MEMBERS / 2) as f64) * 1e-7;
            run(
                path,
                &[
                    ("physics.step", json!(step)),
                    ("control.target", json!([0.75 + dx, -0.25, 1.15])),
                ],
            )
            .0
        };
        let members = std::thread::scope(|scope| {
            let odd = scope.spawn(|| (1..MEMBERS).step_by(2).map(member).collect::<Vec<_>>());
            let even: Vec<RunReport> = (0..MEMBERS).step_by(2).map(member).collect();
            let odd = odd.join().unwrap();
            let mut all: Vec<Option<RunReport>> = (0..MEMBERS).map(|_| None).collect();
            for (k, r) in (0..MEMBERS).step_by(2).zip(even) {
                all[k] = Some(r);
            }
            for (k, r) in (1..MEMBERS).step_by(2).zip(odd) {
                all[k] = Some(r);
            }
            all.into_iter().map(Option::unwrap).collect()
        });
        Ensemble { step, members }
    }

    /// Row `k` of every member: the value of the quantity `f` (a point in R^d).
    fn row(&self, f: &Quantity, k: usize) -> Vec<Vec<f64>> {
        self.members.iter().map(|r| f(r, k)).collect()
    }
}

/// A quantity of the trace at row `k`, as a point in R^d.
type Quantity = dyn Fn(&RunReport, usize) -> Vec<f64>;

/// Mean of points.
fn mean(points: &[Vec<f64>]) -> Vec<f64> {
    let n = points.len() as f64;
    (0..points[0].len())
        .map(|i| points.iter().map(|p| p[i]).sum::<f64>() / n)
        .collect()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Spread of points: sqrt(sum |p - mean|^2 / (n - 1)), the sample standard deviation for
/// a scalar.
fn spread(points: &[Vec<f64>]) -> f64 {
    let m = mean(points);
    let n = points.len() as f64;
    (points.iter().map(|p| distance(p, &m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

/// One quantity of the convergence study: an ensemble against a reference ensemble.
#[derive(Debug)]
struct Convergence {
    /// Largest distance over the run between the two ensembles' means (relative to the
    /// reference mean for a relative quantity).
    distance: f64,
    /// Largest spread of the ensemble over the run (same units).
    spread: f64,
    /// Largest excess over the run of the means' distance above `bound + 3 se`, se the
    /// standard error of a difference of two means at that row; <= 0 passes.
    excess: f64,
}

fn convergence(
    ensemble: &Ensemble,
    reference: &Ensemble,
    f: &Quantity,
    relative: bool,
    bound: f64,
) -> Convergence {
    let mut c = Convergence {
        distance: 0.0,
        spread: 0.0,
        excess: f64::NEG_INFINITY,
    };
    for k in 0..reference.members[0].trace.len() {
        let (a, b) = (ensemble.row(f, k), reference.row(f, k));
        let scale = if relative { mean(&b)[0].abs() } else { 1.0 };
        let d = distance(&mean(&a), &mean(&b)) / scale;
        let (sa, sb) = (spread(&a) / scale, spread(&b) / scale);
        let standard_error = ((sa * sa + sb * sb) / MEMBERS as f64).sqrt();
        c.distance = c.distance.max(d);
        c.spread = c.spread.max(sa);
        c.excess = c.excess.max(d - bound - 3.0 * standard_error);
    }
    c
}

/// The physics step by convergence, judged on ensembles rather than single trajectories.
///
/// Why ensembles: a run that is sensitive to rounding cannot be judged by one pair of runs,
/// since two single runs at different steps would differ by that sensitivity as much as by
/// the step's discretisation error. So each step runs an ensemble of `MEMBERS` runs whose
/// targets differ by rounding-level displacements (`Ensemble`); the discretisation error is
/// the distance between the ensembles' means, and the noise in that distance is the standard
/// error of a difference of two means, se = sqrt((s_h^2 + s_ref^2) / MEMBERS), s the
/// ensembles' spreads at that row. The SM run was that sensitive while the controller's null
/// level sat at 1e-12 of a Gram matrix's trace, where a near-redundant direction of the
/// balance task crossed it (`control::pinv::NULL_RELATIVE`): members spread by up to 3.7 mm
/// in base position and the 1 ms ensemble lay 21 mm from the 0.5 ms one. At the shipped
/// 1e-10 the members agree to rounding and the study converges in order.
///
/// The judgement, at every row: distance of the means <= bound + 3 se, against the 0.5 ms
/// ensemble: 1 mm for the hand error, feet drift, CoM error and base position, 2 % for
/// manip_dist; C5 must pass at the default too. 5 and 10 ms are printed: 5 ms passes this
/// judgement but misses the slip that 0.5-2 ms show for a one-step command jump
/// (`experiment_time_scaling.rs`, method.md 8.2), so the default stays 2 ms. The default step's ensemble must itself be rounding-insensitive in hand, feet,
/// CoM and base (spread below a tenth of the bound), so that for them the judgement is the
/// bound itself. The figures of every step are printed for the table of docs/measurements.md.
#[test]
#[ignore = "study"]
fn the_default_physics_step_is_converged() {
    let path = scenarios().join("sm_prescrewing.yaml");
    let ensembles: Vec<Ensemble> = [0.0005, 0.001, 0.002, 0.005, 0.01]
        .into_iter()
        .map(|h| Ensemble::run(&path, h))
        .collect();
    let (finest, fine, default) = (&ensembles[0], &ensembles[1], &ensembles[2]);
    assert_eq!(default.step, PhysicsConfig::default().step);
    let scalar =
        |c: &'static str| move |r: &RunReport, k: usize| vec![r.trace.numbers(c).unwrap()[k]];
    let base = |r: &RunReport, k: usize| {
        ["base_x", "base_y", "base_z"]
            .iter()
            .map(|c| r.trace.numbers(c).unwrap()[k])
            .collect()
    };
    let (hand, feet, com, manip) = (
        scalar("pos_err"),
        scalar("feet_drift"),
        scalar("com_err"),
        scalar("manip_dist"),
    );
    // (name, quantity, relative, bound, rounding-insensitive at the default step)
    let quantities: [(&str, &Quantity, bool, f64, bool); 5] = [
        ("hand error", &hand, false, 1e-3, true),
        ("feet drift", &feet, false, 1e-3, true),
        ("CoM error", &com, false, 1e-3, true),
        ("manip_dist", &manip, true, 0.02, false),
        ("base position", &base, false, 1e-3, true),
    ];
    let mut failures = Vec::new();
    eprintln!(
        "| step | per quantity: largest mean distance ± spread against 0.5 ms, then against \
         1 ms (finer steps only; mm, manip_dist in %) |"
    );
    for e in &ensembles {
        let mut line = format!("| {} ms |", e.step * 1e3);
        for (name, f, relative, bound, insensitive) in &quantities {
            let unit = if *relative { 100.0 } else { 1e3 };
            for r in [finest, fine] {
                if r.step < e.step || std::ptr::eq(r, e) {
                    let c = convergence(e, r, *f, *relative, *bound);
                    line += &format!(" {:.2} ± {:.2} |", c.distance * unit, c.spread * unit);
                }
            }
            if std::ptr::eq(e, default) {
                let c = convergence(e, finest, *f, *relative, *bound);
                if c.excess > 0.0 {
                    failures.push(format!("2 ms, {name} against 0.5 ms: {c:?}"));
                }
                if *insensitive && c.spread >= 0.1 * bound {
                    failures.push(format!(
                        "2 ms, {name}: spread {} (bound {bound}), not rounding-insensitive",
                        c.spread
                    ));
                }
            }
        }
        eprintln!("{line}");
    }
    failures.extend(c5_converges_at_the_default_step());
    assert!(failures.is_empty(), "{failures:#?}");
}

/// C5 (fixed grasp) at the default step against 0.5 ms, single runs (its members
/// agree to 0.002 mm, so one run per step judges it): hand, feet, CoM and base within 1 mm,
/// manip_dist within 2 %. Returns the quantities out of bound.
fn c5_converges_at_the_default_step() -> Vec<String> {
    let path = scenarios().join("c5_carrying.yaml");
    let step = PhysicsConfig::default().step;
    let (fine, default) = (
        run(&path, &[("physics.step", json!(0.0005))]).0,
        run(&path, &[("physics.step", json!(step))]).0,
    );
    let mut failures = Vec::new();
    for (column, bound, relative) in [
        ("pos_err", 1e-3, false),
        ("feet_drift", 1e-3, false),
        ("com_err", 1e-3, false),
        ("base_x", 1e-3, false),
        ("base_y", 1e-3, false),
        ("base_z", 1e-3, false),
        ("manip_dist", 0.02, true),
    ] {
        let (a, b) = (
            fine.trace.numbers(column).unwrap(),
            default.trace.numbers(column).unwrap(),
        );
        let worst = a
            .iter()
            .zip(b.iter())
            .map(|(x, y)| (x - y).abs() / if relative { x.abs() } else { 1.0 })
            .fold(0.0, f64::max);
        eprintln!("C5 at {} ms, {column}: {worst:.2e} from 0.5 ms", step * 1e3);
        if worst > bound {
            failures.push(format!("C5 {column}: {worst} (bound {bound})"));
        }
    }
    failures
}

/// Six right-hand targets (two to the side, one far forward, one low, one high, one to the
/// left), from `home`, under position first with the default controller, in both modes:
/// the bounds of issue 26 for every cell (feet and CoM under 5 mm / 10 mm, hand under 1 cm /
/// 2 cm, kinematic / motors). Measured 2026-12-25: feet under 0.8 mm, CoM under 1.2 mm, hand
/// under 1.9 mm. Before the error clamp and the balance gains of 5 (method.md 6.15, 8.16) it
/// held only with the manipulability task damped below 0.1; two of these cells then drifted
/// 82 and 115 mm in kinematic mode (method.md 8.12).
#[test]
fn an_edge_slice_of_the_reach_map_keeps_its_balance() {
    let targets = [
        [0.3, -0.8, 1.1],
        [0.5, -0.7, 1.15],
        [0.95, -0.2, 1.15],
        [0.7, -0.5, 0.8],
        [0.6, 0.2, 1.3],
        [0.2, -0.6, 1.5],
    ];
    for (mode, balance, hand) in [("kinematic", 0.005, 0.01), ("motors", 0.01, 0.02)] {
        for target in targets {
            let (r, _dir) = run(
                &scenarios().join("sm_position_first.yaml"),
                &[
                    ("physics.actuation", json!(mode)),
                    ("control.target", json!(target)),
                ],
            );
            let (feet, com, end) = (
                max(&r, "feet_drift"),
                max(&r, "com_err"),
                last(&r, "pos_err"),
            );
            eprintln!("{mode} {target:?}: feet {feet:.4}, CoM {com:.4}, hand {end:.4} m");
            assert!(
                feet < balance && com < balance,
                "{mode} {target:?}: feet {feet}, CoM {com}"
            );
            assert!(end < hand, "{mode} {target:?}: hand {end}");
        }
    }
}
