//! The tasks of the whole-body controller (method.md section 6), from plain kinematic data.

use nalgebra::{Matrix3xX, Matrix6xX, UnitQuaternion, Vector3, Vector6};

use super::task::Task;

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

/// The balance task, written into `out` (reshaped only when its size is wrong, so a
/// reused task allocates nothing): `J_b` stacks the linear Jacobians (the first 3 rows of
/// each 6 x (6 + n) point Jacobian) of the foot contact points and the x, y rows of the
/// centre-of-mass Jacobian; `xdot_b = [K_f (x_f,ref - x_f) for each foot ; K_com (c_ref -
/// c)_xy]`. With `no_rolling` every foot adds its angular rows x, y with desired velocity 0
/// (after the foot rows), with `hold_base_orientation` three rows `omega_base = 0` and with
/// `hold_base_height` one row `v_base,z = 0` (in that order, before the CoM rows).
pub fn balance_task(
    reference: &BalanceReference,
    foot_jacobians: &[Matrix6xX<f64>],
    foot_positions: &[Vector3<f64>],
    com_jacobian: &Matrix3xX<f64>,
    com: &Vector3<f64>,
    out: &mut Task,
) {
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
    out.reset(rows, dim);
    let (jacobian, velocity) = (&mut out.jacobian, &mut out.velocity);
    for (f, jf) in foot_jacobians.iter().enumerate() {
        jacobian
            .rows_mut(3 * f, 3)
            .copy_from(&jf.fixed_rows::<3>(0));
        let e = reference.feet[f] - foot_positions[f];
        velocity
            .rows_mut(3 * f, 3)
            .copy_from(&(e * reference.k_feet));
        if reference.no_rolling {
            jacobian
                .rows_mut(3 * nf + 2 * f, 2)
                .copy_from(&jf.fixed_rows::<2>(3));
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
    jacobian
        .rows_mut(r, 2)
        .copy_from(&com_jacobian.fixed_rows::<2>(0));
    velocity[r] = reference.k_com * (reference.com.x - com.x);
    velocity[r + 1] = reference.k_com * (reference.com.y - com.y);
}

/// The orientations an end-effector task holds: the hands' current and reference
/// orientations (world), in the order of the hands.
#[derive(Debug, Clone, Copy)]
pub struct OrientationHold<'a> {
    /// Current orientations `R`.
    pub current: &'a [UnitQuaternion<f64>],
    /// Reference orientations `R_ref`.
    pub reference: &'a [UnitQuaternion<f64>],
}

/// The end-effector task of one or more hands, written into `out` (reshaped only when its
/// size is wrong): the linear Jacobians (rows 0..3 of the point Jacobians) stacked,
/// `xdot = xdot_ref + K_x (x_ref - x)` per hand (`xdot_ref` the reference's velocity, zero
/// for a fixed target). With an orientation hold, the angular Jacobians (rows 3..6) follow
/// below the linear ones with `omega = K_x log(R_ref R^T)` (the rotation vector of the
/// orientation error, world axes): used when both hands grip one rigid load, since the
/// grasp fixes the hands' relative pose and turning a wrist under a held position would
/// fight the load's fixed joints.
pub fn position_task(
    jacobians: &[Matrix6xX<f64>],
    positions: &[Vector3<f64>],
    references: &[Vector3<f64>],
    reference_velocities: &[Vector3<f64>],
    orientations: Option<OrientationHold<'_>>,
    k_x: f64,
    out: &mut Task,
) {
    let dim = jacobians.first().map_or(0, |j| j.ncols());
    let hands = jacobians.len();
    let rows = if orientations.is_some() { 6 } else { 3 } * hands;
    out.reset(rows, dim);
    let (jacobian, velocity) = (&mut out.jacobian, &mut out.velocity);
    for (h, j) in jacobians.iter().enumerate() {
        jacobian.rows_mut(3 * h, 3).copy_from(&j.fixed_rows::<3>(0));
        let v = reference_velocities[h] + (references[h] - positions[h]) * k_x;
        velocity.rows_mut(3 * h, 3).copy_from(&v);
    }
    if let Some(hold) = orientations {
        let top = 3 * hands;
        for (h, j) in jacobians.iter().enumerate() {
            jacobian
                .rows_mut(top + 3 * h, 3)
                .copy_from(&j.fixed_rows::<3>(3));
            let error = (hold.reference[h] * hold.current[h].inverse()).scaled_axis();
            velocity.rows_mut(top + 3 * h, 3).copy_from(&(error * k_x));
        }
    }
}

/// The manipulability tracking task, written into `out`: `J_m nu = K_M c e_M` with `J_m` the
/// manipulability Jacobian (6 x (6 + n), Mandel rows), `e_M = vec(Log_M(M_hat))` the
/// Mandel vector of the logarithmic map of the desired ellipsoid at the current one, and
/// `c = min(1, d_max / d)` the error clamp of [`error_clamp`] (`d = d(M, M_hat)`).
pub fn manipulability_task(
    manipulability_jacobian: &Matrix6xX<f64>,
    error: &Vector6<f64>,
    clamp: f64,
    k_m: f64,
    out: &mut Task,
) {
    out.reset(6, manipulability_jacobian.ncols());
    out.jacobian.copy_from(manipulability_jacobian);
    out.velocity.copy_from(&(error * (k_m * clamp)));
}

/// The error clamp `min(1, d_max / d)` of the manipulability task (method.md 6.15): beyond
/// the affine-invariant distance `d_max` the task asks for the direction of `Log_M(M_hat)`
/// at the length it has at `d_max`, not for more. 1 for `d <= d_max` (and for `d = 0`).
pub fn error_clamp(distance: f64, max_distance: f64) -> f64 {
    if distance > max_distance {
        max_distance / distance
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn empty() -> Task {
        Task::new(DMatrix::zeros(0, 0), DVector::zeros(0))
    }

    #[test]
    fn balance_rows_and_velocities_follow_the_layout() {
        let dim = 8;
        let feet: Vec<Matrix6xX<f64>> = (0..4)
            .map(|f| Matrix6xX::from_fn(dim, |i, j| (f * 100 + i * 10 + j) as f64))
            .collect();
        let pos: Vec<Vector3<f64>> = (0..4).map(|f| Vector3::new(f as f64, 0.0, 0.0)).collect();
        let refs: Vec<Vector3<f64>> = (0..4).map(|f| Vector3::new(f as f64, 1.0, 0.0)).collect();
        let com_j = Matrix3xX::from_fn(dim, |i, j| -((i * 10 + j) as f64));
        let reference = BalanceReference {
            feet: refs,
            com: Vector3::new(0.0, 0.0, 5.0),
            k_feet: 2.0,
            k_com: 3.0,
            no_rolling: false,
            hold_base_orientation: false,
            hold_base_height: false,
        };
        let mut t = empty();
        balance_task(
            &reference,
            &feet,
            &pos,
            &com_j,
            &Vector3::new(0.1, 0.2, 0.9),
            &mut t,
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
        balance_task(
            &rolling,
            &feet,
            &pos,
            &com_j,
            &Vector3::new(0.1, 0.2, 0.9),
            &mut t,
        );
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
        balance_task(
            &held,
            &feet,
            &pos,
            &com_j,
            &Vector3::new(0.1, 0.2, 0.9),
            &mut t,
        );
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
        balance_task(
            &orientation_only,
            &feet,
            &pos,
            &com_j,
            &Vector3::new(0.1, 0.2, 0.9),
            &mut t,
        );
        assert_eq!(t.jacobian.shape(), (25, dim));
        assert_eq!(t.jacobian[(22, 5)], 1.0);
        // Row 23 is now the first CoM row.
        assert_eq!(t.jacobian[(23, 2)], -2.0);
    }

    #[test]
    fn orientation_hold_appends_angular_rows_with_the_rotation_error() {
        // One hand over two coordinates: linear rows x, y from the columns, angular z from both.
        let j = Matrix6xX::from_row_slice(&[
            1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0,
        ]);
        let current = [UnitQuaternion::from_euler_angles(0.0, 0.0, 0.2)];
        let reference = [UnitQuaternion::from_euler_angles(0.0, 0.0, 0.5)];
        let mut task = empty();
        position_task(
            std::slice::from_ref(&j),
            &[Vector3::zeros()],
            &[Vector3::new(0.05, 0.1, 0.15)],
            &[Vector3::zeros()],
            Some(OrientationHold {
                current: &current,
                reference: &reference,
            }),
            2.0,
            &mut task,
        );
        assert_eq!(task.jacobian.shape(), (6, 2));
        assert_eq!(task.jacobian[(5, 0)], 1.0);
        assert_eq!(task.jacobian[(1, 1)], 1.0);
        assert!((task.velocity[0] - 0.1).abs() < 1e-15);
        // A 0.3 rad error about z, times the gain.
        assert!((task.velocity[5] - 0.6).abs() < 1e-12);
        assert!(task.velocity[3].abs() < 1e-12 && task.velocity[4].abs() < 1e-12);
        // Without the hold: the linear rows only.
        position_task(
            std::slice::from_ref(&j),
            &[Vector3::zeros()],
            &[Vector3::new(0.05, 0.1, 0.15)],
            &[Vector3::zeros()],
            None,
            2.0,
            &mut task,
        );
        assert_eq!(task.jacobian.shape(), (3, 2));
    }

    #[test]
    fn position_task_adds_feed_forward_to_the_error_term() {
        let j = Matrix6xX::from_fn(4, |i, c| (i + c) as f64);
        let mut t = empty();
        position_task(
            &[j.clone(), j],
            &[Vector3::zeros(), Vector3::new(1.0, 1.0, 1.0)],
            &[Vector3::new(1.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 1.0)],
            &[Vector3::new(0.0, 0.5, 0.0), Vector3::zeros()],
            None,
            4.0,
            &mut t,
        );
        assert_eq!(t.jacobian.shape(), (6, 4));
        assert_eq!(t.velocity.as_slice(), &[4.0, 0.5, 0.0, 0.0, 0.0, 0.0]);
        // Hand 2's row z is the source's row 2.
        assert_eq!(t.jacobian[(5, 3)], 5.0);
    }

    #[test]
    fn a_reused_task_is_rewritten_whole() {
        let jm = Matrix6xX::from_fn(3, |i, c| (i * 3 + c) as f64);
        let mut t = Task::new(
            DMatrix::from_element(6, 3, 9.0),
            DVector::from_element(6, 9.0),
        );
        manipulability_task(
            &jm,
            &Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0),
            1.0,
            0.5,
            &mut t,
        );
        assert_eq!(
            t.jacobian,
            DMatrix::from_fn(6, 3, |i, c| (i * 3 + c) as f64)
        );
        assert_eq!(t.velocity.as_slice(), &[0.5, 1.0, 1.5, 2.0, 2.5, 3.0]);
    }

    /// The clamped error keeps its direction and has the length the error has at `d_max`:
    /// for a desired ellipsoid `M_hat = M^(1/2) expm(s X) M^(1/2)` (`|X|_F = 1`) the
    /// distance is `s` and `Log_M(M_hat)` is linear in `s`, so the clamped task at distance
    /// `d > d_max` equals the unclamped one at `d_max`.
    #[test]
    fn the_error_clamp_shortens_the_error_to_its_length_at_the_largest_distance() {
        use crate::spd::{SpdPoint, mandel3};
        use nalgebra::Matrix3;
        let m = Matrix3::new(0.3, 0.05, 0.0, 0.05, 0.2, 0.02, 0.0, 0.02, 0.1);
        let x = Matrix3::new(0.5, 0.2, -0.1, 0.2, -0.3, 0.4, -0.1, 0.4, 0.1);
        let point = SpdPoint::new(&m).unwrap();
        let desired_at = |d: f64| point.exp_whitened(&(x * (d / x.norm()))).unwrap();
        let jm = Matrix6xX::from_element(2, 1.0);
        let task_at = |d: f64, d_max: f64| {
            let md = desired_at(d);
            let distance = point.distance(&md).unwrap();
            assert!((distance - d).abs() < 1e-9, "{distance} {d}");
            let e = mandel3(&point.log(&md).unwrap());
            let mut t = Task::new(DMatrix::zeros(0, 0), DVector::zeros(0));
            manipulability_task(&jm, &e, error_clamp(distance, d_max), 3.0, &mut t);
            t.velocity
        };
        let at_max = task_at(1.8, 100.0);
        let clamped = task_at(3.6, 1.8);
        assert!((&clamped - &at_max).norm() < 1e-9 * at_max.norm());
        assert_eq!(task_at(1.2, 1.8), task_at(1.2, 100.0));
        assert_eq!(error_clamp(0.0, 1.8), 1.0);
        assert_eq!(error_clamp(3.6, 1.8), 0.5);
    }
}
