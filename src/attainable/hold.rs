//! What the position task holds while it leads (method.md section 13.1), as equality
//! constraints of the posture problem: the hands' positions (SM), their poses (a load in
//! a fixed grasp), or the relative grasp's relative pose with its common pose inside the
//! box (three slack variables per box, bounded like the box).

use nalgebra::{DMatrix, Matrix3, Matrix6xX, UnitQuaternion, Vector3};

use crate::control::Evaluation;
use crate::control::RelativeGrasp;

/// The constraints of the position-led phases.
#[derive(Debug, Clone, PartialEq)]
pub enum Hold {
    /// Nothing held: the manipulability task leads.
    Free,
    /// The hands at `positions` (end-effector order), and at `rotations` when given.
    Poses {
        /// Reference positions, world.
        positions: Vec<Vector3<f64>>,
        /// Held orientations, world.
        rotations: Option<Vec<UnitQuaternion<f64>>>,
    },
    /// The relative grasp: the relative pose held, the common point and rotation within
    /// their bounds of the start.
    Relative(RelativeGrasp),
}

/// `J_l^-1(phi)`, the inverse left Jacobian of SO(3): `d phi = J_l^-1(phi) w dt` for the
/// world-frame rotation vector `phi` of a rotation turning at `w`:
/// `I - [phi]x / 2 + (1 / theta^2 - (1 + cos theta) / (2 theta sin theta)) [phi]x^2`.
pub fn log_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let k = phi.cross_matrix();
    let c = if theta < 1e-4 {
        1.0 / 12.0 + theta * theta / 720.0
    } else {
        1.0 / (theta * theta) - (1.0 + theta.cos()) / (2.0 * theta * theta.sin())
    };
    Matrix3::identity() - 0.5 * k + c * k * k
}

/// Rows `rows` of column `c` of a hand Jacobian.
fn part(j: &Matrix6xX<f64>, row: usize, c: usize) -> Vector3<f64> {
    Vector3::new(j[(row, c)], j[(row + 1, c)], j[(row + 2, c)])
}

impl Hold {
    /// The number of constraint rows.
    pub fn constraints(&self) -> usize {
        match self {
            Hold::Free => 0,
            Hold::Poses {
                positions,
                rotations,
            } => positions.len() * if rotations.is_some() { 6 } else { 3 },
            Hold::Relative(_) => 12,
        }
    }

    /// The slack variables' bounds (after the joints in the variable vector).
    pub fn slack_bounds(&self) -> Vec<(f64, f64)> {
        match self {
            Hold::Relative(g) => [g.bound; 3]
                .into_iter()
                .chain([g.rotation_bound; 3])
                .map(|b| (-b, b))
                .collect(),
            _ => Vec::new(),
        }
    }

    /// The slack variables' values at an evaluation (the common pose's offsets from its
    /// start; they may lie outside their bounds).
    pub fn slack_at(&self, e: &Evaluation) -> Vec<f64> {
        match self {
            Hold::Relative(g) => {
                let (c, theta) = common_pose(g, e);
                c.iter().chain(theta.iter()).copied().collect()
            }
            _ => Vec::new(),
        }
    }

    /// Writes the constraint `c` and its Jacobian (columns `columns` of the hands'
    /// Jacobians for the joints, then `-I` on the slack) at evaluation `e` with slack
    /// values `slack`.
    pub fn write(
        &self,
        e: &Evaluation,
        columns: &[usize],
        slack: &[f64],
        c: &mut nalgebra::DVector<f64>,
        jacobian: &mut DMatrix<f64>,
    ) {
        match self {
            Hold::Free => {}
            Hold::Poses {
                positions,
                rotations,
            } => {
                for (h, reference) in positions.iter().enumerate() {
                    let j = &e.hand_jacobians[h];
                    c.fixed_rows_mut::<3>(3 * h)
                        .copy_from(&(e.hands[h] - reference));
                    for (i, &col) in columns.iter().enumerate() {
                        jacobian
                            .fixed_view_mut::<3, 1>(3 * h, i)
                            .copy_from(&part(j, 0, col));
                    }
                }
                let Some(rotations) = rotations else { return };
                let base = 3 * positions.len();
                for (h, reference) in rotations.iter().enumerate() {
                    let phi = (e.hand_rotations[h] * reference.inverse()).scaled_axis();
                    let inverse = log_jacobian_inverse(&phi);
                    c.fixed_rows_mut::<3>(base + 3 * h).copy_from(&phi);
                    for (i, &col) in columns.iter().enumerate() {
                        let w = inverse * part(&e.hand_jacobians[h], 3, col);
                        jacobian
                            .fixed_view_mut::<3, 1>(base + 3 * h, i)
                            .copy_from(&w);
                    }
                }
            }
            Hold::Relative(g) => relative_rows(g, e, columns, slack, c, jacobian),
        }
    }
}

/// The common point's and rotation's offsets from their start (method.md section 6.11).
fn common_pose(g: &RelativeGrasp, e: &Evaluation) -> (Vector3<f64>, Vector3<f64>) {
    let c = 0.5 * (e.hands[0] + e.hands[1]) - g.common_start;
    let theta = 0.5
        * ((e.hand_rotations[0] * g.start_rotations[0].inverse()).scaled_axis()
            + (e.hand_rotations[1] * g.start_rotations[1].inverse()).scaled_axis());
    (c, theta)
}

/// The relative grasp's 12 rows: the relative position `R_0 p_rel - (p_1 - p_0)`, the
/// relative rotation `log(R_0 R_rel R_1^T)`, then the common point and rotation minus
/// their slack.
fn relative_rows(
    g: &RelativeGrasp,
    e: &Evaluation,
    columns: &[usize],
    slack: &[f64],
    c: &mut nalgebra::DVector<f64>,
    jacobian: &mut DMatrix<f64>,
) {
    let (r0, r1) = (e.hand_rotations[0], e.hand_rotations[1]);
    let offset = r0 * g.position;
    let relative = r0 * g.rotation * r1.inverse();
    let phi = relative.scaled_axis();
    let phis = [0, 1].map(|h| (e.hand_rotations[h] * g.start_rotations[h].inverse()).scaled_axis());
    let (common, theta) = common_pose(g, e);
    c.fixed_rows_mut::<3>(0)
        .copy_from(&(offset - (e.hands[1] - e.hands[0])));
    c.fixed_rows_mut::<3>(3).copy_from(&phi);
    c.fixed_rows_mut::<3>(6)
        .copy_from(&(common - Vector3::from_column_slice(&slack[0..3])));
    c.fixed_rows_mut::<3>(9)
        .copy_from(&(theta - Vector3::from_column_slice(&slack[3..6])));
    let (j0, j1) = (&e.hand_jacobians[0], &e.hand_jacobians[1]);
    let inverse = log_jacobian_inverse(&phi);
    let inverses = phis.map(|p| log_jacobian_inverse(&p));
    for (i, &col) in columns.iter().enumerate() {
        let (v0, w0, v1, w1) = (
            part(j0, 0, col),
            part(j0, 3, col),
            part(j1, 0, col),
            part(j1, 3, col),
        );
        let rows = [
            w0.cross(&offset) - (v1 - v0),
            inverse * (w0 - relative * w1),
            0.5 * (v0 + v1),
            0.5 * (inverses[0] * w0 + inverses[1] * w1),
        ];
        for (k, row) in rows.iter().enumerate() {
            jacobian.fixed_view_mut::<3, 1>(3 * k, i).copy_from(row);
        }
    }
    let n = columns.len();
    for k in 0..6 {
        jacobian[(6 + k, n + k)] = -1.0;
    }
}
