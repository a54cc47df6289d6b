//! One control period (10 ms = 5 physics steps of 2 ms) of the standing Centauro (home
//! posture, zero command) in each actuation mode, at the default settings (1 solver iteration
//! with 4 PGS sweeps, friction in the bias pass, merged fixed links, neck, velodyne, wrist F/T
//! and wheel joints frozen) and at Rapier's solver defaults (4 solver iterations, 1 PGS sweep,
//! friction only in the stabilization pass; the simulator's defaults before). The figure per
//! physics step is the measured time / 5; the real-time factor is 2 ms / that.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use mantra::robot::RobotDescription;
use mantra::sim::{Actuation, SimConfig, World};

fn physics_step(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/centauro");
    let defaults =
        SimConfig::for_robot(&RobotDescription::beside(&root.join("centauro.urdf")).unwrap());
    let rapier_defaults = SimConfig {
        solver_iterations: 4,
        pgs_iterations: 1,
        friction_in_bias_pass: false,
        ..defaults.clone()
    };
    for (label, base) in [
        ("defaults", defaults),
        ("rapier solver defaults", rapier_defaults),
    ] {
        for actuation in [Actuation::Kinematic, Actuation::Motors] {
            let config = SimConfig {
                actuation,
                ..base.clone()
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
                format!("control period (5 physics steps), {actuation:?}, {label}"),
                |b| b.iter(|| black_box(world.step()).unwrap()),
            );
            group.finish();
        }
    }
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts, which CI machines may lack.
    config = Criterion::default().without_plots();
    targets = physics_step
}
criterion_main!(benches);
