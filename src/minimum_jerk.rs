//! The minimum-jerk profile, shared by the robot's hand references ([`crate::control`]'s
//! position task, through the experiment) and the synthetic participant's motion
//! ([`crate::human::synthetic`]) (method.md sections 4.6 and 6.4).

use nalgebra::Vector3;

/// The minimum-jerk phase `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5` and its derivative
/// `ds/dtau = 30 tau^2 (1 - tau)^2` at `tau` in [0, 1] (`s(0) = 0`, `s(1) = 1`, zero
/// velocity and acceleration at both ends). `tau` outside [0, 1] is the caller's to clamp.
pub fn minimum_jerk_phase(tau: f64) -> (f64, f64) {
    let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    let ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
    (s, ds)
}

/// Minimum-jerk interpolation from `start` to `goal` over `[0, duration]`:
/// `x(t) = start + (goal - start) s(tau)`, `xdot(t) = (goal - start) (ds/dtau) / duration`,
/// with [`minimum_jerk_phase`] and `tau = t / duration` clamped to [0, 1]. Returns the
/// position and the velocity (the goal at rest from `t >= duration`, or when
/// `duration <= 0`).
pub fn minimum_jerk(
    start: &Vector3<f64>,
    goal: &Vector3<f64>,
    t: f64,
    duration: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    if duration <= 0.0 || t >= duration {
        return (*goal, Vector3::zeros());
    }
    let (s, ds) = minimum_jerk_phase((t / duration).max(0.0));
    let d = goal - start;
    (start + d * s, d * (ds / duration))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_meets_its_boundary_conditions_and_its_derivative_is_the_slope() {
        let (s0, v0) = minimum_jerk_phase(0.0);
        let (s1, v1) = minimum_jerk_phase(1.0);
        assert_eq!((s0, v0, s1, v1), (0.0, 0.0, 1.0, 0.0));
        assert_eq!(minimum_jerk_phase(0.5).0, 0.5);
        // Zero acceleration at both ends: the velocity's central difference vanishes there.
        let h = 1e-5;
        let acc =
            |tau: f64| (minimum_jerk_phase(tau + h).1 - minimum_jerk_phase(tau - h).1) / (2.0 * h);
        assert!(acc(0.0).abs() < 1e-8 && acc(1.0).abs() < 1e-8);
        // Against the polynomial written in monomials, and its finite difference.
        for tau in [0.1, 0.37, 0.5, 0.8, 0.99] {
            let (s, ds) = minimum_jerk_phase(tau);
            let poly = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
            // The monomial form sums terms of up to 15 in size: a few 1e-15 of rounding,
            // which depends on how `powi` is compiled (the dev profile's opt-level 1 calls
            // a runtime routine, opt-level 3 multiplies inline).
            assert!((s - poly).abs() < 1e-14, "tau {tau}: {s} vs {poly}");
            let fd = (minimum_jerk_phase(tau + 1e-6).0 - minimum_jerk_phase(tau - 1e-6).0) / 2e-6;
            assert!((fd - ds).abs() < 1e-8, "tau {tau}: {fd} vs {ds}");
        }
    }

    #[test]
    fn path_starts_and_ends_at_rest_and_its_velocity_is_the_derivative() {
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
        // Before the start and after the end: held at the ends, at rest after the goal.
        assert_eq!(minimum_jerk(&a, &b, -1.0, 2.0).0, a);
        assert_eq!(minimum_jerk(&a, &b, 5.0, 2.0), (b, Vector3::zeros()));
        assert_eq!(minimum_jerk(&a, &b, 0.5, 0.0), (b, Vector3::zeros()));
    }
}
