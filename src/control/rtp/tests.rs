//! Tests of the recursive solver: its results against closed forms and SVD references,
//! and each of its paths.

use nalgebra::{DMatrix, DVector};

use super::super::pinv::NULL_RELATIVE;
use super::*;
use crate::control::Task;
use crate::control::literal_composition;
use crate::control::{damped_pinv, row_space_projector};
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
    let lit = literal_composition(&tasks[0], &tasks[1], &tasks[1], &p0, [1e-6; 3]);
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
    let lit = literal_composition(&b, &t1, &t2, &p0, [1e-6; 3]);
    assert!((&rec - &lit).norm() < 1e-9);
    assert!((rec - DVector::from_vec(vec![0.5, 1.0, -2.0, 0.0])).norm() < 1e-9);

    // A secondary task that shares a coordinate with balance (which holds x0 still):
    // the literal form computes its command without balance and projects it through
    // N_b afterwards, losing half of it; the recursive form reaches it through x1.
    let b = Task::new(row([1.0, 0.0, 0.0, 0.0]), DVector::from_vec(vec![0.0]));
    let t1 = Task::new(row([1.0, 1.0, 0.0, 0.0]), DVector::from_vec(vec![1.0]));
    let rec = recursive_task_priority(&[b.clone(), t1.clone(), t2.clone()], &p0, 1e-6);
    let lit = literal_composition(&b, &t1, &t2, &p0, [1e-6; 3]);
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

/// A task with the given singular values along random orthonormal directions.
fn task_with_singular_values(rng: &mut ChaCha8Rng, s: &[f64], n: usize) -> Task {
    let m = s.len();
    let u = random(rng, m, m).qr().q();
    let v = random(rng, n, m).qr().q();
    let sigma = DMatrix::from_diagonal(&DVector::from_column_slice(s));
    let r = DVector::from_fn(m, |_, _| rng.random_range(-1.0..1.0));
    Task::new(&u * sigma * v.transpose(), r)
}

#[test]
fn damped_levels_without_eigendecomposition_match_the_damped_inverse() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let n = 12;
    let t = 0.045;
    // Damping on with no null direction; damping on because of one null direction, of
    // a cluster of three (exactly null, so that G itself does not factor) and of two
    // (numerically null, 1e-9 and 1e-10 against 3).
    for s in [
        vec![2.0, 1.0, 0.5, 0.3, 0.02],
        vec![2.0, 1.0, 0.5, 0.3, 0.02, 1e-9],
        vec![3.0, 1.0, 0.4, 0.1, 0.2, 0.0],
        vec![2.0, 1.0, 0.5, 0.02, 0.0, 0.0, 0.0],
        vec![3.0, 1.0, 0.4, 0.03, 1e-9, 1e-10],
    ] {
        let high = task_with_singular_values(&mut rng, &s, n);
        let low = random_task(&mut rng, 4, n);
        let mut solver = RecursiveTaskPriority::new();
        let nu = solver
            .solve(&[&high, &low], &[false; 12], &DVector::zeros(n), &[t, t])
            .clone();
        assert_eq!(
            solver.eigendecompositions, 0,
            "{s:?}: the fallback was used"
        );
        // Level 1 by the eigen-based inverse; level 2 in the exact null space of level 1.
        let nu1 = damped_pinv(&high.jacobian, t) * &high.velocity;
        let null = DMatrix::identity(n, n) - row_space_projector(&high.jacobian);
        let a2 = &low.jacobian * &null;
        let expected = &nu1 + damped_pinv(&a2, t) * (&low.velocity - &low.jacobian * &nu1);
        assert!(
            (&nu - &expected).norm() < 1e-9 * expected.norm(),
            "{s:?}: {}",
            (&nu - &expected).norm()
        );
    }
}

/// `A^+ r` damped as [`damped_pinv`] damps it, and the projector onto the row space of
/// `A`, both from the singular value decomposition of `A` itself (accurate to
/// `eps ||A|| / s`, where Gram-based bases are accurate to `eps cond(A A^T)`).
fn damped_solve_by_svd(a: &DMatrix<f64>, r: &DVector<f64>, t: f64) -> (DVector<f64>, DMatrix<f64>) {
    let svd = a.clone().svd(true, true);
    let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
    let s = &svd.singular_values;
    let mut s2_min = s.iter().fold(f64::INFINITY, |m, x| m.min(x * x));
    if a.nrows() > s.len() {
        s2_min = 0.0;
    }
    let lambda2 = (t * t - s2_min).max(0.0);
    let level = NULL_RELATIVE * s.max().powi(2).max(a.norm_squared());
    let mut x = DVector::zeros(a.ncols());
    let mut projector = DMatrix::zeros(a.ncols(), a.ncols());
    for j in 0..s.len() {
        if s[j] * s[j] > level {
            let vj = v_t.row(j).transpose();
            x += &vj * (s[j] / (s[j] * s[j] + lambda2) * u.column(j).dot(r));
            projector += &vj * vj.transpose();
        }
    }
    (x, projector)
}

/// Two levels with the coordinates where `held` is true held still, from singular value
/// decompositions ([`damped_solve_by_svd`]) of the free columns. nalgebra's SVD loses
/// accuracy on some matrices with a cluster of small singular values a few percent apart:
/// with one column held it was 2.2e-3 off (of `A P0`, the column zeroed) and 3e-4 off (of
/// the free columns) the damped solution on which a Cholesky solve of
/// `A^T (A A^T + lambda^2 I)^-1 r`, the eigendecomposition of `A A^T` and every path of
/// the solver agree to 1e-10, and 4e-5 (relative) off without a held column on a cluster
/// of three 2 % apart with two null directions.
fn two_levels_by_svd(high: &Task, low: &Task, held: &[bool], t: f64) -> DVector<f64> {
    let free: Vec<usize> = (0..held.len()).filter(|&c| !held[c]).collect();
    let a1 = high.jacobian.select_columns(&free);
    let (nu1, projector) = damped_solve_by_svd(&a1, &high.velocity, t);
    let null = DMatrix::identity(free.len(), free.len()) - projector;
    let a2 = low.jacobian.select_columns(&free);
    let (nu2, _) = damped_solve_by_svd(&(&a2 * &null), &(&low.velocity - &a2 * &nu1), t);
    let mut nu = DVector::zeros(held.len());
    for (k, &c) in free.iter().enumerate() {
        nu[c] = nu1[k] + nu2[k];
    }
    nu
}

#[test]
fn clusters_of_small_singular_values_are_solved_by_block_iteration_and_restart_from_it() {
    // Four small singular values (C5's top level has such a cluster): numerically null
    // (s^2 about 1e-13 tr G), which one-vector inverse iteration splits off one by
    // one, and above the null level but damped (about 1e-9 tr G) and 1 % apart, which
    // it cannot separate: block iteration solves it, and the two solves after the
    // first start from its cluster.
    // On a level of more than 12 rows, null directions that one-vector iteration split
    // off one by one at a solve go to the block at the next (the third solve starts
    // from its cluster).
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let n = 24;
    let t = 0.045;
    let few = vec![3.0, 1.0, 0.4, 0.03];
    let many = vec![3.0, 2.0, 1.5, 1.0, 0.8, 0.6, 0.4, 0.3, 0.2, 0.1, 0.05, 0.03];
    for (rows, cluster, warm) in [
        (&few, [1.0e-6, 0.9e-6, 0.75e-6, 0.6e-6], 0),
        (&few, [1.0e-4, 0.99e-4, 0.98e-4, 0.97e-4], 2),
        (&many, [1.0e-6, 0.9e-6, 0.75e-6, 0.6e-6], 1),
    ] {
        let mut s = rows.clone();
        s.extend(cluster);
        let high = task_with_singular_values(&mut rng, &s, n);
        let low = random_task(&mut rng, 4, n);
        let mut solver = RecursiveTaskPriority::new();
        let mut held = vec![false; n];
        for round in 0..3 {
            if round > 0 {
                // The saturation's next solve: one more coordinate held.
                held[round + 5] = true;
            }
            let nu = solver
                .solve(&[&high, &low], &held, &DVector::zeros(n), &[t, t])
                .clone();
            let expected = two_levels_by_svd(&high, &low, &held, t);
            // Gram-based bases are accurate to eps cond(A A^T), 6e-7 for the second
            // cluster; the eigendecomposition's fallback is no closer.
            assert!(
                (&nu - &expected).norm() < 1e-6 * expected.norm(),
                "{cluster:?}, round {round}: {}",
                (&nu - &expected).norm()
            );
            for (c, _) in held.iter().enumerate().filter(|(_, h)| **h) {
                assert_eq!(nu[c], 0.0);
            }
        }
        assert_eq!(
            solver.eigendecompositions, 0,
            "{cluster:?}: the fallback was used"
        );
        assert_eq!(solver.warm_clusters, warm, "{cluster:?}");
    }
}

/// Every path of the solve, forced, and the solve as it runs (`None`).
const PATHS: [Option<SolverPath>; 5] = [
    None,
    Some(SolverPath::Undamped),
    Some(SolverPath::SingleDirection),
    Some(SolverPath::Block),
    Some(SolverPath::Eigen),
];

/// Per round, the held coordinates and the solution.
type Rounds = Vec<(Vec<bool>, DVector<f64>)>;

/// Two rounds of `tasks` (the second with one more coordinate held, as the saturation's
/// re-solve) on `path`: the solutions, and the eigendecompositions used.
fn solve_on_path(path: Option<SolverPath>, tasks: &[&Task], t: f64) -> (Rounds, usize) {
    let n = tasks[0].jacobian.ncols();
    let mut solver = RecursiveTaskPriority::new();
    if let Some(p) = path {
        solver.force_path(p);
    }
    let mut held = vec![false; n];
    let mut out = Vec::new();
    for round in 0..2 {
        if round > 0 {
            held[3] = true;
        }
        let nu = solver
            .solve(tasks, &held, &DVector::zeros(n), &vec![t; tasks.len()])
            .clone();
        out.push((held.clone(), nu));
    }
    (out, solver.eigendecompositions)
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 300,
        rng_seed: proptest::test_runner::RngSeed::Fixed(28),
        failure_persistence: None,
        ..proptest::prelude::ProptestConfig::default()
    })]

    /// Planted clusters of small singular values (damped, 1e-7 to 3e-3, spread by up to
    /// 5 %, with or without two numerically null ones) below four well-separated ones, two
    /// levels, two rounds (the second with a coordinate held): every path, forced, holds
    /// what is held and gives the solution of the forced eigendecomposition (nalgebra's
    /// symmetric eigendecomposition of each level's Gram matrix, sharing none of the
    /// iterations and splits) to `1e-6` of its norm (rounding amplified by `tr G / s^2`,
    /// up to 1e9 here); the forced eigendecomposition solves every level itself. Not
    /// against an SVD of the tasks: nalgebra's is off by up to 4e-5 (relative) on these
    /// clusters ([`two_levels_by_svd`]). Fixed seed: the same 300 cases on every run.
    #[test]
    fn every_solver_path_agrees_with_the_eigendecomposition_on_planted_clusters(
        seed in 0u64..1000,
        size in 1usize..=5,
        magnitude in proptest::sample::select(vec![1e-7, 1e-6, 1e-5, 1e-4, 3e-3]),
        spread in 0.0f64..0.05,
        with_null in proptest::bool::ANY,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = 20;
        let t = 0.045;
        let mut s = vec![3.0, 1.0, 0.4, 0.03];
        s.extend((0..size).map(|k| magnitude * (1.0 - spread * k as f64 / size as f64)));
        if with_null {
            s.extend([2e-9, 1e-9]);
        }
        let high = task_with_singular_values(&mut rng, &s, n);
        let low = random_task(&mut rng, 4, n);
        let (reference, eigen) = solve_on_path(Some(SolverPath::Eigen), &[&high, &low], t);
        proptest::prop_assert_eq!(eigen, 4);
        for path in PATHS {
            let (solutions, _) = solve_on_path(path, &[&high, &low], t);
            for ((held, nu), (_, expected)) in solutions.iter().zip(&reference) {
                let error = (nu - expected).norm();
                proptest::prop_assert!(
                    error < 1e-6 * expected.norm(),
                    "{path:?}: {error:e} against {:e}", expected.norm()
                );
                for (c, _) in held.iter().enumerate().filter(|(_, h)| **h) {
                    proptest::prop_assert_eq!(nu[c], 0.0);
                }
            }
        }
    }
}

/// Each forced path solves the level it is made for by itself, both rounds: the undamped
/// path a level far above the threshold, one-vector inverse iteration a level with two
/// numerically null directions, block iteration a damped cluster 1 % apart (which one
/// vector cannot separate). Forced onto a level it cannot certify, a path leaves it to
/// the eigendecomposition (the undamped path on the damped levels; one-vector iteration on
/// the cluster), and the result is the eigendecomposition's.
#[test]
fn each_forced_path_solves_its_own_case_and_leaves_the_others_to_the_eigendecomposition() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let n = 20;
    let t = 0.045;
    let clear = task_with_singular_values(&mut rng, &[3.0, 1.0, 0.5], n);
    let nulls = task_with_singular_values(&mut rng, &[3.0, 1.0, 0.5, 1e-9, 5e-10], n);
    let cluster = task_with_singular_values(&mut rng, &[3.0, 1.0, 1e-4, 0.99e-4, 0.98e-4], n);
    let eigen = |path, high: &Task| solve_on_path(Some(path), &[high], t).1;
    assert_eq!(eigen(SolverPath::Undamped, &clear), 0);
    assert_eq!(eigen(SolverPath::SingleDirection, &nulls), 0);
    assert_eq!(eigen(SolverPath::Block, &cluster), 0);
    assert_eq!(eigen(SolverPath::Undamped, &nulls), 2);
    assert_eq!(eigen(SolverPath::Undamped, &cluster), 2);
    assert_eq!(eigen(SolverPath::SingleDirection, &cluster), 2);
    for high in [&clear, &nulls, &cluster] {
        let (reference, _) = solve_on_path(Some(SolverPath::Eigen), &[high], t);
        for path in PATHS {
            let (solutions, _) = solve_on_path(path, &[high], t);
            for ((_, nu), (_, expected)) in solutions.iter().zip(&reference) {
                let error = (nu - expected).norm();
                assert!(error < 1e-9 * expected.norm(), "{path:?}: {error:e}");
            }
        }
    }
}
