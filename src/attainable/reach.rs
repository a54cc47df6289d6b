//! Whether the hand can reach a target at all, and the reach map of a sweep over targets
//! (method.md section 8.13): a target is reachable when some posture of the ellipsoid's
//! joints (torso and right arm for SM) within the controller's joint ranges puts the
//! end-effector there with the base, the legs and the other joints at the run's start. A
//! map's cell is then judged by how its run kept its balance, and an unreachable target is
//! reported as such, not as the run's failure.

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::hold::Hold;
use super::optimum::{Settings, feasible_point};
use super::posture::PostureProblem;
use super::{AttainableError, free_joints, search_box, start_point};
use crate::experiment::prepare;
use crate::scenario::{Scenario, Target};
use crate::trace::compare::load_runs;
use crate::trace::reach_map::ReachCell;

/// For the start of scenario `s` (its posture, moved into the operational ranges), whether
/// the first end-effector can be put at each of `targets` (world), from `starts` starts (the
/// start posture first; seeded, so deterministic). `cache` holds the learned model.
pub fn reachable(
    s: &Scenario,
    cache: &Path,
    targets: &[Vector3<f64>],
    starts: usize,
) -> Result<Vec<bool>, AttainableError> {
    let prepared = prepare(s, cache, false)?;
    let state = prepared.world.read_state();
    let robot = prepared.control.robot();
    let free = free_joints(robot, &prepared.control.controller().limits().frozen);
    let ranges = prepared.control.joint_ranges();
    let settings = Settings::default();
    targets
        .par_iter()
        .enumerate()
        .map(|(k, target)| {
            let hold = Hold::Poses {
                positions: vec![*target],
                rotations: None,
            };
            let mut problem = PostureProblem::new(
                robot.clone(),
                state.clone(),
                free.clone(),
                &Matrix3::identity(),
                hold,
            )?;
            let own = problem.run_posture()?;
            let (lower, upper) = search_box(&free, &ranges, &own, Vec::new());
            let mut rng = ChaCha8Rng::seed_from_u64(k as u64);
            for i in 0..starts {
                let start = start_point(i, &own, &lower, &upper, &mut rng);
                if let Ok(Some(_)) = feasible_point(&mut problem, &start, &lower, &upper, &settings)
                {
                    return Ok(true);
                }
            }
            Ok(false)
        })
        .collect()
}

/// The largest tilt of the base from upright over a trace (rad): the angle between the
/// base's z axis and the vertical, `2 asin(sqrt(qx^2 + qy^2))` for the unit quaternion.
fn largest_tilt(trace: &crate::trace::Trace) -> Result<f64, crate::trace::TraceError> {
    let (qx, qy) = (trace.numbers("base_qx")?, trace.numbers("base_qy")?);
    Ok(qx
        .iter()
        .zip(qy)
        .map(|(x, y)| 2.0 * (x * x + y * y).sqrt().min(1.0).asin())
        .fold(0.0, f64::max))
}

/// The cells of the reach map of the sweep folder `sweep` (every run in it, with a target
/// point), with the reachability of each target from each start posture (`starts` starts;
/// the sweep's `.cache` holds the learned models).
pub fn reach_map(sweep: &Path, starts: usize) -> Result<Vec<ReachCell>, AttainableError> {
    let runs = load_runs(&[sweep.to_path_buf()]).map_err(|e| AttainableError::Sweep {
        path: sweep.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut scenarios = Vec::with_capacity(runs.len());
    for run in &runs {
        let s = Scenario::load(&run.dir.join("scenario.yaml"))?;
        let Some(Target::Point(target)) = s.control.target else {
            return Err(AttainableError::Sweep {
                path: run.dir.clone(),
                message: "the run has no target point: a reach map varies control.target".into(),
            });
        };
        scenarios.push((s, Vector3::from(target)));
    }
    // Reachability per start posture, over the distinct targets.
    let mut reach: BTreeMap<String, (Vec<Vector3<f64>>, Vec<bool>)> = BTreeMap::new();
    for (s, target) in &scenarios {
        let entry = reach
            .entry(s.robot.posture.clone())
            .or_insert_with(|| (Vec::new(), Vec::new()));
        if !entry.0.contains(target) {
            entry.0.push(*target);
        }
    }
    let cache = sweep.join(crate::experiment::sweep::CACHE_DIR);
    for (posture, (targets, flags)) in reach.iter_mut() {
        let s = &scenarios
            .iter()
            .find(|(s, _)| &s.robot.posture == posture)
            .expect("a run of this posture")
            .0;
        *flags = reachable(s, &cache, targets, starts)?;
    }
    runs.iter()
        .zip(&scenarios)
        .map(|(run, (s, target))| {
            let (targets, flags) = &reach[&s.robot.posture];
            let reachable = flags[targets.iter().position(|t| t == target).expect("listed")];
            let stat = |e: Option<&crate::trace::ErrorStats>, final_value: bool| {
                e.map_or(
                    f64::NAN,
                    |e| if final_value { e.final_value } else { e.max },
                )
            };
            let summary = &run.summary;
            let tilt = match &run.trace {
                Some(t) if !t.is_empty() => largest_tilt(t)?,
                _ => f64::NAN,
            };
            Ok(ReachCell {
                run: run.name.clone(),
                posture: s.robot.posture.clone(),
                actuation: s.physics.actuation,
                hierarchy: summary.hierarchy.clone(),
                target: [target.x, target.y, target.z],
                reachable,
                completed: summary.status == crate::trace::RunStatus::Completed,
                feet: stat(summary.feet_drift.as_ref(), false),
                com: stat(summary.com_err.as_ref(), false),
                tilt,
                hand: stat(summary.pos_err.as_ref(), true),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use nalgebra::UnitQuaternion;

    use super::*;
    use crate::trace::{Cell, Trace};

    #[test]
    fn the_base_tilt_is_the_angle_of_the_rotation_away_from_the_vertical() {
        // A yaw does not tilt; a rotation by a about a horizontal axis tilts by a,
        // whatever yaw comes first.
        let mut trace = Trace::new(&["t", "base_qx", "base_qy"]).unwrap();
        let rotations = [
            UnitQuaternion::from_euler_angles(0.0, 0.0, 1.2),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7)
                * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.05),
            UnitQuaternion::from_axis_angle(
                &nalgebra::Unit::new_normalize(Vector3::new(1.0, -2.0, 0.0)),
                -0.2,
            ),
        ];
        let mut expected = 0.0_f64;
        for (k, r) in rotations.iter().enumerate() {
            let up: Vector3<f64> = r * Vector3::z();
            expected = expected.max(up.z.clamp(-1.0, 1.0).acos());
            let q = r.quaternion();
            trace
                .push_row(&[Cell::Number(k as f64), Cell::Number(q.i), Cell::Number(q.j)])
                .unwrap();
        }
        assert!((largest_tilt(&trace).unwrap() - 0.2).abs() < 1e-12);
        assert!((expected - 0.2).abs() < 1e-12);
    }
}
