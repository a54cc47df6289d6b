//! A start posture moved into the robot's operational ranges before a run (method.md
//! section 6.13): the joints outside their range go inside it, and the other leg joints and
//! the base height are re-solved so that every foot keeps its height and its orientation.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix6xX, Vector3};

use crate::kinematics::{
    Configuration, Data, JointChange, LinkId, Model, forward_kinematics, link_pose, point_jacobian,
};
use crate::robot::RobotDescription;

/// Why a start posture could not be moved into the operational ranges.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the start posture puts {outside} outside the operational ranges of {}, and it cannot be moved into them with every foot at its height and orientation: {reason}",
    file.display()
)]
pub struct StartPostureError {
    /// The joints found outside their ranges, with their positions.
    pub outside: String,
    /// The robot description.
    pub file: std::path::PathBuf,
    /// What failed.
    pub reason: String,
}

/// Largest Gauss-Newton iterations of the adjustment.
const ITERATIONS: usize = 50;
/// Residual (m and rad) at which the feet count as kept.
const TOLERANCE: f64 = 1e-10;

/// `q` with every joint outside its operational range moved `margin` inside it
/// ([`crate::robot::OperationalRange::moved_inside`]), and the other joints of the `legs`
/// group and the base height solved (Gauss-Newton, least-norm steps) so that each foot link
/// keeps the height and the orientation it has in `q`; with the joints changed (by more than
/// 1e-12). `q` itself and no change when every joint is inside its range.
pub fn into_operational_ranges(
    model: &Model,
    robot: &RobotDescription,
    q: &Configuration,
    margin: f64,
) -> Result<(Configuration, Vec<JointChange>), StartPostureError> {
    let mut out = q.clone();
    let mut fixed = vec![false; model.n_joints()];
    let mut outside = Vec::new();
    for range in &robot.operational_ranges {
        let Some(i) = model.joint_index(&range.joint) else {
            continue;
        };
        if let Some(inside) = range.moved_inside(q.joints[i], margin) {
            outside.push(format!("`{}` at {}", range.joint, q.joints[i]));
            out.joints[i] = inside;
            fixed[i] = true;
        }
    }
    if outside.is_empty() {
        return Ok((out, Vec::new()));
    }
    let fail = |reason: String| StartPostureError {
        outside: outside.join(", "),
        file: robot.file.clone(),
        reason,
    };
    // The unknowns: the base height (velocity column 2) and the free leg joints.
    let mut columns = vec![2];
    let mut unknowns = vec![None];
    for (i, joint) in model.joints().iter().enumerate() {
        if robot.legs.contains(&joint.name) && !fixed[i] {
            columns.push(model.joint_column(i));
            unknowns.push(Some(i));
        }
    }
    let feet: Vec<_> = robot
        .feet
        .iter()
        .filter_map(|f| model.link_id(f).ok())
        .collect();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).map_err(|e| fail(e.to_string()))?;
    let goals: Vec<_> = feet.iter().map(|&f| *link_pose(&data, f)).collect();
    let mut solver = FootHold::new(model, columns.len(), feet.len());
    for _ in 0..ITERATIONS {
        forward_kinematics(model, &mut data, &out).map_err(|e| fail(e.to_string()))?;
        solver.linearize(model, &data, &feet, &goals, &columns);
        if solver.r.norm() < TOLERANCE {
            return changes(model, robot, q, out, &fail);
        }
        let step = solver
            .a
            .clone()
            .svd(true, true)
            .solve(&solver.r, 1e-9)
            .map_err(|e| fail(e.to_string()))?;
        for (c, unknown) in unknowns.iter().enumerate() {
            match unknown {
                None => out.base_position.z += step[c],
                Some(i) => out.joints[*i] += step[c],
            }
        }
    }
    Err(fail(format!(
        "the feet stay {:.3e} (m, rad) from their height and orientation after {ITERATIONS} iterations",
        solver.r.norm()
    )))
}

/// The feet's residual `r` (per foot: the height error, then the rotation vector of the
/// orientation error) and its Jacobian `a` over the unknowns' velocity columns.
struct FootHold {
    jacobian: Matrix6xX<f64>,
    a: DMatrix<f64>,
    r: DVector<f64>,
}

impl FootHold {
    fn new(model: &Model, unknowns: usize, feet: usize) -> FootHold {
        FootHold {
            jacobian: Matrix6xX::zeros(model.nv()),
            a: DMatrix::zeros(4 * feet, unknowns),
            r: DVector::zeros(4 * feet),
        }
    }

    /// Fills `r` and `a` at the posture of `data`.
    fn linearize(
        &mut self,
        model: &Model,
        data: &Data,
        feet: &[LinkId],
        goals: &[Isometry3<f64>],
        columns: &[usize],
    ) {
        for (k, (&foot, goal)) in feet.iter().zip(goals).enumerate() {
            let pose = link_pose(data, foot);
            point_jacobian(model, data, foot, &Vector3::zeros(), &mut self.jacobian);
            self.r[4 * k] = goal.translation.z - pose.translation.z;
            let turn = (goal.rotation * pose.rotation.inverse()).scaled_axis();
            self.r.rows_mut(4 * k + 1, 3).copy_from(&turn);
            for (c, &col) in columns.iter().enumerate() {
                self.a[(4 * k, c)] = self.jacobian[(2, col)];
                for axis in 0..3 {
                    self.a[(4 * k + 1 + axis, c)] = self.jacobian[(3 + axis, col)];
                }
            }
        }
    }
}

/// The joints that `adjusted` changed from `q`, after checking that it keeps every joint
/// within its URDF range and its operational range.
fn changes(
    model: &Model,
    robot: &RobotDescription,
    q: &Configuration,
    adjusted: Configuration,
    fail: &dyn Fn(String) -> StartPostureError,
) -> Result<(Configuration, Vec<JointChange>), StartPostureError> {
    let mut changed = Vec::new();
    for (i, joint) in model.joints().iter().enumerate() {
        let (from, to) = (q.joints[i], adjusted.joints[i]);
        let (lower, upper) = robot
            .operational_range(&joint.name)
            .map_or((joint.lower, joint.upper), |r| (r.lower, r.upper));
        if !(lower..=upper).contains(&to) && (to - from).abs() > 1e-12 {
            return Err(fail(format!(
                "`{}` would go to {to}, outside [{lower}, {upper}]",
                joint.name
            )));
        }
        if (to - from).abs() > 1e-12 {
            changed.push(JointChange {
                joint: joint.name.clone(),
                from,
                to,
            });
        }
    }
    Ok((adjusted, changed))
}
