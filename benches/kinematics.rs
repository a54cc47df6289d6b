//! One full control-step evaluation of the kinematics on Centauro (floating base, home
//! posture perturbed): forward kinematics, the four foot Jacobians (wheel centres), the
//! centre-of-mass Jacobian, both hand Jacobians, the right hand's velocity manipulability
//! and its manipulability Jacobian (right arm + torso columns).

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use mantra::ellipsoid::velocity_manipulability;
use mantra::kinematics::{
    BaseKind, Data, Model, Postures, com_jacobian, forward_kinematics, manipulability_jacobian,
    point_jacobian,
};
use mantra::robot::{JointGroup, RobotDescription};
use nalgebra::{Matrix3xX, Matrix6xX, Vector3};

fn control_step(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/centauro");
    let model = Model::from_urdf_file(&root.join("centauro.urdf"), BaseKind::Floating).unwrap();
    let mut q = Postures::read(&root.join("postures.yaml"))
        .unwrap()
        .configuration(&model, "home")
        .unwrap();
    for (i, v) in q.joints.iter_mut().enumerate() {
        *v += 0.01 * (i as f64).sin();
    }
    let feet: Vec<_> = (1..=4)
        .map(|k| model.link_id(&format!("wheel_{k}")).unwrap())
        .collect();
    let left = model.link_id("arm1_8").unwrap();
    let right = model.link_id("arm2_8").unwrap();
    let robot = RobotDescription::beside(&root.join("centauro.urdf")).unwrap();
    let columns = robot
        .joint_groups_columns(&model, &[JointGroup::RightArm, JointGroup::Torso])
        .unwrap();
    let mut data = Data::new(&model);
    let mut jf = vec![Matrix6xX::zeros(model.nv()); 4];
    let mut jc = Matrix3xX::zeros(model.nv());
    let mut jl = Matrix6xX::zeros(model.nv());
    let mut jr = Matrix6xX::zeros(model.nv());
    let mut jm = Matrix6xX::zeros(model.nv());
    let origin = Vector3::zeros();
    c.bench_function(
        "centauro control step (FK, 4 feet, CoM, 2 hands, J_m)",
        |b| {
            b.iter(|| {
                forward_kinematics(&model, &mut data, black_box(&q)).unwrap();
                for (foot, j) in feet.iter().zip(jf.iter_mut()) {
                    point_jacobian(&model, &data, *foot, &origin, j);
                }
                com_jacobian(&model, &data, &mut jc);
                point_jacobian(&model, &data, left, &origin, &mut jl);
                point_jacobian(&model, &data, right, &origin, &mut jr);
                let m = velocity_manipulability(&jr, &columns);
                manipulability_jacobian(&model, right, &jr, &columns, &mut jm);
                black_box((&jf, &jc, &jl, &m, &jm));
            })
        },
    );
    c.bench_function("centauro forward kinematics", |b| {
        b.iter(|| forward_kinematics(&model, &mut data, black_box(&q)).unwrap())
    });
    let all = robot
        .joint_groups_columns(&model, &[JointGroup::All])
        .unwrap();
    c.bench_function("centauro manipulability Jacobian (all 44 columns)", |b| {
        b.iter(|| manipulability_jacobian(&model, right, black_box(&jr), &all, &mut jm))
    });
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts, which CI machines may lack.
    config = Criterion::default().without_plots();
    targets = control_step
}
criterion_main!(benches);
