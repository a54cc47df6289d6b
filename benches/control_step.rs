//! One control step of the SM scenario on Centauro, split into its parts: the kinematic
//! evaluation (forward kinematics, foot / hand / CoM Jacobians, manipulability Jacobian),
//! the prioritized command (balance, position, manipulability) and one physics step of the
//! simulator (one control period).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DVector, Matrix3};

use mantra::control::{self, BalanceReference, Controller, Hierarchy, joint_velocity_bounds};
use mantra::experiment::RobotKinematics;
use mantra::kinematics::{BaseKind, Model, Postures};
use mantra::scenario::{Composition, Task};
use mantra::sim::{SimConfig, World};

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let urdf = root.join("robots/centauro/centauro.urdf");
    let model = Model::from_urdf_file(&urdf, BaseKind::Floating).unwrap();
    let q0 = Postures::read(&root.join("robots/centauro/postures.yaml"))
        .unwrap()
        .configuration(&model, "home")
        .unwrap();
    let lower: Vec<f64> = model.joints().iter().map(|j| j.lower).collect();
    let upper: Vec<f64> = model.joints().iter().map(|j| j.upper).collect();
    let vmax: Vec<f64> = model.joints().iter().map(|j| j.velocity.max(1.0)).collect();
    let mut world =
        World::from_urdf_file(&urdf, q0.joints.as_slice(), SimConfig::default()).unwrap();
    let state = world.read_state();
    let mut robot = RobotKinematics::new(
        model,
        Task::Sm,
        &["arm2_8".to_string()],
        &["torso".to_string(), "right_arm".to_string()],
    )
    .unwrap();
    let eval = robot.evaluate(&state).unwrap();
    let balance = BalanceReference {
        feet: eval.feet.clone(),
        com: eval.com,
        k_feet: 10.0,
        k_com: 10.0,
        no_rolling: true,
        hold_base_orientation: true,
        hold_base_height: true,
    };
    let target = vec![eval.hands[0] + nalgebra::Vector3::new(0.1, 0.0, 0.1)];
    let controller = Controller {
        hierarchy: Hierarchy::Switching { t: 1.0 },
        composition: Composition::Recursive,
        damping_threshold: 0.045,
    };
    let md = eval.manipulability * 1.5 + Matrix3::identity() * 0.01;
    let q: Vec<f64> = state.q.iter().copied().collect();

    c.bench_function("kinematic evaluation (SM)", |b| {
        b.iter(|| robot.evaluate(&state).unwrap())
    });
    c.bench_function("prioritized command (SM)", |b| {
        b.iter(|| {
            let bt = control::balance_task(
                &balance,
                &eval.foot_jacobians,
                &eval.feet,
                &eval.com_jacobian,
                &eval.com,
            );
            let pt = control::position_task(
                &eval.hand_jacobians,
                &eval.hands,
                &target,
                &[nalgebra::Vector3::zeros()],
                2.0,
            );
            let log = mantra::spd::log_map(&eval.manipulability, &md).unwrap();
            let e = DVector::from_iterator(6, mantra::spd::mandel3(&log).iter().copied());
            let mt = control::manipulability_task(&eval.manipulability_jacobian, &e, 3.0);
            let bounds = joint_velocity_bounds(&q, &lower, &upper, &vmax, 0.01, 0.02);
            controller.command(1.5, &bt, &pt, &mt, &bounds)
        })
    });
    let zero = vec![0.0; q.len()];
    c.bench_function("physics, one control period (10 ms)", |b| {
        b.iter(|| {
            world.send_command(&zero).unwrap();
            world.step().unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
