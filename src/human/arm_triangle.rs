//! The arm-triangle parameterization {r, l, alpha, p, f} and the joint angles it maps to
//! one-to-one (method.md section 4): joint angles from the shoulder, elbow and wrist
//! positions and the hand orientation, as measured by motion capture.
//!
//! * `r` - unit upper-arm direction, shoulder to elbow: `r = R_upper (0, 0, -1)`;
//! * `l` - unit normal of the arm-triangle plane, `l = r x u / |r x u|` with `u` the
//!   forearm direction; it is the elbow axis: `l = -R_upper y`;
//! * `alpha` - the elbow angle of the triangle (between elbow->shoulder and elbow->wrist),
//!   `q4 = pi - alpha`;
//! * `p` - palm normal, `p = sign * R_hand y` (+1 right, -1 left arm);
//! * `f` - finger direction, `f = -R_hand z`.
//!
//! From {r, l}: `R_upper = [l x r, -l, -r]` (columns), decomposed as
//! `Ry(q1) Rx(q2) Rz(q3)`; from {p, f}: `R_hand = [sign f x p, sign p, -f]`, and
//! `R_fore^T R_hand = Rz(q5) Rx(q6) Ry(q7)`.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use super::arm::ArmJoints;
use crate::sides::Side;

/// The five arm-triangle parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmTriangle {
    /// Upper-arm direction (unit).
    pub r: Unit<Vector3<f64>>,
    /// Normal of the arm plane, the elbow axis (unit, orthogonal to r).
    pub l: Unit<Vector3<f64>>,
    /// Elbow angle of the triangle (rad), pi for a straight arm.
    pub alpha: f64,
    /// Palm normal (unit).
    pub p: Unit<Vector3<f64>>,
    /// Finger direction (unit, orthogonal to p).
    pub f: Unit<Vector3<f64>>,
}

/// Measured joint centres and hand orientation of one arm, in the arm's base frame axes
/// (any common origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmPoints {
    /// Shoulder joint centre.
    pub shoulder: Vector3<f64>,
    /// Elbow joint centre.
    pub elbow: Vector3<f64>,
    /// Wrist joint centre.
    pub wrist: Vector3<f64>,
    /// Hand orientation `R_hand` (hand segment axes: x forward, y left, z up when the
    /// arm hangs with the palm towards the body).
    pub hand_rotation: Rotation3<f64>,
}

/// Measured points that define no arm.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ArmError {
    /// Two joint centres coincide (or a coordinate is not finite).
    #[error("the {segment} has length {length:e} m: the joint centres do not define an arm")]
    DegenerateSegment {
        /// `"upper arm"` or `"forearm"`.
        segment: &'static str,
        /// Its measured length.
        length: f64,
    },
}

/// Below this |r x u| the arm counts as straight and the plane normal is chosen.
const STRAIGHT: f64 = 1e-9;

impl ArmTriangle {
    /// The parameters of measured points. A straight arm (no triangle) gets the plane
    /// normal `l` orthogonal to r closest to -y (the elbow axis of the hanging arm), so
    /// that the elbow axis stays the anatomical one.
    pub fn from_points(side: Side, points: &ArmPoints) -> Result<Self, ArmError> {
        let upper = points.elbow - points.shoulder;
        let fore = points.wrist - points.elbow;
        let (lu, lf) = (upper.norm(), fore.norm());
        for (segment, length) in [("upper arm", lu), ("forearm", lf)] {
            if !(length > 1e-6 && length.is_finite()) {
                return Err(ArmError::DegenerateSegment { segment, length });
            }
        }
        let r = upper / lu;
        let u = fore / lf;
        let n = r.cross(&u);
        let l = if n.norm() > STRAIGHT {
            n / n.norm()
        } else {
            // Straight arm: the elbow axis at q = 0 is -y; take the direction orthogonal
            // to r closest to it, else the one closest to x.
            let reference = -Vector3::y();
            let mut v = reference - r * r.dot(&reference);
            if v.norm() < 1e-6 {
                v = Vector3::x() - r * r.dot(&Vector3::x());
            }
            v.normalize()
        };
        let alpha = (-r.dot(&u)).clamp(-1.0, 1.0).acos();
        let rh = points.hand_rotation.matrix();
        let p = side.sign() * rh.column(1).into_owned();
        let f = -rh.column(2).into_owned();
        Ok(ArmTriangle {
            r: Unit::new_normalize(r),
            l: Unit::new_normalize(l),
            alpha,
            p: Unit::new_normalize(p),
            f: Unit::new_normalize(f),
        })
    }

    /// The upper-arm orientation `R_upper = [l x r, -l, -r]`.
    pub fn upper_arm_rotation(&self) -> Matrix3<f64> {
        let (r, l) = (self.r.into_inner(), self.l.into_inner());
        Matrix3::from_columns(&[l.cross(&r), -l, -r])
    }

    /// The hand orientation `R_hand = [sign f x p, sign p, -f]`.
    pub fn hand_rotation(&self, side: Side) -> Matrix3<f64> {
        let (p, f, s) = (self.p.into_inner(), self.f.into_inner(), side.sign());
        Matrix3::from_columns(&[s * f.cross(&p), s * p, -f])
    }

    /// The joint angles q1..q7 (the inverse of [`ArmTriangle::from_joints`]).
    pub fn joints(&self, side: Side) -> ArmJoints {
        let ru = self.upper_arm_rotation();
        // Ry(a) Rx(b) Rz(c): row 1 = [cb sc, cb cc, -sb], column 2 = [sa cb, -sb, ca cb].
        let q2 = (-ru[(1, 2)]).atan2(ru[(1, 0)].hypot(ru[(1, 1)]));
        let q3 = ru[(1, 0)].atan2(ru[(1, 1)]);
        let q1 = ru[(0, 2)].atan2(ru[(2, 2)]);
        let q4 = std::f64::consts::PI - self.alpha;
        let rf = ru * Rotation3::from_axis_angle(&Vector3::y_axis(), -q4).matrix();
        let rw = rf.transpose() * self.hand_rotation(side);
        // Rz(c) Rx(b) Ry(a): row 2 = [-cb sa, sb, cb ca], column 1 = [-sc cb, cc cb, sb].
        let q6 = rw[(2, 1)].atan2(rw[(2, 0)].hypot(rw[(2, 2)]));
        let q7 = (-rw[(2, 0)]).atan2(rw[(2, 2)]);
        let q5 = (-rw[(0, 1)]).atan2(rw[(1, 1)]);
        ArmJoints::from([q1, q2, q3, q4, q5, q6, q7])
    }

    /// The parameters of joint angles q (through the chain of [`super::arm`]).
    pub fn from_joints(side: Side, q: &ArmJoints) -> Self {
        let r_of =
            |axis: Unit<Vector3<f64>>, a: f64| *Rotation3::from_axis_angle(&axis, a).matrix();
        let ru = r_of(Vector3::y_axis(), q[0])
            * r_of(Vector3::x_axis(), q[1])
            * r_of(Vector3::z_axis(), q[2]);
        let rf = ru * r_of(Vector3::y_axis(), -q[3]);
        let rh = rf
            * r_of(Vector3::z_axis(), q[4])
            * r_of(Vector3::x_axis(), q[5])
            * r_of(Vector3::y_axis(), q[6]);
        ArmTriangle {
            r: Unit::new_normalize(-ru.column(2).into_owned()),
            l: Unit::new_normalize(-ru.column(1).into_owned()),
            alpha: std::f64::consts::PI - q[3],
            p: Unit::new_normalize(side.sign() * rh.column(1).into_owned()),
            f: Unit::new_normalize(-rh.column(2).into_owned()),
        }
    }
}

/// Joint angles from measured joint centres and hand orientation:
/// `ArmTriangle::from_points(..).joints(side)`.
pub fn inverse_kinematics(side: Side, points: &ArmPoints) -> Result<ArmJoints, ArmError> {
    Ok(ArmTriangle::from_points(side, points)?.joints(side))
}

#[cfg(test)]
mod tests {
    use super::super::arm::{ArmData, ArmModel, forward_kinematics};
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn model(side: Side) -> ArmModel {
        ArmModel {
            side,
            upper_arm: 0.31,
            forearm: 0.26,
            grasp_offset: 0.09,
        }
    }

    fn random_joints(rng: &mut ChaCha8Rng) -> ArmJoints {
        // Away from the two decomposition singularities (q2, q6 = +-pi/2) and with a bent
        // elbow (0 < q4 < pi).
        ArmJoints::from([
            rng.random_range(-2.5..1.0),
            rng.random_range(-1.3..1.3),
            rng.random_range(-1.5..1.5),
            rng.random_range(0.05..2.6),
            rng.random_range(-1.5..1.5),
            rng.random_range(-1.2..1.2),
            rng.random_range(-1.0..1.0),
        ])
    }

    #[test]
    fn fk_of_ik_reproduces_the_pose_and_the_joint_angles() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for side in [Side::Right, Side::Left] {
            let m = model(side);
            for _ in 0..500 {
                let q = random_joints(&mut rng);
                let mut d = ArmData::default();
                forward_kinematics(&m, &mut d, &q);
                let points = ArmPoints {
                    shoulder: Vector3::zeros(),
                    elbow: d.elbow,
                    wrist: d.wrist,
                    hand_rotation: Rotation3::from_matrix_unchecked(d.hand_rotation),
                };
                let qi = inverse_kinematics(side, &points).unwrap();
                assert!((qi - q).amax() < 1e-9, "{q} -> {qi}");
                let mut di = ArmData::default();
                forward_kinematics(&m, &mut di, &qi);
                assert!((di.elbow - d.elbow).norm() < 1e-12);
                assert!((di.wrist - d.wrist).norm() < 1e-12);
                assert!((di.hand - d.hand).norm() < 1e-12);
                assert!((di.hand_rotation - d.hand_rotation).amax() < 1e-12);
                let tri = ArmTriangle::from_joints(side, &q);
                let tri_points = ArmTriangle::from_points(side, &points).unwrap();
                assert!((tri.r.into_inner() - tri_points.r.into_inner()).norm() < 1e-12);
                assert!((tri.l.into_inner() - tri_points.l.into_inner()).norm() < 1e-9);
                assert!((tri.alpha - tri_points.alpha).abs() < 1e-9);
                assert!((tri.p.into_inner() - tri_points.p.into_inner()).norm() < 1e-12);
                assert!((tri.f.into_inner() - tri_points.f.into_inner()).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn triangle_of_a_measured_arm() {
        // Right arm, upper arm hanging, forearm forward, palm towards the body.
        let points = ArmPoints {
            shoulder: Vector3::new(0.1, -0.2, 1.4),
            elbow: Vector3::new(0.1, -0.2, 1.1),
            wrist: Vector3::new(0.35, -0.2, 1.1),
            hand_rotation: Rotation3::from_axis_angle(
                &Vector3::y_axis(),
                -std::f64::consts::FRAC_PI_2,
            ),
        };
        let tri = ArmTriangle::from_points(Side::Right, &points).unwrap();
        assert!((tri.r.into_inner() + Vector3::z()).norm() < 1e-12);
        assert!((tri.l.into_inner() + Vector3::y()).norm() < 1e-12);
        assert!((tri.alpha - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((tri.f.into_inner() - Vector3::x()).norm() < 1e-12);
        assert!((tri.p.into_inner() - Vector3::y()).norm() < 1e-12);
        let q = tri.joints(Side::Right);
        let expected = ArmJoints::from([0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0]);
        assert!((q - expected).amax() < 1e-12, "{q}");
    }

    #[test]
    fn straight_arm_and_degenerate_points() {
        let straight = ArmPoints {
            shoulder: Vector3::zeros(),
            elbow: Vector3::new(0.0, 0.0, -0.3),
            wrist: Vector3::new(0.0, 0.0, -0.55),
            hand_rotation: Rotation3::identity(),
        };
        let q = inverse_kinematics(Side::Left, &straight).unwrap();
        assert!(q.amax() < 1e-12, "{q}");
        let broken = ArmPoints {
            elbow: Vector3::zeros(),
            ..straight
        };
        assert_eq!(
            inverse_kinematics(Side::Left, &broken)
                .unwrap_err()
                .to_string(),
            "the upper arm has length 0e0 m: the joint centres do not define an arm"
        );
    }
}
