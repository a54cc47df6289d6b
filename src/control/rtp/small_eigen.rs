//! The smallest eigenvalues of a level's Gram matrix `G`: one-vector inverse iteration
//! with its certificate, and block inverse iteration with Rayleigh-Ritz for a cluster that
//! one vector cannot separate (method.md sections 6.7 and 8.9).

use nalgebra::{DMatrix, SymmetricEigen};

use super::super::dense::{backward_substitute, cholesky_in_place, forward_substitute};
use super::{
    BLOCK, CLUSTER_RELATIVE, INVERSE_ITERATIONS, NullLevels, RITZ_RESIDUAL, ROUNDING_RESIDUAL,
    RecursiveTaskPriority, STAGNATION,
};

impl RecursiveTaskPriority {
    /// The factor `L L^T` of `G` (the leading `m x m` block of `gram`) into `factor`, or of
    /// `G + null_low I` when `G` itself does not factor (numerically singular); `false`
    /// when neither does. Records which in `factor_is_gram`.
    pub(super) fn factor_for_inverse_iteration(&mut self, m: usize, null_low: f64) -> bool {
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
    pub(super) fn smallest_eigenpair(&mut self, m: usize, null_low: f64) -> Option<(f64, f64)> {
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
    pub(super) fn all_eigenvalues_above(&mut self, m: usize, sigma: f64) -> bool {
        let mut shifted = self.shifted.view_mut((0, 0), (m, m));
        shifted.copy_from(&self.gram.view((0, 0), (m, m)));
        for i in 0..m {
            shifted[(i, i)] -= sigma;
        }
        cholesky_in_place(&mut self.shifted, m)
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
    pub(super) fn smallest_eigenspace(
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
    pub(super) fn ritz_summary(&self, b: usize, null_low: f64) -> (f64, f64, usize) {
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
    pub(super) fn rayleigh_ritz(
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

    /// Copies the first `size` columns of `block` into the cluster of level `index`.
    pub(super) fn keep_cluster(&mut self, index: usize, m: usize, size: usize) {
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
}
