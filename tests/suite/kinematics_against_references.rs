//! Tests of the kinematics: analytic derivatives against central finite differences, the
//! project URDF against the reference description, planar arms against closed forms, and
//! bad inputs against their error messages.

use crate::common;

use std::path::{Path, PathBuf};

use mantra::ellipsoid::{dual_arm_manipulability, force_manipulability, velocity_manipulability};
use mantra::kinematics::{
    BaseKind, Configuration, Data, Model, Postures, base_velocity_for_momentum, center_of_mass,
    centroidal_momentum_matrix, com_jacobian, dual_manipulability_jacobian,
    force_manipulability_jacobian, forward_kinematics, integrate, jacobian_derivative, link_pose,
    manipulability_jacobian, point_jacobian, point_position, read_configuration,
    world_point_jacobian,
};
use mantra::robot::{JointGroup, RobotDescription};
use mantra::spd::mandel3;
use nalgebra::{DVector, Matrix3, Matrix3xX, Matrix6xX, UnitQuaternion, Vector3, Vector6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn centauro_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/centauro/centauro.urdf")
}

fn centauro(base: BaseKind) -> Model {
    Model::from_urdf_file(&centauro_path(), base).expect("the project URDF loads")
}

/// A random configuration: joints uniform within their limits (continuous joints in
/// [-pi, pi]), base anywhere in a 1 m cube with a random orientation.
fn random_configuration(model: &Model, rng: &mut ChaCha8Rng) -> Configuration {
    let mut q = Configuration::neutral(model);
    for (i, j) in model.joints().iter().enumerate() {
        let (lo, hi) = if j.lower.is_finite() {
            (j.lower, j.upper)
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        };
        q.joints[i] = lo + (hi - lo) * rng.random::<f64>();
    }
    q.base_position = Vector3::new(rng.random(), rng.random(), rng.random());
    let axis = Vector3::new(
        rng.random::<f64>() - 0.5,
        rng.random::<f64>() - 0.5,
        rng.random::<f64>() - 0.5,
    );
    q.base_orientation = UnitQuaternion::from_scaled_axis(axis * 4.0);
    q
}

fn unit_velocity(model: &Model, k: usize) -> DVector<f64> {
    let mut v = DVector::zeros(model.nv());
    v[k] = 1.0;
    v
}

/// Central finite difference of a matrix-valued function of the configuration along
/// coordinate k (base rotations perturbed as `R <- exp(e_b h) R`).
fn central_difference<F, M>(model: &Model, q: &Configuration, k: usize, h: f64, mut f: F) -> M
where
    F: FnMut(&Configuration) -> M,
    M: std::ops::Sub<Output = M> + std::ops::Mul<f64, Output = M>,
{
    let v = unit_velocity(model, k);
    let plus = f(&integrate(model, q, &v, h));
    let minus = f(&integrate(model, q, &v, -h));
    (plus - minus) * (0.5 / h)
}

const H: f64 = 1e-6;

/// Asserts `diff <= tol * max(scale, 1)`.
fn assert_close(what: &str, diff: f64, scale: f64, tol: f64) {
    assert!(
        diff <= tol * scale.max(1.0),
        "{what}: difference {diff:e} above {tol:e} (scale {scale:e})"
    );
}

fn fk(model: &Model, q: &Configuration) -> Data {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    data
}

fn jacobian_at(
    model: &Model,
    q: &Configuration,
    link: &str,
    point: &Vector3<f64>,
) -> Matrix6xX<f64> {
    let data = fk(model, q);
    let mut j = Matrix6xX::zeros(model.nv());
    point_jacobian(model, &data, model.link_id(link).unwrap(), point, &mut j);
    j
}

// ---------------------------------------------------------------------------------------
// Finite differences on Centauro.

#[test]
fn point_jacobians_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for base in [BaseKind::Floating, BaseKind::Fixed] {
        let model = centauro(base);
        for (trial, link) in ["arm2_8", "arm1_8", "wheel_3", "neck_2", "torso_2", "pelvis"]
            .iter()
            .enumerate()
        {
            let q = random_configuration(&model, &mut rng);
            let point = Vector3::new(0.05, -0.02, 0.1 * trial as f64);
            let id = model.link_id(link).unwrap();
            let j = jacobian_at(&model, &q, link, &point);
            for k in 0..model.nv() {
                let v = unit_velocity(&model, k);
                let qp = integrate(&model, &q, &v, H);
                let qm = integrate(&model, &q, &v, -H);
                let (dp, dm) = (fk(&model, &qp), fk(&model, &qm));
                let lin =
                    (point_position(&dp, id, &point) - point_position(&dm, id, &point)) / (2.0 * H);
                let rp = link_pose(&dp, id).rotation;
                let rm = link_pose(&dm, id).rotation;
                let ang = (rp * rm.inverse()).scaled_axis() / (2.0 * H);
                let mut fd = Vector6::zeros();
                fd.fixed_rows_mut::<3>(0).copy_from(&lin);
                fd.fixed_rows_mut::<3>(3).copy_from(&ang);
                let diff = (fd - j.column(k)).norm();
                assert_close(&format!("{link} column {k} ({base:?})"), diff, 1.0, 1e-7);
            }
            // The same point given in world coordinates has the same Jacobian.
            let data = fk(&model, &q);
            let mut jw = Matrix6xX::zeros(model.nv());
            world_point_jacobian(
                &model,
                &data,
                id,
                &point_position(&data, id, &point),
                &mut jw,
            );
            assert!((jw - &j).norm() < 1e-12);
        }
    }
}

#[test]
fn com_jacobian_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for base in [BaseKind::Floating, BaseKind::Fixed] {
        let model = centauro(base);
        for _ in 0..3 {
            let q = random_configuration(&model, &mut rng);
            let data = fk(&model, &q);
            let mut jc = Matrix3xX::zeros(model.nv());
            com_jacobian(&model, &data, &mut jc);
            for k in 0..model.nv() {
                let fd = central_difference(&model, &q, k, H, |q| center_of_mass(&fk(&model, q)));
                let diff = (fd - jc.column(k)).norm();
                assert_close(&format!("CoM column {k} ({base:?})"), diff, 1.0, 1e-7);
            }
        }
    }
}

/// The centroidal momentum `[p; k_G]` of generalized velocity `nu`, summed link by link from
/// the links' point Jacobians at their centres of mass (no body merging, no subtree sums).
fn momentum_from_links(model: &Model, q: &Configuration, nu: &DVector<f64>) -> Vector6<f64> {
    let data = fk(model, q);
    let c = center_of_mass(&data);
    let mut j = Matrix6xX::zeros(model.nv());
    let (mut p, mut k) = (Vector3::zeros(), Vector3::zeros());
    for link in model.links() {
        let id = model.link_id(&link.name).unwrap();
        point_jacobian(model, &data, id, &link.com, &mut j);
        let twist = &j * nu;
        let v = twist.fixed_rows::<3>(0).into_owned();
        let w = twist.fixed_rows::<3>(3).into_owned();
        let r = link_pose(&data, id).rotation.to_rotation_matrix();
        let cl = point_position(&data, id, &link.com);
        p += link.mass * v;
        k += r * link.inertia * r.transpose() * w + (cl - c).cross(&(link.mass * v));
    }
    Vector6::new(p.x, p.y, p.z, k.x, k.y, k.z)
}

#[test]
fn centroidal_momentum_matrix_is_the_sum_of_the_link_momenta() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for base in [BaseKind::Floating, BaseKind::Fixed] {
        let model = centauro(base);
        for _ in 0..4 {
            let q = random_configuration(&model, &mut rng);
            let mut data = fk(&model, &q);
            let mut a_g = Matrix6xX::zeros(0);
            centroidal_momentum_matrix(&model, &mut data, &mut a_g);
            assert_eq!(a_g.ncols(), model.nv());
            let nu = DVector::from_fn(model.nv(), |_, _| rng.random::<f64>() * 2.0 - 1.0);
            let expected = momentum_from_links(&model, &q, &nu);
            let got = &a_g * &nu;
            let diff = (got - expected).norm();
            assert_close(&format!("A_G nu ({base:?})"), diff, expected.norm(), 1e-12);
        }
    }
}

#[test]
fn centroidal_momentum_matrix_matches_finite_differences() {
    // Column k of A_G is the momentum of the motion along coordinate k; each link's
    // velocity and angular velocity are taken by central differences of its pose.
    let model = centauro(BaseKind::Floating);
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let q = random_configuration(&model, &mut rng);
    let mut data = fk(&model, &q);
    let c = center_of_mass(&data);
    let mut a_g = Matrix6xX::zeros(model.nv());
    centroidal_momentum_matrix(&model, &mut data, &mut a_g);
    let h = 1e-6;
    for k in 0..model.nv() {
        let v = unit_velocity(&model, k);
        let plus = fk(&model, &integrate(&model, &q, &v, h));
        let minus = fk(&model, &integrate(&model, &q, &v, -h));
        let (mut p, mut l) = (Vector3::zeros(), Vector3::zeros());
        for link in model.links() {
            let id = model.link_id(&link.name).unwrap();
            let vel = (point_position(&plus, id, &link.com)
                - point_position(&minus, id, &link.com))
                / (2.0 * h);
            let turn = link_pose(&plus, id).rotation * link_pose(&minus, id).rotation.inverse();
            let w = turn.scaled_axis() / (2.0 * h);
            let r = link_pose(&data, id).rotation.to_rotation_matrix();
            let cl = point_position(&data, id, &link.com);
            p += link.mass * vel;
            l += r * link.inertia * r.transpose() * w + (cl - c).cross(&(link.mass * vel));
        }
        let fd = Vector6::new(p.x, p.y, p.z, l.x, l.y, l.z);
        let diff = (fd - a_g.column(k)).norm();
        assert_close(&format!("A_G column {k}"), diff, fd.norm(), 1e-6);
    }
}

#[test]
fn base_velocity_for_momentum_inverts_the_base_columns() {
    let model = centauro(BaseKind::Floating);
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let q = random_configuration(&model, &mut rng);
    let mut data = fk(&model, &q);
    let mut a_g = Matrix6xX::zeros(model.nv());
    centroidal_momentum_matrix(&model, &mut data, &mut a_g);
    let nu = DVector::from_fn(model.nv(), |_, _| rng.random::<f64>() - 0.5);
    let h = &a_g * &nu;
    let qdot = nu.rows(6, model.n_joints()).into_owned();
    let base = base_velocity_for_momentum(&a_g, &h, &qdot).expect("A_b is invertible");
    assert!(
        (base - nu.fixed_rows::<6>(0)).norm() < 1e-10,
        "{base} vs {nu}"
    );
    // The angular rows of the base rotation columns are the centroidal inertia: a pure base
    // rotation about the CoM carries no linear momentum.
    let rotation = a_g.fixed_view::<3, 3>(3, 3).into_owned();
    assert!((rotation - rotation.transpose()).norm() < 1e-10);
    assert!(rotation.symmetric_eigenvalues().iter().all(|&l| l > 0.0));
    let wrong = DVector::zeros(3);
    assert!(base_velocity_for_momentum(&a_g, &h, &wrong).is_none());
}

#[test]
fn centre_of_mass_is_the_mass_weighted_mean_of_the_links() {
    let model = centauro(BaseKind::Floating);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let q = random_configuration(&model, &mut rng);
    let data = fk(&model, &q);
    let mut sum = Vector3::zeros();
    let mut mass = 0.0;
    for link in model.links() {
        let id = model.link_id(&link.name).unwrap();
        sum += link.mass * point_position(&data, id, &link.com);
        mass += link.mass;
    }
    assert!((mass - model.total_mass()).abs() < 1e-12);
    assert!((sum / mass - center_of_mass(&data)).norm() < 1e-12);
}

#[test]
fn joint_derivative_jacobian_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for base in [BaseKind::Floating, BaseKind::Fixed] {
        let model = centauro(base);
        for link in ["arm2_8", "wheel_1", "arm1_6"] {
            let q = random_configuration(&model, &mut rng);
            let point = Vector3::new(0.01, 0.03, -0.07);
            let id = model.link_id(link).unwrap();
            let j = jacobian_at(&model, &q, link, &point);
            let mut dj = Matrix6xX::zeros(model.nv());
            for k in 0..model.nv() {
                jacobian_derivative(&model, id, &j, k, &mut dj);
                let fd =
                    central_difference(&model, &q, k, H, |q| jacobian_at(&model, q, link, &point));
                let diff = (fd - &dj).norm();
                assert_close(&format!("dJ/dq_{k} of {link} ({base:?})"), diff, 1.0, 1e-6);
            }
        }
    }
}

fn single_ellipsoid(
    model: &Model,
    q: &Configuration,
    link: &str,
    columns: &[usize],
) -> Matrix3<f64> {
    velocity_manipulability(&jacobian_at(model, q, link, &Vector3::zeros()), columns)
}

fn dual_ellipsoid(model: &Model, q: &Configuration, columns: &[usize]) -> Matrix3<f64> {
    let l = jacobian_at(model, q, "arm1_8", &Vector3::zeros());
    let r = jacobian_at(model, q, "arm2_8", &Vector3::zeros());
    dual_arm_manipulability(&r, &l, columns)
}

/// A configuration away from the arms' singularities and joint limits (home posture plus
/// a random perturbation), for the force ellipsoids.
fn home_perturbed(model: &Model, rng: &mut ChaCha8Rng) -> Configuration {
    let postures = Postures::read(&centauro_path().with_file_name("postures.yaml")).unwrap();
    let mut q = postures.configuration(model, "home").unwrap();
    for i in 0..model.n_joints() {
        q.joints[i] += 0.2 * (rng.random::<f64>() - 0.5);
    }
    q.base_orientation = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.2, 1.0));
    q
}

#[test]
fn manipulability_jacobians_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for base in [BaseKind::Floating, BaseKind::Fixed] {
        let model = centauro(base);
        let actuated: Vec<usize> = (model.base_dofs()..model.nv()).collect();
        let arm_torso = {
            let robot = RobotDescription::beside(&centauro_path()).unwrap();
            let mut c = robot
                .joint_group_columns(&model, JointGroup::RightArm)
                .unwrap();
            c.extend(
                robot
                    .joint_group_columns(&model, JointGroup::Torso)
                    .unwrap(),
            );
            c
        };
        for columns in [actuated, arm_torso] {
            let q = home_perturbed(&model, &mut rng);
            let right = jacobian_at(&model, &q, "arm2_8", &Vector3::zeros());
            let left = jacobian_at(&model, &q, "arm1_8", &Vector3::zeros());
            let rid = model.link_id("arm2_8").unwrap();
            let lid = model.link_id("arm1_8").unwrap();

            let m = velocity_manipulability(&right, &columns);
            let mut jm = Matrix6xX::zeros(model.nv());
            manipulability_jacobian(&model, rid, &right, &columns, &mut jm);
            let md = dual_arm_manipulability(&right, &left, &columns);
            let mut jmd = Matrix6xX::zeros(model.nv());
            dual_manipulability_jacobian(&model, rid, &right, lid, &left, &columns, &mut jmd);
            let mut jf = Matrix6xX::zeros(model.nv());
            force_manipulability_jacobian(&m, &jm, &mut jf).unwrap();
            let mut jfd = Matrix6xX::zeros(model.nv());
            force_manipulability_jacobian(&md, &jmd, &mut jfd).unwrap();

            let scale = jm.norm();
            for k in 0..model.nv() {
                let tag = format!("column {k} ({base:?}, {} columns)", columns.len());
                let fd = central_difference(&model, &q, k, H, |q| {
                    mandel3(&single_ellipsoid(&model, q, "arm2_8", &columns))
                });
                assert_close(
                    &format!("single J_m {tag}"),
                    (fd - jm.column(k)).norm(),
                    scale,
                    1e-7,
                );
                let fd = central_difference(&model, &q, k, H, |q| {
                    mandel3(&dual_ellipsoid(&model, q, &columns))
                });
                assert_close(
                    &format!("dual J_m {tag}"),
                    (fd - jmd.column(k)).norm(),
                    scale,
                    1e-7,
                );
                let fd = central_difference(&model, &q, k, H, |q| {
                    mandel3(
                        &force_manipulability(&single_ellipsoid(&model, q, "arm2_8", &columns))
                            .unwrap(),
                    )
                });
                assert_close(
                    &format!("force J_m {tag}"),
                    (fd - jf.column(k)).norm(),
                    jf.norm(),
                    1e-6,
                );
                let fd = central_difference(&model, &q, k, H, |q| {
                    mandel3(&force_manipulability(&dual_ellipsoid(&model, q, &columns)).unwrap())
                });
                assert_close(
                    &format!("dual force J_m {tag}"),
                    (fd - jfd.column(k)).norm(),
                    jfd.norm(),
                    1e-6,
                );
            }
            // Translating the base changes no ellipsoid; columns of other branches are zero.
            if base == BaseKind::Floating {
                for k in 0..3 {
                    assert_eq!(jm.column(k).norm(), 0.0);
                }
                assert!(
                    jm.column(3).norm() > 0.0,
                    "turning the base turns the ellipsoid"
                );
            }
            let wheel = model.joint_column(model.joint_index("knee_pitch_2").unwrap());
            assert_eq!(jm.column(wheel).norm(), 0.0);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Centauro structure, groups and postures.

#[test]
fn centauro_coordinate_order_and_groups() {
    let model = centauro(BaseKind::Floating);
    assert_eq!(model.n_joints(), 44);
    assert_eq!(model.nv(), 50);
    assert_eq!(model.root_link(), "pelvis");
    let names = model.joint_names();
    let expected_start = [
        "torso_yaw",
        "neck_yaw",
        "neck_pitch",
        "neck_velodyne",
        "j_arm1_1",
        "j_arm1_2",
        "j_arm1_3",
        "j_arm1_4",
        "j_arm1_5",
        "j_arm1_6",
        "j_arm1_7",
        "j_ft_1",
        "j_arm2_1",
    ];
    assert_eq!(&names[..expected_start.len()], &expected_start);
    assert_eq!(
        &names[20..26],
        &[
            "hip_yaw_1",
            "hip_pitch_1",
            "knee_pitch_1",
            "ankle_pitch_1",
            "ankle_yaw_1",
            "j_wheel_1"
        ]
    );
    assert_eq!(names[43], "j_wheel_4");
    let robot = RobotDescription::beside(&centauro_path()).unwrap();
    let group = |g| robot.joint_group_columns(&model, g).unwrap();
    let right = group(JointGroup::RightArm);
    assert_eq!(right.len(), 7);
    assert_eq!(right[0], 6 + model.joint_index("j_arm2_1").unwrap());
    assert_eq!(group(JointGroup::LeftArm).len(), 7);
    assert_eq!(group(JointGroup::Torso), vec![6]);
    assert_eq!(group(JointGroup::Legs).len(), 24);
    assert_eq!(group(JointGroup::All), (6..50).collect::<Vec<_>>());
    assert_eq!("legs".parse::<JointGroup>().unwrap(), JointGroup::Legs);
    let err = "arms".parse::<JointGroup>().unwrap_err();
    assert!(err.contains("unknown joint group `arms`"), "{err}");
}

#[test]
fn fixed_links_keep_their_offsets() {
    // arm2_8 hangs from ft_arm2 by a fixed joint: origin 0, yaw -pi/2 (the URDF writes
    // -1.5707963268, within 1e-10 of it).
    let model = centauro(BaseKind::Floating);
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let q = random_configuration(&model, &mut rng);
    let data = fk(&model, &q);
    let hand = link_pose(&data, model.link_id("arm2_8").unwrap());
    let ft = link_pose(&data, model.link_id("ft_arm2").unwrap());
    let offset = ft.inverse() * hand;
    assert!(offset.translation.vector.norm() < 1e-12);
    let expected = UnitQuaternion::from_euler_angles(0.0, 0.0, -std::f64::consts::FRAC_PI_2);
    assert!(offset.rotation.angle_to(&expected) < 1e-9);
    // The root link sits at the base pose.
    let pelvis = link_pose(&data, model.link_id("pelvis").unwrap());
    assert!((pelvis.translation.vector - q.base_position).norm() < 1e-15);
}

#[test]
fn home_posture_has_the_srdf_figures() {
    let model = centauro(BaseKind::Floating);
    let postures = Postures::read(&centauro_path().with_file_name("postures.yaml")).unwrap();
    assert_eq!(postures.names()[0], "home");
    let q = postures.configuration(&model, "home").unwrap();
    let at = |n: &str| q.joints[model.joint_index(n).unwrap()];
    assert_eq!(at("knee_pitch_1"), -1.55576);
    assert_eq!(at("j_arm2_4"), 2.111);
    assert_eq!(at("neck_pitch"), 0.45);
    assert_eq!(at("j_wheel_1"), 0.0);
    for (i, j) in model.joints().iter().enumerate() {
        assert!(
            q.joints[i] >= j.lower && q.joints[i] <= j.upper,
            "{} outside its limits",
            j.name
        );
    }
    // The posture's base height stands the robot on its wheels: the four wheel centres
    // one wheel radius (0.078 m) above the ground z = 0.
    assert_eq!(q.base_position, Vector3::new(0.0, 0.0, 0.71885));
    let data = fk(&model, &q);
    for k in 1..=4 {
        let z = link_pose(&data, model.link_id(&format!("wheel_{k}")).unwrap())
            .translation
            .z;
        assert!((z - 0.078).abs() < 1e-5, "wheel_{k} centre at z = {z}");
    }
}

// ---------------------------------------------------------------------------------------
// The project's URDF against the reference description.

#[test]
fn project_urdf_matches_the_reference() {
    let Some(dir) = common::reference_dir("project_urdf_matches_the_reference") else {
        return;
    };
    let reference = Model::from_urdf_file(&dir.join("centauro.urdf"), BaseKind::Floating).unwrap();
    let project = centauro(BaseKind::Floating);
    assert_eq!(project.joint_names(), reference.joint_names());
    for (a, b) in project.joints().iter().zip(reference.joints()) {
        assert_eq!(a.kind, b.kind, "{}", a.name);
        assert_eq!(a.axis, b.axis, "{}", a.name);
        assert_eq!((a.lower, a.upper), (b.lower, b.upper), "{}", a.name);
        assert_eq!((a.effort, a.velocity), (b.effort, b.velocity), "{}", a.name);
        assert_eq!(
            (&a.parent_link, &a.child_link),
            (&b.parent_link, &b.child_link)
        );
    }
    assert_eq!(project.links().len(), reference.links().len());
    for link in reference.links() {
        let mine = project.link(project.link_id(&link.name).unwrap());
        assert_eq!(mine.mass, link.mass, "{}", link.name);
        assert_eq!(mine.com, link.com, "{}", link.name);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..20 {
        let q = random_configuration(&project, &mut rng);
        let (dp, dr) = (fk(&project, &q), fk(&reference, &q));
        for link in reference.links() {
            let a = link_pose(&dp, project.link_id(&link.name).unwrap());
            let b = link_pose(&dr, reference.link_id(&link.name).unwrap());
            let dt = (a.translation.vector - b.translation.vector).norm();
            let dr = a.rotation.angle_to(&b.rotation);
            assert!(
                dt < 1e-9 && dr < 1e-9,
                "{}: {dt:e} m, {dr:e} rad",
                link.name
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// Planar arms against closed forms.

fn planar_arm(lengths: &[f64]) -> String {
    let mut s = String::from("<robot name=\"planar\">\n<link name=\"l0\"/>\n");
    let mut parent = "l0".to_string();
    let mut offset = 0.0;
    for (i, l) in lengths.iter().enumerate() {
        let child = format!("l{}", i + 1);
        s += &format!(
            "<link name=\"{child}\"><inertial><origin xyz=\"{} 0 0\"/><mass value=\"1\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>\n",
            l / 2.0
        );
        s += &format!(
            "<joint name=\"q{}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/><origin xyz=\"{offset} 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i + 1
        );
        parent = child;
        offset = *l;
    }
    s += &format!(
        "<link name=\"tip\"/><joint name=\"tip_joint\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"tip\"/><origin xyz=\"{offset} 0 0\"/></joint>\n</robot>\n"
    );
    s
}

/// Closed-form planar Jacobian (x, y rows) of the tip: `dx/dq_i = -sum_{j>=i} l_j sin(phi_j)`,
/// `dy/dq_i = sum_{j>=i} l_j cos(phi_j)` with `phi_j = q_1 + .. + q_j`.
fn planar_closed_form(lengths: &[f64], q: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = lengths.len();
    let phi: Vec<f64> = (0..n).map(|j| q[..=j].iter().sum()).collect();
    let jx = (0..n)
        .map(|i| -(i..n).map(|j| lengths[j] * phi[j].sin()).sum::<f64>())
        .collect();
    let jy = (0..n)
        .map(|i| (i..n).map(|j| lengths[j] * phi[j].cos()).sum::<f64>())
        .collect();
    (jx, jy)
}

#[test]
fn planar_arms_match_closed_forms() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for lengths in [vec![0.7, 0.4], vec![0.5, 0.35, 0.2]] {
        let model = Model::from_urdf_str(
            &planar_arm(&lengths),
            Path::new("planar.urdf"),
            BaseKind::Fixed,
        )
        .unwrap();
        let n = lengths.len();
        assert_eq!(model.nv(), n);
        let tip = model.link_id("tip").unwrap();
        for _ in 0..5 {
            let mut q = Configuration::neutral(&model);
            for i in 0..n {
                q.joints[i] = 6.0 * rng.random::<f64>() - 3.0;
            }
            let data = fk(&model, &q);
            let mut j = Matrix6xX::zeros(n);
            point_jacobian(&model, &data, tip, &Vector3::zeros(), &mut j);
            let (jx, jy) = planar_closed_form(&lengths, q.joints.as_slice());
            for i in 0..n {
                assert!((j[(0, i)] - jx[i]).abs() < 1e-12);
                assert!((j[(1, i)] - jy[i]).abs() < 1e-12);
                assert_eq!(j[(2, i)], 0.0);
                assert_eq!((j[(3, i)], j[(4, i)], j[(5, i)]), (0.0, 0.0, 1.0));
            }
            let columns: Vec<usize> = (0..n).collect();
            let m = velocity_manipulability(&j, &columns);
            let mxx: f64 = jx.iter().map(|a| a * a).sum();
            let myy: f64 = jy.iter().map(|a| a * a).sum();
            let mxy: f64 = jx.iter().zip(&jy).map(|(a, b)| a * b).sum();
            assert!((m[(0, 0)] - mxx).abs() < 1e-12 && (m[(1, 1)] - myy).abs() < 1e-12);
            assert!((m[(0, 1)] - mxy).abs() < 1e-12 && m[(2, 2)] == 0.0);
            if n == 2 {
                // Yoshikawa: det(J) = l1 l2 sin(q2) for the 2-link arm.
                let det = mxx * myy - mxy * mxy;
                let closed = (lengths[0] * lengths[1] * q.joints[1].sin()).powi(2);
                assert!((det - closed).abs() < 1e-12, "{det} vs {closed}");
            }
            // Tip position, and the centre of mass of unit masses at mid-links.
            let phi: Vec<f64> = (0..n)
                .map(|k| q.joints.as_slice()[..=k].iter().sum())
                .collect();
            let x: f64 = (0..n).map(|k| lengths[k] * phi[k].cos()).sum();
            let y: f64 = (0..n).map(|k| lengths[k] * phi[k].sin()).sum();
            let p = link_pose(&data, tip).translation.vector;
            assert!((p - Vector3::new(x, y, 0.0)).norm() < 1e-12);
            let mut cx = 0.0;
            let mut acc = 0.0;
            for k in 0..n {
                cx += acc + 0.5 * lengths[k] * phi[k].cos();
                acc += lengths[k] * phi[k].cos();
            }
            assert!((center_of_mass(&data).x - cx / n as f64).abs() < 1e-12);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Bad inputs.

fn model_error(text: &str) -> String {
    Model::from_urdf_str(text, Path::new("bad.urdf"), BaseKind::Fixed)
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_urdfs_are_refused_with_the_file_and_element() {
    let msg = model_error("<robot name=\"x\"><link name=\"a\"></robot>");
    assert!(msg.starts_with("bad.urdf: not a valid URDF"), "{msg}");

    let cycle = r#"<robot name="c"><link name="r"/><link name="a"/><link name="b"/>
        <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#;
    let msg = model_error(cycle);
    assert_eq!(msg, "bad.urdf: the joints form a cycle through link `a`");

    let two_roots = r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint></robot>"#;
    let msg = model_error(two_roots);
    assert_eq!(
        msg,
        "bad.urdf: the URDF has 2 root links (a, b), a tree has exactly one"
    );

    let two_parents = r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
        <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#;
    let msg = model_error(two_parents);
    assert_eq!(
        msg,
        "bad.urdf: link `c` is the child of two joints, `ac` and `bc`"
    );

    let missing = r#"<robot name="m"><link name="a"/>
        <joint name="j" type="fixed"><parent link="a"/><child link="ghost"/></joint></robot>"#;
    let msg = model_error(missing);
    assert_eq!(
        msg,
        "bad.urdf: joint `j` refers to link `ghost`, which is not defined"
    );

    let floating = r#"<robot name="f"><link name="a"/><link name="b"/>
        <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#;
    let msg = model_error(floating);
    assert!(
        msg.starts_with("bad.urdf: joint `free` has type floating"),
        "{msg}"
    );

    let duplicate = r#"<robot name="d"><link name="a"/><link name="a"/></robot>"#;
    assert_eq!(
        model_error(duplicate),
        "bad.urdf: link `a` is defined twice"
    );

    let zero_axis = r#"<robot name="z"><link name="a"/><link name="b"/>
        <joint name="spin" type="continuous"><parent link="a"/><child link="b"/>
        <axis xyz="0 0 0"/></joint></robot>"#;
    assert_eq!(
        model_error(zero_axis),
        "bad.urdf: joint `spin` has the axis [0 0 0], which has no direction"
    );

    let missing_file = Model::from_urdf_file(Path::new("/nonexistent/robot.urdf"), BaseKind::Fixed)
        .unwrap_err()
        .to_string();
    assert!(
        missing_file.starts_with("/nonexistent/robot.urdf: cannot read"),
        "{missing_file}"
    );
}

#[test]
fn bad_configurations_and_postures_are_refused() {
    let model = centauro(BaseKind::Floating);
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };

    let p = write("unknown.yaml", "j_arm2_4: 1.0\nj_arm9_1: 0.5\n");
    let msg = read_configuration(&model, &p).unwrap_err().to_string();
    assert_eq!(
        msg,
        format!(
            "{}: configuration: unknown joint `j_arm9_1` (not an actuated joint of the model)",
            p.display()
        )
    );

    let p = write(
        "quat.yaml",
        "base:\n  position: [0, 0, 1]\n  quaternion: [1.0, 0.1, 0.0, 0.0]\n",
    );
    let msg = read_configuration(&model, &p).unwrap_err().to_string();
    assert!(
        msg.starts_with(&format!(
            "{}: configuration: base.quaternion [1 0.1 0 0] has norm 1.00498",
            p.display()
        )),
        "{msg}"
    );

    let p = write(
        "good.yaml",
        "j_arm2_4: 1.25\nbase: {position: [0.5, 0, 1], quaternion: [0, 0, 0, 1]}\n",
    );
    let q = read_configuration(&model, &p).unwrap();
    assert_eq!(q.joints[model.joint_index("j_arm2_4").unwrap()], 1.25);
    assert_eq!(q.joints.iter().filter(|v| **v != 0.0).count(), 1);
    assert_eq!(q.base_position, Vector3::new(0.5, 0.0, 1.0));
    assert!((q.base_orientation.angle() - std::f64::consts::PI).abs() < 1e-12);

    let p = write("syntax.yaml", "j_arm2_4: [1.0\n");
    let msg = read_configuration(&model, &p).unwrap_err().to_string();
    assert!(msg.starts_with(&format!("{}:", p.display())), "{msg}");

    let postures = Postures::read(&centauro_path().with_file_name("postures.yaml")).unwrap();
    let msg = postures
        .configuration(&model, "crouch")
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        format!(
            "{}: no posture named `crouch` (the file defines: home, straight_legs)",
            postures.file().display()
        )
    );

    let p = write(
        "postures.yaml",
        "ready:\n  torso_yaw: 0.1\nbroken:\n  elbow: 1.0\n",
    );
    let postures = Postures::read(&p).unwrap();
    assert_eq!(postures.names(), vec!["ready", "broken"]);
    let msg = postures
        .configuration(&model, "broken")
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        format!(
            "{}: posture `broken`: unknown joint `elbow` (not an actuated joint of the model)",
            p.display()
        )
    );

    let mut q = Configuration::neutral(&model);
    q.joints[3] = f64::NAN;
    let mut data = Data::new(&model);
    let msg = forward_kinematics(&model, &mut data, &q)
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        "robot `centauro`: joint `neck_velodyne` has the value NaN, which is not finite"
    );
    let msg = model.link_id("hand").unwrap_err().to_string();
    assert_eq!(msg, "robot `centauro` has no link `hand`");
}
