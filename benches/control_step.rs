//! One control step (kinematics, the three tasks, the recursive task priority within joint
//! bounds, the trace row) of every shipped scenario, through the same [`ControlLoop`] that
//! `mantra run` uses, on the states the shipped runs visit: the setup records them with
//! [`mantra::experiment::collect_states`] (the run's own preparation and loop), and each iteration
//! replays the next recorded state.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};

use mantra::experiment::collect_states;
use mantra::scenario::Scenario;

const SCENARIOS: [&str; 4] = [
    "sm_prescrewing",
    "sm_position_first",
    "sm_manipulability_first",
    "c5_carrying",
];

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cache = root.join("target/bench-cache");
    for name in SCENARIOS {
        let s = Scenario::load(&root.join(format!("scenarios/{name}.yaml"))).unwrap();
        let mut recording = collect_states(&s, &cache).unwrap();
        assert!(
            recording.failure.is_none(),
            "{name}: {:?}",
            recording.failure
        );
        let states = recording.states;
        let mut i = 0;
        c.bench_function(&format!("control step ({name})"), |b| {
            b.iter(|| {
                let (t, state) = &states[i % states.len()];
                i += 1;
                recording.control.step(*t, state).unwrap().qdot[0]
            })
        });
    }
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts, which CI machines may lack.
    config = Criterion::default().sample_size(30).without_plots();
    targets = bench
}
criterion_main!(benches);
