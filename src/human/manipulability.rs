//! Human manipulability ellipsoids (method.md section 3): single-arm velocity
//! manipulability in the shoulder frame, dual-arm (force) manipulability in the neck frame.
//!
//! Both frames have x forward, y left, z up; their orientation in the world is given as
//! a rotation `R_frame` (world <- frame). Ellipsoids do not depend on the frame's origin,
//! only on its axes: a matrix `M_w` in world axes is `R_frame^T M_w R_frame` in the frame.

use nalgebra::{Matrix3, Rotation3, SMatrix};

use super::arm::{ArmData, ArmModel, forward_kinematics};
use super::arm_triangle::{ArmError, ArmPoints, inverse_kinematics};
use super::demonstrations::EllipsoidKind;
use super::jacobian::{hand_jacobian, position_rows};
use crate::ellipsoid::{
    EllipsoidError, dual_arm_manipulability, force_manipulability, velocity_manipulability,
};
use crate::sides::{Side, Sides};

/// An ellipsoid that cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ManipulabilityError {
    /// The measured points define no arm.
    #[error("{side} arm: {source}")]
    Arm {
        /// Which arm.
        side: &'static str,
        /// Why.
        source: ArmError,
    },
    /// The velocity ellipsoid has no inverse, the force ellipsoid.
    #[error(transparent)]
    Ellipsoid(#[from] EllipsoidError),
}

/// The ellipsoid of `kind` from a velocity ellipsoid: itself, or its inverse.
fn of_kind(
    kind: EllipsoidKind,
    velocity: Matrix3<f64>,
) -> Result<Matrix3<f64>, ManipulabilityError> {
    match kind {
        EllipsoidKind::Velocity => Ok(velocity),
        EllipsoidKind::Force => Ok(force_manipulability(&velocity)?),
    }
}

/// The arm model and grasp-centre position Jacobian of measured points, with every
/// coordinate first expressed in the frame's axes (origin at the shoulder).
pub fn arm_position_jacobian(
    model: &ArmModel,
    frame: &Rotation3<f64>,
    points: &ArmPoints,
) -> Result<SMatrix<f64, 3, 7>, ManipulabilityError> {
    let to_frame = frame.inverse();
    let local = ArmPoints {
        shoulder: nalgebra::Vector3::zeros(),
        elbow: to_frame * (points.elbow - points.shoulder),
        wrist: to_frame * (points.wrist - points.shoulder),
        hand_rotation: to_frame * points.hand_rotation,
    };
    let q = inverse_kinematics(model.side, &local).map_err(|source| ManipulabilityError::Arm {
        side: model.side.as_str(),
        source,
    })?;
    let mut data = ArmData::default();
    forward_kinematics(model, &mut data, &q);
    Ok(position_rows(&hand_jacobian(&data)))
}

/// The arm model whose segment lengths are those of the measured points, with the grasp
/// centre `grasp_ratio * upper arm` beyond the wrist (so that FK(IK(points)) = points).
pub fn measured_arm(side: Side, points: &ArmPoints, grasp_ratio: f64) -> ArmModel {
    let upper_arm = (points.elbow - points.shoulder).norm();
    ArmModel {
        side,
        upper_arm,
        forearm: (points.wrist - points.elbow).norm(),
        grasp_offset: grasp_ratio * upper_arm,
    }
}

/// Single-arm ellipsoid of measured points in the (shoulder) frame: `M = J J^T`, or its
/// inverse for `EllipsoidKind::Force`.
pub fn single_arm_ellipsoid(
    kind: EllipsoidKind,
    model: &ArmModel,
    frame: &Rotation3<f64>,
    points: &ArmPoints,
) -> Result<Matrix3<f64>, ManipulabilityError> {
    let jp = arm_position_jacobian(model, frame, points)?;
    of_kind(kind, velocity_manipulability(&jp, 0..7))
}

/// Dual-arm ellipsoid of measured points in the (neck) frame: `M_d`
/// of two independent arms (`J_d = blkdiag(J_right, J_left)`, paper eq. 9, by
/// [`dual_arm_manipulability`] over the 14 columns of both arms), or `M_dF = M_d^-1` for
/// `EllipsoidKind::Force`.
pub fn dual_arm_ellipsoid(
    kind: EllipsoidKind,
    models: Sides<&ArmModel>,
    frame: &Rotation3<f64>,
    points: Sides<&ArmPoints>,
) -> Result<Matrix3<f64>, ManipulabilityError> {
    let mut right = SMatrix::<f64, 3, 14>::zeros();
    let mut left = SMatrix::<f64, 3, 14>::zeros();
    right
        .fixed_view_mut::<3, 7>(0, 0)
        .copy_from(&arm_position_jacobian(models.right, frame, points.right)?);
    left.fixed_view_mut::<3, 7>(0, 7)
        .copy_from(&arm_position_jacobian(models.left, frame, points.left)?);
    of_kind(kind, dual_arm_manipulability(&right, &left, 0..14))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::human::arm::ArmJoints;
    use nalgebra::Vector3;

    fn model(side: Side) -> ArmModel {
        ArmModel {
            side,
            upper_arm: 0.33,
            forearm: 0.26,
            grasp_offset: 0.09,
        }
    }

    fn points_of(model: &ArmModel, q: &ArmJoints, shoulder: Vector3<f64>) -> ArmPoints {
        let mut d = ArmData::default();
        forward_kinematics(model, &mut d, q);
        ArmPoints {
            shoulder,
            elbow: shoulder + d.elbow,
            wrist: shoulder + d.wrist,
            hand_rotation: Rotation3::from_matrix_unchecked(d.hand_rotation),
        }
    }

    #[test]
    fn ellipsoid_turns_with_the_frame_and_ignores_the_origin() {
        let m = model(Side::Right);
        let q = ArmJoints::from([-0.6, 0.2, 0.3, 1.2, 0.1, 0.2, -0.1]);
        let base = points_of(&m, &q, Vector3::new(0.3, -0.2, 1.4));
        let id = Rotation3::identity();
        let m0 = single_arm_ellipsoid(EllipsoidKind::Velocity, &m, &id, &base).unwrap();
        // The same arm joint angles: M = J J^T of the FK Jacobian.
        let mut d = ArmData::default();
        forward_kinematics(&m, &mut d, &q);
        let jp = position_rows(&hand_jacobian(&d));
        assert!((m0 - jp * jp.transpose()).amax() < 1e-12);
        // The whole body turned by 40 degrees about z, frame turned with it: same ellipsoid.
        let yaw = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.7);
        let turned = ArmPoints {
            shoulder: yaw * base.shoulder,
            elbow: yaw * base.elbow,
            wrist: yaw * base.wrist,
            hand_rotation: yaw * base.hand_rotation,
        };
        let m1 = single_arm_ellipsoid(EllipsoidKind::Velocity, &m, &yaw, &turned).unwrap();
        assert!((m1 - m0).amax() < 1e-12);
        let measured = measured_arm(Side::Right, &base, 0.09 / 0.33);
        assert!((measured.upper_arm - 0.33).abs() < 1e-12);
        assert!((measured.forearm - 0.26).abs() < 1e-12);
        assert!((measured.grasp_offset - 0.09).abs() < 1e-12);
    }

    #[test]
    fn dual_arm_force_ellipsoid_of_measured_arms() {
        let (mr, ml) = (model(Side::Right), model(Side::Left));
        let qr = ArmJoints::from([-0.4, 0.1, 0.2, 1.4, 0.0, 0.1, 0.0]);
        let ql = ArmJoints::from([-0.4, -0.1, -0.2, 1.4, 0.0, -0.1, 0.0]);
        let pr = points_of(&mr, &qr, Vector3::new(0.0, -0.22, 1.4));
        let pl = points_of(&ml, &ql, Vector3::new(0.0, 0.22, 1.4));
        let id = Rotation3::identity();
        let mf = dual_arm_ellipsoid(
            EllipsoidKind::Force,
            Sides::new(&mr, &ml),
            &id,
            Sides::new(&pr, &pl),
        )
        .unwrap();
        let vr = single_arm_ellipsoid(EllipsoidKind::Velocity, &mr, &id, &pr).unwrap();
        let vl = single_arm_ellipsoid(EllipsoidKind::Velocity, &ml, &id, &pl).unwrap();
        let md = 0.25 * (vr + vl);
        assert!((mf * md - Matrix3::identity()).amax() < 1e-9);
    }
}
