//! Mandel vectorization of symmetric matrices (method.md section 1): the diagonal first,
//! then `sqrt(2)` times the first super-diagonal, then `sqrt(2)` times the second, ...
//! For 3 x 3: `[m11, m22, m33, s m12, s m23, s m13]`, `s = sqrt(2)`. The Euclidean norm
//! of the vector equals the Frobenius norm of the matrix.

use nalgebra::allocator::Allocator;
use nalgebra::storage::RawStorage;
use nalgebra::{DMatrix, DVector, DefaultAllocator, Dim, Matrix, Matrix3, OMatrix, U1, Vector6};

use super::SpdError;
use super::functions::check_symmetric;

/// Length `D (D + 1) / 2` of the Mandel vector of a `D x D` symmetric matrix.
pub const fn mandel_len(dim: usize) -> usize {
    dim * (dim + 1) / 2
}

/// The matrix size `D` whose Mandel vectors have length `len`, if any.
pub fn mandel_dim(len: usize) -> Option<usize> {
    (1..=len).find(|&d| mandel_len(d) == len)
}

/// The upper-triangle elements `(row, col, weight)` of a `dim x dim` matrix in Mandel
/// order (the module documentation's): weight 1 on the diagonal, `sqrt(2)` off it.
fn mandel_order(dim: usize) -> impl Iterator<Item = (usize, usize, f64)> {
    (0..dim).flat_map(move |offset| {
        let w = if offset == 0 {
            1.0
        } else {
            std::f64::consts::SQRT_2
        };
        (0..dim - offset).map(move |i| (i, i + offset, w))
    })
}

/// The `(row, col)` element (upper triangle, `row <= col`) behind Mandel component `k` of
/// a `dim x dim` matrix, in the order of the module documentation.
pub fn mandel_element(dim: usize, k: usize) -> Option<(usize, usize)> {
    mandel_order(dim).nth(k).map(|(row, col, _)| (row, col))
}

/// Mandel vector of a symmetric matrix (validated by
/// [`check_symmetric`](super::check_symmetric); the upper triangle is read).
pub fn mandel<D: Dim>(m: &OMatrix<f64, D, D>) -> Result<DVector<f64>, SpdError>
where
    DefaultAllocator: Allocator<D, D>,
{
    check_symmetric(m)?;
    let n = m.nrows();
    let mut v = DVector::zeros(mandel_len(n));
    for (k, (i, j, w)) in mandel_order(n).enumerate() {
        v[k] = w * m[(i, j)];
    }
    Ok(v)
}

/// Symmetric matrix of a Mandel vector (any storage: `Vector6`, `DVector`, views).
/// The output size `D` is fixed by the caller's type (`Matrix3`, `DMatrix`, ...); the
/// vector length must be `D (D + 1) / 2` ([`SpdError::MandelLength`] otherwise).
pub fn unmandel<D: Dim, R: Dim, S: RawStorage<f64, R>>(
    v: &Matrix<f64, R, U1, S>,
) -> Result<OMatrix<f64, D, D>, SpdError>
where
    DefaultAllocator: Allocator<D, D>,
{
    let len = v.len();
    let n = mandel_dim(len).ok_or(SpdError::MandelLength { len, dim: 0 })?;
    if let Some(expected) = D::try_to_usize()
        && expected != n
    {
        return Err(SpdError::MandelLength { len, dim: expected });
    }
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(SpdError::NonFinite {
            row: k,
            col: 0,
            value: v[k],
        });
    }
    let dim = D::from_usize(n);
    let mut m = OMatrix::<f64, D, D>::zeros_generic(dim, dim);
    for (k, (i, j, w)) in mandel_order(n).enumerate() {
        let x = v[k] / w;
        m[(i, j)] = x;
        m[(j, i)] = x;
    }
    Ok(m)
}

/// Mandel vector of a symmetric 3 x 3 matrix, `[m11, m22, m33, s m12, s m23, s m13]`
/// (static fast path; the upper triangle is read, symmetry is the caller's promise).
pub fn mandel3(m: &Matrix3<f64>) -> Vector6<f64> {
    let s = std::f64::consts::SQRT_2;
    Vector6::new(
        m[(0, 0)],
        m[(1, 1)],
        m[(2, 2)],
        s * m[(0, 1)],
        s * m[(1, 2)],
        s * m[(0, 2)],
    )
}

/// Symmetric 3 x 3 matrix of a Mandel vector `[m11, m22, m33, s m12, s m23, s m13]`
/// (static fast path, the inverse of [`mandel3`]).
pub fn unmandel3(v: &Vector6<f64>) -> Matrix3<f64> {
    let s = std::f64::consts::SQRT_2;
    let (m12, m23, m13) = (v[3] / s, v[4] / s, v[5] / s);
    Matrix3::new(v[0], m12, m13, m12, v[1], m23, m13, m23, v[2])
}

/// The matrix of a linear map `L -> A L A^T` on symmetric `D x D` matrices in Mandel
/// coordinates: column `j` is `mandel(A E_j A^T)` with `E_j = unmandel(e_j)`. It is
/// orthogonal when `A` is.
pub(crate) fn congruence_map<D: Dim>(a: &OMatrix<f64, D, D>) -> DMatrix<f64>
where
    DefaultAllocator: Allocator<D, D>,
{
    let n = a.nrows();
    let m = mandel_len(n);
    let mut t = DMatrix::zeros(m, m);
    for (j, (p, q, _)) in mandel_order(n).enumerate() {
        // A E_j A^T with E_j = e_p e_p^T (p = q), or (e_p e_q^T + e_q e_p^T) / sqrt(2).
        for (k, (i, c, w)) in mandel_order(n).enumerate() {
            let value = if p == q {
                a[(i, p)] * a[(c, p)]
            } else {
                (a[(i, p)] * a[(c, q)] + a[(i, q)] * a[(c, p)]) * std::f64::consts::FRAC_1_SQRT_2
            };
            t[(k, j)] = w * value;
        }
    }
    t
}
