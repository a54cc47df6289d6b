//! Sweep speed-up: the same sweep of 8 short SM runs with 1 and with 2 worker threads.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use mantra::experiment::sweep::{Sweep, SweepOptions, run_experiments};

fn sweep_speedup(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sm_prescrewing.yaml");
    let path = dir.path().join("sweep.yaml");
    std::fs::write(
        &path,
        format!(
            "base: {}\nset: {{control.duration: 1.0}}\ngrid:\n  control.switch_time: [0.2, 0.4, 0.6, 0.8]\n\
             variants:\n  - {{control.hierarchy: switching}}\n  - {{control.hierarchy: position_first}}\n",
            base.display()
        ),
    )
    .unwrap();
    let sweep = Sweep::load(&path).unwrap();
    assert_eq!(sweep.runs.len(), 8);
    let mut group = c.benchmark_group("sweep_8_runs");
    group.sample_size(10);
    for jobs in [1usize, 2] {
        group.bench_function(format!("{jobs}_threads"), |b| {
            b.iter(|| {
                let out = dir.path().join(format!("out{jobs}"));
                let options = SweepOptions {
                    out,
                    jobs,
                    resume: false,
                    shard: None,
                    progress: false,
                };
                run_experiments(&sweep, &options, &Default::default()).unwrap()
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts, which CI machines may lack.
    config = Criterion::default().without_plots();
    targets = sweep_speedup
}
criterion_main!(benches);
