//! The tasks of the whole-body controller (method.md section 6), from plain kinematic data.

use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

use super::priority::Task;

/// The references and gains of the balance task, fixed at the start of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct BalanceReference {
    /// Reference positions of the four foot contact points (wheel centres).
    pub feet: Vec<Vector3<f64>>,
    /// Reference centre of mass (only x and y are used).
    pub com: Vector3<f64>,
    /// Foot gain K_f, 1/s.
    pub k_feet: f64,
    /// Centre-of-mass gain K_com, 1/s.
    pub k_com: f64,
    /// Also hold each wheel's rotation about the horizontal axes (angular rows x, y of the
    /// foot Jacobian, desired 0): a wheel on the ground cannot turn about a horizontal axis
    /// through its centre without rolling, so commanding it would move the centre in
    /// reality but not in the model.
    pub no_rolling: bool,
    /// Also hold the base orientation (angular base velocity 0, three rows), so that the
    /// secondary tasks move the arms and torso rather than tilting the whole body.
    pub hold_base_orientation: bool,
    /// Also hold the base height (vertical base velocity 0, one row), so that the
    /// secondary tasks do not lift or squat the whole body.
    pub hold_base_height: bool,
}

/// The balance task: `J_b` stacks the linear Jacobians (the first 3 rows of each 6 x (6 + n)
/// point Jacobian) of the foot contact points and the x, y rows of the centre-of-mass
/// Jacobian; `xdot_b = [K_f (x_f,ref - x_f) for each foot ; K_com (c_ref - c)_xy]`. With
/// `no_rolling` every foot adds its angular rows x, y with desired velocity 0 (after the
/// foot rows), with `hold_base_orientation` three rows `omega_base = 0` and with
/// `hold_base_height` one row `v_base,z = 0` (in that order, before the CoM rows).
pub fn balance_task(
    reference: &BalanceReference,
    foot_jacobians: &[DMatrix<f64>],
    foot_positions: &[Vector3<f64>],
    com_jacobian: &DMatrix<f64>,
    com: &Vector3<f64>,
) -> Task {
    let dim = com_jacobian.ncols();
    let nf = foot_jacobians.len();
    let rolling_rows = if reference.no_rolling { 2 * nf } else { 0 };
    let orientation_rows = if reference.hold_base_orientation {
        3
    } else {
        0
    };
    let base_rows = orientation_rows + usize::from(reference.hold_base_height);
    let rows = 3 * nf + rolling_rows + base_rows + 2;
    let mut jacobian = DMatrix::zeros(rows, dim);
    let mut velocity = DVector::zeros(rows);
    for (f, jf) in foot_jacobians.iter().enumerate() {
        jacobian.rows_mut(3 * f, 3).copy_from(&jf.rows(0, 3));
        let e = reference.feet[f] - foot_positions[f];
        velocity
            .rows_mut(3 * f, 3)
            .copy_from(&(e * reference.k_feet));
        if reference.no_rolling {
            jacobian
                .rows_mut(3 * nf + 2 * f, 2)
                .copy_from(&jf.rows(3, 2));
        }
    }
    let b = 3 * nf + rolling_rows;
    if reference.hold_base_orientation {
        for i in 0..3 {
            jacobian[(b + i, 3 + i)] = 1.0;
        }
    }
    if reference.hold_base_height {
        jacobian[(b + orientation_rows, 2)] = 1.0;
    }
    let r = 3 * nf + rolling_rows + base_rows;
    jacobian.rows_mut(r, 2).copy_from(&com_jacobian.rows(0, 2));
    velocity[r] = reference.k_com * (reference.com.x - com.x);
    velocity[r + 1] = reference.k_com * (reference.com.y - com.y);
    Task::new(jacobian, velocity)
}

/// The end-effector position task of one or more hands: the linear Jacobians stacked,
/// `xdot = xdot_ref + K_x (x_ref - x)` per hand (`xdot_ref` the reference's velocity, zero
/// for a fixed target).
pub fn position_task(
    jacobians: &[DMatrix<f64>],
    positions: &[Vector3<f64>],
    references: &[Vector3<f64>],
    reference_velocities: &[Vector3<f64>],
    k_x: f64,
) -> Task {
    let dim = jacobians.first().map_or(0, |j| j.ncols());
    let rows = 3 * jacobians.len();
    let mut jacobian = DMatrix::zeros(rows, dim);
    let mut velocity = DVector::zeros(rows);
    for (h, j) in jacobians.iter().enumerate() {
        jacobian.rows_mut(3 * h, 3).copy_from(&j.rows(0, 3));
        let v = reference_velocities[h] + (references[h] - positions[h]) * k_x;
        velocity.rows_mut(3 * h, 3).copy_from(&v);
    }
    Task::new(jacobian, velocity)
}

/// The position task extended with an orientation hold of every hand: the angular
/// Jacobians appended below the linear ones, `omega = K_x log(R_ref R^T)` (the rotation
/// vector of the orientation error, world axes). Used when both hands grip one rigid load:
/// the grasp fixes the hands' relative pose, so turning a wrist under a held position
/// would fight the load's fixed joints.
pub fn with_orientation_hold(
    position: Task,
    angular_jacobians: &[DMatrix<f64>],
    rotations: &[UnitQuaternion<f64>],
    references: &[UnitQuaternion<f64>],
    k_x: f64,
) -> Task {
    let rows = position.jacobian.nrows();
    let extra = 3 * angular_jacobians.len();
    let dim = position.jacobian.ncols();
    let mut jacobian = DMatrix::zeros(rows + extra, dim);
    let mut velocity = DVector::zeros(rows + extra);
    jacobian.rows_mut(0, rows).copy_from(&position.jacobian);
    velocity.rows_mut(0, rows).copy_from(&position.velocity);
    for (h, j) in angular_jacobians.iter().enumerate() {
        jacobian.rows_mut(rows + 3 * h, 3).copy_from(j);
        let error = (references[h] * rotations[h].inverse()).scaled_axis();
        velocity.rows_mut(rows + 3 * h, 3).copy_from(&(error * k_x));
    }
    Task::new(jacobian, velocity)
}

/// The manipulability tracking task: `J_m nu = K_M e_M` with `J_m` the manipulability
/// Jacobian (6 x (6 + n), Mandel rows) and `e_M = vec(Log_M(M_hat))` the Mandel vector of
/// the logarithmic map of the desired ellipsoid at the current one.
pub fn manipulability_task(
    manipulability_jacobian: &DMatrix<f64>,
    error: &DVector<f64>,
    k_m: f64,
) -> Task {
    Task::new(manipulability_jacobian.clone(), error * k_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balance_rows_and_velocities_follow_the_layout() {
        let dim = 8;
        let feet: Vec<DMatrix<f64>> = (0..4)
            .map(|f| DMatrix::from_fn(6, dim, |i, j| (f * 100 + i * 10 + j) as f64))
            .collect();
        let pos: Vec<Vector3<f64>> = (0..4).map(|f| Vector3::new(f as f64, 0.0, 0.0)).collect();
        let refs: Vec<Vector3<f64>> = (0..4).map(|f| Vector3::new(f as f64, 1.0, 0.0)).collect();
        let com_j = DMatrix::from_fn(3, dim, |i, j| -((i * 10 + j) as f64));
        let reference = BalanceReference {
            feet: refs,
            com: Vector3::new(0.0, 0.0, 5.0),
            k_feet: 2.0,
            k_com: 3.0,
            no_rolling: false,
            hold_base_orientation: false,
            hold_base_height: false,
        };
        let t = balance_task(
            &reference,
            &feet,
            &pos,
            &com_j,
            &Vector3::new(0.1, 0.2, 0.9),
        );
        assert_eq!(t.jacobian.shape(), (14, dim));
        // Foot 2, row y is the source's row 1 (linear rows only).
        assert_eq!(t.jacobian[(7, 5)], 215.0);
        assert_eq!(t.jacobian[(13, 4)], -14.0);
        assert_eq!(t.velocity[7], 2.0);
        assert_eq!(t.velocity[6], 0.0);
        assert!((t.velocity[12] + 0.3).abs() < 1e-12);
        assert!((t.velocity[13] + 0.6).abs() < 1e-12);
        let rolling = BalanceReference {
            no_rolling: true,
            ..reference
        };
        let t = balance_task(&rolling, &feet, &pos, &com_j, &Vector3::new(0.1, 0.2, 0.9));
        assert_eq!(t.jacobian.shape(), (22, dim));
        // Foot 1's angular x row is its source row 3; desired 0.
        assert_eq!(t.jacobian[(14, 2)], 132.0);
        assert_eq!(t.velocity[14], 0.0);
        assert!((t.velocity[21] + 0.6).abs() < 1e-12);
        // Base rows between the rolling rows (12-19) and the CoM rows (last two):
        // omega_x, y, z at columns 3-5, then v_z at column 2, all with desired velocity 0.
        let held = BalanceReference {
            hold_base_orientation: true,
            hold_base_height: true,
            ..rolling.clone()
        };
        let t = balance_task(&held, &feet, &pos, &com_j, &Vector3::new(0.1, 0.2, 0.9));
        assert_eq!(t.jacobian.shape(), (26, dim));
        for (row, col) in [(20, 3), (21, 4), (22, 5), (23, 2)] {
            assert_eq!(t.jacobian.row(row).sum(), 1.0);
            assert_eq!(t.jacobian[(row, col)], 1.0);
            assert_eq!(t.velocity[row], 0.0);
        }
        let orientation_only = BalanceReference {
            hold_base_height: false,
            ..held
        };
        let t = balance_task(
            &orientation_only,
            &feet,
            &pos,
            &com_j,
            &Vector3::new(0.1, 0.2, 0.9),
        );
        assert_eq!(t.jacobian.shape(), (25, dim));
        assert_eq!(t.jacobian[(22, 5)], 1.0);
        // Row 23 is now the first CoM row.
        assert_eq!(t.jacobian[(23, 2)], -2.0);
    }

    #[test]
    fn orientation_hold_appends_angular_rows_with_the_rotation_error() {
        let position = Task::new(
            DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
            DVector::from_vec(vec![0.1, 0.2, 0.3]),
        );
        let angular = [DMatrix::from_row_slice(
            3,
            2,
            &[0.0, 0.0, 0.0, 0.0, 1.0, 1.0],
        )];
        let current = [UnitQuaternion::from_euler_angles(0.0, 0.0, 0.2)];
        let reference = [UnitQuaternion::from_euler_angles(0.0, 0.0, 0.5)];
        let task = with_orientation_hold(position, &angular, &current, &reference, 2.0);
        assert_eq!(task.jacobian.nrows(), 6);
        assert_eq!(task.jacobian[(5, 0)], 1.0);
        assert_eq!(task.velocity[0], 0.1);
        // A 0.3 rad error about z, times the gain.
        assert!((task.velocity[5] - 0.6).abs() < 1e-12);
        assert!(task.velocity[3].abs() < 1e-12 && task.velocity[4].abs() < 1e-12);
    }

    #[test]
    fn position_task_adds_feed_forward_to_the_error_term() {
        let j = DMatrix::from_fn(6, 4, |i, c| (i + c) as f64);
        let t = position_task(
            &[j.clone(), j],
            &[Vector3::zeros(), Vector3::new(1.0, 1.0, 1.0)],
            &[Vector3::new(1.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 1.0)],
            &[Vector3::new(0.0, 0.5, 0.0), Vector3::zeros()],
            4.0,
        );
        assert_eq!(t.jacobian.shape(), (6, 4));
        assert_eq!(t.velocity.as_slice(), &[4.0, 0.5, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(t.jacobian[(5, 3)], 5.0);
    }
}
