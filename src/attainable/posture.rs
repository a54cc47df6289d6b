//! The robot's ellipsoid at one instant of a run as a function of the joints that build it
//! (method.md section 13.1): the residual `vec(logm(M_hat^-1/2 M(q) M_hat^-1/2))`, whose
//! norm is the manipulability distance, with the hands held at their references when the
//! position task leads.

use nalgebra::{DVector, Matrix3, Vector3};

use super::error::AttainableError;
use super::hold::Hold;
use super::optimum::{Linearization, Problem};
use crate::experiment::RobotKinematics;
use crate::kinematics::Model;
use crate::sim::RobotState;
use crate::spd::{LogDerivative, inv_sqrtm, mandel3, unmandel3};

/// The distance to one desired ellipsoid over the free joints, everything else (base,
/// legs, the other joints) where the run had it.
#[derive(Debug, Clone)]
pub struct PostureProblem {
    robot: RobotKinematics,
    state: RobotState,
    free: Vec<usize>,
    whitening: Matrix3<f64>,
    hold: Hold,
    columns: Vec<usize>,
}

impl PostureProblem {
    /// The problem at the run's `state` for the desired ellipsoid `desired`, varying the
    /// joints `free` (coordinate indices) and the slack variables of `hold`.
    pub fn new(
        robot: RobotKinematics,
        state: RobotState,
        free: Vec<usize>,
        desired: &Matrix3<f64>,
        hold: Hold,
    ) -> Result<PostureProblem, AttainableError> {
        let whitening = inv_sqrtm(desired)?;
        let base = robot.model().base_dofs();
        let columns = free.iter().map(|j| base + j).collect();
        Ok(PostureProblem {
            robot,
            state,
            free,
            whitening,
            hold,
            columns,
        })
    }

    /// The variables in the run's state: the free joints, then the slack variables (which
    /// may lie outside their bounds).
    pub fn run_posture(&mut self) -> Result<DVector<f64>, AttainableError> {
        let e = self.robot.evaluate(&self.state)?;
        let slack = self.hold.slack_at(e);
        let joints = self.free.iter().map(|&j| self.state.q[j]);
        let n = self.free.len() + slack.len();
        Ok(DVector::from_iterator(n, joints.chain(slack)))
    }

    /// The velocity ellipsoid `M_F = sum s_c s_c^T` of the fixed columns: the ellipsoid's
    /// columns of joints that no free joint moves, whose velocity at the held hands
    /// (`s_c = w_c x (x_ref - o_c)`, averaged over both hands for C5) no posture of the free
    /// joints changes; zero unless the hands' positions are held.
    pub fn fixed_column_ellipsoid(&mut self) -> Result<Matrix3<f64>, AttainableError> {
        let mut fixed = Matrix3::zeros();
        let Hold::Poses { positions, .. } = &self.hold else {
            return Ok(fixed);
        };
        let columns = fixed_columns(
            self.robot.model(),
            &self.free,
            self.robot.ellipsoid_columns(),
        );
        let e = self.robot.evaluate(&self.state)?;
        for c in columns {
            let mut s = Vector3::zeros();
            for (h, reference) in positions.iter().enumerate() {
                let j = &e.hand_jacobians[h];
                let linear = Vector3::new(j[(0, c)], j[(1, c)], j[(2, c)]);
                let angular = Vector3::new(j[(3, c)], j[(4, c)], j[(5, c)]);
                s += linear + angular.cross(&(reference - e.hands[h]));
            }
            s /= positions.len() as f64;
            fixed += s * s.transpose();
        }
        Ok(fixed)
    }
}

/// The ellipsoid columns (of `columns`) whose joint has no free joint among its ancestors:
/// the axis and origin of such a joint do not move with the free joints.
pub fn fixed_columns(model: &Model, free: &[usize], columns: &[usize]) -> Vec<usize> {
    let base = model.base_dofs();
    columns
        .iter()
        .copied()
        .filter(|&c| {
            let joint = c - base;
            free.iter()
                .all(|&i| i == joint || !model.joint_supports_body(i, joint + 1))
        })
        .collect()
}

impl Problem for PostureProblem {
    type Error = AttainableError;

    fn evaluate(&mut self, x: &DVector<f64>, out: &mut Linearization) -> Result<(), Self::Error> {
        let n = self.free.len();
        for (i, &j) in self.free.iter().enumerate() {
            self.state.q[j] = x[i];
        }
        let e = self.robot.evaluate(&self.state)?;
        let w = &self.whitening;
        let log = LogDerivative::at(&(w * e.manipulability * w))?;
        let rows = self.hold.constraints();
        if out.residual.len() != 6 || out.constraint.len() != rows {
            *out = Linearization::zeros(6, rows, x.len());
        }
        out.residual
            .copy_from_slice(mandel3(&log.log()?).as_slice());
        for (i, &c) in self.columns.iter().enumerate() {
            let dm = unmandel3(&e.manipulability_jacobian.fixed_view::<6, 1>(0, c).into());
            let dr = mandel3(&log.apply(&(w * dm * w)));
            out.residual_jacobian.column_mut(i).copy_from(&dr);
        }
        self.hold.write(
            e,
            &self.columns,
            &x.as_slice()[n..],
            &mut out.constraint,
            &mut out.constraint_jacobian,
        );
        Ok(())
    }
}
