//! The immutable kinematic model: a tree of rigid bodies built once from a URDF.
//!
//! Every actuated URDF joint (revolute, continuous, prismatic) starts a body; links attached
//! by fixed joints are merged into the body of their parent (their mass and centre of mass
//! are added to it) but stay addressable by name, with their constant offset in the body.
//! Actuated joints are numbered depth first from the root, the children of a link taken in
//! the order their joints appear in the URDF file: this is the coordinate order of the
//! configuration and of the Jacobian columns (after the 6 base columns of a floating base).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, UnitVector3, Vector3};

use super::error::KinematicsError;

/// Whether the root link is fixed in the world or a free floating base.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseKind {
    /// The root is placed at the configuration's base pose, which is no coordinate: the
    /// Jacobians have n columns.
    Fixed,
    /// The root is a free body: 6 base columns (linear then angular velocity, world axes)
    /// come before the n joint columns.
    Floating,
}

/// The motion of an actuated joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within position limits.
    Revolute,
    /// Rotation about the axis, unlimited.
    Continuous,
    /// Translation along the axis.
    Prismatic,
}

/// An actuated joint of the model (one coordinate).
#[derive(Debug, Clone)]
pub struct Joint {
    /// The URDF joint name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// Unit axis in the joint frame.
    pub axis: UnitVector3<f64>,
    /// Lower position limit (rad or m); minus infinity for a continuous joint.
    pub lower: f64,
    /// Upper position limit; plus infinity for a continuous joint.
    pub upper: f64,
    /// Effort limit of the URDF (N m or N).
    pub effort: f64,
    /// Velocity limit of the URDF (rad/s or m/s).
    pub velocity: f64,
    /// The URDF parent link.
    pub parent_link: String,
    /// The URDF child link.
    pub child_link: String,
    /// The body this joint hangs from: 0 is the root body, `i + 1` the body of joint `i`.
    pub(crate) parent_body: usize,
    /// The joint frame (at zero motion) in the parent body's frame.
    pub(crate) placement: Isometry3<f64>,
    /// Joints `self..subtree_end` (coordinate indices) are this joint and its descendants.
    pub(crate) subtree_end: usize,
}

/// A URDF link: the body it belongs to and its constant offset in that body.
#[derive(Debug, Clone)]
pub struct Link {
    /// The URDF link name.
    pub name: String,
    /// Mass of the link's own inertial (kg).
    pub mass: f64,
    /// Centre of mass of the link in its own frame.
    pub com: Vector3<f64>,
    /// Rotational inertia of the link about its centre of mass, in the link frame
    /// (`R I_urdf R^T`, R the rotation of the URDF `<inertial><origin rpy>`).
    pub inertia: Matrix3<f64>,
    /// The parent link (index in the model's link order), `None` for the root.
    pub(crate) parent: Option<usize>,
    /// The body: 0 is the root body, `i + 1` the body of actuated joint `i`.
    pub(crate) body: usize,
    /// The link frame in the body frame.
    pub(crate) offset: Isometry3<f64>,
}

/// Index of a link in a [`Model`] (see [`Model::link_id`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LinkId(pub(crate) usize);

impl LinkId {
    /// Position of the link in [`Model::links`].
    pub fn index(self) -> usize {
        self.0
    }
}

/// The kinematic and mass model of a robot, immutable once built.
#[derive(Debug, Clone)]
pub struct Model {
    name: String,
    file: PathBuf,
    base: BaseKind,
    root_link: String,
    joints: Vec<Joint>,
    links: Vec<Link>,
    link_index: HashMap<String, usize>,
    joint_index: HashMap<String, usize>,
    /// Mass of every body (index 0 the root body).
    pub(crate) body_mass: Vec<f64>,
    /// Mass-weighted centre of mass of every body, in the body frame (sum of m c).
    pub(crate) body_moment: Vec<Vector3<f64>>,
    /// Mass of every body together with all its descendants.
    pub(crate) subtree_mass: Vec<f64>,
    /// Rotational inertia of every body about its own centre of mass, in the body frame
    /// (the URDF link inertias rotated into the body frame and combined by the parallel-axis
    /// theorem).
    pub(crate) body_inertia: Vec<Matrix3<f64>>,
    total_mass: f64,
}

impl Model {
    /// Reads and builds the model of a URDF file.
    pub fn from_urdf_file(path: &Path, base: BaseKind) -> Result<Model, KinematicsError> {
        let text = std::fs::read_to_string(path).map_err(|source| KinematicsError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        Model::from_urdf_str(&text, path, base)
    }

    /// Builds the model of a URDF given as text; `file` names it in error messages.
    pub fn from_urdf_str(
        text: &str,
        file: &Path,
        base: BaseKind,
    ) -> Result<Model, KinematicsError> {
        let file_buf = file.to_path_buf();
        let robot = urdf_rs::read_from_string(text).map_err(|e| KinematicsError::UrdfParse {
            file: file_buf.clone(),
            message: e.to_string(),
        })?;
        build(robot, file_buf, base)
    }

    /// The robot name of the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The URDF file the model was read from.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// Fixed or floating base.
    pub fn base(&self) -> BaseKind {
        self.base
    }

    /// The root link of the tree.
    pub fn root_link(&self) -> &str {
        &self.root_link
    }

    /// Number of base velocity columns: 6 for a floating base, 0 for a fixed one.
    pub fn base_dofs(&self) -> usize {
        match self.base {
            BaseKind::Fixed => 0,
            BaseKind::Floating => 6,
        }
    }

    /// Number n of actuated joints (coordinates of the joint vector).
    pub fn n_joints(&self) -> usize {
        self.joints.len()
    }

    /// Number of velocity coordinates and Jacobian columns: `base_dofs() + n_joints()`.
    pub fn nv(&self) -> usize {
        self.base_dofs() + self.joints.len()
    }

    /// Jacobian column of actuated joint `i`: `base_dofs() + i`.
    pub fn joint_column(&self, i: usize) -> usize {
        self.base_dofs() + i
    }

    /// The actuated joints, in coordinate order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Names of the actuated joints, in coordinate order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Coordinate index of an actuated joint, or `None` when the model has no actuated
    /// joint of that name (fixed joints have no coordinate).
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joint_index.get(name).copied()
    }

    /// Every URDF link, in depth-first order from the root.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The ids of every link, in the order of [`Model::links`].
    pub fn link_ids(&self) -> impl Iterator<Item = LinkId> + use<> {
        (0..self.links.len()).map(LinkId)
    }

    /// The link of a given id.
    pub fn link(&self, id: LinkId) -> &Link {
        &self.links[id.0]
    }

    /// Looks a link up by its URDF name.
    pub fn link_id(&self, name: &str) -> Result<LinkId, KinematicsError> {
        self.link_index
            .get(name)
            .map(|&i| LinkId(i))
            .ok_or_else(|| KinematicsError::UnknownLink {
                robot: self.name.clone(),
                link: name.to_string(),
            })
    }

    /// The parent link of a link, `None` for the root.
    pub fn link_parent(&self, link: LinkId) -> Option<LinkId> {
        self.links[link.0].parent.map(LinkId)
    }

    /// Total mass of the robot (kg).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// The actuated joints between the root and a link, root first (coordinate indices):
    /// the joints whose motion moves the link.
    pub fn support(&self, link: LinkId) -> Vec<usize> {
        let mut out = Vec::new();
        let mut body = self.links[link.0].body;
        while body != 0 {
            out.push(body - 1);
            body = self.joints[body - 1].parent_body;
        }
        out.reverse();
        out
    }

    /// True when actuated joint `joint` moves the body `body` (it is the body's own joint or
    /// one of its ancestors). Body 0 is the root body, `i + 1` the body of joint `i`.
    pub(crate) fn joint_supports_body(&self, joint: usize, body: usize) -> bool {
        body > joint && body <= self.joints[joint].subtree_end
    }
}

fn finite_pose(
    pose: &urdf_rs::Pose,
    file: &Path,
    element: &str,
) -> Result<Isometry3<f64>, KinematicsError> {
    let [x, y, z] = pose.xyz.0;
    let [r, p, yaw] = pose.rpy.0;
    if ![x, y, z, r, p, yaw].iter().all(|v| v.is_finite()) {
        return Err(KinematicsError::NotFinite {
            file: file.to_path_buf(),
            element: element.to_string(),
        });
    }
    Ok(Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yaw),
    ))
}

/// The model of a parsed URDF: its links indexed by name, its joints checked and the tree
/// they make, its root, then the bodies in depth-first order and their mass properties.
fn build(robot: urdf_rs::Robot, file: PathBuf, base: BaseKind) -> Result<Model, KinematicsError> {
    let urdf_link = links_by_name(&robot, &file)?;
    let tree = Tree::of_joints(&robot, &urdf_link, &file)?;
    let root = tree.root(&robot, &file)?;
    let (joints, links) = bodies(&robot, &file, &tree.children, root)?;
    let masses = BodyMasses::of(&joints, &links);
    let link_index = links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.clone(), i))
        .collect();
    let joint_index = joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.clone(), i))
        .collect();
    Ok(Model {
        name: robot.name.clone(),
        root_link: robot.links[root].name.clone(),
        file,
        base,
        joints,
        links,
        link_index,
        joint_index,
        body_mass: masses.body_mass,
        body_moment: masses.body_moment,
        subtree_mass: masses.subtree_mass,
        body_inertia: masses.body_inertia,
        total_mass: masses.total_mass,
    })
}

/// The index of every URDF link by name; a name given twice is refused.
fn links_by_name<'r>(
    robot: &'r urdf_rs::Robot,
    file: &Path,
) -> Result<HashMap<&'r str, usize>, KinematicsError> {
    let mut urdf_link: HashMap<&str, usize> = HashMap::new();
    for (i, link) in robot.links.iter().enumerate() {
        if urdf_link.insert(link.name.as_str(), i).is_some() {
            return Err(KinematicsError::DuplicateLink {
                file: file.to_path_buf(),
                link: link.name.clone(),
            });
        }
    }
    Ok(urdf_link)
}

/// The tree the URDF joints make of the links (indices in the URDF's order).
struct Tree {
    /// The joint whose child each link is, `None` for a root.
    parent_joint: Vec<Option<usize>>,
    /// The joints whose parent each link is, in file order.
    children: Vec<Vec<usize>>,
}

impl Tree {
    /// The tree of the URDF joints, each checked in file order: its name unique, its links
    /// defined, its child without another parent and not its own parent, its type
    /// supported (revolute, continuous, prismatic or fixed).
    fn of_joints(
        robot: &urdf_rs::Robot,
        urdf_link: &HashMap<&str, usize>,
        file: &Path,
    ) -> Result<Tree, KinematicsError> {
        let mut joint_names: HashMap<&str, usize> = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (j, joint) in robot.joints.iter().enumerate() {
            if joint_names.insert(joint.name.as_str(), j).is_some() {
                return Err(KinematicsError::DuplicateJoint {
                    file: file.to_path_buf(),
                    joint: joint.name.clone(),
                });
            }
            let lookup = |name: &str| {
                urdf_link
                    .get(name)
                    .copied()
                    .ok_or_else(|| KinematicsError::MissingLink {
                        file: file.to_path_buf(),
                        joint: joint.name.clone(),
                        link: name.to_string(),
                    })
            };
            let parent = lookup(&joint.parent.link)?;
            let child = lookup(&joint.child.link)?;
            if let Some(first) = parent_joint[child] {
                return Err(KinematicsError::TwoParents {
                    file: file.to_path_buf(),
                    link: joint.child.link.clone(),
                    first: robot.joints[first].name.clone(),
                    second: joint.name.clone(),
                });
            }
            if parent == child {
                return Err(KinematicsError::Cycle {
                    file: file.to_path_buf(),
                    link: joint.child.link.clone(),
                });
            }
            parent_joint[child] = Some(j);
            children[parent].push(j);
            use urdf_rs::JointType as T;
            match joint.joint_type {
                T::Revolute | T::Continuous | T::Prismatic | T::Fixed => {}
                ref other => {
                    return Err(KinematicsError::UnsupportedJoint {
                        file: file.to_path_buf(),
                        joint: joint.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    });
                }
            }
        }
        Ok(Tree {
            parent_joint,
            children,
        })
    }

    /// The one link without a parent joint. Refused when there is none (the robot has no
    /// link, or its joints make a cycle) or several (named).
    fn root(&self, robot: &urdf_rs::Robot, file: &Path) -> Result<usize, KinematicsError> {
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| self.parent_joint[l].is_none())
            .collect();
        match roots.len() {
            1 => Ok(roots[0]),
            0 => {
                let link = robot
                    .links
                    .first()
                    .map(|l| l.name.clone())
                    .unwrap_or_default();
                if robot.links.is_empty() {
                    return Err(KinematicsError::UrdfParse {
                        file: file.to_path_buf(),
                        message: "the robot has no link".to_string(),
                    });
                }
                Err(KinematicsError::Cycle {
                    file: file.to_path_buf(),
                    link,
                })
            }
            _ => Err(KinematicsError::SeveralRoots {
                file: file.to_path_buf(),
                roots: roots.iter().map(|&l| robot.links[l].name.clone()).collect(),
            }),
        }
    }
}

/// The actuated joints and the links, numbered depth first from the root, the children of
/// a link in file order ([`Builder::visit`]); a link the traversal does not reach (on a
/// cycle apart from the root's tree) is refused.
fn bodies(
    robot: &urdf_rs::Robot,
    file: &Path,
    children: &[Vec<usize>],
    root: usize,
) -> Result<(Vec<Joint>, Vec<Link>), KinematicsError> {
    let mut builder = Builder {
        robot,
        file,
        children,
        joints: Vec::new(),
        links: Vec::new(),
        visited: vec![false; robot.links.len()],
    };
    builder.visit(root, None, 0, Isometry3::identity())?;
    if let Some(l) = builder.visited.iter().position(|v| !v) {
        return Err(KinematicsError::Cycle {
            file: file.to_path_buf(),
            link: robot.links[l].name.clone(),
        });
    }
    Ok((builder.joints, builder.links))
}

/// The mass properties of the bodies (index 0 the root body, `i + 1` the body of joint i).
struct BodyMasses {
    /// Mass of every body.
    body_mass: Vec<f64>,
    /// Mass-weighted centre of mass of every body, in the body frame (sum of m c).
    body_moment: Vec<Vector3<f64>>,
    /// Rotational inertia of every body about its centre of mass, in the body frame.
    body_inertia: Vec<Matrix3<f64>>,
    /// Mass of every body together with all its descendants.
    subtree_mass: Vec<f64>,
    /// Mass of the robot, the root body's subtree.
    total_mass: f64,
}

impl BodyMasses {
    /// The sums over the links of each body, in link order: mass `m = sum_l m_l`, moment
    /// `sum_l m_l c_l` (c_l the link's centre of mass in the body frame), inertia about the
    /// body origin `I_o = sum_l R_l I_l R_l^T + m_l (|c_l|^2 1 - c_l c_l^T)` shifted to the
    /// centre of mass `c`, `I_c = I_o - m (|c|^2 1 - c c^T)`; then the subtree masses, the
    /// bodies taken from the last joint back.
    fn of(joints: &[Joint], links: &[Link]) -> BodyMasses {
        let n_bodies = joints.len() + 1;
        let mut body_mass = vec![0.0; n_bodies];
        let mut body_moment = vec![Vector3::zeros(); n_bodies];
        for link in links {
            body_mass[link.body] += link.mass;
            body_moment[link.body] +=
                link.mass * (link.offset * nalgebra::Point3::from(link.com)).coords;
        }
        let point_inertia = |m: f64, c: &Vector3<f64>| {
            m * (Matrix3::identity() * c.norm_squared() - c * c.transpose())
        };
        let mut body_inertia = vec![Matrix3::zeros(); n_bodies];
        for link in links {
            let r = link.offset.rotation.to_rotation_matrix();
            let c = (link.offset * nalgebra::Point3::from(link.com)).coords;
            body_inertia[link.body] +=
                r * link.inertia * r.transpose() + point_inertia(link.mass, &c);
        }
        for (b, inertia) in body_inertia.iter_mut().enumerate() {
            if body_mass[b] > 0.0 {
                let c = body_moment[b] / body_mass[b];
                *inertia -= point_inertia(body_mass[b], &c);
            }
        }
        let mut subtree_mass = body_mass.clone();
        for i in (0..joints.len()).rev() {
            let parent = joints[i].parent_body;
            subtree_mass[parent] += subtree_mass[i + 1];
        }
        let total_mass = subtree_mass[0];
        BodyMasses {
            body_mass,
            body_moment,
            body_inertia,
            subtree_mass,
            total_mass,
        }
    }
}

struct Builder<'a> {
    robot: &'a urdf_rs::Robot,
    file: &'a Path,
    children: &'a [Vec<usize>],
    joints: Vec<Joint>,
    links: Vec<Link>,
    visited: Vec<bool>,
}

impl Builder<'_> {
    fn visit(
        &mut self,
        link: usize,
        parent: Option<usize>,
        body: usize,
        offset: Isometry3<f64>,
    ) -> Result<(), KinematicsError> {
        self.visited[link] = true;
        let urdf = &self.robot.links[link];
        let inertial = &urdf.inertial;
        let mass = inertial.mass.value;
        let com = Vector3::from(inertial.origin.xyz.0);
        if !mass.is_finite() || mass < 0.0 || !com.iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::NotFinite {
                file: self.file.to_path_buf(),
                element: format!("link `{}` inertial (mass or origin)", urdf.name),
            });
        }
        let i = &inertial.inertia;
        let tensor = Matrix3::new(
            i.ixx, i.ixy, i.ixz, //
            i.ixy, i.iyy, i.iyz, //
            i.ixz, i.iyz, i.izz,
        );
        let [r, p, y] = inertial.origin.rpy.0;
        if !tensor.iter().all(|v| v.is_finite()) || ![r, p, y].iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::NotFinite {
                file: self.file.to_path_buf(),
                element: format!("link `{}` inertia", urdf.name),
            });
        }
        let rotation = UnitQuaternion::from_euler_angles(r, p, y).to_rotation_matrix();
        let inertia = rotation * tensor * rotation.transpose();
        let me = self.links.len();
        self.links.push(Link {
            name: urdf.name.clone(),
            mass,
            com,
            inertia,
            parent,
            body,
            offset,
        });
        for &j in &self.children[link] {
            let joint = &self.robot.joints[j];
            let child = self
                .robot
                .links
                .iter()
                .position(|l| l.name == joint.child.link)
                .expect("child link checked while indexing the joints");
            let origin = finite_pose(
                &joint.origin,
                self.file,
                &format!("joint `{}` origin", joint.name),
            )?;
            let placement = offset * origin;
            use urdf_rs::JointType as T;
            let kind = match joint.joint_type {
                T::Fixed => {
                    self.visit(child, Some(me), body, placement)?;
                    continue;
                }
                T::Revolute => JointKind::Revolute,
                T::Continuous => JointKind::Continuous,
                _ => JointKind::Prismatic,
            };
            let raw = Vector3::from(joint.axis.xyz.0);
            let axis = if raw.iter().all(|v| v.is_finite()) && raw.norm() > 1e-12 {
                UnitVector3::new_normalize(raw)
            } else {
                return Err(KinematicsError::BadAxis {
                    file: self.file.to_path_buf(),
                    joint: joint.name.clone(),
                    axis: joint.axis.xyz.0,
                });
            };
            let (lower, upper) = match kind {
                JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
                _ => (joint.limit.lower, joint.limit.upper),
            };
            if lower.is_nan() || upper.is_nan() || lower > upper {
                return Err(KinematicsError::BadLimits {
                    file: self.file.to_path_buf(),
                    joint: joint.name.clone(),
                    lower,
                    upper,
                });
            }
            let index = self.joints.len();
            self.joints.push(Joint {
                name: joint.name.clone(),
                kind,
                axis,
                lower,
                upper,
                effort: joint.limit.effort,
                velocity: joint.limit.velocity,
                parent_link: joint.parent.link.clone(),
                child_link: joint.child.link.clone(),
                parent_body: body,
                placement,
                subtree_end: index + 1,
            });
            self.visit(child, Some(me), index + 1, Isometry3::identity())?;
            self.joints[index].subtree_end = self.joints.len();
        }
        Ok(())
    }
}
