//! The centroidal momentum matrix (Orin and Goswami 2008): the linear momentum of the whole
//! robot and its angular momentum about the centre of mass, as a linear map of the
//! generalized velocity.

use nalgebra::{DVector, Matrix3, Matrix6, Matrix6xX, Vector3, Vector6};

use super::data::Data;
use super::model::{JointKind, Model};

/// `m (|r|^2 1 - r r^T)`: the rotational inertia of a point mass `m` at `r` about the origin.
fn point_inertia(m: f64, r: &Vector3<f64>) -> Matrix3<f64> {
    m * (Matrix3::identity() * r.norm_squared() - r * r.transpose())
}

/// Writes into `out` (6 x `model.nv()`, resized only if its shape is wrong) the centroidal
/// momentum matrix `A_G` of the configuration of the last
/// [`forward_kinematics`](super::forward_kinematics): `h_G = [p; k_G] = A_G nu`, with
/// `p = sum_b m_b v_b` the linear momentum and `k_G = sum_b (I_b w_b + m_b (c_b - c) x v_b)`
/// the angular momentum about the centre of mass `c` (world axes; `v_b`, `w_b` the velocity
/// of body b's centre of mass and its angular velocity).
///
/// A joint i moving its subtree S (mass `M_S`, centre `c_S`, inertia `I_S^(o)` about the
/// joint origin `o_i`) contributes, for a revolute axis `w_i`, the column
/// `[M_S w_i x (c_S - o_i); I_S^(o) w_i + (o_i - c) x M_S w_i x (c_S - o_i)]`, and for a
/// prismatic axis `[M_S w_i; M_S (c_S - c) x w_i]`. Floating base: the translation columns
/// are `[M 1; 0]`, the rotation columns (about world x, y, z through the base origin) those
/// of a revolute joint at the base origin moving the whole tree, which reduce to
/// `[M e_a x (c - p_base); I_G e_a]`. Subtree inertias are accumulated about the world
/// origin in one backward pass (`data` holds them), so the cost is linear in the joints.
pub fn centroidal_momentum_matrix(model: &Model, data: &mut Data, out: &mut Matrix6xX<f64>) {
    if out.ncols() != model.nv() {
        *out = Matrix6xX::zeros(model.nv());
    } else {
        out.fill(0.0);
    }
    let n = model.n_joints();
    for b in 0..=n {
        let pose = &data.body_pose[b];
        let r = pose.rotation.to_rotation_matrix();
        let mass = model.body_mass[b];
        let own = r * model.body_inertia[b] * r.transpose();
        data.subtree_inertia[b] = if mass > 0.0 {
            let c = pose.rotation * (model.body_moment[b] / mass) + pose.translation.vector;
            own + point_inertia(mass, &c)
        } else {
            own
        };
    }
    for (i, joint) in model.joints().iter().enumerate().rev() {
        let child = data.subtree_inertia[i + 1];
        data.subtree_inertia[joint.parent_body] += child;
    }
    let c = data.com;
    // Inertia of subtree `b` about the point `o`, from its inertia about the world origin:
    // shift to its own centre, then to `o`.
    let about = |b: usize, o: &Vector3<f64>| -> Matrix3<f64> {
        let m = model.subtree_mass[b];
        if m <= 0.0 {
            return data.subtree_inertia[b];
        }
        let cs = data.subtree_moment[b] / m;
        data.subtree_inertia[b] - point_inertia(m, &cs) + point_inertia(m, &(cs - o))
    };
    let nb = model.base_dofs();
    if nb == 6 {
        let total = model.total_mass();
        let inertia_g = about(0, &c);
        for a in 0..3 {
            let e = Vector3::ith(a, 1.0);
            out[(a, a)] = total;
            let linear = (e * total).cross(&(c - data.base_origin));
            out.fixed_view_mut::<3, 1>(0, 3 + a).copy_from(&linear);
            out.fixed_view_mut::<3, 1>(3, 3 + a)
                .copy_from(&(inertia_g * e));
        }
    }
    for (i, joint) in model.joints().iter().enumerate() {
        let m = model.subtree_mass[i + 1];
        if m <= 0.0 {
            continue;
        }
        let w = data.axis[i];
        let o = data.origin[i];
        let cs = data.subtree_moment[i + 1] / m;
        let (linear, angular) = match joint.kind {
            JointKind::Revolute | JointKind::Continuous => {
                let linear = (w * m).cross(&(cs - o));
                (linear, about(i + 1, &o) * w + (o - c).cross(&linear))
            }
            JointKind::Prismatic => (w * m, (cs - c).cross(&w) * m),
        };
        out.fixed_view_mut::<3, 1>(0, nb + i).copy_from(&linear);
        out.fixed_view_mut::<3, 1>(3, nb + i).copy_from(&angular);
    }
}

/// The floating-base velocity `nu_b = A_b^-1 (h - A_j qdot)` (base origin linear velocity,
/// angular velocity, world axes) under which the robot with joint rates `qdot` carries the
/// centroidal momentum `h`, where `A_G = [A_b A_j]` from [`centroidal_momentum_matrix`]
/// (its first 6 columns are the base's). This is the reaction of a free-floating base to
/// prescribed joint motion: with no external impulse, a jump of the joint rates leaves `h`
/// unchanged, so the base velocity jumps by `-A_b^-1 A_j dqdot` (the impulse form of
/// `M_bb a_b + M_bj qddot_j = 0`). `None` for a fixed-base model, a `qdot` of the wrong
/// length, or a massless robot (`A_b` singular).
pub fn base_velocity_for_momentum(
    a_g: &Matrix6xX<f64>,
    h: &Vector6<f64>,
    qdot: &DVector<f64>,
) -> Option<Vector6<f64>> {
    if a_g.ncols() != qdot.len() + 6 {
        return None;
    }
    let a_b: Matrix6<f64> = a_g.fixed_columns::<6>(0).into_owned();
    let rhs = h - a_g.columns(6, qdot.len()) * qdot;
    a_b.lu().solve(&rhs)
}
