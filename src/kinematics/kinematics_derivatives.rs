//! The joint derivative of a point Jacobian (method.md section 3).

use nalgebra::{Matrix6xX, Vector3};

use super::model::{LinkId, Model};

/// Derivative of column `i` of the point Jacobian `jacobian` of a point on `link`, with
/// respect to coordinate `k` (both Jacobian column indices), as (linear, angular) parts.
///
/// With `J_i = [v_i; w_i]`: for k an ancestor of (or equal to) i,
/// `dJ_i/dq_k = [w_k x v_i; w_k x w_i]`; for k a descendant of i, `[w_i x v_k; 0]`; for k not
/// on the path to the point, zero. Base translation is an ancestor that changes no column;
/// base rotations are ancestors of every joint (`dJ_i/dtheta_b = e_b x J_i`), and for a
/// base-rotation column i the derivative follows the descendant rule (the world axis e_i is
/// fixed, the lever arm turns), with base rotation perturbations `R <- exp(e_b dtheta) R`.
pub(crate) fn column_derivative(
    model: &Model,
    body: usize,
    jacobian: &Matrix6xX<f64>,
    i: usize,
    k: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let nb = model.base_dofs();
    let zero = (Vector3::zeros(), Vector3::zeros());
    if nb == 6 && (i < 3 || k < 3) {
        return zero;
    }
    let k_base = k < nb;
    if !k_base && !model.joint_supports_body(k - nb, body) {
        return zero;
    }
    let i_base = i < nb;
    let vi: Vector3<f64> = jacobian.fixed_view::<3, 1>(0, i).into();
    let wi: Vector3<f64> = jacobian.fixed_view::<3, 1>(3, i).into();
    let k_ancestor = if k_base { !i_base } else { !i_base && k <= i };
    if k_ancestor {
        let wk: Vector3<f64> = jacobian.fixed_view::<3, 1>(3, k).into();
        (wk.cross(&vi), wk.cross(&wi))
    } else {
        let vk: Vector3<f64> = jacobian.fixed_view::<3, 1>(0, k).into();
        (wi.cross(&vk), Vector3::zeros())
    }
}

/// Writes into `out` (6 x `model.nv()`, resized only if its shape is wrong) the derivative
/// `dJ/dq_k` of the point Jacobian `jacobian` of a point on `link` (computed by
/// [`point_jacobian`](super::point_jacobian) at the current configuration) with respect to
/// coordinate `k` (a Jacobian column index), column by column with the rules of
/// `column_derivative`: `[w_k x v_i; w_k x w_i]` for k an ancestor of i, `[w_i x v_k; 0]`
/// for k a descendant, zero off the path.
pub fn jacobian_derivative(
    model: &Model,
    link: LinkId,
    jacobian: &Matrix6xX<f64>,
    k: usize,
    out: &mut Matrix6xX<f64>,
) {
    if out.ncols() != model.nv() {
        *out = Matrix6xX::zeros(model.nv());
    }
    let body = model.link(link).body;
    for i in 0..model.nv() {
        let (v, w) = column_derivative(model, body, jacobian, i, k);
        out.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
        out.fixed_view_mut::<3, 1>(3, i).copy_from(&w);
    }
}
