//! Criterion benchmarks of the 3 x 3 SPD kernels used by the controller and the GMM.

use criterion::{Criterion, criterion_group, criterion_main};
use mantra::spd::{self, SpdPoint};
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::hint::black_box;

fn spd_matrix(a: f64, b: f64, c: f64, l: [f64; 3]) -> Matrix3<f64> {
    let r = *Rotation3::from_euler_angles(a, b, c).matrix();
    r * Matrix3::from_diagonal(&Vector3::from(l)) * r.transpose()
}

fn kernels(c: &mut Criterion) {
    let a = spd_matrix(0.3, -0.7, 1.1, [2.0, 0.5, 0.1]);
    let b = spd_matrix(-1.2, 0.4, 0.25, [0.3, 1.7, 4.0]);
    let l = spd::log_map(&a, &b).unwrap();
    let p = SpdPoint::new(&a).unwrap();
    c.bench_function("spd3/distance", |bench| {
        bench.iter(|| spd::distance(black_box(&a), black_box(&b)).unwrap())
    });
    c.bench_function("spd3/exp_map", |bench| {
        bench.iter(|| spd::exp_map(black_box(&a), black_box(&l)).unwrap())
    });
    c.bench_function("spd3/log_map", |bench| {
        bench.iter(|| spd::log_map(black_box(&a), black_box(&b)).unwrap())
    });
    c.bench_function("spd3/log_map_cached_base", |bench| {
        bench.iter(|| black_box(&p).log(black_box(&b)).unwrap())
    });
    c.bench_function("spd3/transport", |bench| {
        bench.iter(|| spd::transport(black_box(&a), black_box(&b), black_box(&l)).unwrap())
    });
    c.bench_function("spd3/transport_map", |bench| {
        bench.iter(|| spd::transport_map(black_box(&a), black_box(&b)).unwrap())
    });
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts, which CI machines may lack.
    config = Criterion::default().without_plots();
    targets = kernels
}
criterion_main!(benches);
