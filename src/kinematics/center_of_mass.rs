//! Whole-body centre of mass and its Jacobian.

use nalgebra::{Matrix3xX, Vector3};

use super::data::Data;
use super::model::{JointKind, Model};

/// Whole-body centre of mass `c = sum_l m_l c_l / M` in world coordinates (as of the last
/// [`forward_kinematics`](super::forward_kinematics)).
pub fn center_of_mass(data: &Data) -> Vector3<f64> {
    data.com
}

/// Writes into `out` (3 x `model.nv()`, resized only if its shape is wrong) the Jacobian of
/// the centre of mass, `c_dot = J_c nu`. Column of a revolute joint i:
/// `(M_i / M) w_i x (c_i - o_i)`, with `M_i` and `c_i` the mass and centre of mass of the
/// subtree that joint i moves; of a prismatic joint `(M_i / M) w_i`. Floating base: `I` for
/// the base translation, `e_b x (c - p_base)` for the base rotation.
pub fn com_jacobian(model: &Model, data: &Data, out: &mut Matrix3xX<f64>) {
    if out.ncols() != model.nv() {
        *out = Matrix3xX::zeros(model.nv());
    } else {
        out.fill(0.0);
    }
    let total = model.total_mass();
    if total <= 0.0 {
        return;
    }
    let nb = model.base_dofs();
    if nb == 6 {
        let r = data.com - data.base_origin;
        for a in 0..3 {
            out[(a, a)] = 1.0;
            let v = Vector3::ith(a, 1.0).cross(&r);
            out.fixed_view_mut::<3, 1>(0, 3 + a).copy_from(&v);
        }
    }
    for (i, joint) in model.joints().iter().enumerate() {
        let m = model.subtree_mass[i + 1];
        if m <= 0.0 {
            continue;
        }
        let w = data.axis[i];
        let v = match joint.kind {
            JointKind::Revolute | JointKind::Continuous => {
                let c = data.subtree_moment[i + 1] / m;
                w.cross(&(c - data.origin[i])) * (m / total)
            }
            JointKind::Prismatic => w * (m / total),
        };
        out.fixed_view_mut::<3, 1>(0, nb + i).copy_from(&v);
    }
}
