//! Point Jacobians (method.md section 1).

use nalgebra::{Matrix6xX, Vector3};

use super::data::Data;
use super::forward_kinematics::point_position;
use super::model::{JointKind, LinkId, Model};

/// Writes into `out` (6 x `model.nv()`, resized only if its shape is wrong) the Jacobian of
/// the point `point` (in the frame of `link`): rows 0..3 the linear velocity of the point,
/// rows 3..6 the angular velocity of the link, world axes.
///
/// Column of a revolute joint i on the path from the root: `[w_i x (p - o_i); w_i]`; of a
/// prismatic joint: `[w_i; 0]`; joints elsewhere in the tree: zero. Floating base: columns
/// 0..3 `[I; 0]` (base linear velocity), columns 3..6 `[e_b x (p - p_base); e_b]` (rotation
/// about world x, y, z through the base origin).
pub fn point_jacobian(
    model: &Model,
    data: &Data,
    link: LinkId,
    point: &Vector3<f64>,
    out: &mut Matrix6xX<f64>,
) {
    let p = point_position(data, link, point);
    write_jacobian(model, data, model.link(link).body, &p, out);
}

/// Like [`point_jacobian`], for a point given in world coordinates and attached to `link`.
pub fn world_point_jacobian(
    model: &Model,
    data: &Data,
    link: LinkId,
    point: &Vector3<f64>,
    out: &mut Matrix6xX<f64>,
) {
    write_jacobian(model, data, model.link(link).body, point, out);
}

fn write_jacobian(
    model: &Model,
    data: &Data,
    body: usize,
    p: &Vector3<f64>,
    out: &mut Matrix6xX<f64>,
) {
    if out.ncols() != model.nv() {
        *out = Matrix6xX::zeros(model.nv());
    } else {
        out.fill(0.0);
    }
    let nb = model.base_dofs();
    if nb == 6 {
        let r = p - data.base_origin;
        for a in 0..3 {
            out[(a, a)] = 1.0;
            let e = Vector3::ith(a, 1.0);
            let v = e.cross(&r);
            out.fixed_view_mut::<3, 1>(0, 3 + a).copy_from(&v);
            out[(3 + a, 3 + a)] = 1.0;
        }
    }
    let mut b = body;
    while b != 0 {
        let i = b - 1;
        let joint = &model.joints()[i];
        let w = data.axis[i];
        let c = nb + i;
        match joint.kind {
            JointKind::Revolute | JointKind::Continuous => {
                let v = w.cross(&(p - data.origin[i]));
                out.fixed_view_mut::<3, 1>(0, c).copy_from(&v);
                out.fixed_view_mut::<3, 1>(3, c).copy_from(&w);
            }
            JointKind::Prismatic => {
                out.fixed_view_mut::<3, 1>(0, c).copy_from(&w);
            }
        }
        b = joint.parent_body;
    }
}
