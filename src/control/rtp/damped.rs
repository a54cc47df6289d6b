//! The damped levels of [`RecursiveTaskPriority`] without an eigendecomposition: a level
//! whose smallest singular value is below the damping threshold, or that has a few
//! numerically null directions (method.md sections 6.7 and 8.9).

use super::super::dense::{
    backward_substitute, cholesky_in_place, forward_substitute, solve_lower_columns,
};
use super::super::pinv::NULL_RELATIVE;
use super::solve::SolverPath;
use super::{
    BLOCK, CERTIFICATE_MARGIN, CLUSTER_RELATIVE, COLD_ITERATIONS, Level, NullLevels,
    RecursiveTaskPriority, WARM_ITERATIONS,
};

impl RecursiveTaskPriority {
    /// The damped level of [`RecursiveTaskPriority::solve`] without an eigendecomposition,
    /// for the cases that occur in practice: no direction of `A N` numerically null but the
    /// smallest singular value below the threshold, or a few null directions (the balance
    /// task has one; with the load held, C5's top level has four). Adds the increment to
    /// `nu_free` and the new basis rows to the basis at column `rank`, and returns their
    /// count; `None` (nothing changed) when the case is not certified, and the
    /// eigendecomposition then decides.
    ///
    /// The smallest eigenpair `(mu, x)` of `G` comes from [`Self::smallest_eigenpair`];
    /// `mu` bounds `s_min^2` from above and a factorization of `G - (mu - delta) I` from
    /// below. With no null direction (`mu - delta` above the null level):
    /// `nu += (A N)^T (G + lambda^2 I)^-1 r` and `W = L^-1 (A N)` from `G = L L^T`. With
    /// null directions (`mu` below every null level the eigendecomposition could use), the
    /// Householder reflection `H` that maps `x` to `e_1` splits one off: `B = (H A N)`
    /// without its first row spans the other directions. This is repeated on `B B^T` while
    /// its smallest eigenpair is null too, until `B B^T - null_level I` is certified
    /// positive definite; then `nu += B^T (B B^T + lambda^2 I)^-1 (H r)_rest` and
    /// `W = L_B^-1 B`. In exact arithmetic both equal the eigendecomposition's
    /// `sum_j (A N)^T u_j u_j^T r / (s_j^2 + lambda^2)` and `(A N)^T u_j / s_j` over the
    /// directions above the null level.
    ///
    /// Where one-vector inverse iteration cannot separate a cluster of small eigenvalues,
    /// block inverse iteration ([`Self::smallest_eigenspace`]) finds them together and all
    /// the null ones are split off at once; the cluster then starts the level's next solve,
    /// which skips the one-vector attempt.
    pub(super) fn damped_level(&mut self, level: Level, t2: f64, scale2: f64) -> Option<usize> {
        let m = level.rows;
        let trace: f64 = self.gram.view((0, 0), (m, m)).diagonal().sum();
        // The eigendecomposition's null level lies between these two.
        let nulls = NullLevels {
            high: NULL_RELATIVE * trace.max(scale2),
            low: NULL_RELATIVE * (trace / m as f64).max(scale2),
        };
        let (single, block) = (
            self.allows(SolverPath::SingleDirection),
            self.allows(SolverPath::Block),
        );
        if block
            && self
                .levels
                .get(level.index)
                .is_some_and(|c| c.rows == m && c.size >= 2)
        {
            if let Some(added) = self.clustered_level(level, t2, nulls, true) {
                #[cfg(test)]
                {
                    self.warm_clusters += 1;
                }
                return Some(added);
            }
            self.levels[level.index].size = 0;
        } else if block && m > 2 * BLOCK && self.memory(level.index, m).several_nulls {
            // The one-vector path split several null directions off at the last solve,
            // one inverse iteration and one failed certificate each: on a level this
            // large the block takes them at once for less (from the fixed start, as null
            // eigenvalues are far below the rest) and leaves its cluster for the next
            // solve.
            if let Some(added) = self.clustered_level(level, t2, nulls, false) {
                return Some(added);
            }
            self.levels[level.index].several_nulls = false;
        }
        if single && let Some(added) = self.single_direction_level(level, t2, nulls) {
            return Some(added);
        }
        if !block {
            return None;
        }
        self.clustered_level(level, t2, nulls, false)
    }

    /// Records whether a level's smallest eigenvalue `mu` is below the damping threshold.
    pub(super) fn remember_damping(&mut self, level: Level, mu: f64, t2: f64) {
        self.memory(level.index, level.rows).damped = mu < t2;
    }

    /// [`Self::damped_level`] with one-vector inverse iteration
    /// ([`Self::smallest_eigenpair`]), splitting null directions off one by one.
    pub(super) fn single_direction_level(
        &mut self,
        level: Level,
        t2: f64,
        nulls: NullLevels,
    ) -> Option<usize> {
        let Level {
            rows: m,
            free: nf,
            rank,
            ..
        } = level;
        let (null_low, null_high) = (nulls.low, nulls.high);
        let trace: f64 = self.gram.view((0, 0), (m, m)).diagonal().sum();
        let (mu, r) = self.smallest_eigenpair(m, null_low)?;
        let delta = (2.0 * r).max(CERTIFICATE_MARGIN * trace);
        let lambda2 = (t2 - mu).max(0.0);
        self.remember_damping(level, mu, t2);
        if mu - delta > null_high {
            return self.undivided_level(m, nf, rank, mu - delta, lambda2);
        }
        if mu + r > null_low || m < 2 {
            return None;
        }
        self.save_level(m, nf);
        let mut split = 0;
        let certified = loop {
            // H = I - beta w w^T with w = x + sign(x_1) e_1 maps x to -sign(x_1) e_1; applied
            // to the remaining rows of A N and of the residual, it leaves x's row first.
            let k = m - split;
            let w = &mut self.iterate.as_mut_slice()[..k];
            w[0] += if w[0] >= 0.0 { 1.0 } else { -1.0 };
            self.reflect(split, k, nf);
            // Gram of the other k - 1 directions, into `gram`: the trailing block of H G H.
            self.reflect_gram(k);
            split += 1;
            let k = m - split;
            if k == 0 {
                break false;
            }
            if self.all_eigenvalues_above(k, null_high) {
                break true;
            }
            match self.smallest_eigenpair(k, null_low) {
                Some((mu_k, r_k)) if mu_k + r_k <= null_low => {}
                _ => break false,
            }
        };
        if certified
            && self
                .damped_increment(m - split, nf, split, lambda2)
                .is_some()
        {
            self.append_basis(m - split, nf, split, rank, false);
            self.memory(level.index, m).several_nulls = split >= 2;
            return Some(m - split);
        }
        self.restore_level(m, nf);
        None
    }

    /// Keeps `A N` and the residual of an `m`-row level, for [`Self::restore_level`] to
    /// undo a split that fails.
    pub(super) fn save_level(&mut self, m: usize, nf: usize) {
        self.saved_t
            .view_mut((0, 0), (nf, m))
            .copy_from(&self.projected_t.view((0, 0), (nf, m)));
        self.saved_residual
            .rows_mut(0, m)
            .copy_from(&self.residual.rows(0, m));
    }

    /// Restores `A N`, the residual and `G` as [`Self::save_level`] kept them.
    pub(super) fn restore_level(&mut self, m: usize, nf: usize) {
        self.projected_t
            .view_mut((0, 0), (nf, m))
            .copy_from(&self.saved_t.view((0, 0), (nf, m)));
        self.residual
            .rows_mut(0, m)
            .copy_from(&self.saved_residual.rows(0, m));
        let pt = self.projected_t.view((0, 0), (nf, m));
        self.gram
            .view_mut((0, 0), (m, m))
            .gemm_tr(1.0, &pt, &pt, 0.0);
    }

    /// [`Self::damped_level`] with block inverse iteration ([`Self::smallest_eigenspace`]),
    /// from the level's cluster at its previous solve (`warm`) or from a fixed start. The
    /// Ritz pairs below the null level are split off at once, each by the Householder
    /// reflection that maps it to the first of the remaining rows (the other Ritz vectors,
    /// orthogonal to it, reflected with them); the rest is certified and solved as in
    /// [`Self::single_direction_level`]. On success the cluster (the Ritz vectors below
    /// [`CLUSTER_RELATIVE`] of `tr G`, and one more) is kept for the next solve.
    pub(super) fn clustered_level(
        &mut self,
        level: Level,
        t2: f64,
        nulls: NullLevels,
        warm: bool,
    ) -> Option<usize> {
        let Level {
            rows: m,
            free: nf,
            rank,
            index,
        } = level;
        let b = if warm {
            self.levels[index].size
        } else {
            BLOCK.min(m)
        };
        if b < 2 {
            return None;
        }
        let iterations = if warm {
            WARM_ITERATIONS
        } else {
            COLD_ITERATIONS
        };
        let start = warm.then_some(index);
        let (mu, r, split) = self.smallest_eigenspace(m, nulls, b, start, iterations)?;
        let trace: f64 = self.gram.view((0, 0), (m, m)).diagonal().sum();
        let small = self.ritz[..b - 1]
            .iter()
            .take_while(|(theta, _)| *theta <= CLUSTER_RELATIVE * trace)
            .count();
        let keep = if small == 0 { 0 } else { (small + 1).min(b) };
        let delta = (2.0 * r).max(CERTIFICATE_MARGIN * trace);
        let lambda2 = (t2 - mu).max(0.0);
        self.remember_damping(level, mu, t2);
        if split == 0 {
            if mu - delta <= nulls.high {
                return None;
            }
            let added = self.undivided_level(m, nf, rank, mu - delta, lambda2)?;
            self.keep_cluster(index, m, keep);
            return Some(added);
        }
        if split >= m {
            return None;
        }
        // Kept before the split reflects the Ritz vectors.
        self.keep_cluster(index, m, keep);
        self.save_level(m, nf);
        self.split_ritz_vectors(m, nf, split);
        let k = m - split;
        if !(self.all_eigenvalues_above(k, nulls.high)
            && self.damped_increment(k, nf, split, lambda2).is_some())
        {
            self.restore_level(m, nf);
            self.levels[index].size = 0;
            return None;
        }
        self.append_basis(k, nf, split, rank, false);
        Some(k)
    }

    /// A damped level with no null direction: certified by a factorization of
    /// `G - sigma I` (`sigma` below the smallest eigenvalue's bound and above the null
    /// level), then `nu += (A N)^T (G + lambda^2 I)^-1 r` and `W = L^-1 (A N)` from
    /// `G = L L^T` (the inverse iteration's factor when it was `G`'s own). Returns the rows
    /// added to the basis, `None` (nothing changed) when the certificate fails.
    pub(super) fn undivided_level(
        &mut self,
        m: usize,
        nf: usize,
        rank: usize,
        sigma: f64,
        lambda2: f64,
    ) -> Option<usize> {
        if !self.all_eigenvalues_above(m, sigma) {
            return None;
        }
        self.damped_increment(m, nf, 0, lambda2)?;
        let factored = self.factor_is_gram;
        self.append_basis(m, nf, 0, rank, factored);
        Some(m)
    }

    /// `nu += B^T (B B^T + lambda^2 I)^-1 r` with `B^T` the `k` columns of `projected_t`
    /// from `first` on, its Gram matrix in `gram` and `r` the residual rows from `first`;
    /// `None` (nothing changed) when `B B^T + lambda^2 I` does not factor.
    pub(super) fn damped_increment(
        &mut self,
        k: usize,
        nf: usize,
        first: usize,
        lambda2: f64,
    ) -> Option<()> {
        let mut shifted = self.shifted.view_mut((0, 0), (k, k));
        shifted.copy_from(&self.gram.view((0, 0), (k, k)));
        for i in 0..k {
            shifted[(i, i)] += lambda2;
        }
        if !cholesky_in_place(&mut self.shifted, k) {
            return None;
        }
        let y = &mut self.work.as_mut_slice()[..k];
        y.copy_from_slice(&self.residual.as_slice()[first..first + k]);
        forward_substitute(&self.shifted, k, y);
        backward_substitute(&self.shifted, k, y);
        let b_t = self.projected_t.view((0, first), (nf, k));
        self.nu_free
            .rows_mut(0, nf)
            .gemv(1.0, &b_t, &self.work.rows(0, k), 1.0);
        Some(())
    }

    /// Appends `W^T = B^T L^-T` (`B B^T = L L^T`, `B^T` the `k` columns of `projected_t` from
    /// `first` on, its Gram matrix in `gram`) to the basis at column `rank`; `W` has
    /// orthonormal rows spanning the row space of `B`. `factored`: `factor` holds `L`
    /// already.
    pub(super) fn append_basis(
        &mut self,
        k: usize,
        nf: usize,
        first: usize,
        rank: usize,
        factored: bool,
    ) {
        if !factored {
            let mut f = self.factor.view_mut((0, 0), (k, k));
            f.copy_from(&self.gram.view((0, 0), (k, k)));
            let factored = cholesky_in_place(&mut self.factor, k);
            debug_assert!(factored, "certified positive definite before");
        }
        let ld = self.projected_t.nrows();
        let data = &mut self.projected_t.as_mut_slice()[first * ld..];
        solve_lower_columns(&self.factor, k, data, ld, nf);
        let wt = self.projected_t.view((0, first), (nf, k));
        self.basis.view_mut((0, rank), (nf, k)).copy_from(&wt);
        wt.transpose_to(&mut self.basis_t.view_mut((rank, 0), (k, nf)));
    }
}
