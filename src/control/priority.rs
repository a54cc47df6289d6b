//! Composition of prioritized velocity tasks by recursive task priority (the default,
//! method.md section 6; its measured effect in section 8); the paper's literal eqs. 10-12
//! are in `literal.rs`.

use nalgebra::{DMatrix, DVector};

use nalgebra::SymmetricEigen;

use super::dense::{backward_substitute, cholesky_in_place, forward_substitute};
use super::pinv::NULL_RELATIVE;
use super::task::Task;

/// Recursive task priority, highest priority first, over the free coordinates of a
/// generalized velocity (the others held at given velocities `nu_h`):
/// `nu_k = nu_{k-1} + (A_k N_{k-1})^+ (xdot_k - A_k nu_h - A_k nu_{k-1})`,
/// `N_k = N_{k-1} - (A_k N_{k-1})^# (A_k N_{k-1})`, from `nu_0 = 0` and `N_0 = I` on the
/// free coordinates; the result is `nu_k + nu_h`. `^+` is the damped inverse of
/// [`damped_pinv`](super::damped_pinv) and `^#` the exact, rank-revealing one of
/// [`row_space_projector`](super::row_space_projector) (a
/// lower task never disturbs a higher one, even where damping is on), each with the null
/// level relative to the task's own scale `||A_k||_F^2` before projection.
///
/// The work is done without `n x n` matrices: the held columns are dropped before the
/// solve, and the null space is kept as `N_k = I - Q_k Q_k^T` with `Q_k` the orthonormal
/// basis of the row spaces solved so far, so that `A_k N_{k-1} = A_k - (A_k Q) Q^T` (m x
/// free) and every inverse goes through the m x m Gram matrix `G = (A_k N)(A_k N)^T`. When
/// `G - lambda_t^2 I` is positive definite (`lambda_t` the damping threshold: the damping
/// is off and no direction is numerically null) its Cholesky factor `G = L L^T` gives both
/// the inverse, `(A_k N)^+ r = W^T L^-1 r` with `W = L^-1 (A_k N)`, and the new basis rows
/// `W` (orthonormal: `W W^T = I`). When the damping is on, the smallest eigenvalue of `G`
/// is found by inverse iteration and certified by a second factorization, and the damped
/// inverse and the basis again come from Cholesky factors; numerically null directions
/// (the balance task has one, C5's top level four) are split off first, one by one, by
/// Householder reflections. A cluster of small eigenvalues that one-vector inverse
/// iteration cannot separate (C5's top level has four) is iterated as a block, its null
/// members split off at once, and the cluster starts the level's next solve (the
/// saturation's re-solves and the next control step). Only the remaining cases (an
/// eigenvalue that neither can certify) go through the symmetric eigendecomposition of `G`, which
/// applies the damping and the null level of [`damped_pinv`](super::damped_pinv) direction by direction. All
/// paths compute the same quantity; they differ by rounding, amplified in directions
/// whose singular value is within a few orders of magnitude of the null level. A reused
/// solver allocates nothing outside the eigendecomposition once its buffers have their
/// size, except for the block's Rayleigh-Ritz step (a `b x b` eigendecomposition, `b <= 6`).
#[derive(Debug, Clone)]
pub struct RecursiveTaskPriority {
    free: Vec<usize>,
    nu_free: DVector<f64>,
    basis: DMatrix<f64>,
    basis_t: DMatrix<f64>,
    reduced: DMatrix<f64>,
    aq: DMatrix<f64>,
    projected: DMatrix<f64>,
    projected_t: DMatrix<f64>,
    gram: DMatrix<f64>,
    factor: DMatrix<f64>,
    residual: DVector<f64>,
    work: DVector<f64>,
    iterate: DVector<f64>,
    image: DVector<f64>,
    shifted: DMatrix<f64>,
    saved_t: DMatrix<f64>,
    saved_residual: DVector<f64>,
    nu: DVector<f64>,
    block: DMatrix<f64>,
    block_image: DMatrix<f64>,
    block_next: DMatrix<f64>,
    ritz: Vec<(f64, f64)>,
    /// What each level's last solve found, by level index.
    levels: Vec<LevelMemory>,
    /// Whether `factor` holds the Cholesky factor of `G` itself (not shifted), as
    /// [`RecursiveTaskPriority::factor_for_inverse_iteration`] left it.
    factor_is_gram: bool,
    /// Levels solved by the eigendecomposition (the fallback), counted for the tests.
    #[cfg(test)]
    eigendecompositions: usize,
    /// Levels solved by block inverse iteration from a level's previous cluster.
    #[cfg(test)]
    warm_clusters: usize,
}

impl Default for RecursiveTaskPriority {
    fn default() -> Self {
        RecursiveTaskPriority::new()
    }
}

/// Inverse iterations [`RecursiveTaskPriority`] spends on the smallest eigenvalue of a
/// Gram matrix before it leaves the work to the symmetric eigendecomposition.
const INVERSE_ITERATIONS: usize = 40;

/// Residual `||G x - mu x||`, relative to `tr G`, at which inverse iteration has reached
/// rounding level.
const ROUNDING_RESIDUAL: f64 = 1e-14;

/// Margin, relative to `tr G`, below the Rayleigh quotient at which the smallest eigenvalue
/// is certified (a factorization closer to it could fail by rounding alone).
const CERTIFICATE_MARGIN: f64 = 1e-13;

/// Ratio of successive inverse-iteration residuals above which the iteration has stopped
/// converging (inside a cluster of numerically null eigenvalues, whose members it cannot
/// tell apart).
const STAGNATION: f64 = 0.5;

/// Largest number of eigenpairs [`RecursiveTaskPriority`] iterates on at once, for a
/// cluster of small eigenvalues that one-vector inverse iteration cannot separate (C5's
/// top level has four numerically null ones, and the block keeps one more as a guard).
const BLOCK: usize = 6;

/// Block inverse iterations from a cluster found at the level's previous solve (the
/// cluster moves little from one solve to the next: a held joint removes a column, which
/// leaves a null direction null, and a control step moves the robot a little).
const WARM_ITERATIONS: usize = 4;

/// Block inverse iterations from a fixed start, when one-vector inverse iteration failed.
const COLD_ITERATIONS: usize = 12;

/// Residual, relative to `tr G`, at which the smallest Ritz value of a block with no null
/// direction is settled: the certificate then bounds `s_min^2` within `2e-12 tr G` of it,
/// and the damping `lambda^2 = t^2 - s_min^2` moves by at most as much (the other Ritz
/// values of such a block are not used once they are clearly above the null level).
const RITZ_RESIDUAL: f64 = 1e-12;

/// Eigenvalues below this fraction of `tr G` belong to a level's cluster of small
/// eigenvalues, whose eigenvectors start the level's next solve.
const CLUSTER_RELATIVE: f64 = 1e-6;

/// One level of a solve: its row count, the free coordinates, the basis size before it and
/// its index in the hierarchy.
#[derive(Debug, Clone, Copy)]
struct Level {
    rows: usize,
    free: usize,
    rank: usize,
    index: usize,
}

/// The null levels between which the eigendecomposition's lies (relative to the level's
/// scale): a Ritz value below `low` (with its residual) is null for it, one above `high`
/// is not.
#[derive(Debug, Clone, Copy)]
struct NullLevels {
    low: f64,
    high: f64,
}

/// What a level's last solve found, from which its next solve starts: whether its
/// smallest eigenvalue was below the damping threshold, and the invariant subspace of a
/// cluster of small eigenvalues.
#[derive(Debug, Clone)]
struct LevelMemory {
    /// Rows of the level (the memory is used only when the level keeps its size).
    rows: usize,
    /// The smallest eigenvalue of `G` was below the damping threshold (the undamped
    /// Cholesky path is then not tried first).
    damped: bool,
    /// One-vector inverse iteration split two or more null directions off (the block is
    /// then tried first).
    several_nulls: bool,
    /// Eigenvectors kept (the cluster and one guard), 0 when there is no cluster.
    size: usize,
    /// The eigenvectors, in the first `size` columns.
    vectors: DMatrix<f64>,
}

impl RecursiveTaskPriority {
    /// An empty solver; its buffers grow to the problem's size at the first solve.
    pub fn new() -> RecursiveTaskPriority {
        RecursiveTaskPriority {
            free: Vec::new(),
            nu_free: DVector::zeros(0),
            basis: DMatrix::zeros(0, 0),
            basis_t: DMatrix::zeros(0, 0),
            reduced: DMatrix::zeros(0, 0),
            aq: DMatrix::zeros(0, 0),
            projected: DMatrix::zeros(0, 0),
            projected_t: DMatrix::zeros(0, 0),
            gram: DMatrix::zeros(0, 0),
            factor: DMatrix::zeros(0, 0),
            residual: DVector::zeros(0),
            work: DVector::zeros(0),
            iterate: DVector::zeros(0),
            image: DVector::zeros(0),
            shifted: DMatrix::zeros(0, 0),
            saved_t: DMatrix::zeros(0, 0),
            saved_residual: DVector::zeros(0),
            nu: DVector::zeros(0),
            block: DMatrix::zeros(0, 0),
            block_image: DMatrix::zeros(0, 0),
            block_next: DMatrix::zeros(0, 0),
            ritz: Vec::with_capacity(BLOCK),
            levels: Vec::new(),
            factor_is_gram: false,
            #[cfg(test)]
            eigendecompositions: 0,
            #[cfg(test)]
            warm_clusters: 0,
        }
    }

    fn reserve(&mut self, dim: usize, rows: usize) {
        let grow = |m: &mut DMatrix<f64>, r: usize, c: usize| {
            if m.nrows() < r || m.ncols() < c {
                *m = DMatrix::zeros(r.max(m.nrows()), c.max(m.ncols()));
            }
        };
        grow(&mut self.basis, dim, dim);
        grow(&mut self.basis_t, dim, dim);
        grow(&mut self.reduced, rows, dim);
        grow(&mut self.aq, rows, dim);
        grow(&mut self.projected, rows, dim);
        grow(&mut self.projected_t, dim, rows);
        grow(&mut self.saved_t, dim, rows);
        grow(&mut self.gram, rows, rows);
        grow(&mut self.factor, rows, rows);
        for (v, n) in [
            (&mut self.nu_free, dim),
            (&mut self.residual, rows),
            (&mut self.work, rows),
            (&mut self.saved_residual, rows),
        ] {
            if v.len() < n {
                *v = DVector::zeros(n);
            }
        }
        if self.nu.len() != dim {
            self.nu = DVector::zeros(dim);
        }
        for (v, n) in [(&mut self.iterate, rows), (&mut self.image, rows.max(dim))] {
            if v.len() < n {
                *v = DVector::zeros(n);
            }
        }
        grow(&mut self.shifted, rows, rows);
        grow(&mut self.block, rows, BLOCK);
        grow(&mut self.block_image, rows, BLOCK);
        grow(&mut self.block_next, rows, BLOCK);
        if self.free.capacity() < dim {
            self.free.reserve(dim);
        }
    }

    /// The factor `L L^T` of `G` (the leading `m x m` block of `gram`) into `factor`, or of
    /// `G + null_low I` when `G` itself does not factor (numerically singular); `false`
    /// when neither does. Records which in `factor_is_gram`.
    fn factor_for_inverse_iteration(&mut self, m: usize, null_low: f64) -> bool {
        let g = self.gram.view((0, 0), (m, m));
        self.factor.view_mut((0, 0), (m, m)).copy_from(&g);
        self.factor_is_gram = cholesky_in_place(&mut self.factor, m);
        if self.factor_is_gram {
            return true;
        }
        let mut f = self.factor.view_mut((0, 0), (m, m));
        f.copy_from(&g);
        for i in 0..m {
            f[(i, i)] += null_low;
        }
        null_low > 0.0 && cholesky_in_place(&mut self.factor, m)
    }

    /// The smallest eigenvalue `mu` of the Gram matrix `G` (m x m, in `gram`) and the
    /// residual `||G x - mu x||` of its unit eigenvector `x` (left in `iterate`), by inverse
    /// iteration with the factor `G = L L^T` (left in `factor`; `G + null_low I` when `G`
    /// itself does not factor, as when it is numerically singular). Returns when the
    /// residual reaches rounding level (`1e-14 tr G`), or, for a direction inside a cluster
    /// of numerically null eigenvalues (where the iteration cannot separate the cluster
    /// and the residual stagnates at the cluster's width), when `mu + r <= null_low` and
    /// the residual fell by less than [`STAGNATION`] in one iteration. `None` when neither
    /// factor exists, when the residual's rate of decrease cannot reach rounding level in
    /// the iterations left of [`INVERSE_ITERATIONS`], or when neither test holds after
    /// them. `mu` is a Rayleigh quotient, so `mu >= s_min^2`, and some eigenvalue lies
    /// within the residual of it.
    fn smallest_eigenpair(&mut self, m: usize, null_low: f64) -> Option<(f64, f64)> {
        if !self.factor_for_inverse_iteration(m, null_low) {
            return None;
        }
        let g = self.gram.view((0, 0), (m, m));
        let trace: f64 = g.diagonal().sum();
        let x = &mut self.iterate.as_mut_slice()[..m];
        x.fill(1.0 / (m as f64).sqrt());
        let mut previous = f64::INFINITY;
        for iteration in 1..=INVERSE_ITERATIONS {
            forward_substitute(&self.factor, m, x);
            backward_substitute(&self.factor, m, x);
            let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(norm.is_finite() && norm > 0.0) {
                return None;
            }
            x.iter_mut().for_each(|v| *v /= norm);
            let gx = &mut self.image.as_mut_slice()[..m];
            for (i, out) in gx.iter_mut().enumerate() {
                *out = (0..m).map(|k| g[(i, k)] * x[k]).sum();
            }
            let mu: f64 = x.iter().zip(gx.iter()).map(|(a, b)| a * b).sum();
            let r = x
                .iter()
                .zip(gx.iter())
                .map(|(a, b)| (b - mu * a).powi(2))
                .sum::<f64>()
                .sqrt();
            let target = ROUNDING_RESIDUAL * trace;
            if r <= target || (mu + r <= null_low && r > STAGNATION * previous) {
                return Some((mu, r));
            }
            // The residual falls geometrically, by the ratio of the two smallest
            // eigenvalues; stop when that rate cannot reach rounding level in the
            // iterations left (a cluster of small eigenvalues: the eigendecomposition
            // separates it at less cost than the iterations would).
            let rate = r / previous;
            if iteration >= 2
                && (rate >= 1.0
                    || (target / r).ln() / rate.ln() > (INVERSE_ITERATIONS - iteration) as f64)
            {
                return None;
            }
            previous = r;
        }
        None
    }

    /// Whether `G - sigma I` (`G` the leading `m x m` block of `gram`) is positive
    /// definite, i.e. every eigenvalue of `G` exceeds `sigma`; uses `shifted`.
    fn all_eigenvalues_above(&mut self, m: usize, sigma: f64) -> bool {
        let mut shifted = self.shifted.view_mut((0, 0), (m, m));
        shifted.copy_from(&self.gram.view((0, 0), (m, m)));
        for i in 0..m {
            shifted[(i, i)] -= sigma;
        }
        cholesky_in_place(&mut self.shifted, m)
    }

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
    fn damped_level(&mut self, level: Level, t2: f64, scale2: f64) -> Option<usize> {
        let m = level.rows;
        let trace: f64 = self.gram.view((0, 0), (m, m)).diagonal().sum();
        // The eigendecomposition's null level lies between these two.
        let nulls = NullLevels {
            high: NULL_RELATIVE * trace.max(scale2),
            low: NULL_RELATIVE * (trace / m as f64).max(scale2),
        };
        if self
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
        } else if m > 2 * BLOCK && self.memory(level.index, m).several_nulls {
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
        if let Some(added) = self.single_direction_level(level, t2, nulls) {
            return Some(added);
        }
        self.clustered_level(level, t2, nulls, false)
    }

    /// Records whether a level's smallest eigenvalue `mu` is below the damping threshold.
    fn remember_damping(&mut self, level: Level, mu: f64, t2: f64) {
        self.memory(level.index, level.rows).damped = mu < t2;
    }

    /// [`Self::damped_level`] with one-vector inverse iteration
    /// ([`Self::smallest_eigenpair`]), splitting null directions off one by one.
    fn single_direction_level(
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
    fn save_level(&mut self, m: usize, nf: usize) {
        self.saved_t
            .view_mut((0, 0), (nf, m))
            .copy_from(&self.projected_t.view((0, 0), (nf, m)));
        self.saved_residual
            .rows_mut(0, m)
            .copy_from(&self.residual.rows(0, m));
    }

    /// Restores `A N`, the residual and `G` as [`Self::save_level`] kept them.
    fn restore_level(&mut self, m: usize, nf: usize) {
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
    fn clustered_level(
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
    fn undivided_level(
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

    /// The memory of level `index`, emptied when the level had another size.
    fn memory(&mut self, index: usize, m: usize) -> &mut LevelMemory {
        while self.levels.len() <= index {
            self.levels.push(LevelMemory {
                rows: 0,
                damped: false,
                several_nulls: false,
                size: 0,
                vectors: DMatrix::zeros(0, 0),
            });
        }
        let memory = &mut self.levels[index];
        if memory.rows != m {
            memory.rows = m;
            memory.damped = false;
            memory.several_nulls = false;
            memory.size = 0;
        }
        memory
    }

    /// Copies the first `size` columns of `block` into the cluster of level `index`.
    fn keep_cluster(&mut self, index: usize, m: usize, size: usize) {
        self.memory(index, m);
        let cluster = &mut self.levels[index];
        if cluster.vectors.nrows() < m || cluster.vectors.ncols() < BLOCK {
            cluster.vectors = DMatrix::zeros(m.max(cluster.vectors.nrows()), BLOCK);
        }
        cluster.size = size;
        cluster
            .vectors
            .view_mut((0, 0), (m, size))
            .copy_from(&self.block.view((0, 0), (m, size)));
    }

    /// Splits the first `count` Ritz vectors (columns of `block`, orthonormal) off the
    /// `m`-row level: for each in turn, the Householder reflection that maps it to the
    /// first remaining row is applied to the rows of `A N`, the residual and `G`
    /// ([`Self::reflect`], [`Self::reflect_gram`]) and to the Ritz vectors still to split,
    /// which lose their first entry (zero up to rounding, by orthogonality).
    fn split_ritz_vectors(&mut self, m: usize, nf: usize, count: usize) {
        let ld = self.block.nrows();
        for s in 0..count {
            let k = m - s;
            let data = self.block.as_mut_slice();
            let x = &data[s * ld..s * ld + k];
            let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
            let w = &mut self.iterate.as_mut_slice()[..k];
            for (wi, xi) in w.iter_mut().zip(x) {
                *wi = xi / norm;
            }
            w[0] += if w[0] >= 0.0 { 1.0 } else { -1.0 };
            let beta = 2.0 / w.iter().map(|v| v * v).sum::<f64>();
            for j in s + 1..count {
                let col = &mut data[j * ld..j * ld + k];
                let t = beta * w.iter().zip(col.iter()).map(|(a, b)| a * b).sum::<f64>();
                for (ci, wi) in col.iter_mut().zip(w.iter()) {
                    *ci -= t * wi;
                }
                col.copy_within(1..k, 0);
            }
            self.reflect(s, k, nf);
            self.reflect_gram(k);
        }
    }

    /// The `b` smallest eigenpairs of `G` (the leading `m x m` block of `gram`) by block
    /// inverse iteration with Rayleigh-Ritz: `Y = G^-1 X` (with the factor of
    /// [`Self::factor_for_inverse_iteration`]), orthonormalized, `H = Y^T G Y = V Theta
    /// V^T`, `X <- Y V`. Starts from the cluster of level `start` or, without one, from
    /// the first `b` cosine vectors `x_j(i) = cos(pi j (i + 1/2) / m)`. Leaves the Ritz
    /// vectors in the first `b` columns of `block`, ascending, and their values and
    /// residuals `||G x - theta x||` in `ritz`. Returns `(theta_1, r_1, nulls)`, `nulls`
    /// the leading Ritz pairs with `theta + r <= null_low`, once every pair but the last
    /// (the guard, which converges slowest) has its residual at rounding level
    /// (`1e-14 tr G`) or is null and no longer converging (as in
    /// [`Self::smallest_eigenpair`]); `None` when the factor does not exist or the
    /// iterations run out first.
    fn smallest_eigenspace(
        &mut self,
        m: usize,
        nulls: NullLevels,
        b: usize,
        start: Option<usize>,
        iterations: usize,
    ) -> Option<(f64, f64, usize)> {
        let null_low = nulls.low;
        let trace: f64 = self.gram.view((0, 0), (m, m)).diagonal().sum();
        let ld = self.block.nrows();
        match start {
            Some(index) => self
                .block
                .view_mut((0, 0), (m, b))
                .copy_from(&self.levels[index].vectors.view((0, 0), (m, b))),
            None => {
                for j in 0..b {
                    for i in 0..m {
                        self.block[(i, j)] =
                            (std::f64::consts::PI * j as f64 * (i as f64 + 0.5) / m as f64).cos();
                    }
                }
            }
        }
        let mut previous = [f64::INFINITY; BLOCK];
        if !self.factor_for_inverse_iteration(m, null_low) {
            return None;
        }
        for _ in 0..iterations {
            let data = self.block.as_mut_slice();
            for j in 0..b {
                let col = &mut data[j * ld..j * ld + m];
                forward_substitute(&self.factor, m, col);
                backward_substitute(&self.factor, m, col);
            }
            if self.rayleigh_ritz(m, b, trace, nulls, &mut previous)? {
                return Some(self.ritz_summary(b, null_low));
            }
        }
        None
    }

    /// `(theta_1, r_1, nulls)` of the Ritz pairs in `ritz` (see
    /// [`Self::smallest_eigenspace`]).
    fn ritz_summary(&self, b: usize, null_low: f64) -> (f64, f64, usize) {
        let nulls = self.ritz[..b - 1]
            .iter()
            .take_while(|(theta, r)| theta + r <= null_low)
            .count();
        let (theta, r) = self.ritz[0];
        (theta, r, nulls)
    }

    /// One Rayleigh-Ritz step of [`Self::smallest_eigenspace`] on the first `b` columns of
    /// `block`: orthonormalizes them (modified Gram-Schmidt, twice, as the columns of
    /// `G^-1 X` are nearly parallel), rotates them onto the Ritz vectors, ascending, and
    /// records the Ritz values and residuals in `ritz` (and the residuals in `previous`).
    /// `Some(true)` when every pair that must settle has; `None` when a column vanishes.
    fn rayleigh_ritz(
        &mut self,
        m: usize,
        b: usize,
        trace: f64,
        nulls: NullLevels,
        previous: &mut [f64; BLOCK],
    ) -> Option<bool> {
        let ld = self.block.nrows();
        let data = self.block.as_mut_slice();
        for _ in 0..2 {
            for j in 0..b {
                let (done, rest) = data.split_at_mut(j * ld);
                let col = &mut rest[..m];
                for i in 0..j {
                    let qi = &done[i * ld..i * ld + m];
                    let d: f64 = qi.iter().zip(col.iter()).map(|(a, c)| a * c).sum();
                    for (c, a) in col.iter_mut().zip(qi) {
                        *c -= d * a;
                    }
                }
                let norm = col.iter().map(|v| v * v).sum::<f64>().sqrt();
                if !(norm.is_finite() && norm > 0.0) {
                    return None;
                }
                col.iter_mut().for_each(|v| *v /= norm);
            }
        }
        let y = self.block.view((0, 0), (m, b));
        let mut gy = self.block_image.view_mut((0, 0), (m, b));
        gy.gemm(1.0, &self.gram.view((0, 0), (m, m)), &y, 0.0);
        let h = y.tr_mul(&gy);
        let eig = SymmetricEigen::new((&h + h.transpose()) * 0.5);
        let mut order: [usize; BLOCK] = std::array::from_fn(|j| j);
        order[..b].sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let mut v = DMatrix::<f64>::zeros(b, b);
        for (jj, &j) in order[..b].iter().enumerate() {
            v.set_column(jj, &eig.eigenvectors.column(j));
        }
        let mut x = self.block_next.view_mut((0, 0), (m, b));
        x.gemm(1.0, &y, &v, 0.0);
        self.block.view_mut((0, 0), (m, b)).copy_from(&x);
        let mut gx = self.block_next.view_mut((0, 0), (m, b));
        gx.gemm(1.0, &self.block_image.view((0, 0), (m, b)), &v, 0.0);
        self.block_image.view_mut((0, 0), (m, b)).copy_from(&gx);
        self.ritz.clear();
        let mut converged = true;
        for (jj, &j) in order[..b].iter().enumerate() {
            let theta = eig.eigenvalues[j];
            let r = self
                .block_image
                .column(jj)
                .rows(0, m)
                .iter()
                .zip(self.block.column(jj).rows(0, m).iter())
                .map(|(g, x)| (g - theta * x).powi(2))
                .sum::<f64>()
                .sqrt();
            self.ritz.push((theta, r));
            let settled = r <= ROUNDING_RESIDUAL * trace
                || (theta + r <= nulls.low && r > STAGNATION * previous[jj])
                || (theta - 2.0 * r > nulls.high && (jj > 0 || r <= RITZ_RESIDUAL * trace));
            if jj + 1 < b && (jj == 0 || theta <= CLUSTER_RELATIVE * trace) && !settled {
                converged = false;
            }
            previous[jj] = r;
        }
        Some(converged)
    }

    /// Applies the Householder reflection `H = I - 2 w w^T / (w^T w)` (`w` the first `k`
    /// entries of `iterate`) to the `k` residual rows from `first` and to the same rows of
    /// `A N` (the columns of `projected_t` from `first`).
    fn reflect(&mut self, first: usize, k: usize, nf: usize) {
        let w = &self.iterate.as_slice()[..k];
        let beta = 2.0 / w.iter().map(|v| v * v).sum::<f64>();
        let residual = &mut self.residual.as_mut_slice()[first..first + k];
        let wr: f64 = w.iter().zip(residual.iter()).map(|(a, b)| a * b).sum();
        for (ri, wi) in residual.iter_mut().zip(w) {
            *ri -= beta * wr * wi;
        }
        // z = (A N)^T w, then column j -= beta w_j z.
        let ld = self.projected_t.nrows();
        let data = &mut self.projected_t.as_mut_slice()[first * ld..];
        let z = &mut self.image.as_mut_slice()[..nf];
        z.fill(0.0);
        for (j, wj) in w.iter().enumerate() {
            for (zk, ak) in z.iter_mut().zip(&data[j * ld..j * ld + nf]) {
                *zk += wj * ak;
            }
        }
        for (j, wj) in w.iter().enumerate() {
            for (ak, zk) in data[j * ld..j * ld + nf].iter_mut().zip(z.iter()) {
                *ak -= beta * wj * zk;
            }
        }
    }

    /// Replaces the `k x k` Gram matrix `G` in `gram` by the trailing `(k - 1) x (k - 1)`
    /// block of `H G H` (`H = I - beta w w^T`, `w` the first `k` entries of `iterate`,
    /// `beta = 2 / w^T w`), moved to the top left: the Gram matrix of the rows that
    /// [`Self::reflect`] leaves after the first. A rank-two update,
    /// `H G H = G - beta (w u^T + u w^T) + beta^2 (w^T u) w w^T` with `u = G w`, in O(k^2)
    /// instead of the O(k^2 n) of recomputing it from the rows.
    fn reflect_gram(&mut self, k: usize) {
        let w = &self.iterate.as_slice()[..k];
        let beta = 2.0 / w.iter().map(|v| v * v).sum::<f64>();
        let u = &mut self.image.as_mut_slice()[..k];
        for (i, ui) in u.iter_mut().enumerate() {
            *ui = (0..k).map(|j| self.gram[(i, j)] * w[j]).sum();
        }
        let gamma: f64 = w.iter().zip(u.iter()).map(|(a, b)| a * b).sum();
        let c = beta * beta * gamma;
        // Row-major in increasing order, so every entry is read before it is overwritten.
        for i in 1..k {
            for j in 1..k {
                let g = self.gram[(i, j)] - beta * (w[i] * u[j] + u[i] * w[j]) + c * w[i] * w[j];
                self.gram[(i - 1, j - 1)] = g;
            }
        }
    }

    /// `nu += B^T (B B^T + lambda^2 I)^-1 r` with `B^T` the `k` columns of `projected_t`
    /// from `first` on, its Gram matrix in `gram` and `r` the residual rows from `first`;
    /// `None` (nothing changed) when `B B^T + lambda^2 I` does not factor.
    fn damped_increment(&mut self, k: usize, nf: usize, first: usize, lambda2: f64) -> Option<()> {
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
    fn append_basis(&mut self, k: usize, nf: usize, first: usize, rank: usize, factored: bool) {
        if !factored {
            let mut f = self.factor.view_mut((0, 0), (k, k));
            f.copy_from(&self.gram.view((0, 0), (k, k)));
            let factored = cholesky_in_place(&mut self.factor, k);
            debug_assert!(factored, "certified positive definite before");
        }
        let l = &self.factor;
        let ld = self.projected_t.nrows();
        let data = &mut self.projected_t.as_mut_slice()[first * ld..];
        for i in 0..k {
            let (done, rest) = data.split_at_mut(i * ld);
            let column = &mut rest[..nf];
            for kk in 0..i {
                let lik = l[(i, kk)];
                for (x, y) in column.iter_mut().zip(&done[kk * ld..kk * ld + nf]) {
                    *x -= lik * y;
                }
            }
            let inv = 1.0 / l[(i, i)];
            for x in column.iter_mut() {
                *x *= inv;
            }
        }
        let wt = self.projected_t.view((0, first), (nf, k));
        self.basis.view_mut((0, rank), (nf, k)).copy_from(&wt);
        wt.transpose_to(&mut self.basis_t.view_mut((rank, 0), (k, nf)));
    }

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
            let t2 = threshold * threshold;
            let m = task.velocity.len();
            if m == 0 || nf == 0 {
                continue;
            }
            // The task's columns of the free coordinates, and its residual.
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
            // The task projected into the null space of the higher ones: A - (A Q) Q^T.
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
            let scale2 = task.jacobian.norm_squared();
            let trace: f64 = g.diagonal().sum();
            let null_level = NULL_RELATIVE * trace.max(scale2).max(0.0);
            let mut factored = false;
            // A level damped at its last solve is tried undamped only when it no longer is
            // (the damped paths compute the undamped solution too, with lambda = 0).
            let damped = self.memory(index, m).damped;
            let g = self.gram.view((0, 0), (m, m));
            if t2 > null_level && !damped {
                let mut f = self.factor.view_mut((0, 0), (m, m));
                f.copy_from(&g);
                for i in 0..m {
                    f[(i, i)] -= t2;
                }
                if cholesky_in_place(&mut self.factor, m) {
                    self.factor.view_mut((0, 0), (m, m)).copy_from(&g);
                    factored = cholesky_in_place(&mut self.factor, m);
                }
            }
            if factored {
                self.memory(index, m).damped = false;
                // W = L^-1 (A N), z = L^-1 r: nu += W^T z, Q <- [Q, W^T]. Forward
                // substitution on the columns of W^T = (A N)^T L^-T (contiguous).
                let l = &self.factor;
                let ld = self.projected_t.nrows();
                let data = self.projected_t.as_mut_slice();
                for i in 0..m {
                    let (done, rest) = data.split_at_mut(i * ld);
                    let column = &mut rest[..nf];
                    let mut zi = self.residual[i];
                    for k in 0..i {
                        let lik = l[(i, k)];
                        for (x, y) in column.iter_mut().zip(&done[k * ld..k * ld + nf]) {
                            *x -= lik * y;
                        }
                        zi -= lik * self.residual[k];
                    }
                    let inv = 1.0 / l[(i, i)];
                    for x in column.iter_mut() {
                        *x *= inv;
                    }
                    self.residual[i] = zi * inv;
                }
                let wt = self.projected_t.view((0, 0), (nf, m));
                self.nu_free
                    .rows_mut(0, nf)
                    .gemv(1.0, &wt, &self.residual.rows(0, m), 1.0);
                self.basis.view_mut((0, rank), (nf, m)).copy_from(&wt);
                wt.transpose_to(&mut self.basis_t.view_mut((rank, 0), (m, nf)));
                rank += m;
            } else if let Some(added) = self.damped_level(
                Level {
                    rows: m,
                    free: nf,
                    rank,
                    index,
                },
                t2,
                scale2,
            ) {
                rank += added;
            } else {
                // G = U diag(s^2) U^T: nu += (A N)^T U diag(1 / (s^2 + lambda^2)) U^T r over
                // the directions above the null level, Q <- [Q, (A N)^T u / s].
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
                for (j, s2) in eig.eigenvalues.iter().enumerate() {
                    if *s2 > null_level && *s2 > 0.0 {
                        let mut v = self.basis.view_mut((0, rank), (nf, 1));
                        v.gemm(1.0 / s2.sqrt(), &pt, &eig.eigenvectors.column(j), 0.0);
                        v.transpose_to(&mut self.basis_t.view_mut((rank, 0), (1, nf)));
                        rank += 1;
                    }
                }
            }
        }
        self.nu.copy_from(held_velocity);
        for (jf, &c) in self.free.iter().enumerate() {
            self.nu[c] += self.nu_free[jf];
        }
        &self.nu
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

#[cfg(test)]
mod tests {
    use super::super::literal::literal_composition;
    use super::super::pinv::{damped_pinv, row_space_projector};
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
    fn damped_solve_by_svd(
        a: &DMatrix<f64>,
        r: &DVector<f64>,
        t: f64,
    ) -> (DVector<f64>, DMatrix<f64>) {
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
    /// decompositions ([`damped_solve_by_svd`]).
    fn two_levels_by_svd(high: &Task, low: &Task, held: &[bool], t: f64) -> DVector<f64> {
        let n = held.len();
        let p0 = DMatrix::from_diagonal(&DVector::from_iterator(
            n,
            held.iter().map(|&h| if h { 0.0 } else { 1.0 }),
        ));
        let (nu1, projector) = damped_solve_by_svd(&(&high.jacobian * &p0), &high.velocity, t);
        let null = &p0 - projector;
        let a2 = &low.jacobian * &null;
        let (nu2, _) = damped_solve_by_svd(&a2, &(&low.velocity - &low.jacobian * &nu1), t);
        nu1 + nu2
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
}
