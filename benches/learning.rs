//! Criterion benchmarks of GMM learning on R x S++ (15 trials x 60 samples, 6 states) and of
//! GMR per query.

use criterion::{Criterion, criterion_group, criterion_main};
use mantra::learning::{Gmm, GmmSettings, Gmr, TimedSample, TrainingData};
use mantra::spd::{self, SpdPoint};
use nalgebra::{Matrix3, Rotation3, U3, Vector3};
use std::hint::black_box;

fn spd_matrix(a: f64, b: f64, c: f64, l: [f64; 3]) -> Matrix3<f64> {
    let r = *Rotation3::from_euler_angles(a, b, c).matrix();
    r * Matrix3::from_diagonal(&Vector3::from(l)) * r.transpose()
}

/// 15 demonstrations of 60 samples along a geodesic with a deterministic perturbation.
fn data() -> TrainingData<U3> {
    let a = spd_matrix(0.2, -0.4, 0.9, [0.2, 0.05, 0.02]);
    let b = spd_matrix(-0.8, 0.3, 0.1, [0.03, 0.12, 0.3]);
    let demos = (0..15)
        .map(|d| {
            (0..60)
                .map(|i| {
                    let t = i as f64 / 59.0;
                    let c = spd::geodesic(&a, &b, t).unwrap();
                    let phase = (d * 60 + i) as f64;
                    let w = Matrix3::new(
                        (phase * 0.7).sin(),
                        (phase * 1.3).sin(),
                        (phase * 0.4).cos(),
                        (phase * 1.3).sin(),
                        (phase * 2.1).cos(),
                        (phase * 0.9).sin(),
                        (phase * 0.4).cos(),
                        (phase * 0.9).sin(),
                        (phase * 1.7).cos(),
                    ) * 0.1;
                    TimedSample {
                        t,
                        m: SpdPoint::new(&c).unwrap().exp_whitened(&w).unwrap(),
                    }
                })
                .collect()
        })
        .collect();
    TrainingData::new(demos)
}

fn learning(c: &mut Criterion) {
    let data = data();
    let settings = GmmSettings::new(6);
    let mut group = c.benchmark_group("learning");
    group.sample_size(10);
    group.bench_function("gmm_fit_15x60_6_states", |bench| {
        bench.iter(|| Gmm::fit(black_box(&data), black_box(&settings)).unwrap())
    });
    group.finish();
    let gmm = Gmm::fit(&data, &settings).unwrap();
    let mut gmr = Gmr::new(&gmm).unwrap();
    let mut t = 0.0;
    c.bench_function("learning/gmr_query_6_states", |bench| {
        bench.iter(|| {
            t = if t >= 1.0 { 0.0 } else { t + 0.01 };
            gmr.regress(black_box(t)).unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts, which CI machines may lack.
    config = Criterion::default().without_plots();
    targets = learning
}
criterion_main!(benches);
