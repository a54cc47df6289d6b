//! One physics step of the standing Centauro (home posture, zero command) in each actuation
//! mode at the default settings (2 ms physics step, 4 solver iterations, merged fixed links,
//! neck, velodyne, wrist F/T and wheel joints frozen). A `World::step` is one control period
//! of 10 ms = 5 physics steps; the figure per physics step is the measured time / 5.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use mantra::sim::{Actuation, SimConfig, World};

fn physics_step(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/centauro");
    for actuation in [Actuation::Kinematic, Actuation::Motors] {
        let config = SimConfig {
            actuation,
            ..SimConfig::default()
        };
        let mut world = World::from_posture(
            &root.join("centauro.urdf"),
            &root.join("postures.yaml"),
            "home",
            config,
        )
        .unwrap();
        let mut group = c.benchmark_group("sim");
        group.sample_size(20);
        group.bench_function(
            format!("control period (5 physics steps), {actuation:?}"),
            |b| b.iter(|| black_box(world.step()).unwrap()),
        );
        group.finish();
    }
}

criterion_group!(benches, physics_step);
criterion_main!(benches);
