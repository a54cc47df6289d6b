//! What a run looks like, independent of any viewer: the robot's collision shapes read from
//! its URDF and posed by the project's kinematics, the manipulability ellipsoid as a solid
//! and the support polygon of the feet. `mantra plot` draws it in orthographic views
//! (`figures::snapshot`); the Rerun recording (feature `record`) logs the same shapes.
//!
//! Conventions (docs/method.md section 11): a shape's geometry is given in its own frame,
//! which is the URDF `<collision><origin>` in the link frame; cylinders and capsules lie
//! along that frame's z axis, centred on its origin (a capsule's caps extend `radius`
//! beyond `length / 2`); a `<mesh>` is its convex hull, as in the simulator.

use std::path::{Path, PathBuf};

use nalgebra::{
    Isometry3, Matrix3, Point3, Rotation3, SymmetricEigen, UnitQuaternion, Vector2, Vector3,
};
use rapier3d::prelude::{Real, SharedShape, Vector};
use rapier3d_urdf::urdf_rs;

use crate::kinematics::{Configuration, Data, LinkId, Model, forward_kinematics, link_pose};
use crate::sim::{MeshError, mesh_vertices, origin_to_iso, resolve_mesh_paths};

/// Length (m) at which the largest half-axis of the ellipsoids of a run is drawn.
pub const ELLIPSOID_DRAWN_LENGTH: f64 = 0.25;

/// A scene could not be built.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The URDF could not be read.
    #[error("{}: cannot read the robot description: {message}", path.display())]
    Urdf {
        /// The URDF file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A collision mesh could not be read or has no volume.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The kinematics refused a configuration or a link name.
    #[error(transparent)]
    Kinematics(#[from] crate::kinematics::KinematicsError),
    /// A postures file could not be read, or does not fit the robot.
    #[error("{}: {message}", path.display())]
    Postures {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// The file in a run folder holding the postures of its snapshots.
pub const POSTURES_FILE: &str = "postures.csv";

/// The base-pose columns of [`POSTURES_FILE`] after `t` (world frame, unit quaternion
/// `w, x, y, z`); the joint columns `q_<joint>` follow in the kinematics' order.
pub const POSTURE_BASE_COLUMNS: [&str; 7] = [
    "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz",
];

/// The control steps whose postures a run keeps for its snapshots: the first, the switch
/// (`switch_step`, for a switching hierarchy; otherwise the middle step) and the last of
/// `0..=steps`.
pub fn snapshot_steps(steps: usize, switch_step: Option<usize>) -> [usize; 3] {
    [0, switch_step.unwrap_or(steps / 2).min(steps), steps]
}

/// The postures as CSV ([`POSTURES_FILE`]): `t`, [`POSTURE_BASE_COLUMNS`], then `q_<joint>`
/// for `joint_names`; times must increase strictly.
pub fn postures_csv(
    joint_names: &[&str],
    postures: &[Posture],
) -> Result<String, crate::trace::TraceError> {
    let names: Vec<String> = std::iter::once("t".to_string())
        .chain(POSTURE_BASE_COLUMNS.iter().map(|c| c.to_string()))
        .chain(joint_names.iter().map(|j| format!("q_{j}")))
        .collect();
    let mut table = crate::trace::Trace::new(&names)?;
    for p in postures {
        let c = &p.configuration;
        let (b, r) = (c.base_position, c.base_orientation.quaternion());
        let cells: Vec<crate::trace::Cell> = [p.t, b.x, b.y, b.z, r.w, r.i, r.j, r.k]
            .into_iter()
            .chain(c.joints.iter().copied())
            .map(crate::trace::Cell::Number)
            .collect();
        table.push_row(&cells)?;
    }
    Ok(table.to_csv_string())
}

/// Reads the postures of [`POSTURES_FILE`] at `path` for the robot `model` (every joint of
/// the model must have its `q_<joint>` column).
pub fn read_postures(path: &Path, model: &Model) -> Result<Vec<Posture>, SceneError> {
    let bad = |message: String| SceneError::Postures {
        path: path.to_path_buf(),
        message,
    };
    let table = crate::trace::Trace::read_csv(path).map_err(|e| bad(e.to_string()))?;
    let column = |name: &str| table.numbers(name).map_err(|e| bad(e.to_string()));
    let base: Vec<&[f64]> = POSTURE_BASE_COLUMNS
        .iter()
        .map(|c| column(c))
        .collect::<Result<_, _>>()?;
    let joints: Vec<&[f64]> = model
        .joint_names()
        .iter()
        .map(|j| column(&format!("q_{j}")))
        .collect::<Result<_, _>>()?;
    (0..table.len())
        .map(|r| {
            let q = nalgebra::Quaternion::new(base[3][r], base[4][r], base[5][r], base[6][r]);
            if (q.norm() - 1.0).abs() > 1e-6 {
                return Err(bad(format!(
                    "row {}: the base quaternion has norm {} (a unit quaternion is expected)",
                    r + 1,
                    q.norm()
                )));
            }
            Ok(Posture {
                t: table.times()[r],
                configuration: Configuration {
                    base_position: Vector3::new(base[0][r], base[1][r], base[2][r]),
                    base_orientation: UnitQuaternion::new_normalize(q),
                    joints: nalgebra::DVector::from_iterator(
                        joints.len(),
                        joints.iter().map(|c| c[r]),
                    ),
                },
            })
        })
        .collect()
}

/// The geometry of one collision shape, in the shape's frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box of half extents `half_size` centred on the origin.
    Box {
        /// Half extents along x, y, z, m.
        half_size: Vector3<f64>,
    },
    /// A cylinder along z, centred on the origin.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length along z, m.
        length: f64,
    },
    /// A capsule along z: the segment `z in [-length/2, length/2]` swept by a ball.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the segment, m.
        length: f64,
    },
    /// A ball centred on the origin.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// The convex hull of a mesh (its vertices scaled by the URDF `scale`).
    Mesh {
        /// The hull's vertices.
        vertices: Vec<Point3<f64>>,
        /// Its triangles (indices into `vertices`, counter-clockwise seen from outside).
        triangles: Vec<[u32; 3]>,
    },
}

/// Points per circle when a round shape is sampled for its outline.
const CIRCLE_POINTS: usize = 24;

impl Geometry {
    /// Points on the shape's surface (in its frame) whose convex hull is the shape, up to
    /// the sampling of round surfaces: every projection of the shape is the convex hull of
    /// the projected points.
    pub fn hull_points(&self) -> Vec<Point3<f64>> {
        let circle = |r: f64, z: f64| {
            (0..CIRCLE_POINTS).map(move |k| {
                let a = std::f64::consts::TAU * k as f64 / CIRCLE_POINTS as f64;
                Point3::new(r * a.cos(), r * a.sin(), z)
            })
        };
        // A ball of radius r centred at height z0, as circles of latitude.
        let ball = |r: f64, z0: f64| {
            (0..=8).flat_map(move |i| {
                let phi = std::f64::consts::PI * i as f64 / 8.0 - std::f64::consts::FRAC_PI_2;
                circle(r * phi.cos(), z0 + r * phi.sin())
            })
        };
        match self {
            Geometry::Box { half_size: h } => (0..8)
                .map(|i| {
                    let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                    Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
                })
                .collect(),
            Geometry::Cylinder { radius, length } => circle(*radius, -length / 2.0)
                .chain(circle(*radius, length / 2.0))
                .collect(),
            Geometry::Capsule { radius, length } => ball(*radius, -length / 2.0)
                .chain(ball(*radius, length / 2.0))
                .collect(),
            Geometry::Sphere { radius } => ball(*radius, 0.0).collect(),
            Geometry::Mesh { vertices, .. } => vertices.clone(),
        }
    }
}

/// One collision shape of a link.
#[derive(Debug, Clone)]
pub struct Shape {
    /// The link carrying it.
    pub link: LinkId,
    /// The URDF link name.
    pub link_name: String,
    /// The shape's frame in the link frame (the URDF `<collision><origin>`).
    pub origin: Isometry3<f64>,
    /// Its geometry.
    pub geometry: Geometry,
}

/// The robot's collision shapes, in URDF order (links, then each link's collisions).
#[derive(Debug, Clone)]
pub struct RobotShapes {
    /// The shapes.
    pub shapes: Vec<Shape>,
}

impl RobotShapes {
    /// The collision shapes of the URDF at `path`, whose links are looked up in `model`
    /// (built from the same file); mesh files are found as the simulator finds them.
    pub fn from_urdf_file(path: &Path, model: &Model) -> Result<RobotShapes, SceneError> {
        let mut robot = urdf_rs::read_file(path).map_err(|e| SceneError::Urdf {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        resolve_mesh_paths(&mut robot, path);
        let mut shapes = Vec::new();
        for link in &robot.links {
            for c in &link.collision {
                let geometry = match &c.geometry {
                    urdf_rs::Geometry::Box { size } => Geometry::Box {
                        half_size: Vector3::new(size[0], size[1], size[2]) / 2.0,
                    },
                    urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
                        radius: *radius,
                        length: *length,
                    },
                    urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
                        radius: *radius,
                        length: *length,
                    },
                    urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
                    urdf_rs::Geometry::Mesh { filename, scale } => {
                        let scale =
                            scale.map_or(Vector3::repeat(1.0), |s| Vector3::new(s[0], s[1], s[2]));
                        convex_hull_mesh(&link.name, Path::new(filename), &scale)?
                    }
                };
                shapes.push(Shape {
                    link: model.link_id(&link.name)?,
                    link_name: link.name.clone(),
                    origin: origin_to_iso(&c.origin),
                    geometry,
                });
            }
        }
        Ok(RobotShapes { shapes })
    }

    /// The world pose of every shape's frame (`T_link * T_origin`) from the link poses of
    /// the last forward kinematics in `data`.
    pub fn world_poses<'a>(&'a self, data: &'a Data) -> impl Iterator<Item = Isometry3<f64>> + 'a {
        self.shapes
            .iter()
            .map(move |s| link_pose(data, s.link) * s.origin)
    }
}

/// The convex hull of the mesh file at `path` (vertices scaled by `scale`) as a triangle
/// mesh.
fn convex_hull_mesh(link: &str, path: &Path, scale: &Vector3<f64>) -> Result<Geometry, SceneError> {
    let err = |message: String| MeshError {
        link: link.to_string(),
        path: path.to_path_buf(),
        message,
    };
    let points: Vec<Vector> = mesh_vertices(path)
        .map_err(err)?
        .iter()
        .map(|p| {
            let q = p.coords.component_mul(scale);
            Vector::new(q.x as Real, q.y as Real, q.z as Real)
        })
        .collect();
    let hull = SharedShape::convex_hull(&points)
        .ok_or_else(|| err("its convex hull has no volume".to_string()))?;
    let polyhedron = hull
        .as_convex_polyhedron()
        .ok_or_else(|| err("its convex hull has no volume".to_string()))?;
    let (vertices, triangles) = polyhedron.to_trimesh();
    Ok(Geometry::Mesh {
        vertices: vertices
            .iter()
            .map(|v| Point3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z)))
            .collect(),
        triangles,
    })
}

/// A posture of the robot: the base pose and the joint positions (kinematics order).
#[derive(Debug, Clone, PartialEq)]
pub struct Posture {
    /// The time of the posture in its run, s.
    pub t: f64,
    /// The configuration.
    pub configuration: Configuration,
}

/// The world pose of every shape of `shapes` at `configuration` (forward kinematics on
/// `model`, workspace `data`).
pub fn posed_shapes(
    model: &Model,
    data: &mut Data,
    shapes: &RobotShapes,
    configuration: &Configuration,
) -> Result<Vec<Isometry3<f64>>, SceneError> {
    forward_kinematics(model, data, configuration)?;
    Ok(shapes.world_poses(data).collect())
}

/// A manipulability ellipsoid drawn as a solid: `{c + s M^1/2 u : |u| <= 1}`, with half-axes
/// `s sqrt(l_i)` along the unit eigenvectors `v_i` of `M = V diag(l) V^T` (largest first).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    /// The centre c, m.
    pub center: Vector3<f64>,
    /// The half-axes `s sqrt(l_i)`, largest first, m.
    pub half_axes: Vector3<f64>,
    /// The rotation whose columns are the eigenvectors (a right-handed frame).
    pub rotation: UnitQuaternion<f64>,
}

impl Ellipsoid {
    /// The ellipsoid of the symmetric matrix `m` at `center`, drawn at `scale` metres per
    /// unit of `sqrt(l)` (negative eigenvalues, from rounding, count as zero).
    pub fn of_matrix(m: &Matrix3<f64>, center: Vector3<f64>, scale: f64) -> Ellipsoid {
        let eig = SymmetricEigen::new(*m);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let mut v = Matrix3::zeros();
        let mut half_axes = Vector3::zeros();
        for (c, &k) in order.iter().enumerate() {
            v.set_column(c, &eig.eigenvectors.column(k));
            half_axes[c] = scale * eig.eigenvalues[k].max(0.0).sqrt();
        }
        if v.determinant() < 0.0 {
            let flipped = -v.column(2);
            v.set_column(2, &flipped);
        }
        Ellipsoid {
            center,
            half_axes,
            rotation: UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(v)),
        }
    }

    /// The three half-axis vectors (world), largest first.
    pub fn axes(&self) -> [Vector3<f64>; 3] {
        let r = self.rotation.to_rotation_matrix();
        [0, 1, 2].map(|c| r.matrix().column(c) * self.half_axes[c])
    }
}

/// The drawing scale of a run's ellipsoids: [`ELLIPSOID_DRAWN_LENGTH`] divided by the largest
/// `sqrt(l_max(M))` over `matrices` (1 when they are all zero).
pub fn ellipsoid_scale<'a>(matrices: impl IntoIterator<Item = &'a Matrix3<f64>>) -> f64 {
    let largest = matrices
        .into_iter()
        .map(|m| SymmetricEigen::new(*m).eigenvalues.max().max(0.0).sqrt())
        .fold(0.0, f64::max);
    if largest > 0.0 && largest.is_finite() {
        ELLIPSOID_DRAWN_LENGTH / largest
    } else {
        1.0
    }
}

/// Where a task's ellipsoid is drawn: the mean of its hands, i.e. the hand for SM and, for
/// the dual-arm ellipsoid of C5, the point of the held object whose velocity is the mean of
/// the hands' (`G^+ = [I3; I3] / 2`, docs/method.md section 3.2).
pub fn ellipsoid_center(hands: &[Vector3<f64>]) -> Vector3<f64> {
    if hands.is_empty() {
        return Vector3::zeros();
    }
    hands.iter().sum::<Vector3<f64>>() / hands.len() as f64
}

/// The support polygon of the feet: the convex hull of their ground projections (x, y),
/// counter-clockwise, without repeated or collinear points (Andrew's monotone chain).
pub fn support_polygon(feet: &[Vector3<f64>]) -> Vec<Vector2<f64>> {
    let mut p: Vec<Vector2<f64>> = feet.iter().map(|f| f.xy()).collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Vector2<f64>> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let points: Box<dyn Iterator<Item = &Vector2<f64>>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for q in points {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipsoid_half_axes_are_scaled_square_roots_of_the_eigenvalues() {
        let r = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.9);
        let rm = r.to_rotation_matrix();
        let m = rm.matrix()
            * Matrix3::from_diagonal(&Vector3::new(0.25, 4.0, 1.0))
            * rm.matrix().transpose();
        let e = Ellipsoid::of_matrix(&m, Vector3::new(1.0, 2.0, 3.0), 0.5);
        assert!((e.half_axes - Vector3::new(1.0, 0.5, 0.25)).norm() < 1e-12);
        // The half-axis vectors rebuild the matrix: M = sum a_i a_i^T / s^2.
        let rebuilt: Matrix3<f64> = e
            .axes()
            .iter()
            .map(|a| a * a.transpose())
            .sum::<Matrix3<f64>>()
            / 0.25;
        assert!((rebuilt - m).norm() < 1e-12, "{rebuilt}");
        assert!((e.rotation.to_rotation_matrix().matrix().determinant() - 1.0).abs() < 1e-12);
        assert!((ellipsoid_scale([&m]) - ELLIPSOID_DRAWN_LENGTH / 2.0).abs() < 1e-12);
    }

    #[test]
    fn support_polygon_is_the_counter_clockwise_hull() {
        let feet = [
            Vector3::new(1.0, 1.0, 0.2),
            Vector3::new(-1.0, -1.0, 0.2),
            Vector3::new(0.0, 0.0, 0.2),
            Vector3::new(1.0, -1.0, 0.2),
            Vector3::new(-1.0, 1.0, 0.2),
        ];
        let hull = support_polygon(&feet);
        assert_eq!(
            hull,
            vec![
                Vector2::new(-1.0, -1.0),
                Vector2::new(1.0, -1.0),
                Vector2::new(1.0, 1.0),
                Vector2::new(-1.0, 1.0)
            ]
        );
        assert_eq!(
            ellipsoid_center(&[Vector3::x(), Vector3::y()]),
            Vector3::new(0.5, 0.5, 0.0)
        );
    }

    #[test]
    fn every_centauro_collision_is_read_and_sampled() {
        let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/centauro/centauro.urdf");
        let model = Model::from_urdf_file(&urdf, crate::kinematics::BaseKind::Floating).unwrap();
        let shapes = RobotShapes::from_urdf_file(&urdf, &model).unwrap();
        // 25 boxes, 16 capsules, 4 cylinders in the shipped description.
        assert_eq!(shapes.shapes.len(), 45);
        for s in &shapes.shapes {
            assert!(s.geometry.hull_points().len() >= 8, "{}", s.link_name);
        }
    }
}
