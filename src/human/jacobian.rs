//! The geometric Jacobian of the arm's grasp centre (method.md section 1 layout: linear
//! velocity rows first, then angular velocity, in the arm's base frame axes).
//!
//! Column i of the 6 x 7 Jacobian, for the unit axis `a_i` through the point `o_i`:
//! `J_i = [a_i x (h - o_i) ; a_i]`, h the grasp centre.

use nalgebra::{Matrix6x1, SMatrix};

use super::arm::ArmData;

/// The 6 x 7 Jacobian of one arm.
pub type ArmJacobian = SMatrix<f64, 6, 7>;

/// The Jacobian of the grasp centre from a workspace filled by
/// [`super::arm::forward_kinematics`].
pub fn hand_jacobian(data: &ArmData) -> ArmJacobian {
    let mut j = ArmJacobian::zeros();
    for i in 0..7 {
        let a = data.axes[i];
        let v = a.cross(&(data.hand - data.axis_points[i]));
        j.set_column(i, &Matrix6x1::new(v.x, v.y, v.z, a.x, a.y, a.z));
    }
    j
}

/// The position rows (3 x 7) of a Jacobian.
pub fn position_rows(j: &ArmJacobian) -> SMatrix<f64, 3, 7> {
    j.fixed_rows::<3>(0).into_owned()
}

#[cfg(test)]
mod tests {
    use super::super::arm::{ArmJoints, ArmModel, forward_kinematics};
    use super::*;
    use crate::sides::Side;
    use nalgebra::Vector3;

    #[test]
    fn jacobian_matches_central_differences() {
        let model = ArmModel {
            side: Side::Right,
            upper_arm: 0.32,
            forearm: 0.25,
            grasp_offset: 0.1,
        };
        let q = ArmJoints::from([-0.7, 0.3, -0.4, 1.1, 0.5, -0.3, 0.2]);
        let mut data = ArmData::default();
        forward_kinematics(&model, &mut data, &q);
        let j = hand_jacobian(&data);
        let h = 1e-6;
        for k in 0..7 {
            let mut dp = ArmData::default();
            let mut dm = ArmData::default();
            let mut qp = q;
            let mut qm = q;
            qp[k] += h;
            qm[k] -= h;
            forward_kinematics(&model, &mut dp, &qp);
            forward_kinematics(&model, &mut dm, &qm);
            let v = (dp.hand - dm.hand) / (2.0 * h);
            // Angular velocity from the rotation difference R+ R-^T = exp([w] 2h): its
            // skew part is sin(2h|w|) [w/|w|] ~ 2h [w].
            let rel = dp.hand_rotation * dm.hand_rotation.transpose();
            let skew = (rel - rel.transpose()) / 2.0;
            let w = Vector3::new(skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]) / (2.0 * h);
            for r in 0..3 {
                assert!((j[(r, k)] - v[r]).abs() < 1e-8, "linear {r},{k}");
                assert!((j[(r + 3, k)] - w[r]).abs() < 1e-8, "angular {r},{k}");
            }
        }
        assert_eq!(position_rows(&j), j.fixed_rows::<3>(0));
    }
}
