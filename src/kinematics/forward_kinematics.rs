//! Forward kinematics: one pass over the tree computes every body and link pose, the world
//! joint axes and origins, and the subtree mass moments used by the centre of mass and its
//! Jacobian. Every other algorithm reads the results from [`Data`].

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::configuration::Configuration;
use super::data::Data;
use super::error::KinematicsError;
use super::model::{JointKind, LinkId, Model};

/// Computes, for configuration `q`, the world pose of every body and link
/// (`T_child = T_parent * T_origin * T_motion(q_i)`), the world axis `w_i = R_i a_i` and
/// origin `o_i` of every joint, and the whole-body centre of mass
/// `c = sum_b m_b c_b / sum_b m_b`. Checks `q` first (length, finite numbers).
pub fn forward_kinematics(
    model: &Model,
    data: &mut Data,
    q: &Configuration,
) -> Result<(), KinematicsError> {
    q.check(model)?;
    data.body_pose[0] =
        Isometry3::from_parts(Translation3::from(q.base_position), q.base_orientation);
    data.base_origin = q.base_position;
    for (i, joint) in model.joints().iter().enumerate() {
        let frame = data.body_pose[joint.parent_body] * joint.placement;
        let value = q.joints[i];
        let motion = match joint.kind {
            JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&joint.axis, value),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(joint.axis.into_inner() * value),
                UnitQuaternion::identity(),
            ),
        };
        data.axis[i] = frame.rotation * joint.axis.into_inner();
        data.origin[i] = frame.translation.vector;
        data.body_pose[i + 1] = frame * motion;
    }
    for (l, link) in model.links().iter().enumerate() {
        data.link_pose[l] = data.body_pose[link.body] * link.offset;
    }
    for b in 0..=model.n_joints() {
        let pose = &data.body_pose[b];
        data.subtree_moment[b] =
            pose.rotation * model.body_moment[b] + model.body_mass[b] * pose.translation.vector;
    }
    for (i, joint) in model.joints().iter().enumerate().rev() {
        let child = data.subtree_moment[i + 1];
        data.subtree_moment[joint.parent_body] += child;
    }
    data.com = if model.total_mass() > 0.0 {
        data.subtree_moment[0] / model.total_mass()
    } else {
        data.base_origin
    };
    Ok(())
}

/// World pose of a link (as of the last [`forward_kinematics`]).
pub fn link_pose(data: &Data, link: LinkId) -> &Isometry3<f64> {
    &data.link_pose[link.0]
}

/// World position of a point given in a link's frame.
pub fn point_position(data: &Data, link: LinkId, point: &Vector3<f64>) -> Vector3<f64> {
    (data.link_pose[link.0] * Point3::from(*point)).coords
}
