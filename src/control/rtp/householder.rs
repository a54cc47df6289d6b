//! Householder splits: a null direction of a level mapped to its first row and left out,
//! on the rows of `A N`, the residual and the Gram matrix (method.md section 6.7).

use super::RecursiveTaskPriority;

impl RecursiveTaskPriority {
    /// Applies the Householder reflection `H = I - 2 w w^T / (w^T w)` (`w` the first `k`
    /// entries of `iterate`) to the `k` residual rows from `first` and to the same rows of
    /// `A N` (the columns of `projected_t` from `first`).
    pub(super) fn reflect(&mut self, first: usize, k: usize, nf: usize) {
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
    pub(super) fn reflect_gram(&mut self, k: usize) {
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

    /// Splits the first `count` Ritz vectors (columns of `block`, orthonormal) off the
    /// `m`-row level: for each in turn, the Householder reflection that maps it to the
    /// first remaining row is applied to the rows of `A N`, the residual and `G`
    /// ([`Self::reflect`], [`Self::reflect_gram`]) and to the Ritz vectors still to split,
    /// which lose their first entry (zero up to rounding, by orthogonality).
    pub(super) fn split_ritz_vectors(&mut self, m: usize, nf: usize, count: usize) {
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
}
