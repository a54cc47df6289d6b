//! The robot description as the simulator uses it: the URDF's actuated joints in the
//! kinematics' coordinate order, frozen joints turned into fixed ones at their initial value,
//! and links attached by fixed joints merged into one rigid body (mass, centre of mass and
//! inertia combined exactly), with the pose of every original link frame in its body.
//!
//! `<mesh>` collision geometry (binary or ASCII STL, Wavefront OBJ) becomes the convex hull
//! of the mesh's vertices, one collider per mesh on the body carrying the link
//! ([`Description::hulls`]); [`resolve_mesh_paths`] makes the mesh file names of a URDF read
//! from a file absolute (`package://` and relative names taken from the URDF's folder).

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use rapier3d::prelude::{Real, SharedShape, Vector};
use rapier3d_urdf::urdf_rs;

use super::error::{MeshError, SimError};

/// The motion type of an actuated joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum JointKind {
    /// Revolute or continuous: rotation about the axis.
    Revolute,
    /// Prismatic: translation along the axis.
    Prismatic,
}

/// One actuated URDF joint.
#[derive(Debug, Clone)]
pub(crate) struct ActuatedJoint {
    pub name: String,
    pub kind: JointKind,
    /// Lower and upper position limits (infinite for continuous joints).
    pub lower: f64,
    pub upper: f64,
    /// Effort limit, N m or N (infinite when the URDF gives none).
    pub effort: f64,
    /// Held at its initial value.
    pub frozen: bool,
}

/// The prepared description.
#[derive(Debug, Clone)]
pub(crate) struct Description {
    /// The URDF as handed to rapier3d-urdf: frozen joints fixed, fixed links merged.
    pub robot: urdf_rs::Robot,
    /// Actuated joints of the original URDF, in the kinematics' coordinate order.
    pub joints: Vec<ActuatedJoint>,
    /// Every original link: the link of `robot` whose body carries it, and the pose of its
    /// frame in that body's frame.
    pub link_frames: HashMap<String, (String, Isometry3<f64>)>,
    /// The root link.
    pub root: String,
    /// The `<mesh>` collisions, removed from `robot`: convex hulls in their body's frame.
    pub hulls: Vec<MeshHull>,
}

/// A `<mesh>` collision as the convex hull of its vertices.
#[derive(Debug, Clone)]
pub(crate) struct MeshHull {
    /// The link of `Description::robot` (the body) that carries it.
    pub body: String,
    /// The hull, in the body's frame.
    pub shape: SharedShape,
}

/// The largest mesh file read (bytes): a collision mesh is a few thousand triangles.
const MAX_MESH_BYTES: u64 = 64 << 20;

/// Makes every `<mesh>` file name of `robot` (read from `urdf_file`) a path: `file://P`
/// becomes `P`; `package://NAME/REST` the first of `D/REST` for `D` the URDF's folder, a
/// folder `NAME` among its ancestors, or the URDF folder's parent; a relative name is taken
/// from the URDF's folder.
pub(crate) fn resolve_mesh_paths(robot: &mut urdf_rs::Robot, urdf_file: &Path) {
    let folder = urdf_file
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let resolve = |name: &str| -> PathBuf {
        if let Some(path) = name.strip_prefix("file://") {
            return PathBuf::from(path);
        }
        if let Some(rest) = name.strip_prefix("package://") {
            let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
            let mut candidates = vec![folder.join(inner)];
            candidates.extend(
                folder
                    .ancestors()
                    .filter(|a| a.file_name().is_some_and(|n| n == package))
                    .map(|a| a.join(inner)),
            );
            if let Some(parent) = folder.parent() {
                candidates.push(parent.join(inner));
            }
            return candidates
                .iter()
                .find(|c| c.is_file())
                .unwrap_or(&candidates[0])
                .clone();
        }
        folder.join(name)
    };
    for link in &mut robot.links {
        for c in &mut link.collision {
            if let urdf_rs::Geometry::Mesh { filename, .. } = &mut c.geometry {
                *filename = resolve(filename).to_string_lossy().into_owned();
            }
        }
    }
}

/// The vertices of the mesh file at `path` (binary or ASCII STL, Wavefront OBJ).
pub(crate) fn mesh_vertices(path: &Path) -> Result<Vec<Point3<f64>>, String> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if !matches!(extension.as_str(), "stl" | "obj") {
        return Err(format!(
            "`.{extension}` meshes are not read (STL and OBJ are): convert it to STL"
        ));
    }
    let size = std::fs::metadata(path)
        .map_err(|e| format!("cannot read it: {e}"))?
        .len();
    if size > MAX_MESH_BYTES {
        return Err(format!(
            "{size} bytes, more than the {MAX_MESH_BYTES} read: simplify the collision mesh"
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read it: {e}"))?;
    let points = if extension == "obj" {
        obj_vertices(&bytes)?
    } else {
        stl_vertices(&bytes)?
    };
    if points.is_empty() {
        return Err("the mesh has no vertices".into());
    }
    Ok(points)
}

fn stl_vertices(bytes: &[u8]) -> Result<Vec<Point3<f64>>, String> {
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if count.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            let mut points = Vec::with_capacity(3 * count);
            for t in 0..count {
                for v in 0..3 {
                    let at = 84 + 50 * t + 12 + 12 * v;
                    let f = |k: usize| {
                        let b = &bytes[at + 4 * k..at + 4 * k + 4];
                        f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                    };
                    points.push(Point3::new(f(0), f(1), f(2)));
                }
            }
            return finite(points, "binary STL triangle");
        }
    }
    let text = std::str::from_utf8(bytes)
        .ok()
        .filter(|t| t.trim_start().starts_with("solid"))
        .ok_or(
            "neither a binary STL (84 + 50 bytes per triangle) nor an ASCII one (`solid ...`)",
        )?;
    let mut points = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("vertex") {
            points.push(coordinates(words, n + 1)?);
        }
    }
    finite(points, "ASCII STL vertex")
}

fn obj_vertices(bytes: &[u8]) -> Result<Vec<Point3<f64>>, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "an OBJ file is text, this is not")?;
    let mut points = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("v") {
            points.push(coordinates(words, n + 1)?);
        }
    }
    finite(points, "OBJ vertex")
}

fn coordinates<'a>(
    mut words: impl Iterator<Item = &'a str>,
    line: usize,
) -> Result<Point3<f64>, String> {
    let mut c = [0.0; 3];
    for v in &mut c {
        *v = words
            .next()
            .and_then(|w| w.parse().ok())
            .ok_or(format!("line {line}: a vertex needs three numbers"))?;
    }
    Ok(Point3::from(c))
}

fn finite(points: Vec<Point3<f64>>, what: &str) -> Result<Vec<Point3<f64>>, String> {
    match points.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
        Some(i) => Err(format!("{what} {} is not finite", i / 3 + 1)),
        None => Ok(points),
    }
}

/// The radius of a wheel whose collision is a `<mesh>`: the largest distance of its
/// vertices (scaled, placed by the collision's origin) from `axis` through the link origin,
/// the axis of the wheel's joint in the link frame. `None` when no collision is a mesh.
pub(crate) fn mesh_wheel_radius(
    link: &urdf_rs::Link,
    axis: &Vector3<f64>,
) -> Result<Option<f64>, SimError> {
    let mut probe = link.clone();
    let axis = axis.try_normalize(1e-12).unwrap_or(Vector3::z());
    let radius = take_meshes(&mut probe)?
        .iter()
        .flat_map(|(_, points)| points.iter())
        .map(|p| (p.coords - axis * p.coords.dot(&axis)).norm())
        .fold(None, |r: Option<f64>, d| Some(r.map_or(d, |r| r.max(d))));
    Ok(radius)
}

/// A mesh file and its vertices.
type MeshPoints = (PathBuf, Vec<Point3<f64>>);

/// Loads the `<mesh>` collisions of `link` and removes them from it: their vertices,
/// scaled and placed by the collision's origin, in the link's frame.
fn take_meshes(link: &mut urdf_rs::Link) -> Result<Vec<MeshPoints>, SimError> {
    let mut meshes = Vec::new();
    let mut kept = Vec::with_capacity(link.collision.len());
    for c in std::mem::take(&mut link.collision) {
        let urdf_rs::Geometry::Mesh { filename, scale } = &c.geometry else {
            kept.push(c);
            continue;
        };
        let path = PathBuf::from(filename);
        let err = |message: String| MeshError {
            link: link.name.clone(),
            path: path.clone(),
            message,
        };
        let scale = scale.map_or(Vector3::repeat(1.0), |s| Vector3::new(s[0], s[1], s[2]));
        let origin = origin_to_iso(&c.origin);
        let points = mesh_vertices(&path).map_err(err)?;
        let placed = points
            .iter()
            .map(|p| origin * Point3::from(p.coords.component_mul(&scale)))
            .collect();
        meshes.push((path, placed));
    }
    link.collision = kept;
    Ok(meshes)
}

/// Pose of a URDF `<origin>`: translation `xyz`, rotation `Rz(yaw) Ry(pitch) Rx(roll)`.
pub(crate) fn origin_to_iso(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(pose.xyz[0], pose.xyz[1], pose.xyz[2]),
        UnitQuaternion::from_euler_angles(pose.rpy[0], pose.rpy[1], pose.rpy[2]),
    )
}

fn iso_to_origin(iso: &Isometry3<f64>) -> urdf_rs::Pose {
    let (roll, pitch, yaw) = iso.rotation.euler_angles();
    let t = iso.translation.vector;
    urdf_rs::Pose {
        xyz: urdf_rs::Vec3([t.x, t.y, t.z]),
        rpy: urdf_rs::Vec3([roll, pitch, yaw]),
    }
}

/// The motion of a joint at position `q`, in the joint frame.
pub(crate) fn joint_motion(joint: &urdf_rs::Joint, q: f64) -> Isometry3<f64> {
    let axis = Vector3::new(joint.axis.xyz[0], joint.axis.xyz[1], joint.axis.xyz[2]);
    match joint.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), q),
        ),
        urdf_rs::JointType::Prismatic => Isometry3::from_parts(
            Translation3::from(axis.normalize() * q),
            UnitQuaternion::identity(),
        ),
        _ => Isometry3::identity(),
    }
}

/// Whether `joint` moves (revolute, continuous or prismatic): one coordinate of the tree.
pub(super) fn is_actuated(joint: &urdf_rs::Joint) -> bool {
    matches!(
        joint.joint_type,
        urdf_rs::JointType::Revolute
            | urdf_rs::JointType::Continuous
            | urdf_rs::JointType::Prismatic
    )
}

/// The root link and, per link, the indices of the joints whose parent it is (in file order).
fn tree(robot: &urdf_rs::Robot) -> Result<(String, HashMap<&str, Vec<usize>>), SimError> {
    let links: HashSet<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    let mut children: HashMap<&str, Vec<usize>> = HashMap::new();
    let mut is_child = HashSet::new();
    for (i, j) in robot.joints.iter().enumerate() {
        for end in [&j.parent.link, &j.child.link] {
            if !links.contains(end.as_str()) {
                return Err(SimError::Robot(format!(
                    "joint `{}` refers to link `{end}`, which does not exist",
                    j.name
                )));
            }
        }
        if !is_child.insert(j.child.link.as_str()) {
            return Err(SimError::Robot(format!(
                "link `{}` is the child of more than one joint",
                j.child.link
            )));
        }
        children.entry(j.parent.link.as_str()).or_default().push(i);
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| !is_child.contains(n))
        .collect();
    if roots.len() != 1 {
        return Err(SimError::Robot(format!(
            "expected one root link, found {}: {roots:?}",
            roots.len()
        )));
    }
    Ok((roots[0].to_string(), children))
}

/// Indices of the URDF joints in depth-first order from the root, children in file order.
fn depth_first(
    root: &str,
    children: &HashMap<&str, Vec<usize>>,
    robot: &urdf_rs::Robot,
) -> Vec<usize> {
    let mut order = Vec::new();
    let mut stack: Vec<usize> = children
        .get(root)
        .map(|c| c.iter().rev().copied().collect())
        .unwrap_or_default();
    while let Some(j) = stack.pop() {
        order.push(j);
        if let Some(c) = children.get(robot.joints[j].child.link.as_str()) {
            stack.extend(c.iter().rev());
        }
    }
    order
}

/// Mass, centre of mass and inertia about the centre of mass, all in the link frame.
#[derive(Debug, Clone, Copy)]
struct Inertia {
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

impl Inertia {
    fn of(link: &urdf_rs::Link) -> Self {
        let i = &link.inertial.inertia;
        let local = Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        let frame = origin_to_iso(&link.inertial.origin);
        let r = frame.rotation.to_rotation_matrix();
        Self {
            mass: link.inertial.mass.value,
            com: frame.translation.vector,
            inertia: r.matrix() * local * r.matrix().transpose(),
        }
    }

    /// Expressed in a frame in which this inertia's frame has pose `pose`.
    fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        let r = pose.rotation.to_rotation_matrix();
        Self {
            mass: self.mass,
            com: (pose * nalgebra::Point3::from(self.com)).coords,
            inertia: r.matrix() * self.inertia * r.matrix().transpose(),
        }
    }

    /// Parallel-axis combination: `I = sum_i I_i + m_i (|d_i|^2 E - d_i d_i^T)`, `d_i = c_i - c`.
    fn combined(&self, other: &Self) -> Self {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Self {
                mass: 0.0,
                com: Vector3::zeros(),
                inertia: Matrix3::zeros(),
            };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |p: &Self| {
            let d = p.com - com;
            p.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * p.mass
        };
        Self {
            mass,
            com,
            inertia: shift(self) + shift(other),
        }
    }

    fn write(&self, link: &mut urdf_rs::Link) {
        let m = &self.inertia;
        link.inertial = urdf_rs::Inertial {
            origin: urdf_rs::Pose {
                xyz: urdf_rs::Vec3([self.com.x, self.com.y, self.com.z]),
                rpy: urdf_rs::Vec3([0.0, 0.0, 0.0]),
            },
            mass: urdf_rs::Mass { value: self.mass },
            inertia: urdf_rs::Inertia {
                ixx: m[(0, 0)],
                ixy: m[(0, 1)],
                ixz: m[(0, 2)],
                iyy: m[(1, 1)],
                iyz: m[(1, 2)],
                izz: m[(2, 2)],
            },
        };
    }
}

/// Names of the actuated joints of `robot` in the kinematics' coordinate order: depth-first
/// from the root link, the children of a link in the order their joints appear in the file.
pub(crate) fn actuated_joint_names(robot: &urdf_rs::Robot) -> Result<Vec<String>, SimError> {
    let (root, children) = tree(robot)?;
    Ok(depth_first(&root, &children, robot)
        .into_iter()
        .filter(|&j| is_actuated(&robot.joints[j]))
        .map(|j| robot.joints[j].name.clone())
        .collect())
}

/// Every original link's body and frame pose in it (see [`Description::link_frames`]).
type LinkFrames = HashMap<String, (String, Isometry3<f64>)>;

/// The root link of `robot` and its actuated joints (indices into `robot.joints`) in the
/// kinematics' coordinate order, checked to be all reachable from the root and `count`
/// (the length of the initial joint positions) in number.
fn actuated_in_order(
    robot: &urdf_rs::Robot,
    count: usize,
) -> Result<(String, Vec<usize>), SimError> {
    let (root, children) = tree(robot)?;
    let order = depth_first(&root, &children, robot);
    if order.len() != robot.joints.len() {
        return Err(SimError::Robot(
            "some joints are not reachable from the root link".to_string(),
        ));
    }
    let actuated: Vec<usize> = order
        .into_iter()
        .filter(|&j| is_actuated(&robot.joints[j]))
        .collect();
    if count != actuated.len() {
        return Err(SimError::Length {
            what: "initial joint positions".to_string(),
            got: count,
            expected: actuated.len(),
        });
    }
    Ok((root, actuated))
}

/// The actuated joint `urdf` as the simulator uses it: continuous joints unbounded, a
/// missing effort limit (zero) infinite, the position limits checked `lower <= upper`.
fn actuated_joint(urdf: &urdf_rs::Joint, frozen: bool) -> Result<ActuatedJoint, SimError> {
    let continuous = urdf.joint_type == urdf_rs::JointType::Continuous;
    let effort = if urdf.limit.effort > 0.0 {
        urdf.limit.effort
    } else {
        f64::INFINITY
    };
    let (lower, upper) = (urdf.limit.lower, urdf.limit.upper);
    if !continuous && (lower.is_nan() || upper.is_nan() || lower > upper) {
        return Err(SimError::Robot(format!(
            "joint `{}`: position limits lower = {} > upper = {}: fix the <limit> of the joint (lower <= upper)",
            urdf.name, urdf.limit.lower, urdf.limit.upper
        )));
    }
    Ok(ActuatedJoint {
        name: urdf.name.clone(),
        kind: if urdf.joint_type == urdf_rs::JointType::Prismatic {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        },
        lower: if continuous {
            f64::NEG_INFINITY
        } else {
            urdf.limit.lower
        },
        upper: if continuous {
            f64::INFINITY
        } else {
            urdf.limit.upper
        },
        effort,
        frozen,
    })
}

/// Merges every link of `prepared` attached by a fixed joint into its parent, one joint at
/// a time: the inertias combined ([`Inertia::combined`]), the child's collisions, visuals
/// and child joints moved to the parent through the joint's origin `T`
/// (`origin' = T origin`), and the frames of `link_frames` on the child's body moved to the
/// parent's (`pose' = T pose`).
fn merge_fixed_links(
    prepared: &mut urdf_rs::Robot,
    link_frames: &mut LinkFrames,
) -> Result<(), SimError> {
    while let Some(j) = prepared
        .joints
        .iter()
        .position(|j| j.joint_type == urdf_rs::JointType::Fixed)
    {
        let joint = prepared.joints.remove(j);
        let offset = origin_to_iso(&joint.origin);
        let child_index = prepared
            .links
            .iter()
            .position(|l| l.name == joint.child.link)
            .ok_or_else(|| SimError::Robot(format!("missing link {}", joint.child.link)))?;
        let child = prepared.links.remove(child_index);
        let parent = prepared
            .links
            .iter_mut()
            .find(|l| l.name == joint.parent.link)
            .ok_or_else(|| SimError::Robot(format!("missing link {}", joint.parent.link)))?;
        Inertia::of(parent)
            .combined(&Inertia::of(&child).transformed(&offset))
            .write(parent);
        for mut c in child.collision {
            c.origin = iso_to_origin(&(offset * origin_to_iso(&c.origin)));
            parent.collision.push(c);
        }
        for mut v in child.visual {
            v.origin = iso_to_origin(&(offset * origin_to_iso(&v.origin)));
            parent.visual.push(v);
        }
        for other in &mut prepared.joints {
            if other.parent.link == child.name {
                other.parent.link = joint.parent.link.clone();
                other.origin = iso_to_origin(&(offset * origin_to_iso(&other.origin)));
            }
        }
        for (body, pose) in link_frames.values_mut() {
            if *body == child.name {
                *body = joint.parent.link.clone();
                *pose = offset * *pose;
            }
        }
    }
    Ok(())
}

/// The convex hull of every mesh `(link, path, vertices in the link frame)`, in the frame
/// of the body that carries the link; a hull without volume is a [`MeshError`].
fn convex_hulls(
    meshes: Vec<(String, PathBuf, Vec<Point3<f64>>)>,
    link_frames: &LinkFrames,
) -> Result<Vec<MeshHull>, SimError> {
    let mut hulls = Vec::with_capacity(meshes.len());
    for (link, path, points) in meshes {
        let (body, pose) = &link_frames[&link];
        let in_body: Vec<Vector> = points
            .iter()
            .map(|p| {
                let q = pose * p;
                Vector::new(q.x as Real, q.y as Real, q.z as Real)
            })
            .collect();
        let flat = || MeshError {
            link: link.clone(),
            path: path.clone(),
            message: "its convex hull has no volume (the vertices are flat or fewer than four)"
                .into(),
        };
        let shape = SharedShape::convex_hull(&in_body).ok_or_else(flat)?;
        if shape.mass_properties(1.0).mass() <= 1e-12 {
            return Err(flat().into());
        }
        hulls.push(MeshHull {
            body: body.clone(),
            shape,
        });
    }
    Ok(hulls)
}

impl Description {
    /// Prepares `robot` for the simulator: joints named in `frozen` (actuated joint names)
    /// become fixed at their value in `q0` (kinematics order), and, if `merge`, every link
    /// attached by a fixed joint is merged into its parent. Link inertias are always rewritten
    /// with their centre-of-mass frame axis-aligned (rapier3d-urdf ignores an inertial `rpy`).
    pub(crate) fn new(
        robot: &urdf_rs::Robot,
        frozen: &HashSet<String>,
        q0: &[f64],
        merge: bool,
    ) -> Result<Self, SimError> {
        let (root, actuated) = actuated_in_order(robot, q0.len())?;
        let mut joints = Vec::with_capacity(actuated.len());
        let mut prepared = robot.clone();
        for (k, &j) in actuated.iter().enumerate() {
            let urdf = &robot.joints[j];
            let joint = actuated_joint(urdf, frozen.contains(&urdf.name))?;
            if joint.frozen {
                let fixed = &mut prepared.joints[j];
                let origin = origin_to_iso(&fixed.origin) * joint_motion(urdf, q0[k]);
                fixed.origin = iso_to_origin(&origin);
                fixed.joint_type = urdf_rs::JointType::Fixed;
            }
            joints.push(joint);
        }
        let mut meshes = Vec::new();
        for link in &mut prepared.links {
            Inertia::of(link).write(link);
            for (path, points) in take_meshes(link)? {
                meshes.push((link.name.clone(), path, points));
            }
        }
        let mut link_frames: LinkFrames = robot
            .links
            .iter()
            .map(|l| (l.name.clone(), (l.name.clone(), Isometry3::identity())))
            .collect();
        if merge {
            merge_fixed_links(&mut prepared, &mut link_frames)?;
        }
        let hulls = convex_hulls(meshes, &link_frames)?;
        Ok(Self {
            robot: prepared,
            joints,
            link_frames,
            root,
            hulls,
        })
    }

    /// Pose of every body (link of the prepared robot) relative to the root body, with the
    /// unfrozen joints at their value in `q0` (kinematics order).
    pub(crate) fn body_poses(&self, q0: &[f64]) -> HashMap<String, Isometry3<f64>> {
        let index: HashMap<&str, usize> = self
            .joints
            .iter()
            .enumerate()
            .map(|(k, j)| (j.name.as_str(), k))
            .collect();
        let mut poses = HashMap::new();
        poses.insert(self.root.clone(), Isometry3::identity());
        let mut pending: Vec<&urdf_rs::Joint> = self.robot.joints.iter().collect();
        while !pending.is_empty() {
            let before = pending.len();
            pending.retain(|joint| {
                let Some(parent) = poses.get(&joint.parent.link).copied() else {
                    return true;
                };
                let q = index.get(joint.name.as_str()).map_or(0.0, |&k| q0[k]);
                let motion = if is_actuated(joint) {
                    joint_motion(joint, q)
                } else {
                    Isometry3::identity()
                };
                poses.insert(
                    joint.child.link.clone(),
                    parent * origin_to_iso(&joint.origin) * motion,
                );
                false
            });
            if pending.len() == before {
                break;
            }
        }
        poses
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A binary STL of the axis-aligned box [0, a] x [0, b] x [0, c] (12 triangles).
    fn box_stl(a: f32, b: f32, c: f32) -> Vec<u8> {
        let v = |i: usize| {
            [
                if i & 1 == 1 { a } else { 0.0 },
                if i & 2 == 2 { b } else { 0.0 },
                if i & 4 == 4 { c } else { 0.0 },
            ]
        };
        let faces = [
            [0, 1, 3],
            [0, 3, 2],
            [4, 6, 7],
            [4, 7, 5],
            [0, 4, 5],
            [0, 5, 1],
            [2, 3, 7],
            [2, 7, 6],
            [0, 2, 6],
            [0, 6, 4],
            [1, 5, 7],
            [1, 7, 3],
        ];
        let mut out = vec![0u8; 80];
        out.extend((faces.len() as u32).to_le_bytes());
        for f in faces {
            out.extend([0u8; 12]);
            for i in f {
                for x in v(i) {
                    out.extend(x.to_le_bytes());
                }
            }
            out.extend([0u8; 2]);
        }
        out
    }

    fn robot(mesh: &str) -> urdf_rs::Robot {
        urdf_rs::read_from_string(&format!(
            r#"<robot name="m">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="tool">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><origin xyz="0 0 1"/><geometry><mesh filename="{mesh}" scale="2 1 1"/></geometry></collision>
  </link>
  <joint name="fix" type="fixed"><parent link="base"/><child link="tool"/><origin xyz="0.5 0 0"/></joint>
</robot>"#
        ))
        .unwrap()
    }

    #[test]
    fn mesh_collisions_become_convex_hulls_in_their_body_frame() {
        let dir = tempfile::tempdir().unwrap();
        let meshes = dir.path().join("meshes");
        std::fs::create_dir(&meshes).unwrap();
        std::fs::write(meshes.join("box.stl"), box_stl(0.1, 0.2, 0.3)).unwrap();
        // The same box as ASCII STL and as OBJ.
        std::fs::write(
            meshes.join("box.obj"),
            "v 0 0 0\nv 0.1 0 0\nv 0 0.2 0\nv 0.1 0.2 0\nv 0 0 0.3\nv 0.1 0 0.3\nv 0 0.2 0.3\nv 0.1 0.2 0.3\nf 1 2 3\n",
        )
        .unwrap();
        let urdf = dir.path().join("robot.urdf");
        for name in [
            "meshes/box.stl",
            "package://robot/meshes/box.stl",
            "meshes/box.obj",
        ] {
            let mut r = robot(name);
            resolve_mesh_paths(&mut r, &urdf);
            let d = Description::new(&r, &HashSet::new(), &[], true).unwrap();
            // `tool` is merged into `base`; no mesh is left for rapier3d-urdf.
            assert!(
                d.robot.links.iter().all(|l| l.collision.is_empty()),
                "{name}"
            );
            assert_eq!(d.hulls.len(), 1, "{name}");
            assert_eq!(d.hulls[0].body, "base");
            let aabb = d.hulls[0].shape.compute_local_aabb();
            // x scaled by 2 and shifted by the joint (0.5), z by the collision origin (1).
            let (lo, hi) = (aabb.mins, aabb.maxs);
            for (got, want) in [
                (lo.x, 0.5),
                (lo.y, 0.0),
                (lo.z, 1.0),
                (hi.x, 0.7),
                (hi.y, 0.2),
                (hi.z, 1.3),
            ] {
                assert!(
                    (f64::from(got) - want).abs() < 1e-5,
                    "{name}: {lo:?} {hi:?}"
                );
            }
        }
    }

    #[test]
    fn a_missing_or_bad_mesh_is_an_error_naming_the_link_and_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let urdf = dir.path().join("robot.urdf");
        let error = |name: &str| {
            let mut r = robot(name);
            resolve_mesh_paths(&mut r, &urdf);
            Description::new(&r, &HashSet::new(), &[], true)
                .unwrap_err()
                .to_string()
        };
        let folder = dir.path().display();
        // A missing mesh file is an error naming the link and the file, never a dropped collision.
        assert_eq!(
            error("meshes/gone.stl"),
            format!(
                "link `tool`: collision mesh {folder}/meshes/gone.stl: cannot read it: No such file or directory (os error 2)"
            )
        );
        // Variants: a file that is no STL, a format not read, a flat mesh.
        std::fs::write(dir.path().join("junk.stl"), "not a mesh").unwrap();
        assert_eq!(
            error("junk.stl"),
            format!(
                "link `tool`: collision mesh {folder}/junk.stl: neither a binary STL (84 + 50 bytes per triangle) nor an ASCII one (`solid ...`)"
            )
        );
        assert_eq!(
            error("package://robot/part.dae"),
            format!(
                "link `tool`: collision mesh {folder}/part.dae: `.dae` meshes are not read (STL and OBJ are): convert it to STL"
            )
        );
        std::fs::write(
            dir.path().join("flat.obj"),
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n",
        )
        .unwrap();
        assert_eq!(
            error("flat.obj"),
            format!(
                "link `tool`: collision mesh {folder}/flat.obj: its convex hull has no volume (the vertices are flat or fewer than four)"
            )
        );
        std::fs::write(dir.path().join("bad.obj"), "v 0 0\n").unwrap();
        assert_eq!(
            error("bad.obj"),
            format!(
                "link `tool`: collision mesh {folder}/bad.obj: line 1: a vertex needs three numbers"
            )
        );
    }

    #[test]
    fn a_joint_with_lower_above_upper_is_refused() {
        let r = urdf_rs::read_from_string(
            r#"<robot name="l"><link name="a"/><link name="b"/>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
            <axis xyz="0 0 1"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>"#,
        )
        .unwrap();
        assert_eq!(
            Description::new(&r, &HashSet::new(), &[0.0], true)
                .unwrap_err()
                .to_string(),
            "invalid robot description: joint `j`: position limits lower = 1 > upper = -1: fix the <limit> of the joint (lower <= upper)"
        );
    }
}
