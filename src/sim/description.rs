//! The robot description as the simulator uses it: the URDF's actuated joints in the
//! kinematics' coordinate order, frozen joints turned into fixed ones at their initial value,
//! and links attached by fixed joints merged into one rigid body (mass, centre of mass and
//! inertia combined exactly), with the pose of every original link frame in its body.

use std::collections::{HashMap, HashSet};

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use rapier3d_urdf::urdf_rs;

use super::error::SimError;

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

fn is_actuated(joint: &urdf_rs::Joint) -> bool {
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
        if q0.len() != actuated.len() {
            return Err(SimError::Length {
                what: "initial joint positions".to_string(),
                got: q0.len(),
                expected: actuated.len(),
            });
        }
        let mut joints = Vec::with_capacity(actuated.len());
        let mut prepared = robot.clone();
        for (k, &j) in actuated.iter().enumerate() {
            let urdf = &robot.joints[j];
            let continuous = urdf.joint_type == urdf_rs::JointType::Continuous;
            let effort = if urdf.limit.effort > 0.0 {
                urdf.limit.effort
            } else {
                f64::INFINITY
            };
            let is_frozen = frozen.contains(&urdf.name);
            joints.push(ActuatedJoint {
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
                frozen: is_frozen,
            });
            if is_frozen {
                let joint = &mut prepared.joints[j];
                let origin = origin_to_iso(&joint.origin) * joint_motion(urdf, q0[k]);
                joint.origin = iso_to_origin(&origin);
                joint.joint_type = urdf_rs::JointType::Fixed;
            }
        }
        for link in &mut prepared.links {
            Inertia::of(link).write(link);
        }
        let mut link_frames: HashMap<String, (String, Isometry3<f64>)> = robot
            .links
            .iter()
            .map(|l| (l.name.clone(), (l.name.clone(), Isometry3::identity())))
            .collect();
        if merge {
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
                    .ok_or_else(|| {
                        SimError::Robot(format!("missing link {}", joint.parent.link))
                    })?;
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
        }
        Ok(Self {
            robot: prepared,
            joints,
            link_frames,
            root,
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
