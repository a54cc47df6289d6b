//! The solve of [`RecursiveTaskPriority`]: level by level, the task projected into the
//! null space of the levels above, then the undamped Cholesky path, the damped paths of
//! `damped.rs`, or the eigendecomposition when neither certifies its case.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::super::dense::cholesky_in_place;
use super::super::pinv::NULL_RELATIVE;
use super::super::task::Task;
use super::{Level, RecursiveTaskPriority};

impl RecursiveTaskPriority {
    /// Solves `tasks` (highest priority first) with the coordinates where `held` is true
    /// held at `held_velocity` (zero elsewhere) and returns the generalized velocity; task
    /// `k` is damped below its own threshold `thresholds[k]` (one per task).
    pub fn solve(
        &mut self,
        tasks: &[&Task],
        held: &[bool],
        held_velocity: &DVector<f64>,
        thresholds: &[f64],
    ) -> &DVector<f64> {
        debug_assert_eq!(tasks.len(), thresholds.len());
        let dim = held.len();
        let rows = tasks.iter().map(|t| t.velocity.len()).max().unwrap_or(0);
        self.reserve(dim, rows);
        self.free.clear();
        self.free.extend((0..dim).filter(|&c| !held[c]));
        let nf = self.free.len();
        self.nu_free.fill(0.0);
        let mut rank = 0;
        for (index, (task, threshold)) in tasks.iter().zip(thresholds).enumerate() {
            let m = task.velocity.len();
            if m == 0 || nf == 0 {
                continue;
            }
            let level = Level {
                rows: m,
                free: nf,
                rank,
                index,
            };
            rank += self.solve_level(task, level, held_velocity, threshold * threshold);
        }
        self.nu.copy_from(held_velocity);
        for (jf, &c) in self.free.iter().enumerate() {
            self.nu[c] += self.nu_free[jf];
        }
        &self.nu
    }

    /// One level: `task` projected ([`Self::project_level`]), then solved by the first path
    /// that certifies its case (undamped, damped without an eigendecomposition, the
    /// eigendecomposition), its increment added to `nu_free` and its basis rows to the
    /// basis; returns the rows added. `t2` is the squared damping threshold.
    fn solve_level(
        &mut self,
        task: &Task,
        level: Level,
        held_velocity: &DVector<f64>,
        t2: f64,
    ) -> usize {
        let m = level.rows;
        self.project_level(task, level, held_velocity);
        let scale2 = task.jacobian.norm_squared();
        if self.allows(SolverPath::Undamped) && self.undamped_level(level, t2, scale2) {
            return m;
        }
        if (self.allows(SolverPath::SingleDirection) || self.allows(SolverPath::Block))
            && let Some(added) = self.damped_level(level, t2, scale2)
        {
            return added;
        }
        self.eigen_level(level, t2, scale2)
    }

    /// The task's columns of the free coordinates `A` into `reduced`, its residual
    /// `xdot - A_full nu_h - A nu_free` into `residual`, `A N = A - (A Q) Q^T` into
    /// `projected` (and transposed into `projected_t`) and `G = (A N)(A N)^T` into `gram`.
    fn project_level(&mut self, task: &Task, level: Level, held_velocity: &DVector<f64>) {
        let Level {
            rows: m,
            free: nf,
            rank,
            ..
        } = level;
        for (jf, &c) in self.free.iter().enumerate() {
            self.reduced
                .view_mut((0, jf), (m, 1))
                .copy_from(&task.jacobian.column(c));
        }
        let a = self.reduced.view((0, 0), (m, nf));
        let mut residual = self.residual.rows_mut(0, m);
        residual.copy_from(&task.velocity);
        residual.gemv(-1.0, &task.jacobian, held_velocity, 1.0);
        residual.gemv(-1.0, &a, &self.nu_free.rows(0, nf), 1.0);
        let mut p = self.projected.view_mut((0, 0), (m, nf));
        p.copy_from(&a);
        if rank > 0 {
            let mut aq = self.aq.view_mut((0, 0), (m, rank));
            aq.gemm(1.0, &a, &self.basis.view((0, 0), (nf, rank)), 0.0);
            p.gemm(-1.0, &aq, &self.basis_t.view((0, 0), (rank, nf)), 1.0);
        }
        let mut pt = self.projected_t.view_mut((0, 0), (nf, m));
        p.transpose_to(&mut pt);
        let mut g = self.gram.view_mut((0, 0), (m, m));
        g.gemm(1.0, &p, &pt, 0.0);
    }

    /// The undamped level, when `G - t^2 I` is positive definite (the damping is off and
    /// no direction is numerically null): `G = L L^T`, `W = L^-1 (A N)`, `z = L^-1 r`,
    /// `nu += W^T z`, `Q <- [Q, W^T]`. A level damped at its last solve is tried only when
    /// the damped paths found it undamped since (they compute the undamped solution too,
    /// with `lambda = 0`). `false` (nothing changed) when the case does not hold.
    fn undamped_level(&mut self, level: Level, t2: f64, scale2: f64) -> bool {
        let Level {
            rows: m,
            free: nf,
            rank,
            index,
        } = level;
        let trace: f64 = self.gram.view((0, 0), (m, m)).diagonal().sum();
        let null_level = NULL_RELATIVE * trace.max(scale2).max(0.0);
        let damped = self.memory(index, m).damped;
        if t2 <= null_level || damped {
            return false;
        }
        let g = self.gram.view((0, 0), (m, m));
        let mut f = self.factor.view_mut((0, 0), (m, m));
        f.copy_from(&g);
        for i in 0..m {
            f[(i, i)] -= t2;
        }
        if !cholesky_in_place(&mut self.factor, m) {
            return false;
        }
        self.factor.view_mut((0, 0), (m, m)).copy_from(&g);
        if !cholesky_in_place(&mut self.factor, m) {
            return false;
        }
        self.memory(index, m).damped = false;
        self.append_basis(m, nf, 0, rank, true);
        let z = &mut self.residual.as_mut_slice()[..m];
        super::super::dense::solve_lower_columns(&self.factor, m, z, 1, 1);
        let wt = self.projected_t.view((0, 0), (nf, m));
        self.nu_free
            .rows_mut(0, nf)
            .gemv(1.0, &wt, &self.residual.rows(0, m), 1.0);
        true
    }

    /// The fallback: `G = U diag(s^2) U^T`, `nu += (A N)^T U diag(1 / (s^2 + lambda^2))
    /// U^T r` over the directions above the null level (as
    /// [`damped_pinv`](crate::control::damped_pinv)), `Q <- [Q, (A N)^T u / s]`; returns
    /// the rows added.
    fn eigen_level(&mut self, level: Level, t2: f64, scale2: f64) -> usize {
        let Level {
            rows: m,
            free: nf,
            mut rank,
            index,
        } = level;
        #[cfg(test)]
        {
            self.eigendecompositions += 1;
        }
        let eig = SymmetricEigen::new(self.gram.view((0, 0), (m, m)).clone_owned());
        let s2_min = eig.eigenvalues.min().max(0.0);
        self.memory(index, m).damped = s2_min < t2;
        let null_level = NULL_RELATIVE * eig.eigenvalues.max().max(scale2).max(0.0);
        let lambda2 = if s2_min < t2 { t2 - s2_min } else { 0.0 };
        let mut coeff = self.work.rows_mut(0, m);
        coeff.gemv_tr(1.0, &eig.eigenvectors, &self.residual.rows(0, m), 0.0);
        for (j, c) in coeff.iter_mut().enumerate() {
            let s2 = eig.eigenvalues[j].max(0.0);
            let d = s2 + lambda2;
            *c *= if s2 > null_level && d > 0.0 {
                1.0 / d
            } else {
                0.0
            };
        }
        let mut dir = self.residual.rows_mut(0, m);
        dir.gemv(1.0, &eig.eigenvectors, &coeff, 0.0);
        let pt = self.projected_t.view((0, 0), (nf, m));
        self.nu_free.rows_mut(0, nf).gemv(1.0, &pt, &dir, 1.0);
        let first = rank;
        for (j, s2) in eig.eigenvalues.iter().enumerate() {
            if *s2 > null_level && *s2 > 0.0 {
                let mut v = self.basis.view_mut((0, rank), (nf, 1));
                v.gemm(1.0 / s2.sqrt(), &pt, &eig.eigenvectors.column(j), 0.0);
                v.transpose_to(&mut self.basis_t.view_mut((rank, 0), (1, nf)));
                rank += 1;
            }
        }
        rank - first
    }
}

/// The paths of a level's solve, in the order they are tried.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum SolverPath {
    /// `G - t^2 I` factors: no damping, no null direction.
    Undamped,
    /// Damped, or with null directions, by one-vector inverse iteration, null directions
    /// split off one by one.
    SingleDirection,
    /// Damped, or with null directions, by block inverse iteration, from the level's last
    /// cluster or from a fixed start.
    Block,
    /// The symmetric eigendecomposition of `G` (always tried last; named for the tests).
    #[cfg(test)]
    Eigen,
}

impl RecursiveTaskPriority {
    /// Whether the solve may try `path`: always, outside the tests.
    #[cfg(not(test))]
    pub(super) fn allows(&self, _: SolverPath) -> bool {
        true
    }

    /// Whether the solve may try `path`: every path unless a test forced one (the
    /// eigendecomposition then still catches what the forced path cannot certify).
    #[cfg(test)]
    pub(super) fn allows(&self, path: SolverPath) -> bool {
        self.forced_path.is_none_or(|forced| forced == path)
    }

    /// Forces every level onto `path` (tests only).
    #[cfg(test)]
    pub(super) fn force_path(&mut self, path: SolverPath) {
        self.forced_path = Some(path);
    }
}

/// Recursive task priority for a one-off problem (see [`RecursiveTaskPriority`]):
/// `P0` the identity, or a diagonal selection of the free coordinates (diagonal 1) when
/// some are held still (diagonal 0).
pub fn recursive_task_priority(tasks: &[Task], p0: &DMatrix<f64>, threshold: f64) -> DVector<f64> {
    let held: Vec<bool> = p0.diagonal().iter().map(|&d| d == 0.0).collect();
    let refs: Vec<&Task> = tasks.iter().collect();
    RecursiveTaskPriority::new()
        .solve(
            &refs,
            &held,
            &DVector::zeros(held.len()),
            &vec![threshold; refs.len()],
        )
        .clone()
}
