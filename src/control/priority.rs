//! Composition of prioritized velocity tasks: the recursive task-priority form (the
//! default, method.md section 6; its measured effect in section 8) and the paper's literal
//! eqs. 10-12.

use nalgebra::{DMatrix, DVector};

use super::pinv::{
    damped_pinv, damped_pinv_scaled, row_space_projector, row_space_projector_scaled,
};

/// A velocity task `A nu = xdot`: a Jacobian `A` (m x (6 + n)) and a desired task velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// The task Jacobian.
    pub jacobian: DMatrix<f64>,
    /// The desired task velocity (feed-forward plus gain times error).
    pub velocity: DVector<f64>,
}

impl Task {
    /// A task from its Jacobian and desired velocity (their row counts must agree).
    pub fn new(jacobian: DMatrix<f64>, velocity: DVector<f64>) -> Task {
        debug_assert_eq!(jacobian.nrows(), velocity.len());
        Task { jacobian, velocity }
    }

    /// The residual `xdot - A nu` of a generalized velocity.
    pub fn residual(&self, nu: &DVector<f64>) -> DVector<f64> {
        &self.velocity - &self.jacobian * nu
    }
}

/// Recursive task priority, highest priority first:
/// `nu_k = nu_{k-1} + (A_k N_{k-1})^+ (xdot_k - A_k nu_{k-1})`,
/// `N_k = N_{k-1} - (A_k N_{k-1})^# (A_k N_{k-1})`, starting from `nu_0 = 0` and
/// `N_0 = P0` (`P0` the identity, or a diagonal selection of the free coordinates when some
/// joints are held by the limits, see [`super::limits`]). `^+` is [`damped_pinv`]; the
/// null-space update uses the exact projector `^#` ([`row_space_projector`]) so that a
/// lower task never disturbs a higher one, even where damping is on.
pub fn recursive_task_priority(tasks: &[Task], p0: &DMatrix<f64>, threshold: f64) -> DVector<f64> {
    let dim = p0.nrows();
    let mut nu = DVector::zeros(dim);
    let mut null = p0.clone();
    for task in tasks {
        let projected = &task.jacobian * &null;
        // Null level relative to the task's own scale before projection.
        let scale2 = task.jacobian.norm_squared();
        let inv = damped_pinv_scaled(&projected, threshold, scale2);
        nu += &inv * task.residual(&nu);
        null -= row_space_projector_scaled(&projected, scale2);
    }
    nu
}

/// The paper's literal composition (eqs. 10-12) of a balance task and two secondary tasks:
/// `qdot_N = A_1^+ xdot_1 + (I - A_1^+ A_1) A_2^+ xdot_2` (eq. 11 or 12, computed without
/// the balance task), then `nu = J_b^+ xdot_b + (I - J_b^+ J_b) qdot_N` (eq. 10); the
/// projectors `I - A^+ A` are the exact ones ([`row_space_projector`]).
/// Coordinates outside the selection `p0` are zeroed in the result (`nu <- P0 nu`).
pub fn literal_composition(
    balance: &Task,
    first: &Task,
    second: &Task,
    p0: &DMatrix<f64>,
    threshold: f64,
) -> DVector<f64> {
    let dim = p0.nrows();
    let identity = DMatrix::<f64>::identity(dim, dim);
    let a1 = &first.jacobian * p0;
    let a2 = &second.jacobian * p0;
    let ab = &balance.jacobian * p0;
    let a1_inv = damped_pinv(&a1, threshold);
    let a2_inv = damped_pinv(&a2, threshold);
    let ab_inv = damped_pinv(&ab, threshold);
    let qdot_n = &a1_inv * &first.velocity
        + (&identity - row_space_projector(&a1)) * (&a2_inv * &second.velocity);
    let nu = &ab_inv * &balance.velocity + (&identity - row_space_projector(&ab)) * qdot_n;
    p0 * nu
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(rng: &mut ChaCha8Rng, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0))
    }

    fn random_task(rng: &mut ChaCha8Rng, m: usize, n: usize) -> Task {
        Task::new(
            random(rng, m, n),
            DVector::from_fn(m, |_, _| rng.random_range(-1.0..1.0)),
        )
    }

    #[test]
    fn the_highest_task_is_achieved_exactly_and_lower_ones_as_well_as_it_allows() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 8;
        for _ in 0..20 {
            let tasks = [
                random_task(&mut rng, 3, n),
                random_task(&mut rng, 3, n),
                random_task(&mut rng, 4, n),
            ];
            let nu = recursive_task_priority(&tasks, &DMatrix::identity(n, n), 1e-6);
            // 3 + 3 rows fit in 8 DoF: both achieved exactly; the 4-row task gets what is left.
            assert!(
                tasks[0].residual(&nu).norm() < 1e-9,
                "{} {} {}",
                tasks[0].residual(&nu).norm(),
                tasks[1].residual(&nu).norm(),
                tasks[2].residual(&nu).norm()
            );
            assert!(tasks[1].residual(&nu).norm() < 1e-9);
            // The lowest task is the least-squares optimum over the remaining null space:
            // its residual is orthogonal to every direction the null space allows.
            let stacked = DMatrix::from_fn(6, n, |i, j| {
                if i < 3 {
                    tasks[0].jacobian[(i, j)]
                } else {
                    tasks[1].jacobian[(i - 3, j)]
                }
            });
            let null =
                DMatrix::identity(n, n) - stacked.clone().pseudo_inverse(1e-12).unwrap() * &stacked;
            let grad = (&tasks[2].jacobian * &null).transpose() * tasks[2].residual(&nu);
            assert!(grad.norm() < 1e-9, "{}", grad.norm());
        }
    }

    #[test]
    fn a_lower_task_never_disturbs_a_higher_one() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let n = 6;
        let high = random_task(&mut rng, 4, n);
        let low_a = random_task(&mut rng, 4, n);
        let low_b = random_task(&mut rng, 4, n);
        let p0 = DMatrix::identity(n, n);
        let nu_a = recursive_task_priority(&[high.clone(), low_a], &p0, 1e-6);
        let nu_b = recursive_task_priority(&[high.clone(), low_b], &p0, 1e-6);
        // Two different lower tasks: the higher task sees the same velocity.
        assert!((&high.jacobian * (&nu_a - &nu_b)).norm() < 1e-9);
        assert!(high.residual(&nu_a).norm() < 1e-9);
    }

    #[test]
    fn conflicting_tasks_favour_the_higher_priority() {
        // Both tasks want x0: the first says 1, the second says -1.
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        let t1 = Task::new(a.clone(), DVector::from_vec(vec![1.0]));
        let t2 = Task::new(a, DVector::from_vec(vec![-1.0]));
        let p0 = DMatrix::identity(2, 2);
        let nu = recursive_task_priority(&[t1.clone(), t2.clone()], &p0, 1e-6);
        assert!((nu[0] - 1.0).abs() < 1e-6);
        let nu = recursive_task_priority(&[t2, t1], &p0, 1e-6);
        assert!((nu[0] + 1.0).abs() < 1e-6);
    }

    #[test]
    fn a_selection_keeps_held_coordinates_still() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let n = 6;
        let tasks = [random_task(&mut rng, 2, n), random_task(&mut rng, 2, n)];
        let mut p0 = DMatrix::identity(n, n);
        p0[(4, 4)] = 0.0;
        let nu = recursive_task_priority(&tasks, &p0, 1e-6);
        assert_eq!(nu[4], 0.0);
        assert!(tasks[0].residual(&nu).norm() < 1e-9);
        assert!(tasks[1].residual(&nu).norm() < 1e-9);
        let lit = literal_composition(&tasks[0], &tasks[1], &tasks[1], &p0, 1e-6);
        assert_eq!(lit[4], 0.0);
    }

    #[test]
    fn literal_and_recursive_agree_without_coupling_and_differ_with_it() {
        let n = 4;
        let p0 = DMatrix::identity(n, n);
        // Decoupled tasks on separate coordinates: both compositions give the same result.
        let row = |v: [f64; 4]| DMatrix::from_row_slice(1, 4, &v);
        let b = Task::new(row([1.0, 0.0, 0.0, 0.0]), DVector::from_vec(vec![0.5]));
        let t1 = Task::new(row([0.0, 1.0, 0.0, 0.0]), DVector::from_vec(vec![1.0]));
        let t2 = Task::new(row([0.0, 0.0, 1.0, 0.0]), DVector::from_vec(vec![-2.0]));
        let rec = recursive_task_priority(&[b.clone(), t1.clone(), t2.clone()], &p0, 1e-6);
        let lit = literal_composition(&b, &t1, &t2, &p0, 1e-6);
        assert!((&rec - &lit).norm() < 1e-9);
        assert!((rec - DVector::from_vec(vec![0.5, 1.0, -2.0, 0.0])).norm() < 1e-9);

        // A secondary task that shares a coordinate with balance (which holds x0 still):
        // the literal form computes its command without balance and projects it through
        // N_b afterwards, losing half of it; the recursive form reaches it through x1.
        let b = Task::new(row([1.0, 0.0, 0.0, 0.0]), DVector::from_vec(vec![0.0]));
        let t1 = Task::new(row([1.0, 1.0, 0.0, 0.0]), DVector::from_vec(vec![1.0]));
        let rec = recursive_task_priority(&[b.clone(), t1.clone(), t2.clone()], &p0, 1e-6);
        let lit = literal_composition(&b, &t1, &t2, &p0, 1e-6);
        assert!(b.residual(&rec).norm() < 1e-9 && b.residual(&lit).norm() < 1e-9);
        assert!(
            (&rec - DVector::from_vec(vec![0.0, 1.0, -2.0, 0.0])).norm() < 1e-9,
            "{rec}"
        );
        // qdot_N = [0.5, 0.5, -2, 0]; N_b removes x0: nu = [0, 0.5, -2, 0], t1 misses 0.5.
        assert!(
            (&lit - DVector::from_vec(vec![0.0, 0.5, -2.0, 0.0])).norm() < 1e-9,
            "{lit}"
        );
        assert!((t1.residual(&lit)[0] - 0.5).abs() < 1e-9);
    }
}
