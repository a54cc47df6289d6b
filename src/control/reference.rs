//! Shaping of references: the minimum-jerk path from a start to a goal.

use nalgebra::Vector3;

/// Minimum-jerk interpolation from `start` to `goal` over `[0, duration]`:
/// `x(t) = start + (goal - start) s(tau)`, `s = 10 tau^3 - 15 tau^4 + 6 tau^5`,
/// `tau = t / duration` clamped to [0, 1]. Returns the position and the velocity.
pub fn minimum_jerk(
    start: &Vector3<f64>,
    goal: &Vector3<f64>,
    t: f64,
    duration: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    if duration <= 0.0 || t >= duration {
        return (*goal, Vector3::zeros());
    }
    let tau = (t / duration).max(0.0);
    let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    let ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration;
    let d = goal - start;
    (start + d * s, d * ds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_and_ends_at_rest_and_its_velocity_is_the_derivative() {
        let a = Vector3::new(0.1, -0.2, 0.9);
        let b = Vector3::new(0.7, -0.3, 1.15);
        let (p0, v0) = minimum_jerk(&a, &b, 0.0, 2.0);
        let (p1, v1) = minimum_jerk(&a, &b, 2.0, 2.0);
        assert!((p0 - a).norm() < 1e-15 && v0.norm() < 1e-15);
        assert!((p1 - b).norm() < 1e-15 && v1.norm() < 1e-15);
        let (pm, _) = minimum_jerk(&a, &b, 1.0, 2.0);
        assert!((pm - (a + b) / 2.0).norm() < 1e-12);
        for t in [0.3, 0.9, 1.6] {
            let h = 1e-6;
            let fd = (minimum_jerk(&a, &b, t + h, 2.0).0 - minimum_jerk(&a, &b, t - h, 2.0).0)
                / (2.0 * h);
            assert!((fd - minimum_jerk(&a, &b, t, 2.0).1).norm() < 1e-8);
        }
    }
}
