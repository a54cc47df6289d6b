//! Body model scaled by stature: segment lengths and joint heights as fractions of the
//! stature H.
//!
//! Ratios from Drillis & Contini (1966), "Body segment parameters", Technical report
//! 1166-03, New York University, as tabulated in D. A. Winter, *Biomechanics and Motor
//! Control of Human Movement*, 4th ed., Wiley 2009, fig. 4.1:
//!
//! | quantity                                   | ratio of H |
//! |--------------------------------------------|-----------:|
//! | upper arm (shoulder to elbow joint)        | 0.186      |
//! | forearm (elbow to wrist joint)             | 0.146      |
//! | hand (wrist to finger tip)                 | 0.108      |
//! | shoulder width (biacromial)                | 0.259      |
//! | shoulder height                            | 0.818      |
//! | hip (greater trochanter) height            | 0.530      |
//!
//! The point whose velocity defines the hand's manipulability is the centre of the
//! grasp, taken half way along the hand (0.054 H from the wrist joint).

/// Segment lengths and joint heights of a participant of stature `stature` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Stature H (m).
    pub stature: f64,
    /// Upper arm, shoulder to elbow joint: 0.186 H.
    pub upper_arm: f64,
    /// Forearm, elbow to wrist joint: 0.146 H.
    pub forearm: f64,
    /// Hand, wrist joint to finger tip: 0.108 H.
    pub hand: f64,
    /// Distance between the two shoulder joints: 0.259 H.
    pub shoulder_width: f64,
    /// Height of the shoulder joints when standing: 0.818 H.
    pub shoulder_height: f64,
    /// Height of the hip joints when standing: 0.530 H.
    pub hip_height: f64,
}

/// Ratio of the upper arm to the stature (Drillis & Contini).
pub const UPPER_ARM_RATIO: f64 = 0.186;
/// Ratio of the forearm to the stature.
pub const FOREARM_RATIO: f64 = 0.146;
/// Ratio of the hand to the stature.
pub const HAND_RATIO: f64 = 0.108;
/// Ratio of the shoulder width to the stature.
pub const SHOULDER_WIDTH_RATIO: f64 = 0.259;
/// Ratio of the shoulder height to the stature.
pub const SHOULDER_HEIGHT_RATIO: f64 = 0.818;
/// Ratio of the hip height to the stature.
pub const HIP_HEIGHT_RATIO: f64 = 0.530;

impl Body {
    /// The body of a participant of stature `stature` (m), every length `ratio * stature`.
    pub fn from_stature(stature: f64) -> Self {
        Body {
            stature,
            upper_arm: UPPER_ARM_RATIO * stature,
            forearm: FOREARM_RATIO * stature,
            hand: HAND_RATIO * stature,
            shoulder_width: SHOULDER_WIDTH_RATIO * stature,
            shoulder_height: SHOULDER_HEIGHT_RATIO * stature,
            hip_height: HIP_HEIGHT_RATIO * stature,
        }
    }

    /// Distance from the wrist joint to the grasp centre: half the hand, 0.054 H.
    pub fn grasp_offset(&self) -> f64 {
        0.5 * self.hand
    }

    /// Trunk length, hip joint to shoulder joint height: (0.818 - 0.530) H.
    pub fn trunk(&self) -> f64 {
        self.shoulder_height - self.hip_height
    }

    /// Greatest distance from the shoulder to the wrist joint (arm straight).
    pub fn reach(&self) -> f64 {
        self.upper_arm + self.forearm
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_scale_with_stature() {
        let b = Body::from_stature(1.75);
        assert!((b.upper_arm - 0.3255).abs() < 1e-12);
        assert!((b.forearm - 0.2555).abs() < 1e-12);
        assert!((b.grasp_offset() - 0.0945).abs() < 1e-12);
        assert!((b.shoulder_height - 1.4315).abs() < 1e-12);
        assert!((b.trunk() - 0.504).abs() < 1e-12);
        let c = Body::from_stature(1.5);
        assert!((c.reach() / b.reach() - 1.5 / 1.75).abs() < 1e-12);
    }
}
