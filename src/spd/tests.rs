//! Tests of the SPD toolbox against closed forms and independent computations.

use nalgebra::{DMatrix, DVector, Dyn, Matrix1, Matrix2, Matrix3, Matrix4, Vector6};
use proptest::prelude::*;

use super::*;

fn assert_close<D: nalgebra::Dim>(
    a: &nalgebra::OMatrix<f64, D, D>,
    b: &nalgebra::OMatrix<f64, D, D>,
    tol: f64,
) where
    nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<D, D>,
{
    let scale = 1.0_f64.max(b.norm());
    assert!(
        (a - b).norm() <= tol * scale,
        "matrices differ by {:e}:\n{a}\n{b}",
        (a - b).norm()
    );
}

/// A rotation from three angles, for SPD matrices with chosen eigenvalues.
fn rotation(a: f64, b: f64, c: f64) -> Matrix3<f64> {
    *nalgebra::Rotation3::from_euler_angles(a, b, c).matrix()
}

fn spd_from(r: &Matrix3<f64>, l: [f64; 3]) -> Matrix3<f64> {
    r * Matrix3::from_diagonal(&l.into()) * r.transpose()
}

fn sample_a() -> Matrix3<f64> {
    spd_from(&rotation(0.3, -0.7, 1.1), [2.0, 0.5, 0.1])
}

fn sample_b() -> Matrix3<f64> {
    spd_from(&rotation(-1.2, 0.4, 0.25), [0.3, 1.7, 4.0])
}

/// Random SPD 3 x 3 matrices with eigenvalues in [0.05, 20] and random axes.
fn spd3() -> impl Strategy<Value = Matrix3<f64>> {
    (
        -3.2..3.2f64,
        -3.2..3.2f64,
        -3.2..3.2f64,
        -3.0..3.0f64,
        -3.0..3.0f64,
        -3.0..3.0f64,
    )
        .prop_map(|(a, b, c, l1, l2, l3)| {
            spd_from(&rotation(a, b, c), [l1.exp(), l2.exp(), l3.exp()])
        })
}

/// Random symmetric 3 x 3 matrices with entries in [-2, 2].
fn sym3() -> impl Strategy<Value = Matrix3<f64>> {
    proptest::array::uniform6(-2.0..2.0f64).prop_map(|v| unmandel3(&Vector6::from(v)))
}

/// Independent whitened logarithm: Cholesky whitening `L^-1 B L^-T` has the same
/// eigenvalues as `A^-1/2 B A^-1/2`.
fn distance_by_cholesky(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let l = a.cholesky().unwrap().l();
    let li = l.try_inverse().unwrap();
    let w = li * b * li.transpose();
    let w = (w + w.transpose()) * 0.5;
    w.symmetric_eigenvalues()
        .iter()
        .map(|x| x.ln().powi(2))
        .sum::<f64>()
        .sqrt()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn exp_of_log_is_identity(s in spd3(), x in spd3()) {
        let l = log_map(&s, &x).unwrap();
        assert_close(&exp_map(&s, &l).unwrap(), &x, 1e-9);
    }

    #[test]
    fn log_of_exp_is_identity(s in spd3(), w in sym3()) {
        // L = S^1/2 W S^1/2: a tangent vector of Riemannian norm ||W||_F <= 6.
        let l = SpdPoint::new(&s).unwrap().unwhiten(&w);
        let x = exp_map(&s, &l).unwrap();
        assert_close(&log_map(&s, &x).unwrap(), &l, 1e-8);
    }

    #[test]
    fn distance_is_symmetric_affine_invariant_and_the_whitened_log_norm(
        a in spd3(), b in spd3(), w in proptest::array::uniform9(-1.0..1.0f64)
    ) {
        let d_ab = distance(&a, &b).unwrap();
        prop_assert!((d_ab - distance(&b, &a).unwrap()).abs() < 1e-9 * (1.0 + d_ab));
        prop_assert!((d_ab - distance_by_cholesky(&a, &b)).abs() < 1e-9 * (1.0 + d_ab));
        // ||Log_A(B)||_A is the same number.
        let p = SpdPoint::new(&a).unwrap();
        prop_assert!((d_ab - p.norm(&p.log(&b).unwrap()).unwrap()).abs() < 1e-9 * (1.0 + d_ab));
        let w = Matrix3::from_row_slice(&w) + Matrix3::identity() * 2.5;
        prop_assume!(w.determinant().abs() > 0.1);
        let wa = w * a * w.transpose();
        let wb = w * b * w.transpose();
        let wa = (wa + wa.transpose()) * 0.5;
        let wb = (wb + wb.transpose()) * 0.5;
        prop_assert!((d_ab - distance(&wa, &wb).unwrap()).abs() < 1e-8 * (1.0 + d_ab));
    }

    #[test]
    fn transport_keeps_the_metric_norm_and_matches_its_mandel_map(
        s1 in spd3(), s2 in spd3(), l in sym3()
    ) {
        let moved = transport(&s1, &s2, &l).unwrap();
        let n1 = SpdPoint::new(&s1).unwrap().norm(&l).unwrap();
        let n2 = SpdPoint::new(&s2).unwrap().norm(&moved).unwrap();
        prop_assert!((n1 - n2).abs() < 1e-8 * (1.0 + n1), "{n1} vs {n2}");
        let t = transport_map(&s1, &s2).unwrap();
        let by_map = &t * DVector::from_column_slice(mandel3(&l).as_slice());
        let direct = DVector::from_column_slice(mandel3(&moved).as_slice());
        prop_assert!((by_map - &direct).norm() < 1e-9 * (1.0 + direct.norm()));
    }
}

#[test]
fn transport_matrix_is_the_square_root_of_s2_s1_inverse() {
    let (a, b) = (sample_a(), sample_b());
    let e = transport_matrix(&a, &b).unwrap();
    assert_close(&(e * e), &(b * a.try_inverse().unwrap()), 1e-10);
}

#[test]
fn transport_carries_the_geodesic_velocity_along_the_geodesic() {
    // The velocity Log_A(B) at A arrives at B as -Log_B(A).
    let (a, b) = (sample_a(), sample_b());
    let moved = transport(&a, &b, &log_map(&a, &b).unwrap()).unwrap();
    assert_close(&moved, &(-log_map(&b, &a).unwrap()), 1e-9);
}

#[test]
fn transport_to_the_same_point_is_the_identity() {
    let a = sample_a();
    let t = transport_map(&a, &a).unwrap();
    assert!((t - DMatrix::<f64>::identity(6, 6)).norm() < 1e-10);
}

#[test]
fn frechet_mean_of_two_is_the_geodesic_midpoint() {
    let (a, b) = (sample_a(), sample_b());
    let (ah, aih) = sqrt_and_inv_sqrt(&a).unwrap();
    let midpoint = ah * sqrtm(&(aih * b * aih)).unwrap() * ah;
    assert_close(&frechet_mean(&[a, b]).unwrap(), &midpoint, 1e-10);
    assert_close(&geodesic(&a, &b, 0.5).unwrap(), &midpoint, 1e-10);
    // Equal distances from both ends, half of d(A, B).
    let d = distance(&a, &b).unwrap();
    assert!((distance(&a, &midpoint).unwrap() - d / 2.0).abs() < 1e-10);
    assert!((distance(&b, &midpoint).unwrap() - d / 2.0).abs() < 1e-10);
}

#[test]
fn weighted_mean_of_two_lies_on_the_geodesic_at_the_weight() {
    let (a, b) = (sample_a(), sample_b());
    let m = weighted_frechet_mean(&[a, b], &[0.75, 0.25]).unwrap();
    assert_close(&m, &geodesic(&a, &b, 0.25).unwrap(), 1e-10);
}

#[test]
fn mean_of_commuting_matrices_is_the_log_euclidean_mean() {
    let r = rotation(0.9, 0.2, -0.4);
    let eigs = [
        [1.0, 2.0, 3.0],
        [0.5, 4.0, 1.5],
        [2.5, 0.2, 0.7],
        [1.1, 1.3, 9.0],
    ];
    let samples: Vec<_> = eigs.iter().map(|l| spd_from(&r, *l)).collect();
    let geometric = |i: usize| (eigs.iter().map(|l| l[i].ln()).sum::<f64>() / 4.0).exp();
    let expected = spd_from(&r, [geometric(0), geometric(1), geometric(2)]);
    assert_close(&frechet_mean(&samples).unwrap(), &expected, 1e-10);
    // The same as expm of the mean logm.
    let mean_log = samples
        .iter()
        .map(|s| logm(s).unwrap())
        .sum::<Matrix3<f64>>()
        / 4.0;
    assert_close(&expm(&mean_log).unwrap(), &expected, 1e-10);
}

#[test]
fn covariance_tensor_of_a_symmetric_pair() {
    // Exp_M(L) and Exp_M(-L) have mean M and covariance 2 vec(L) vec(L)^T / (2 - 1).
    let m = sample_a();
    let l = unmandel3(&Vector6::new(0.1, -0.05, 0.02, 0.03, 0.04, -0.06));
    let samples = [exp_map(&m, &l).unwrap(), exp_map(&m, &(-l)).unwrap()];
    let mean = frechet_mean(&samples).unwrap();
    assert_close(&mean, &m, 1e-10);
    let s = covariance_tensor(&samples, &mean).unwrap();
    let v = DVector::from_column_slice(mandel3(&l).as_slice());
    let expected = &v * v.transpose() * 2.0;
    assert!((s - &expected).norm() < 1e-10 * expected.norm());
}

#[test]
fn mandel_order_norm_and_inverse() {
    let s = std::f64::consts::SQRT_2;
    let m = Matrix3::new(1.0, 4.0, 6.0, 4.0, 2.0, 5.0, 6.0, 5.0, 3.0);
    let expected = Vector6::new(1.0, 2.0, 3.0, 4.0 * s, 5.0 * s, 6.0 * s);
    assert!((mandel3(&m) - expected).norm() < 1e-15);
    let v = mandel(&m).unwrap();
    assert!((v.as_slice().iter().zip(expected.iter())).all(|(a, b)| (a - b).abs() < 1e-15));
    assert!((v.norm() - m.norm()).abs() < 1e-12);
    assert_close(&unmandel::<nalgebra::U3, _, _>(&v).unwrap(), &m, 1e-15);
    assert_close(&unmandel3(&expected), &m, 1e-15);
    // 4 x 4: diagonal, first super-diagonal (12, 23, 34), second (13, 24), third (14).
    let m4 = Matrix4::new(
        1.0, 5.0, 8.0, 10.0, 5.0, 2.0, 6.0, 9.0, 8.0, 6.0, 3.0, 7.0, 10.0, 9.0, 7.0, 4.0,
    );
    let v4 = mandel(&m4).unwrap();
    let want: Vec<f64> = (1..=10)
        .map(|k| if k <= 4 { k as f64 } else { k as f64 * s })
        .collect();
    assert!(v4.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-12));
    assert!((v4.norm() - m4.norm()).abs() < 1e-12);
    let back: DMatrix<f64> = unmandel::<Dyn, _, _>(&v4).unwrap();
    assert_close(
        &back,
        &DMatrix::from_column_slice(4, 4, m4.as_slice()),
        1e-15,
    );
    assert_eq!(mandel_element(4, 7), Some((0, 2)));
    assert_eq!(mandel_element(4, 9), Some((0, 3)));
    assert_eq!(mandel_element(4, 10), None);
}

#[test]
fn one_by_one_closed_forms() {
    let a = Matrix1::new(2.0);
    let b = Matrix1::new(5.0);
    assert!((distance(&a, &b).unwrap() - (5.0f64 / 2.0).ln().abs()).abs() < 1e-14);
    assert!((log_map(&a, &b).unwrap()[0] - 2.0 * (2.5f64).ln()).abs() < 1e-14);
    assert!((exp_map(&a, &Matrix1::new(0.7)).unwrap()[0] - 2.0 * (0.35f64).exp()).abs() < 1e-14);
    let mean = weighted_frechet_mean(&[a, b], &[0.3, 0.7]).unwrap();
    assert!((mean[0] - (0.3 * 2.0f64.ln() + 0.7 * 5.0f64.ln()).exp()).abs() < 1e-13);
    // Transport on the line: E = sqrt(b / a).
    assert!((transport_matrix(&a, &b).unwrap()[0] - (2.5f64).sqrt()).abs() < 1e-14);
}

#[test]
fn diagonal_closed_forms() {
    let a = Matrix3::from_diagonal(&nalgebra::Vector3::new(4.0, 0.25, 9.0));
    let b = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, 1.0));
    let diag = |m: Matrix3<f64>| m.diagonal();
    assert!((diag(sqrtm(&a).unwrap()) - nalgebra::Vector3::new(2.0, 0.5, 3.0)).norm() < 1e-14);
    assert!(
        (diag(inv_sqrtm(&a).unwrap()) - nalgebra::Vector3::new(0.5, 2.0, 1.0 / 3.0)).norm() < 1e-14
    );
    let ln = nalgebra::Vector3::new(4.0f64.ln(), 0.25f64.ln(), 9.0f64.ln());
    assert!((diag(logm(&a).unwrap()) - ln).norm() < 1e-14);
    assert!((diag(expm(&Matrix3::from_diagonal(&ln)).unwrap()) - a.diagonal()).norm() < 1e-13);
    assert!((distance(&a, &b).unwrap() - ln.norm()).abs() < 1e-14);
    assert!((det(&a).unwrap() - 9.0).abs() < 1e-13);
    assert!((cond(&a).unwrap() - 36.0).abs() < 1e-12);
    assert!((powm(&a, 1.5).unwrap()[(2, 2)] - 27.0).abs() < 1e-12);
}

#[test]
fn det_and_cond_are_rotation_invariant() {
    let m = spd_from(&rotation(0.5, 1.0, -2.0), [3.0, 0.5, 2.0]);
    assert!((det(&m).unwrap() - 3.0).abs() < 1e-12);
    assert!((cond(&m).unwrap() - 6.0).abs() < 1e-12);
}

#[test]
fn dynamic_and_static_paths_agree() {
    let (a, b) = (sample_a(), sample_b());
    let da = DMatrix::from_column_slice(3, 3, a.as_slice());
    let db = DMatrix::from_column_slice(3, 3, b.as_slice());
    assert!((distance(&a, &b).unwrap() - distance(&da, &db).unwrap()).abs() < 1e-12);
    let l = log_map(&da, &db).unwrap();
    assert!(
        (l - DMatrix::from_column_slice(3, 3, log_map(&a, &b).unwrap().as_slice())).norm() < 1e-12
    );
    let t_static = transport_map(&a, &b).unwrap();
    assert!((t_static - transport_map(&da, &db).unwrap()).norm() < 1e-12);
    // 5 x 5 dynamic matrices work the same way.
    let q = DMatrix::from_fn(5, 5, |i, j| ((i * 5 + j) as f64 * 0.37).sin());
    let s5 = &q * q.transpose() + DMatrix::identity(5, 5);
    let x5 = exp_map(&s5, &DMatrix::from_fn(5, 5, |i, j| 0.1 * (i + j) as f64)).unwrap();
    let back = exp_map(&s5, &log_map(&s5, &x5).unwrap()).unwrap();
    assert!((back - &x5).norm() < 1e-10 * x5.norm());
}

#[test]
fn two_by_two_rejects_the_degenerate() {
    let singular = Matrix2::new(1.0, 1.0, 1.0, 1.0);
    assert!(matches!(
        sqrtm(&singular),
        Err(SpdError::NotPositiveDefinite { .. })
    ));
}

#[test]
fn invalid_inputs_give_typed_errors() {
    let a = sample_a();
    let mut asym = a;
    asym[(0, 2)] += 1e-3;
    assert!(matches!(
        logm(&asym),
        Err(SpdError::NotSymmetric { row: 0, col: 2, .. })
    ));
    let negative = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, -2.0, 3.0));
    assert_eq!(
        sqrtm(&negative),
        Err(SpdError::NotPositiveDefinite { eigenvalue: -2.0 })
    );
    assert!(matches!(
        distance(&a, &negative),
        Err(SpdError::NotPositiveDefinite { .. })
    ));
    assert!(matches!(
        log_map(&a, &Matrix3::zeros()),
        Err(SpdError::NotPositiveDefinite { .. })
    ));
    let mut nan = a;
    nan[(1, 2)] = f64::NAN;
    assert!(matches!(
        exp_map(&a, &nan),
        Err(SpdError::NonFinite { row: 1, col: 2, .. })
    ));
    let mut inf = a;
    inf[(2, 0)] = f64::INFINITY;
    assert!(matches!(
        cond(&inf),
        Err(SpdError::NonFinite { row: 2, col: 0, .. })
    ));
    assert!(matches!(
        expm(&(Matrix3::identity() * 1e4)),
        Err(SpdError::Overflow { .. })
    ));
    let rect = DMatrix::<f64>::zeros(2, 3);
    assert_eq!(logm(&rect), Err(SpdError::NotSquare { rows: 2, cols: 3 }));
    assert_eq!(
        distance(&DMatrix::<f64>::identity(2, 2), &DMatrix::identity(3, 3)),
        Err(SpdError::DimensionMismatch {
            expected: 2,
            got: 3
        })
    );
    assert_eq!(
        unmandel::<Dyn, _, _>(&DVector::from_element(5, 1.0)),
        Err(SpdError::MandelLength { len: 5, dim: 0 })
    );
    assert_eq!(
        unmandel::<nalgebra::U2, _, _>(&DVector::from_element(6, 1.0)),
        Err(SpdError::MandelLength { len: 6, dim: 2 })
    );
    assert_eq!(
        frechet_mean::<nalgebra::U3>(&[]),
        Err(SpdError::TooFewSamples {
            operation: "the Frechet mean",
            needed: 1,
            got: 0
        })
    );
    assert_eq!(
        frechet_mean(&[a, negative]),
        Err(SpdError::NotPositiveDefinite { eigenvalue: -2.0 }.at_sample(1))
    );
    assert_eq!(
        frechet_mean(&[a, negative]).unwrap_err().to_string(),
        "sample 1: matrix is not positive definite: smallest eigenvalue -2e0"
    );
    assert!(matches!(
        weighted_frechet_mean(&[a, a], &[0.5, 0.6]),
        Err(SpdError::InvalidWeights { .. })
    ));
    assert!(matches!(
        weighted_frechet_mean(&[a, a], &[1.5, -0.5]),
        Err(SpdError::InvalidWeights { .. })
    ));
    assert!(matches!(
        covariance_tensor(&[a], &a),
        Err(SpdError::TooFewSamples {
            needed: 2,
            got: 1,
            ..
        })
    ));
}
