//! Wheels that do not steer by accident (method.md 6.18): a locked wheel on the ground turns
//! about the vertical only by scrubbing, so the command sets each foot's steering joint (a
//! joint that turns the wheel about an axis through its centre, `ankle_yaw` on Centauro)
//! so that the foot's heading rate is `-K theta_f`, with `theta_f` its turn since the start.

use nalgebra::{DVector, Matrix6xX};

use super::limits::VelocityBounds;

/// The steering joint of every foot, as a generalized column (`6 + j`), in foot order, and
/// the gain `K` (1/s) that turns a heading back; an empty hold steers nothing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WheelHeadingHold {
    columns: Vec<usize>,
    gain: f64,
}

impl WheelHeadingHold {
    /// The hold with `columns[f]` the generalized column of foot `f`'s steering joint and
    /// the gain `gain`, 1/s.
    pub fn new(columns: Vec<usize>, gain: f64) -> WheelHeadingHold {
        WheelHeadingHold { columns, gain }
    }

    /// Sets every steering joint's velocity so that its foot's heading rate `w_f = J_f,wz
    /// nu` (row 5 of the foot's point Jacobian, world vertical) is `-K theta_f`
    /// (`turns[f]`, rad): `nu_a <- nu_a - (w_f + K theta_f) / J_f,wz[a]`, clamped into the
    /// joint's velocity bounds (`bounds[a - offset]`, with `offset = nu.len() -
    /// bounds.len()`). Returns the largest `|w_f + K theta_f|` left, rad/s: zero unless a
    /// steering joint is at a bound.
    pub fn apply(
        &self,
        foot_jacobians: &[Matrix6xX<f64>],
        turns: &[f64],
        bounds: &[VelocityBounds],
        nu: &mut DVector<f64>,
    ) -> f64 {
        let offset = nu.len() - bounds.len();
        let mut left: f64 = 0.0;
        for ((jf, &a), &turn) in foot_jacobians.iter().zip(&self.columns).zip(turns) {
            let rate = jf.row(5).transpose().dot(nu) + self.gain * turn;
            let b = bounds[a - offset];
            let wanted = nu[a] - rate / jf[(5, a)];
            let set = wanted.clamp(b.lower, b.upper);
            left = left.max((jf[(5, a)] * (wanted - set)).abs());
            nu[a] = set;
        }
        left
    }
}

/// The turn about the world vertical of a rotation `r` relative to `start` (`r start^T`),
/// rad in `(-pi, pi]`: the yaw of the relative rotation, exact for a turn about the
/// vertical and first-order in any tilt.
pub fn heading_turn(
    r: &nalgebra::UnitQuaternion<f64>,
    start: &nalgebra::UnitQuaternion<f64>,
) -> f64 {
    let m = (r * start.inverse()).to_rotation_matrix();
    let m = m.matrix();
    (m[(1, 0)] - m[(0, 1)]).atan2(m[(0, 0)] + m[(1, 1)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    fn free(n: usize) -> Vec<VelocityBounds> {
        vec![
            VelocityBounds {
                lower: -10.0,
                upper: 10.0,
            };
            n
        ]
    }

    /// Two feet on a base with four joints: foot 0's heading turns with the base yaw
    /// (column 5), joint 0 (column 6, weight -1) and its steering joint 1 (column 7, -1);
    /// foot 1's with the base and joints 2, 3.
    fn feet() -> Vec<Matrix6xX<f64>> {
        let mut a = Matrix6xX::zeros(10);
        a[(5, 5)] = 1.0;
        a[(5, 6)] = -1.0;
        a[(5, 7)] = -1.0;
        a[(0, 6)] = 0.1;
        let mut b = Matrix6xX::zeros(10);
        b[(5, 5)] = 1.0;
        b[(5, 8)] = 1.0;
        b[(5, 9)] = 2.0;
        vec![a, b]
    }

    #[test]
    fn the_steering_joints_cancel_every_heading_rate() {
        let jf = feet();
        let hold = WheelHeadingHold::new(vec![7, 9], 2.0);
        let mut nu = DVector::from_vec(vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.2, 0.5, 0.1, -0.3, 0.4]);
        let left = hold.apply(&jf, &[0.0, 0.0], &free(4), &mut nu);
        assert_eq!(left, 0.0);
        for f in &jf {
            assert!(f.row(5).transpose().dot(&nu).abs() < 1e-15);
        }
        // Foot 0: 0.2 - 0.5 - nu_7 = 0; foot 1: 0.2 - 0.3 + 2 nu_9 = 0.
        assert!((nu[7] + 0.3).abs() < 1e-15);
        assert!((nu[9] - 0.05).abs() < 1e-15);
        // Only the steering columns change.
        assert_eq!(nu[6], 0.5);
        assert_eq!(nu[8], -0.3);
        // A wheel turned by 0.1 rad is turned back at K 0.1 = 0.2 rad/s.
        hold.apply(&jf, &[0.1, 0.0], &free(4), &mut nu);
        assert!((jf[0].row(5).transpose().dot(&nu) + 0.2).abs() < 1e-15);
        assert!(jf[1].row(5).transpose().dot(&nu).abs() < 1e-15);
    }

    #[test]
    fn a_steering_joint_at_its_bound_leaves_the_rest_of_the_rate() {
        let jf = feet();
        let hold = WheelHeadingHold::new(vec![7, 9], 2.0);
        let mut bounds = free(4);
        bounds[1] = VelocityBounds {
            lower: -0.1,
            upper: 0.1,
        };
        let mut nu = DVector::from_vec(vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.2, 0.5, 0.1, -0.3, 0.4]);
        let left = hold.apply(&jf, &[0.0, 0.0], &bounds, &mut nu);
        assert_eq!(nu[7], -0.1);
        assert!((left - 0.2).abs() < 1e-15);
        assert!((jf[0].row(5).transpose().dot(&nu) + 0.2).abs() < 1e-15);
    }

    #[test]
    fn an_empty_hold_changes_nothing() {
        let mut nu = DVector::from_element(10, 0.3);
        let before = nu.clone();
        assert_eq!(
            WheelHeadingHold::default().apply(&feet(), &[0.1, 0.1], &free(4), &mut nu),
            0.0
        );
        assert_eq!(nu, before);
    }

    #[test]
    fn the_heading_turn_is_the_yaw_relative_to_the_start() {
        let start = UnitQuaternion::from_euler_angles(0.0, 0.3, 1.0);
        let turned = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -0.25) * start;
        assert!((heading_turn(&turned, &start) + 0.25).abs() < 1e-12);
        let tilted = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.2) * start;
        assert!(heading_turn(&tilted, &start).abs() < 1e-12);
        assert_eq!(heading_turn(&start, &start), 0.0);
    }
}
