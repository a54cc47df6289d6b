//! The motion every body has from the joint rates alone, the base at rest: what the
//! kinematic simulation adds to the rigid motion of the whole robot at a contact
//! (method.md section 9.4).

use nalgebra::Vector3;

use super::data::Data;
use super::model::{JointKind, Model};

/// The velocity field of one body: its angular velocity `w` and the velocity `v_0` of the
/// body-fixed point at the world origin, world axes; a point `p` of the body moves at
/// `v_0 + w x p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// Angular velocity, rad/s.
    pub angular: Vector3<f64>,
    /// Velocity of the body-fixed point at the world origin, m/s.
    pub linear_at_origin: Vector3<f64>,
}

impl BodyMotion {
    /// The velocity of the body's point `p` (world): `v_0 + w x p`.
    pub fn velocity_at(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.linear_at_origin + self.angular.cross(p)
    }
}

/// Writes into `out` (resized to one entry per body: 0 the root, `i + 1` the body of joint
/// `i`) the motion of every body under the joint rates `qdot` (one per actuated joint) with
/// the base at rest, by the forward recursion over the tree from `w = v_0 = 0` at the root:
/// `w_i = w_p + a_i qdot_i`, `v_0,i = v_0,p + o_i x a_i qdot_i` for a revolute joint and
/// `v_0,i = v_0,p + a_i qdot_i` for a prismatic one, with `a_i` the joint axis and `o_i` a
/// point of it (world) from the last [`forward_kinematics`](super::forward_kinematics).
pub fn joint_motion(model: &Model, data: &Data, qdot: &[f64], out: &mut Vec<BodyMotion>) {
    let rest = BodyMotion {
        angular: Vector3::zeros(),
        linear_at_origin: Vector3::zeros(),
    };
    out.clear();
    out.resize(model.n_joints() + 1, rest);
    for (i, joint) in model.joints().iter().enumerate() {
        let parent = out[joint.parent_body];
        let rate = data.axis[i] * qdot[i];
        out[i + 1] = match joint.kind {
            JointKind::Revolute | JointKind::Continuous => BodyMotion {
                angular: parent.angular + rate,
                linear_at_origin: parent.linear_at_origin + data.origin[i].cross(&rate),
            },
            JointKind::Prismatic => BodyMotion {
                angular: parent.angular,
                linear_at_origin: parent.linear_at_origin + rate,
            },
        };
    }
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use nalgebra::DVector;

    use super::*;
    use crate::kinematics::{BaseKind, Configuration, forward_kinematics, link_pose};

    /// Every link's origin velocity and angular velocity equal central differences of the
    /// forward kinematics at `q -/+ e qdot`, the base held.
    #[test]
    fn joint_motion_is_the_derivative_of_the_link_poses() {
        let urdf = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots/centauro/centauro.urdf");
        let model = Model::from_urdf_file(&urdf, BaseKind::Floating).unwrap();
        let n = model.n_joints();
        let q = DVector::from_fn(n, |k, _| 0.2 * ((k as f64) * 0.9).cos());
        let qdot: Vec<f64> = (0..n)
            .map(|k| 0.3 * ((k as f64) * 1.7).sin() + 0.1)
            .collect();
        let mut data = Data::new(&model);
        let at = |data: &mut Data, joints: DVector<f64>| {
            let c = Configuration {
                joints,
                ..Configuration::neutral(&model)
            };
            forward_kinematics(&model, data, &c).unwrap();
        };
        at(&mut data, q.clone());
        let mut motion = Vec::new();
        joint_motion(&model, &data, &qdot, &mut motion);
        let e = 1e-6;
        let step = DVector::from_column_slice(&qdot) * e;
        let (mut minus, mut plus) = (Data::new(&model), Data::new(&model));
        at(&mut minus, &q - &step);
        at(&mut plus, &q + &step);
        let mut turning = 0;
        for id in model.link_ids() {
            let m = motion[model.link(id).body];
            let (a, b, c) = (
                link_pose(&minus, id),
                link_pose(&plus, id),
                link_pose(&data, id),
            );
            let linear = (b.translation.vector - a.translation.vector) / (2.0 * e);
            let angular = (b.rotation * a.rotation.inverse()).scaled_axis() / (2.0 * e);
            let v = m.velocity_at(&c.translation.vector);
            assert!(
                (linear - v).norm() < 1e-6 * (1.0 + v.norm()),
                "{linear} vs {v}"
            );
            assert!((angular - m.angular).norm() < 1e-6 * (1.0 + m.angular.norm()));
            if m.angular.norm() > 0.1 {
                turning += 1;
            }
        }
        assert!(turning > 20, "only {turning} links turn");
    }
}
