//! The reusable workspace of the kinematic algorithms (Pinocchio's `Data`).

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::model::Model;

/// Results of the last [`forward_kinematics`](super::forward_kinematics) call, read by the
/// other algorithms. Allocated once per model by [`Data::new`]; no algorithm allocates
/// afterwards.
#[derive(Debug, Clone)]
pub struct Data {
    /// World pose of every body frame (0 the root body, `i + 1` the child frame of joint `i`).
    pub(crate) body_pose: Vec<Isometry3<f64>>,
    /// World pose of every URDF link, in the model's link order.
    pub(crate) link_pose: Vec<Isometry3<f64>>,
    /// World direction of every actuated joint's axis.
    pub(crate) axis: Vec<Vector3<f64>>,
    /// World position of every actuated joint's frame origin (a point of its axis).
    pub(crate) origin: Vec<Vector3<f64>>,
    /// Sum of m c (world) over every body and its descendants.
    pub(crate) subtree_moment: Vec<Vector3<f64>>,
    /// World position of the root link's origin (the base origin).
    pub(crate) base_origin: Vector3<f64>,
    /// Whole-body centre of mass (world).
    pub(crate) com: Vector3<f64>,
    /// Workspace of [`centroidal_momentum_matrix`](super::centroidal_momentum_matrix): the
    /// rotational inertia of every body and its descendants about the world origin.
    pub(crate) subtree_inertia: Vec<Matrix3<f64>>,
}

impl Data {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> Data {
        let n = model.n_joints();
        Data {
            body_pose: vec![Isometry3::identity(); n + 1],
            link_pose: vec![Isometry3::identity(); model.links().len()],
            axis: vec![Vector3::zeros(); n],
            origin: vec![Vector3::zeros(); n],
            subtree_moment: vec![Vector3::zeros(); n + 1],
            base_origin: Vector3::zeros(),
            com: Vector3::zeros(),
            subtree_inertia: vec![Matrix3::zeros(); n + 1],
        }
    }
}
