//! Tests of GMM/GMR on R x S++, the model file and the profile file.

use nalgebra::{Matrix3, Rotation3, U3, Vector3, Vector6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::spd::{self, unmandel3};

fn spd_from(a: f64, b: f64, c: f64, l: [f64; 3]) -> Matrix3<f64> {
    let r = *Rotation3::from_euler_angles(a, b, c).matrix();
    r * Matrix3::from_diagonal(&Vector3::from(l)) * r.transpose()
}

fn ends() -> (Matrix3<f64>, Matrix3<f64>) {
    (
        spd_from(0.2, -0.4, 0.9, [0.2, 0.05, 0.02]),
        spd_from(-0.8, 0.3, 0.1, [0.03, 0.12, 0.3]),
    )
}

/// `demos` noisy demonstrations of the geodesic from A to B, `n` samples each at
/// `t_i = i / (n - 1)`: `M = Exp_{M(t)}(M(t)^1/2 W M(t)^1/2)`, W symmetric with entries
/// of size `noise`.
fn geodesic_data(demos: usize, n: usize, noise: f64, seed: u64) -> TrainingData<U3> {
    let (a, b) = ends();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let demonstrations = (0..demos)
        .map(|_| {
            (0..n)
                .map(|i| {
                    let t = i as f64 / (n - 1) as f64;
                    let c = spd::geodesic(&a, &b, t).unwrap();
                    let w = unmandel3(&Vector6::from_fn(|_, _| {
                        noise * rng.random_range(-1.0..1.0)
                    }));
                    let p = spd::SpdPoint::new(&c).unwrap();
                    TimedSample {
                        t,
                        m: p.exp_whitened(&w).unwrap(),
                    }
                })
                .collect()
        })
        .collect();
    TrainingData::new(demonstrations)
}

#[test]
fn log_likelihood_never_decreases_over_em() {
    // The default 10 iterations on several synthetic data sets. (The M-step mean is the
    // weighted Frechet mean of method.md, a tangent-space approximation of the maximizer:
    // run far past convergence, the likelihood can drift down by a small amount.)
    for (seed, states, noise) in [(7, 4, 0.1), (8, 6, 0.2), (9, 3, 0.05), (10, 5, 0.15)] {
        let data = geodesic_data(4, 30, noise, seed);
        let gmm = Gmm::fit(&data, &GmmSettings::new(states)).unwrap();
        assert_eq!(gmm.log_likelihood.len(), 10);
        let mut previous = gmm.initial_log_likelihood;
        for (i, &ll) in gmm.log_likelihood.iter().enumerate() {
            assert!(ll.is_finite());
            assert!(
                ll >= previous - 1e-9 * previous.abs(),
                "seed {seed}, iteration {}: {ll} < {previous}",
                i + 1
            );
            previous = ll;
        }
        assert!(gmm.log_likelihood[9] > gmm.initial_log_likelihood);
        // The recorded value is the log-likelihood of the final model.
        let flat: Vec<_> = data.demonstrations.iter().flatten().cloned().collect();
        let again = gmm.log_likelihood_of(&flat).unwrap();
        assert!((again - gmm.log_likelihood[9]).abs() < 1e-9 * again.abs());
    }
}

#[test]
fn k_bins_initialization_uses_rounded_linspace_edges() {
    // 10 samples, 3 states: edges round([0, 3.33, 6.67, 10]) = [0, 3, 7, 10].
    let data = geodesic_data(2, 10, 0.05, 1);
    let mut settings = GmmSettings::new(3);
    settings.iterations = 0;
    let gmm = Gmm::fit(&data, &settings).unwrap();
    let priors: Vec<f64> = gmm.components.iter().map(|c| c.prior).collect();
    assert_eq!(priors, vec![6.0 / 20.0, 8.0 / 20.0, 6.0 / 20.0]);
    let t = |i: usize| i as f64 / 9.0;
    assert!((gmm.components[1].mean_t - (t(3) + t(4) + t(5) + t(6)) / 4.0).abs() < 1e-15);
    // mu_M is the Frechet mean of the bin; Sigma its unbiased covariance plus 1e-4 I.
    let bin: Vec<Matrix3<f64>> = data
        .demonstrations
        .iter()
        .flat_map(|d| d[7..10].iter().map(|s| s.m))
        .collect();
    let mean = spd::frechet_mean(&bin).unwrap();
    assert!(spd::distance(&mean, &gmm.components[2].mean_m).unwrap() < 1e-10);
    let s = spd::covariance_tensor(&bin, &mean).unwrap();
    let c = &gmm.components[2].covariance;
    assert!(
        (c.view((1, 1), (6, 6)) - &s - nalgebra::DMatrix::<f64>::identity(6, 6) * 1e-4).norm()
            < 1e-12
    );
}

#[test]
fn one_state_gmr_is_the_frechet_mean_at_every_t() {
    // Two mirrored demonstrations Exp_C(+L_i), Exp_C(-L_i) at the same times: their Frechet
    // mean is C and time is uncorrelated with the matrix, so GMR must return it at every t.
    let c = ends().0;
    let p = spd::SpdPoint::new(&c).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut plus = Vec::new();
    let mut minus = Vec::new();
    for i in 0..20 {
        let t = i as f64 / 19.0;
        let w = unmandel3(&Vector6::from_fn(|_, _| 0.3 * rng.random_range(-1.0..1.0)));
        plus.push(TimedSample {
            t,
            m: p.exp_whitened(&w).unwrap(),
        });
        minus.push(TimedSample {
            t,
            m: p.exp_whitened(&(-w)).unwrap(),
        });
    }
    let all: Vec<Matrix3<f64>> = plus.iter().chain(&minus).map(|s| s.m).collect();
    let frechet = spd::frechet_mean(&all).unwrap();
    assert!(spd::distance(&frechet, &c).unwrap() < 1e-9);
    let data = TrainingData::new(vec![plus, minus]);
    let gmm = Gmm::fit(&data, &GmmSettings::new(1)).unwrap();
    let mut gmr = Gmr::new(&gmm).unwrap();
    for i in 0..=10 {
        let t = i as f64 / 10.0;
        let out = gmr.regress(t).unwrap();
        let d = spd::distance(&out.mean, &frechet).unwrap();
        assert!(d < 1e-8, "t = {t}: d = {d}");
    }
}

#[test]
fn gmr_reproduces_a_geodesic() {
    let (a, b) = ends();
    let span = spd::distance(&a, &b).unwrap();
    let data = geodesic_data(5, 40, 0.05, 11);
    let gmm = Gmm::fit(&data, &GmmSettings::new(5)).unwrap();
    let profile = Profile::from_gmm(&gmm, 51).unwrap();
    let mut worst: f64 = 0.0;
    for p in &profile.points {
        let truth = spd::geodesic(&a, &b, p.t).unwrap();
        worst = worst.max(spd::distance(&p.mean, &truth).unwrap());
    }
    assert!(worst < 0.03 * span, "worst distance {worst} (span {span})");
}

#[test]
fn gmr_output_is_spd_with_a_symmetric_covariance_for_every_t() {
    let data = geodesic_data(3, 25, 0.2, 5);
    let gmm = Gmm::fit(&data, &GmmSettings::new(4)).unwrap();
    let mut gmr = Gmr::new(&gmm).unwrap();
    for i in 0..=200 {
        let t = -0.2 + 1.4 * i as f64 / 200.0;
        let out = gmr.regress(t).unwrap();
        spd::check_spd(&out.mean).unwrap();
        assert!(out.covariance.iter().all(|x| x.is_finite()));
        assert!((&out.covariance - out.covariance.transpose()).norm() == 0.0);
        let h: f64 = gmr.activations(t).iter().sum();
        assert!((h - 1.0).abs() < 1e-12);
    }
}

#[test]
fn learning_is_deterministic() {
    let data = geodesic_data(3, 20, 0.1, 9);
    let settings = GmmSettings::new(3);
    let g1 = Gmm::fit(&data, &settings).unwrap();
    let g2 = Gmm::fit(&data, &settings).unwrap();
    assert_eq!(g1, g2);
    assert_eq!(g1.to_yaml().unwrap(), g2.to_yaml().unwrap());
}

#[test]
fn model_file_round_trips_and_rejects_bad_content() {
    let data = geodesic_data(2, 15, 0.1, 2);
    let gmm = Gmm::fit(&data, &GmmSettings::new(2)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("model.yaml");
    gmm.save(&path).unwrap();
    let back = Gmm::<U3>::load(&path).unwrap();
    assert_eq!(back, gmm);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("log_likelihood"));
    let wrong_dim = Gmm::<nalgebra::U2>::from_yaml(&text, "m.yaml").unwrap_err();
    assert!(
        wrong_dim.to_string().starts_with("m.yaml: dimension 3"),
        "{wrong_dim}"
    );
    let bad = text.replacen("format: mantra-gmm-spd", "format: other", 1);
    assert!(Gmm::<U3>::from_yaml(&bad, "m.yaml").is_err());
    let syntax = Gmm::<U3>::from_yaml("format: [", "m.yaml").unwrap_err();
    assert!(syntax.to_string().contains("line"), "{syntax}");
}

#[test]
fn profile_has_both_ends_and_round_trips_through_csv() {
    let data = geodesic_data(2, 15, 0.1, 4);
    let gmm = Gmm::fit(&data, &GmmSettings::new(3)).unwrap();
    let profile = Profile::from_gmm(&gmm, 11).unwrap();
    assert_eq!(profile.points.len(), 11);
    assert_eq!(profile.points[0].t, 0.0);
    assert_eq!(profile.points[10].t, 1.0);
    assert!((profile.points[3].t - 0.3).abs() < 1e-15);
    let text = profile.to_csv().unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("t,m_xx,m_xy,m_xz,m_yy,m_yz,m_zz,c_11,c_12,"));
    assert!(header.ends_with("c_56,c_66"));
    assert_eq!(header.split(',').count(), 28);
    let back = Profile::from_csv(&text, "p.csv").unwrap();
    assert_eq!(back, profile);
    // Geodesic interpolation hits the points and clamps at the ends.
    let m = profile.at(0.6, 2.0).unwrap();
    assert!(spd::distance(&m, &profile.points[3].mean).unwrap() < 1e-12);
    let end = profile.at(5.0, 2.0).unwrap();
    assert!(spd::distance(&end, &profile.points[10].mean).unwrap() < 1e-12);
    // A non-SPD ellipsoid names its line.
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut fields: Vec<String> = lines[3].split(',').map(str::to_string).collect();
    fields[1] = "-1".into();
    lines[3] = fields.join(",");
    let err = Profile::from_csv(&lines.join("\n"), "p.csv").unwrap_err();
    assert!(
        err.to_string()
            .starts_with("p.csv: row 4: ellipsoid: matrix is not positive definite"),
        "{err}"
    );
}

#[test]
fn bad_training_inputs_are_named() {
    let mut data = geodesic_data(2, 10, 0.05, 8);
    let settings = GmmSettings::new(3);
    let too_many = Gmm::fit(&data, &GmmSettings::new(11)).unwrap_err();
    assert_eq!(
        too_many.to_string(),
        "11 states need at least 11 samples in every demonstration and 2 per state; demonstration 0 has 10 samples"
    );
    assert!(matches!(
        Gmm::fit(&data, &GmmSettings::new(0)),
        Err(LearnError::BadSetting { name: "states", .. })
    ));
    data.demonstrations[1][4].m = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    let err = Gmm::fit(&data, &settings).unwrap_err();
    assert_eq!(
        err.to_string(),
        "demonstration 1, sample 4: matrix is not positive definite: smallest eigenvalue -1e0"
    );
    data.demonstrations[1][4].m[(0, 1)] = 0.5;
    let err = Gmm::fit(&data, &settings).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("demonstration 1, sample 4: matrix is not symmetric")
    );
    data.demonstrations[1][4].t = f64::NAN;
    assert!(matches!(
        Gmm::fit(&data, &settings),
        Err(LearnError::BadTime { location, .. }) if location == "demonstration 1, sample 4"
    ));
    let empty = TrainingData::<U3>::new(vec![]);
    assert!(matches!(
        Gmm::fit(&empty, &settings),
        Err(LearnError::NoData(_))
    ));
}
