//! Composition of prioritized velocity tasks by recursive task priority (the default,
//! method.md section 6; its measured effect in section 8); the paper's literal eqs. 10-12
//! are in `control/literal.rs`. The solver's state and buffers are here; its parts, one
//! file each: the solve level by level (`solve.rs`), the damped levels without an
//! eigendecomposition (`damped.rs`), the small eigenvalues by inverse and block inverse
//! iteration (`small_eigen.rs`) and the Householder splits of null directions
//! (`householder.rs`).

use nalgebra::{DMatrix, DVector};

mod damped;
mod householder;
mod small_eigen;
mod solve;
#[cfg(test)]
mod tests;

#[cfg(test)]
use solve::SolverPath;
pub use solve::recursive_task_priority;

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
    /// The one path the tests force every level onto (the eigendecomposition still
    /// catches what it cannot certify); `None`: every path, in order.
    #[cfg(test)]
    forced_path: Option<SolverPath>,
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
            #[cfg(test)]
            forced_path: None,
        }
    }

    /// Grows every buffer to `dim` coordinates and `rows` task rows (never shrinks).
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
}
