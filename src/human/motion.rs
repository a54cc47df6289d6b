//! From body motion to demonstration samples: the part shared by the synthetic
//! participant and motion-capture recordings.
//!
//! A recording is a sequence of [`BodyFrame`]s (joint centres and segment orientations in
//! the recording's frame, z up) and action labels (frame ranges). Each action is subsampled
//! to K equally spaced frames (`round(linspace(start, end, K))`, method.md section 4); at each
//! kept frame the arm joint angles follow from the arm triangle, then the Jacobian and the
//! ellipsoid in the shoulder (single arm) or neck (dual arm) frame. The frame's axes are
//! x forward, y left, z up: z is the recording's vertical and x the upper trunk's heading
//! (the horizontal projection of the trunk segment's x axis).

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::arm_triangle::ArmPoints;
use super::body::{HAND_RATIO, UPPER_ARM_RATIO};
use super::demonstrations::{Arms, EllipsoidKind, Sample, normalized_times};
use super::labels::Label;
use super::manipulability::{
    ManipulabilityError, dual_arm_ellipsoid, measured_arm, single_arm_ellipsoid,
};
use super::task::Action;
use crate::sides::{Side, Sides};

/// Distance from the wrist to the grasp centre as a fraction of the upper arm: the body
/// model's `(0.108 / 2) / 0.186` (see [`super::body`]).
pub const GRASP_RATIO: f64 = 0.5 * HAND_RATIO / UPPER_ARM_RATIO;

/// One frame of body motion, in the recording's frame (z up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyFrame {
    /// Orientation of the upper trunk (Xsens T8 segment; x forward, y left, z up when
    /// standing).
    pub trunk_rotation: Rotation3<f64>,
    /// Each arm's joint centres and hand orientation.
    pub arm_points: Sides<ArmPoints>,
}

/// Which arm(s) a demonstration uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmSelection {
    /// The right arm alone (shoulder frame).
    Right,
    /// The left arm alone (shoulder frame).
    Left,
    /// Both arms holding one object (neck frame).
    Both,
}

impl ArmSelection {
    /// Single or dual.
    pub fn arms(self) -> Arms {
        match self {
            ArmSelection::Both => Arms::Dual,
            _ => Arms::Single,
        }
    }
}

/// The heading frame of a trunk orientation: `Rz(yaw)`, yaw of the trunk's x axis
/// projected on the horizontal plane (`atan2(R_yx, R_xx)`).
pub fn heading_frame(trunk: &Rotation3<f64>) -> Rotation3<f64> {
    let m = trunk.matrix();
    let yaw = m[(1, 0)].atan2(m[(0, 0)]);
    Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)
}

/// The ellipsoid of one frame: single arm in its shoulder frame, or both arms in the neck
/// frame; segment lengths measured on the frame (so that FK(IK) reproduces it).
pub fn frame_ellipsoid(
    kind: EllipsoidKind,
    arms: ArmSelection,
    frame: &BodyFrame,
) -> Result<Matrix3<f64>, ManipulabilityError> {
    let axes = heading_frame(&frame.trunk_rotation);
    let models = Sides::from_fn(|side| measured_arm(side, &frame.arm_points[side], GRASP_RATIO));
    let single =
        |side: Side| single_arm_ellipsoid(kind, &models[side], &axes, &frame.arm_points[side]);
    match arms {
        ArmSelection::Right => single(Side::Right),
        ArmSelection::Left => single(Side::Left),
        ArmSelection::Both => {
            dual_arm_ellipsoid(kind, models.as_ref(), &axes, frame.arm_points.as_ref())
        }
    }
}

/// `k` equally spaced frames of `start..=end`: `round(start + j (end - start) / (k - 1))`
/// (the start frame alone when k = 1).
pub fn subsample(start: usize, end: usize, k: usize) -> Vec<usize> {
    if k == 1 {
        return vec![start];
    }
    let span = end.saturating_sub(start) as f64;
    (0..k)
        .map(|j| start + (span * j as f64 / (k - 1) as f64).round() as usize)
        .collect()
}

/// The frames needed for one trial: for every label in order, its `k` subsampled frames.
pub fn needed_frames(labels: &[Label], k: usize) -> Vec<(Action, usize)> {
    labels
        .iter()
        .flat_map(|l| {
            subsample(l.start_frame, l.end_frame, k)
                .into_iter()
                .map(move |f| (l.action, f))
        })
        .collect()
}

/// The samples of one trial from the ellipsoids at its needed frames (in the order of
/// [`needed_frames`]): `t = i / (N - 1)` over the trial's N samples.
pub fn trial_samples(
    trial: usize,
    frames: &[(Action, usize)],
    ellipsoids: Vec<Matrix3<f64>>,
) -> Vec<Sample> {
    let times = normalized_times(frames.len());
    frames
        .iter()
        .zip(ellipsoids)
        .zip(times)
        .map(|((&(action, _), m), t)| Sample {
            trial,
            action,
            t,
            m,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsampling_keeps_both_ends_and_equal_spacing() {
        assert_eq!(subsample(10, 20, 3), vec![10, 15, 20]);
        assert_eq!(subsample(0, 9, 4), vec![0, 3, 6, 9]);
        assert_eq!(subsample(5, 5, 3), vec![5, 5, 5]);
        assert_eq!(subsample(7, 30, 1), vec![7]);
        let labels = [
            Label {
                start_frame: 0,
                end_frame: 10,
                action: Action::Pi,
            },
            Label {
                start_frame: 11,
                end_frame: 21,
                action: Action::Ca,
            },
        ];
        assert_eq!(
            needed_frames(&labels, 2),
            vec![
                (Action::Pi, 0),
                (Action::Pi, 10),
                (Action::Ca, 11),
                (Action::Ca, 21)
            ]
        );
    }

    #[test]
    fn heading_ignores_pitch_and_roll() {
        let yaw = 0.4;
        let r = Rotation3::from_euler_angles(0.2, 0.7, yaw);
        let h = heading_frame(&r);
        assert!((h.angle() - yaw).abs() < 1e-12);
        assert!((GRASP_RATIO - 0.054 / 0.186).abs() < 1e-15);
    }
}
