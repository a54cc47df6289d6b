//! The 7-DoF anthropomorphic arm: model, data workspace and forward kinematics
//! (method.md section 4).
//!
//! The chain, in the arm's base frame (origin at the shoulder joint, x forward, y left,
//! z up), with the arm hanging along the body, fingers down and palm towards the body at
//! q = 0:
//!
//! ```text
//! R_upper = Ry(q1) Rx(q2) Rz(q3)      shoulder: flexion, abduction, humeral rotation
//! elbow   = R_upper (0, 0, -L_u)
//! R_fore  = R_upper Ry(-q4)           elbow flexion (q4 = pi - alpha), forearm forward
//! wrist   = elbow + R_fore (0, 0, -L_f)
//! R_hand  = R_fore Rz(q5) Rx(q6) Ry(q7)   forearm rotation, then the two wrist axes
//! hand    = wrist + R_hand (0, 0, -d_h)   (the grasp centre)
//! ```
//!
//! Joint axes (world): `a1 = y`, `a2 = Ry(q1) x`, `a3 = Ry(q1) Rx(q2) z` through the
//! shoulder, `a4 = -R_upper y` through the elbow, `a5 = R_fore z`, `a6 = R_fore Rz(q5) x`,
//! `a7 = R_fore Rz(q5) Rx(q6) y` through the wrist. The shoulder decomposition is singular
//! only with the arm horizontal sideways (q2 = +-pi/2), the wrist's at q6 = +-pi/2.

use nalgebra::{Matrix3, Rotation3, SVector, Vector3};

use super::body::Body;
use crate::sides::Side;

/// Joint angles q1..q7 of one arm (rad).
pub type ArmJoints = SVector<f64, 7>;

/// The immutable arm model: side and segment lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmModel {
    /// Which arm.
    pub side: Side,
    /// Shoulder to elbow joint L_u (m).
    pub upper_arm: f64,
    /// Elbow to wrist joint L_f (m).
    pub forearm: f64,
    /// Wrist joint to the grasp centre d_h (m).
    pub grasp_offset: f64,
}

impl ArmModel {
    /// The arm of a body model (lengths from the stature ratios of [`Body`]).
    pub fn from_body(body: &Body, side: Side) -> Self {
        ArmModel {
            side,
            upper_arm: body.upper_arm,
            forearm: body.forearm,
            grasp_offset: body.grasp_offset(),
        }
    }
}

/// The workspace filled by [`forward_kinematics`]: every joint's axis and a point on it,
/// the joint centres, the grasp centre and the segment orientations, all in the arm's base
/// frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ArmData {
    /// Joint axes a1..a7 (unit).
    pub axes: [Vector3<f64>; 7],
    /// A point on each axis (shoulder, shoulder, shoulder, elbow, wrist, wrist, wrist).
    pub axis_points: [Vector3<f64>; 7],
    /// The elbow joint centre.
    pub elbow: Vector3<f64>,
    /// The wrist joint centre.
    pub wrist: Vector3<f64>,
    /// The grasp centre, the point whose velocity the manipulability describes.
    pub hand: Vector3<f64>,
    /// Orientation of the upper arm `R_upper`.
    pub upper_arm_rotation: Matrix3<f64>,
    /// Orientation of the forearm `R_fore`.
    pub forearm_rotation: Matrix3<f64>,
    /// Orientation of the hand `R_hand`.
    pub hand_rotation: Matrix3<f64>,
}

fn rot(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), angle).matrix()
}

/// Forward kinematics of the chain in the module documentation: fills `data` for joint
/// angles `q` (shoulder at the origin).
pub fn forward_kinematics(model: &ArmModel, data: &mut ArmData, q: &ArmJoints) {
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    let r1 = rot(y, q[0]);
    let r2 = r1 * rot(x, q[1]);
    let r3 = r2 * rot(z, q[2]);
    let r4 = r3 * rot(y, -q[3]);
    let r5 = r4 * rot(z, q[4]);
    let r6 = r5 * rot(x, q[5]);
    let r7 = r6 * rot(y, q[6]);
    let shoulder = Vector3::zeros();
    let elbow = r3 * Vector3::new(0.0, 0.0, -model.upper_arm);
    let wrist = elbow + r4 * Vector3::new(0.0, 0.0, -model.forearm);
    let hand = wrist + r7 * Vector3::new(0.0, 0.0, -model.grasp_offset);
    data.axes = [y, r1 * x, r2 * z, -(r3 * y), r4 * z, r5 * x, r6 * y];
    data.axis_points = [shoulder, shoulder, shoulder, elbow, wrist, wrist, wrist];
    data.elbow = elbow;
    data.wrist = wrist;
    data.hand = hand;
    data.upper_arm_rotation = r3;
    data.forearm_rotation = r4;
    data.hand_rotation = r7;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_configuration_hangs_along_the_body() {
        let model = ArmModel::from_body(&Body::from_stature(1.75), Side::Right);
        let mut data = ArmData::default();
        forward_kinematics(&model, &mut data, &ArmJoints::zeros());
        let down = model.upper_arm + model.forearm + model.grasp_offset;
        assert!((data.hand - Vector3::new(0.0, 0.0, -down)).norm() < 1e-15);
        assert_eq!(data.hand_rotation, Matrix3::identity());
    }

    #[test]
    fn elbow_flexion_brings_the_forearm_forward() {
        let model = ArmModel::from_body(&Body::from_stature(1.75), Side::Left);
        let mut data = ArmData::default();
        let mut q = ArmJoints::zeros();
        q[3] = std::f64::consts::FRAC_PI_2;
        forward_kinematics(&model, &mut data, &q);
        let expected_wrist = Vector3::new(model.forearm, 0.0, -model.upper_arm);
        assert!((data.wrist - expected_wrist).norm() < 1e-15);
        // Shoulder flexion (q1 < 0) lifts the straight arm forward.
        let mut q = ArmJoints::zeros();
        q[0] = -std::f64::consts::FRAC_PI_2;
        forward_kinematics(&model, &mut data, &q);
        assert!((data.elbow - Vector3::new(model.upper_arm, 0.0, 0.0)).norm() < 1e-15);
    }
}
