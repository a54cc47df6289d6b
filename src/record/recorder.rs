//! The Rerun recorder: a run observer that writes `recording.rrd` (module `record`).

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Vector3};
use re_sdk::RecordingStream;
use re_sdk::log::TimeColumn;
use re_sdk_types::archetypes::{
    Arrows3D, Boxes3D, Capsules3D, Cylinders3D, Ellipsoids3D, LineStrips3D, Mesh3D, Points3D,
    Scalars, TextDocument, TextLog, Transform3D,
};
use re_sdk_types::components::{Color, FillMode};
use re_sdk_types::datatypes::Quaternion;

use crate::control::Evaluation;
use crate::kinematics::Model;
use crate::learning::Profile;
use crate::observe::{ControlStep, ObserverError, RunObserver, RunStart};
use crate::scenario::Scenario;
use crate::scene::{self, Ellipsoid, Geometry, RobotShapes};
use crate::sim::RobotState;
use crate::trace::Priority;

use super::{RECORDING_FILE, RecordError, rerun_error};

/// The timeline of the recording: simulated time, s.
pub const TIMELINE: &str = "sim_time";
/// The control steps buffered before they are sent as columns.
pub const CHUNK_STEPS: usize = 1000;
/// The trace columns recorded as time series under `plots/`.
pub const PLOTTED_COLUMNS: [&str; 4] = ["manip_dist", "pos_err", "com_err", "feet_drift"];

fn f3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn quaternion(r: &nalgebra::UnitQuaternion<f64>) -> Quaternion {
    let q = r.quaternion();
    Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32])
}

/// Per-step data waiting to be sent.
/// One ellipsoid's buffered columns: centres, half-axes, rotations, axis arrows (3 per step).
type EllipsoidColumns = (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<Quaternion>, Vec<[f32; 3]>);

#[derive(Default)]
struct Buffer {
    times: Vec<f64>,
    /// Per recorded link, its translations and rotations.
    link_translations: Vec<Vec<[f32; 3]>>,
    link_rotations: Vec<Vec<Quaternion>>,
    load: (Vec<[f32; 3]>, Vec<Quaternion>),
    /// Reproduced and desired.
    ellipsoids: [EllipsoidColumns; 2],
    com: Vec<[f32; 3]>,
    com_ground: Vec<[f32; 3]>,
    support: Vec<Vec<[f32; 3]>>,
    reference: Vec<[f32; 3]>,
    scalars: [Vec<f64>; 4],
}

/// The recording of one run, open: what it streams and what it buffers.
struct OpenRecording {
    stream: RecordingStream,
    partial: PathBuf,
    path: PathBuf,
    /// The links with shapes: their index in the model and their entity path.
    links: Vec<(crate::kinematics::LinkId, String)>,
    hands: Vec<crate::kinematics::LinkId>,
    scale: f64,
    with_load: bool,
    priority: Option<Priority>,
    path_points: Vec<[f32; 3]>,
    buffer: Buffer,
}

const REPRODUCED: [u8; 4] = [40, 90, 230, 160];
const DESIRED: [u8; 4] = [40, 180, 60, 110];

/// The Rerun recorder of runs: a [`RunObserver`] that writes `recording.rrd` into each
/// run's folder (to a sibling `.partial` file, renamed into place when the run finishes).
#[derive(Default)]
pub struct Recorder {
    open: Option<OpenRecording>,
}

impl RunObserver for Recorder {
    fn output(&self) -> &str {
        RECORDING_FILE
    }

    fn start(&mut self, run: &RunStart<'_>) -> Result<(), ObserverError> {
        let path = run.out.join(RECORDING_FILE);
        let open = OpenRecording::new(&path, run.scenario, run.model, run.first, run.profile)?;
        self.open = Some(open);
        Ok(())
    }

    fn observe(&mut self, state: &RobotState, step: &ControlStep<'_>) -> Result<(), ObserverError> {
        match &mut self.open {
            Some(open) => Ok(open.observe(state, step)?),
            None => Err("the recorder was shown a step before the run started".into()),
        }
    }

    fn finish(&mut self) -> Result<(), ObserverError> {
        match self.open.take() {
            Some(open) => Ok(open.finish()?),
            None => Ok(()),
        }
    }
}

impl OpenRecording {
    /// Starts the recording of a run of scenario `s` into `path` (written to a sibling
    /// `.partial` file, renamed by [`OpenRecording::finish`]): the static scene (ground,
    /// props, the load's box, every collision shape of the robot in its link, the feet and
    /// hand references come with the first step), the scenario document and the blueprint.
    /// `model` is the run's kinematic model, `first` the evaluation at its first state and
    /// `desired` its desired profile (for the scale).
    fn new(
        path: &Path,
        s: &Scenario,
        model: &Model,
        first: &Evaluation,
        desired: &Profile,
    ) -> Result<OpenRecording, RecordError> {
        let shapes = RobotShapes::from_urdf_file(&s.robot.urdf, model)?;
        let io = |e: std::io::Error| RecordError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let partial = path.with_extension("rrd.partial");
        let stream = re_sdk::RecordingStreamBuilder::new("mantra")
            .recording_name(s.name.clone())
            .save(&partial)
            .map_err(rerun_error)?;

        log_world(&stream, s)?;
        let links = log_robot_shapes(&stream, &shapes)?;
        stream
            .log_static(
                "scenario",
                &TextDocument::from_markdown(format!("```yaml\n{}\n```", s.to_yaml())),
            )
            .map_err(rerun_error)?;
        log_ellipsoid_styles(&stream)?;
        send_blueprint(&stream)?;

        let hands = s
            .end_effectors()
            .iter()
            .map(|h| model.link_id(h))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| RecordError::Scene(e.into()))?;
        let scale = scene::ellipsoid_scale(
            desired
                .points
                .iter()
                .map(|p| &p.mean)
                .chain([&first.manipulability]),
        );
        let n = links.len();
        Ok(OpenRecording {
            stream,
            partial,
            path: path.to_path_buf(),
            buffer: Buffer {
                link_translations: vec![Vec::new(); n],
                link_rotations: vec![Vec::new(); n],
                ..Buffer::default()
            },
            links,
            hands,
            scale,
            with_load: s.world.load.is_some(),
            priority: None,
            path_points: Vec::new(),
        })
    }

    /// Records one control step: the link poses of the step's forward kinematics, the
    /// load, the ellipsoids, the centre of mass, the support polygon, the hand reference,
    /// the trace's errors and a log entry when the priority changes.
    fn observe(&mut self, state: &RobotState, step: &ControlStep<'_>) -> Result<(), RecordError> {
        let row = &step.row;
        let data = step.data;
        let eval = step.evaluation;
        let b = &mut self.buffer;
        if self.priority.is_none() {
            // The first step: the static references.
            let points = |p: &[Vector3<f64>]| p.iter().map(f3).collect::<Vec<_>>();
            self.stream
                .log_static(
                    "world/feet/reference",
                    &Points3D::new(points(step.feet_references))
                        .with_radii([0.03])
                        .with_colors([Color::from_rgb(230, 140, 0)]),
                )
                .map_err(rerun_error)?;
            self.stream
                .log_static(
                    "world/hand/target",
                    &Points3D::new(points(step.hand_goals))
                        .with_radii([0.025])
                        .with_colors([Color::from_rgb(220, 30, 30)]),
                )
                .map_err(rerun_error)?;
        }
        if self.priority != Some(row.priority) {
            let text = match self.priority {
                None => format!("priority: {}", row.priority.as_str()),
                Some(_) => format!(
                    "switch: priority to {} at t = {:.3} s",
                    row.priority.as_str(),
                    row.t
                ),
            };
            self.stream.set_duration_secs(TIMELINE, row.t);
            self.stream
                .log("log/priority", &TextLog::new(text))
                .map_err(rerun_error)?;
            self.priority = Some(row.priority);
        }
        b.times.push(row.t);
        for (k, (id, _)) in self.links.iter().enumerate() {
            let pose: &Isometry3<f64> = crate::kinematics::link_pose(data, *id);
            b.link_translations[k].push(f3(&pose.translation.vector));
            b.link_rotations[k].push(quaternion(&pose.rotation));
        }
        if self.with_load
            && let Some(load) = &state.load_pose
        {
            b.load.0.push(f3(&load.translation.vector));
            b.load.1.push(quaternion(&load.rotation));
        }
        let hands: Vec<Vector3<f64>> = self
            .hands
            .iter()
            .map(|&h| crate::kinematics::link_pose(data, h).translation.vector)
            .collect();
        let center = scene::ellipsoid_center(&hands);
        for (slot, m) in b.ellipsoids.iter_mut().zip([&row.m, &row.md]) {
            let e = Ellipsoid::of_matrix(m, center, self.scale);
            slot.0.push(f3(&e.center));
            slot.1.push(f3(&e.half_axes));
            slot.2.push(quaternion(&e.rotation));
            slot.3.extend(e.axes().iter().map(f3));
        }
        b.com.push(f3(&eval.com));
        b.com_ground
            .push([eval.com.x as f32, eval.com.y as f32, 0.0]);
        let mut polygon: Vec<[f32; 3]> = scene::support_polygon(&eval.feet)
            .iter()
            .map(|p| [p.x as f32, p.y as f32, 0.002])
            .collect();
        if let Some(&first) = polygon.first() {
            polygon.push(first);
        }
        b.support.push(polygon);
        let reference = step.hand_references.first().map(f3).unwrap_or([0.0; 3]);
        b.reference.push(reference);
        self.path_points.push(reference);
        for (column, value) in
            b.scalars
                .iter_mut()
                .zip([row.manip_dist, row.pos_err, row.com_err, row.feet_drift])
        {
            column.push(value);
        }
        if b.times.len() >= CHUNK_STEPS {
            self.send()?;
        }
        Ok(())
    }

    /// Sends the buffered steps as columns and empties the buffer.
    fn send(&mut self) -> Result<(), RecordError> {
        let b = &mut self.buffer;
        if b.times.is_empty() {
            return Ok(());
        }
        let n = b.times.len();
        let time = || TimeColumn::new_duration_secs(TIMELINE, b.times.iter().copied());
        let s = &self.stream;
        for (k, (_, entity)) in self.links.iter().enumerate() {
            s.send_columns(
                entity.as_str(),
                [time()],
                Transform3D::update_fields()
                    .with_many_translation(std::mem::take(&mut b.link_translations[k]))
                    .with_many_quaternion(std::mem::take(&mut b.link_rotations[k]))
                    .columns_of_unit_batches()
                    .map_err(rerun_error)?,
            )
            .map_err(rerun_error)?;
        }
        if !b.load.0.is_empty() && b.load.0.len() == n {
            s.send_columns(
                "world/load",
                [time()],
                Transform3D::update_fields()
                    .with_many_translation(std::mem::take(&mut b.load.0))
                    .with_many_quaternion(std::mem::take(&mut b.load.1))
                    .columns_of_unit_batches()
                    .map_err(rerun_error)?,
            )
            .map_err(rerun_error)?;
        }
        for (name, slot) in ["reproduced", "desired"]
            .iter()
            .zip(b.ellipsoids.iter_mut())
        {
            let (centers, half, rotations, axes) = std::mem::take(slot);
            s.send_columns(
                format!("world/ellipsoid/{name}"),
                [time()],
                Ellipsoids3D::update_fields()
                    .with_centers(centers.clone())
                    .with_half_sizes(half)
                    .with_quaternions(rotations)
                    .columns_of_unit_batches()
                    .map_err(rerun_error)?,
            )
            .map_err(rerun_error)?;
            let origins: Vec<[f32; 3]> = centers.iter().flat_map(|c| [*c; 3]).collect();
            s.send_columns(
                format!("world/ellipsoid/{name}/axes"),
                [time()],
                Arrows3D::from_vectors(axes)
                    .with_origins(origins)
                    .columns(std::iter::repeat_n(3, n))
                    .map_err(rerun_error)?,
            )
            .map_err(rerun_error)?;
        }
        for (entity, points, radius, color) in [
            (
                "world/com",
                std::mem::take(&mut b.com),
                0.03,
                Color::from_rgb(20, 20, 20),
            ),
            (
                "world/com/ground",
                std::mem::take(&mut b.com_ground),
                0.02,
                Color::from_rgb(120, 120, 120),
            ),
            (
                "world/hand/reference",
                std::mem::take(&mut b.reference),
                0.015,
                Color::from_rgb(220, 30, 30),
            ),
        ] {
            s.send_columns(
                entity,
                [time()],
                Points3D::new(points)
                    .columns_of_unit_batches()
                    .map_err(rerun_error)?,
            )
            .map_err(rerun_error)?;
            s.log_static(
                entity,
                &Points3D::update_fields()
                    .with_radii([radius])
                    .with_colors([color]),
            )
            .map_err(rerun_error)?;
        }
        s.send_columns(
            "world/support_polygon",
            [time()],
            LineStrips3D::new(std::mem::take(&mut b.support))
                .columns_of_unit_batches()
                .map_err(rerun_error)?,
        )
        .map_err(rerun_error)?;
        for (name, values) in PLOTTED_COLUMNS.iter().zip(b.scalars.iter_mut()) {
            s.send_columns(
                format!("plots/{name}"),
                [time()],
                Scalars::new(std::mem::take(values))
                    .columns_of_unit_batches()
                    .map_err(rerun_error)?,
            )
            .map_err(rerun_error)?;
        }
        b.times.clear();
        Ok(())
    }

    /// Sends what is buffered and the whole hand reference path, closes the file and
    /// renames it into place.
    fn finish(mut self) -> Result<(), RecordError> {
        self.send()?;
        self.stream
            .log_static(
                "world/hand/reference_path",
                &LineStrips3D::new([std::mem::take(&mut self.path_points)])
                    .with_colors([Color::from_rgb(220, 30, 30)]),
            )
            .map_err(rerun_error)?;
        self.stream
            .log_static(
                "world/support_polygon",
                &LineStrips3D::update_fields()
                    .with_colors([Color::from_rgb(230, 140, 0)])
                    .with_radii([0.006]),
            )
            .map_err(rerun_error)?;
        self.stream.flush_blocking().map_err(rerun_error)?;
        let OpenRecording {
            stream,
            partial,
            path,
            ..
        } = self;
        drop(stream);
        std::fs::rename(&partial, &path).map_err(|e| RecordError::Io {
            path: path.clone(),
            message: format!("cannot rename {} into place: {e}", partial.display()),
        })
    }
}

/// The static world of scenario `s`: the ground, the props, the load's box.
fn log_world(stream: &RecordingStream, s: &Scenario) -> Result<(), RecordError> {
    if s.world.ground {
        stream
            .log_static(
                "world/ground",
                &Boxes3D::from_centers_and_half_sizes([[0.0, 0.0, -0.005]], [[3.0, 3.0, 0.005]])
                    .with_colors([Color::from_unmultiplied_rgba(150, 140, 120, 255)])
                    .with_fill_mode(FillMode::Solid),
            )
            .map_err(rerun_error)?;
    }
    for p in &s.world.props {
        stream
            .log_static(
                format!("world/props/{}", p.name),
                &Boxes3D::from_centers_and_half_sizes(
                    [[
                        p.position[0] as f32,
                        p.position[1] as f32,
                        p.position[2] as f32,
                    ]],
                    [[
                        (p.size[0] / 2.0) as f32,
                        (p.size[1] / 2.0) as f32,
                        (p.size[2] / 2.0) as f32,
                    ]],
                )
                .with_colors([Color::from_unmultiplied_rgba(170, 120, 70, 255)])
                .with_fill_mode(FillMode::Solid),
            )
            .map_err(rerun_error)?;
    }
    if let Some(l) = &s.world.load {
        stream
            .log_static(
                "world/load/box",
                &Boxes3D::from_half_sizes([[
                    (l.size[0] / 2.0) as f32,
                    (l.size[1] / 2.0) as f32,
                    (l.size[2] / 2.0) as f32,
                ]])
                .with_colors([Color::from_unmultiplied_rgba(200, 80, 40, 255)])
                .with_fill_mode(FillMode::Solid),
            )
            .map_err(rerun_error)?;
    }
    Ok(())
}

/// Every collision shape of the robot, static, under its link's entity
/// (`world/robot/<link>/collision_<k>`); returns the links with shapes and their entities.
fn log_robot_shapes(
    stream: &RecordingStream,
    shapes: &RobotShapes,
) -> Result<Vec<(crate::kinematics::LinkId, String)>, RecordError> {
    let mut links: Vec<(crate::kinematics::LinkId, String)> = Vec::new();
    let mut counts: Vec<usize> = Vec::new();
    for shape in &shapes.shapes {
        let k = match links.iter().position(|(id, _)| *id == shape.link) {
            Some(k) => k,
            None => {
                links.push((shape.link, format!("world/robot/{}", shape.link_name)));
                counts.push(0);
                links.len() - 1
            }
        };
        let entity = format!("{}/collision_{}", links[k].1, counts[k]);
        counts[k] += 1;
        log_shape(stream, &entity, &shape.origin, &shape.geometry)?;
    }
    Ok(links)
}

/// The colours and fill of the reproduced and desired ellipsoids and of their axes.
fn log_ellipsoid_styles(stream: &RecordingStream) -> Result<(), RecordError> {
    for (name, color) in [("reproduced", REPRODUCED), ("desired", DESIRED)] {
        stream
            .log_static(
                format!("world/ellipsoid/{name}"),
                &Ellipsoids3D::update_fields()
                    .with_colors([Color::from_unmultiplied_rgba(
                        color[0], color[1], color[2], color[3],
                    )])
                    .with_fill_mode(FillMode::Solid),
            )
            .map_err(rerun_error)?;
        stream
            .log_static(
                format!("world/ellipsoid/{name}/axes"),
                &Arrows3D::update_fields()
                    .with_colors([Color::from_rgb(color[0], color[1], color[2])]),
            )
            .map_err(rerun_error)?;
    }
    Ok(())
}

/// Logs one collision shape, static: its frame in the link and its geometry.
fn log_shape(
    stream: &RecordingStream,
    entity: &str,
    origin: &Isometry3<f64>,
    geometry: &Geometry,
) -> Result<(), RecordError> {
    stream
        .log_static(
            entity,
            &Transform3D::from_translation(f3(&origin.translation.vector))
                .with_quaternion(quaternion(&origin.rotation)),
        )
        .map_err(rerun_error)?;
    let color = [Color::from_unmultiplied_rgba(185, 190, 200, 255)];
    let shape = format!("{entity}/shape");
    let result = match geometry {
        Geometry::Box { half_size } => stream.log_static(
            shape,
            &Boxes3D::from_half_sizes([f3(half_size)])
                .with_colors(color)
                .with_fill_mode(FillMode::Solid),
        ),
        Geometry::Cylinder { radius, length } => stream.log_static(
            shape,
            &Cylinders3D::from_lengths_and_radii([*length as f32], [*radius as f32])
                .with_colors(color)
                .with_fill_mode(FillMode::Solid),
        ),
        // Rerun's capsule starts at the origin and extends along +z.
        Geometry::Capsule { radius, length } => stream.log_static(
            shape,
            &Capsules3D::from_lengths_and_radii([*length as f32], [*radius as f32])
                .with_translations([[0.0, 0.0, -(*length as f32) / 2.0]])
                .with_colors(color)
                .with_fill_mode(FillMode::Solid),
        ),
        Geometry::Sphere { radius } => stream.log_static(
            shape,
            &Ellipsoids3D::from_half_sizes([[*radius as f32; 3]])
                .with_colors(color)
                .with_fill_mode(FillMode::Solid),
        ),
        Geometry::Mesh {
            vertices,
            triangles,
        } => stream.log_static(
            shape,
            &Mesh3D::new(vertices.iter().map(|v| f3(&v.coords)))
                .with_triangle_indices(triangles.iter().copied())
                .with_albedo_factor(re_sdk_types::datatypes::Rgba32::from_unmultiplied_rgba(
                    185, 190, 200, 255,
                )),
        ),
    };
    result.map_err(rerun_error)
}

/// The layout: the 3-D view of `world` beside the time series of `plots`, the priority log
/// and the scenario.
fn send_blueprint(stream: &RecordingStream) -> Result<(), RecordError> {
    use re_sdk::blueprint::{
        Blueprint, BlueprintActivation, Horizontal, Spatial3DView, TextDocumentView, TextLogView,
        TimeSeriesView, Vertical,
    };
    let blueprint = Blueprint::new(
        Horizontal::new([
            Spatial3DView::new("robot").with_origin("world").into(),
            Vertical::new([
                TimeSeriesView::new("errors").with_origin("plots").into(),
                TextLogView::new("priority").with_origin("log").into(),
                TextDocumentView::new("scenario")
                    .with_origin("scenario")
                    .into(),
            ])
            .into(),
        ])
        .with_column_shares([0.62, 0.38]),
    );
    blueprint
        .send(stream, BlueprintActivation::default())
        .map_err(rerun_error)
}
