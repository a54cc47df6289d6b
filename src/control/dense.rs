//! Dense kernels of the recursive solver on the leading block of a reused matrix: the
//! Cholesky factor in place and the two triangular substitutions (method.md 8.9).

use nalgebra::DMatrix;

/// Lower Cholesky factor of the leading `m x m` block of `a`, in place (the upper triangle
/// is left as it was); `false` when a pivot is not positive.
pub(super) fn cholesky_in_place(a: &mut DMatrix<f64>, m: usize) -> bool {
    for j in 0..m {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let l = d.sqrt();
        a[(j, j)] = l;
        for i in j + 1..m {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / l;
        }
    }
    true
}

/// Solves `L z = b` in place, `L` the lower factor in the leading `m x m` block of `l`.
pub(super) fn forward_substitute(l: &DMatrix<f64>, m: usize, b: &mut [f64]) {
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// Solves `L^T x = b` in place, `L` the lower factor in the leading `m x m` block of `l`.
pub(super) fn backward_substitute(l: &DMatrix<f64>, m: usize, b: &mut [f64]) {
    for i in (0..m).rev() {
        let mut s = b[i];
        for k in i + 1..m {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// Solves `L Y = X` in place for `k` rows, `L` the lower factor in the leading `k x k`
/// block of `l` and row `i` of `X` stored as `len` contiguous values at `data[i ld..]`
/// (a column of `X^T` with leading dimension `ld`): row `i` becomes
/// `(x_i - sum_(j < i) l_ij y_j) / l_ii`, the division done as a multiplication by
/// `1 / l_ii`. With `ld = len = 1` it is a forward substitution on a vector.
pub(super) fn solve_lower_columns(
    l: &DMatrix<f64>,
    k: usize,
    data: &mut [f64],
    ld: usize,
    len: usize,
) {
    for i in 0..k {
        let (done, rest) = data.split_at_mut(i * ld);
        let row = &mut rest[..len];
        for j in 0..i {
            let lij = l[(i, j)];
            for (x, y) in row.iter_mut().zip(&done[j * ld..j * ld + len]) {
                *x -= lij * y;
            }
        }
        let inv = 1.0 / l[(i, i)];
        for x in row.iter_mut() {
            *x *= inv;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// The factor of the leading 3 x 3 block of a larger buffer, and `L L^T x = b` solved
    /// by the two substitutions, against nalgebra's Cholesky of the same block.
    #[test]
    fn the_leading_block_is_factored_and_solved_as_nalgebra_does() {
        let g = DMatrix::from_row_slice(3, 3, &[4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0]);
        let mut a = DMatrix::from_element(5, 5, 7.0);
        a.view_mut((0, 0), (3, 3)).copy_from(&g);
        assert!(cholesky_in_place(&mut a, 3));
        let reference = g.clone().cholesky().unwrap();
        let l = reference.l();
        for i in 0..3 {
            for j in 0..=i {
                assert!((a[(i, j)] - l[(i, j)]).abs() < 1e-14, "L[{i},{j}]");
            }
        }
        // The upper triangle and the rest of the buffer are left as they were.
        assert_eq!(a[(0, 1)], 2.0);
        assert_eq!(a[(4, 4)], 7.0);
        let b = [1.0, -2.0, 0.5];
        let mut x = b;
        forward_substitute(&a, 3, &mut x);
        backward_substitute(&a, 3, &mut x);
        let expected = reference.solve(&DVector::from_column_slice(&b));
        for i in 0..3 {
            assert!((x[i] - expected[i]).abs() < 1e-14, "x[{i}]");
        }
    }

    #[test]
    fn a_matrix_that_is_not_positive_definite_is_refused() {
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert!(!cholesky_in_place(&mut a, 2));
        let mut nan = DMatrix::from_element(1, 1, f64::NAN);
        assert!(!cholesky_in_place(&mut nan, 1));
    }
}
