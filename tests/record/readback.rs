//! The Rerun recording of a short SM run, read back with Rerun's own decoder: the entity
//! paths, one time point per control step, the link poses against the trace's base pose
//! and joints through the project's kinematics, the ellipsoids' half-axes against the
//! trace's eigenvalues, the time series against the trace.
#![cfg(feature = "record")]

use std::collections::BTreeMap;
use std::path::Path;

use mantra::experiment::{self, RunOptions};
use mantra::kinematics::{BaseKind, Configuration, Data, Model, forward_kinematics, link_pose};
use mantra::observe::Observers;
use mantra::record::{PLOTTED_COLUMNS, RECORDING_FILE, Recorder, TIMELINE, read_recording};
use mantra::scenario::Scenario;
use mantra::scene::{RobotShapes, ellipsoid_scale};
use nalgebra::{DVector, Quaternion, SymmetricEigen, UnitQuaternion, Vector3};
use re_sdk::log::Chunk;
use re_sdk_types::archetypes::{Ellipsoids3D, Scalars, TextLog, Transform3D};

/// Per entity, its rows: (time in ns, or None when static; the chunk and the row index).
struct Recorded {
    chunks: Vec<Chunk>,
}

impl Recorded {
    fn entities(&self) -> Vec<String> {
        let mut e: Vec<String> = self
            .chunks
            .iter()
            .map(|c| {
                c.entity_path()
                    .to_string()
                    .trim_start_matches('/')
                    .to_string()
            })
            .collect();
        e.sort();
        e.dedup();
        e
    }

    /// The values of one component of `entity` at every time point, in time order.
    fn series<C: re_sdk::Component + Clone>(
        &self,
        entity: &str,
        component: re_sdk::ComponentIdentifier,
    ) -> Vec<(i64, Vec<C>)> {
        let mut out = BTreeMap::new();
        for c in &self.chunks {
            if c.entity_path().to_string().trim_start_matches('/') != entity || c.is_static() {
                continue;
            }
            let Some(times) = c
                .timelines()
                .get(&re_sdk::TimelineName::from_static_str(TIMELINE))
            else {
                continue;
            };
            let times = times.times_raw().to_vec();
            for (t, batch) in times.iter().zip(c.iter_component::<C>(component)) {
                if !batch.is_empty() {
                    assert!(
                        out.insert(*t, batch.to_vec()).is_none(),
                        "{entity}: time {t} twice"
                    );
                }
            }
        }
        out.into_iter().collect()
    }
}

#[test]
fn a_recorded_sm_run_reads_back_with_the_traces_poses_ellipsoids_and_errors() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let s = Scenario::load_with_overrides(
        &root.join("scenarios/sm_prescrewing.yaml"),
        &["control.duration=1.2".to_string()],
    )
    .unwrap();
    let options = RunOptions {
        out: dir.path().join("run"),
        joints: true,
        progress: false,
        cache_dir: Some(dir.path().join("cache")),
        observers: Observers::default().with(|| Box::new(Recorder::default())),
    };
    let report = experiment::run(&s, &options).unwrap();
    let trace = &report.trace;
    let n = trace.len();
    assert_eq!(n, 121);
    let file = options.out.join(RECORDING_FILE);
    assert!(!options.out.join("recording.rrd.partial").exists());
    let recorded = Recorded {
        chunks: read_recording(&file).unwrap(),
    };

    // The entity paths.
    let model = Model::from_urdf_file(&s.robot.urdf, BaseKind::Floating).unwrap();
    let shapes = RobotShapes::from_urdf_file(&s.robot.urdf, &model).unwrap();
    let entities = recorded.entities();
    let mut links: Vec<String> = shapes.shapes.iter().map(|s| s.link_name.clone()).collect();
    links.dedup();
    let mut expected: Vec<String> = [
        "world/ground",
        "world/ellipsoid/reproduced",
        "world/ellipsoid/desired",
        "world/ellipsoid/reproduced/axes",
        "world/ellipsoid/desired/axes",
        "world/com",
        "world/com/ground",
        "world/support_polygon",
        "world/feet/reference",
        "world/hand/target",
        "world/hand/reference",
        "world/hand/reference_path",
        "log/priority",
        "scenario",
    ]
    .iter()
    .map(|e| e.to_string())
    .chain(PLOTTED_COLUMNS.iter().map(|c| format!("plots/{c}")))
    .chain(links.iter().map(|l| format!("world/robot/{l}")))
    .chain(
        links
            .iter()
            .map(|l| format!("world/robot/{l}/collision_0/shape")),
    )
    .collect();
    expected.sort();
    for e in &expected {
        assert!(entities.contains(e), "missing entity {e} in {entities:?}");
    }

    // One time point per control step, at the trace's times.
    let times_ns: Vec<i64> = trace
        .times()
        .iter()
        .map(|t| (t * 1e9).round() as i64)
        .collect();
    let translation = Transform3D::descriptor_translation().component;
    let rotation = Transform3D::descriptor_quaternion().component;
    let mut data = Data::new(&model);
    let joints: Vec<&[f64]> = model
        .joint_names()
        .iter()
        .map(|j| trace.numbers(&format!("q_{j}")).unwrap())
        .collect();
    let col = |name: &str| trace.numbers(name).unwrap();
    let configurations: Vec<Configuration> = (0..n)
        .map(|r| Configuration {
            base_position: Vector3::new(col("base_x")[r], col("base_y")[r], col("base_z")[r]),
            base_orientation: UnitQuaternion::new_normalize(Quaternion::new(
                col("base_qw")[r],
                col("base_qx")[r],
                col("base_qy")[r],
                col("base_qz")[r],
            )),
            joints: DVector::from_iterator(joints.len(), joints.iter().map(|c| c[r])),
        })
        .collect();
    let mut worst = 0.0f64;
    for link in &links {
        let entity = format!("world/robot/{link}");
        let positions =
            recorded.series::<re_sdk_types::components::Translation3D>(&entity, translation);
        let rotations =
            recorded.series::<re_sdk_types::components::RotationQuat>(&entity, rotation);
        assert_eq!(
            positions.iter().map(|p| p.0).collect::<Vec<_>>(),
            times_ns,
            "{entity}"
        );
        assert_eq!(rotations.len(), n, "{entity}");
        let id = model.link_id(link).unwrap();
        for r in 0..n {
            forward_kinematics(&model, &mut data, &configurations[r]).unwrap();
            let pose = link_pose(&data, id);
            let p = positions[r].1[0].0.0.map(f64::from);
            let got = Vector3::new(p[0], p[1], p[2]);
            // Rerun's quaternions are x, y, z, w.
            let [x, y, z, w] = rotations[r].1[0].0.0.map(f64::from);
            let got_r = UnitQuaternion::new_normalize(Quaternion::new(w, x, y, z));
            worst = worst
                .max((got - pose.translation.vector).norm())
                .max(got_r.angle_to(&pose.rotation));
        }
    }
    assert!(worst < 1e-4, "link poses off by {worst}");

    // The ellipsoids' half-axes: the square roots of the trace's eigenvalues times the scale.
    let desired: Vec<_> = (0..n).map(|r| trace.matrix("md", r).unwrap()).collect();
    let first = trace.matrix("m", 0).unwrap();
    let scale = ellipsoid_scale(desired.iter().chain([&first]));
    let half = Ellipsoids3D::descriptor_half_sizes().component;
    for (name, prefix) in [("reproduced", "m"), ("desired", "md")] {
        let recorded_half = recorded.series::<re_sdk_types::components::HalfSize3D>(
            &format!("world/ellipsoid/{name}"),
            half,
        );
        assert_eq!(recorded_half.len(), n, "{name}");
        for (r, (t, h)) in recorded_half.iter().enumerate() {
            assert_eq!(*t, times_ns[r]);
            let mut want: Vec<f64> = SymmetricEigen::new(trace.matrix(prefix, r).unwrap())
                .eigenvalues
                .iter()
                .map(|l| scale * l.max(0.0).sqrt())
                .collect();
            want.sort_by(|a, b| b.total_cmp(a));
            let h = h[0].0.0;
            for (got, want) in h.iter().zip(&want) {
                assert!(
                    (f64::from(*got) - want).abs() <= 1e-4 * want.max(1e-3),
                    "{name} row {r}: {got} vs {want}"
                );
            }
        }
    }

    // The time series are the trace's columns.
    let scalar = Scalars::descriptor_scalars().component;
    for c in PLOTTED_COLUMNS {
        let v = recorded.series::<re_sdk_types::components::Scalar>(&format!("plots/{c}"), scalar);
        assert_eq!(v.len(), n, "{c}");
        for (r, (_, x)) in v.iter().enumerate() {
            assert_eq!(x[0].0.0, trace.numbers(c).unwrap()[r], "{c} row {r}");
        }
    }

    // The priority log: the first priority, then the switch at 1 s.
    let text = TextLog::descriptor_text().component;
    let log = recorded.series::<re_sdk_types::components::Text>("log/priority", text);
    let lines: Vec<(i64, String)> = log
        .iter()
        .map(|(t, x)| (*t, x[0].as_str().to_string()))
        .collect();
    assert_eq!(
        lines,
        vec![
            (0, "priority: manipulability".to_string()),
            (
                1_000_000_000,
                "switch: priority to position at t = 1.000 s".to_string()
            )
        ]
    );
}
