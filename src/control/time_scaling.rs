//! Time scaling of the hand reference: the reference's clock slows down while the joint
//! command uses more than a share of the joints' velocity limits (method.md section 6.16).

/// Settings of the [`TimeScaling`] (a scenario's `control.time_scaling`).
///
/// A minimum-jerk reference asks for the same hand speed wherever the arm is. Near the edge
/// of the reach the arm can give that speed only with joints at their velocity limits,
/// which the saturation then holds, and the remaining joints take over at their own limits
/// from one control step to the next: the body's momentum jumps and the wheels slip
/// (method.md 8.17). The reference's clock `tau` therefore advances at a rate `sigma` in
/// `(0, 1]` that falls while the command's largest joint speed exceeds `share` of its limit
/// and comes back over `recovery` once it does not. The trade-off: a smaller `share`
/// slows the hand earlier and more often (a reach whose reference is slowed ends later, so
/// it may not reach its target within the run); a larger one lets the command come closer to
/// the velocity limits before the reference gives way. A shorter `recovery` gives the
/// speed back sooner and lets a demand that is not over return sooner.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeScalingSettings {
    /// Off: the reference runs on the run's own time.
    pub enabled: bool,
    /// Largest share of a joint's velocity limit the command may use before the reference
    /// slows down, in `(0, 1]`.
    pub share: f64,
    /// Time over which the rate returns from 0 to 1 once the command is within `share` (s).
    pub recovery: f64,
}

impl Default for TimeScalingSettings {
    fn default() -> Self {
        TimeScalingSettings {
            enabled: true,
            share: 0.7,
            recovery: 0.2,
        }
    }
}

/// The smallest rate of the reference's clock, so that a reference never stops for good.
pub const MIN_RATE: f64 = 0.05;

/// The reference's clock: `tau_{k+1} = tau_k + sigma_k dt`, with the rate `sigma_k` set from
/// the last command's joint velocities `qdot`: with `u = max_j |qdot_j| / qdot_max,j` (over
/// the joints that move), `sigma_k = max(MIN_RATE, sigma_{k-1} share / u)` when `u > share`
/// and `min(1, sigma_{k-1} + dt / recovery)` otherwise. While the reference is at rest
/// (before its start, after its end) the rate is 1: a reference that asks nothing is not
/// slowed, and its start is not delayed.
#[derive(Debug, Clone)]
pub struct TimeScaling {
    settings: TimeScalingSettings,
    /// How far the clock is behind the run's time, `t - tau` (exactly 0 while the rate has
    /// been 1, so an unslowed reference is evaluated at the run's own times).
    lag: f64,
    rate: f64,
}

impl TimeScaling {
    /// A clock at rate 1, on the run's time.
    pub fn new(settings: TimeScalingSettings) -> Self {
        TimeScaling {
            settings,
            lag: 0.0,
            rate: 1.0,
        }
    }

    /// The reference time at the run's time `t`.
    pub fn time(&self, t: f64) -> f64 {
        t - self.lag
    }

    /// The reference time and rate of the step at time `t` (period `dt`) after the command
    /// `qdot` (joint velocities, limits `vmax`, joints where `frozen` is true left out), and
    /// the clock advanced by `rate dt` for the next step; `moving` says whether the
    /// reference moves at [`TimeScaling::time`]. Disabled, it returns `(t, 1)`.
    pub fn step(&mut self, t: f64, dt: f64, motion: JointMotion<'_>, moving: bool) -> (f64, f64) {
        if !self.settings.enabled {
            return (t, 1.0);
        }
        let tau = self.time(t);
        if !moving {
            self.rate = 1.0;
            return (tau, 1.0);
        }
        let JointMotion { qdot, vmax, frozen } = motion;
        let use_of_limits = qdot
            .iter()
            .zip(vmax)
            .zip(frozen)
            .filter(|(_, f)| !**f)
            .map(|((q, v), _)| q.abs() / v)
            .fold(0.0, f64::max);
        let share = self.settings.share;
        self.rate = if use_of_limits > share {
            (self.rate * share / use_of_limits).max(MIN_RATE)
        } else {
            (self.rate + dt / self.settings.recovery).min(1.0)
        };
        self.lag += (1.0 - self.rate) * dt;
        (tau, self.rate)
    }
}

/// The last command's joint velocities `qdot`, their limits `vmax` and the joints that do
/// not count (`frozen`), one entry per joint.
#[derive(Debug, Clone, Copy)]
pub struct JointMotion<'a> {
    /// Joint velocities of the last command, rad/s or m/s.
    pub qdot: &'a [f64],
    /// Velocity limits, positive.
    pub vmax: &'a [f64],
    /// Joints left out (held by the simulator).
    pub frozen: &'a [bool],
}

#[cfg(test)]
mod tests {
    use super::*;

    const VMAX: [f64; 2] = [2.0, 10.0];
    const FREE: [bool; 2] = [false, false];

    fn motion<'a>(qdot: &'a [f64], frozen: &'a [bool]) -> JointMotion<'a> {
        JointMotion {
            qdot,
            vmax: &VMAX,
            frozen,
        }
    }

    #[test]
    fn the_clock_follows_time_while_the_command_stays_within_its_share() {
        let mut c = TimeScaling::new(TimeScalingSettings::default());
        // 1.3 of 2 rad/s is 0.65 of the limit, within 0.7.
        for k in 0..5 {
            let t = 0.5 + 0.01 * k as f64;
            assert_eq!(c.step(t, 0.01, motion(&[1.3, -6.0], &FREE), true), (t, 1.0));
        }
    }

    #[test]
    fn the_rate_falls_by_share_over_use_and_returns_over_the_recovery_time() {
        let mut c = TimeScaling::new(TimeScalingSettings::default());
        // The second joint at 8.75 of 10 rad/s: u = 0.875, rate 0.7 / 0.875 = 0.8.
        let (tau0, r0) = c.step(1.0, 0.01, motion(&[0.0, 8.75], &FREE), true);
        assert_eq!(tau0, 1.0);
        assert!((r0 - 0.8).abs() < 1e-15);
        // Again: 0.8 * 0.8 = 0.64; the clock advanced by 0.8 dt.
        let (tau1, r1) = c.step(1.01, 0.01, motion(&[0.0, 8.75], &FREE), true);
        assert!((tau1 - 1.008).abs() < 1e-15);
        assert!((r1 - 0.64).abs() < 1e-15);
        // Within the share: + dt / recovery = 0.05 per step, up to 1 and no further.
        let rates: Vec<f64> = (0..9)
            .map(|k| {
                c.step(1.02 + 0.01 * k as f64, 0.01, motion(&[0.0; 2], &FREE), true)
                    .1
            })
            .collect();
        assert!((rates[0] - 0.69).abs() < 1e-12);
        assert!((rates[6] - 0.99).abs() < 1e-12);
        assert_eq!((rates[7], rates[8]), (1.0, 1.0));
    }

    #[test]
    fn the_rate_never_falls_below_its_floor_and_frozen_joints_do_not_count() {
        let mut c = TimeScaling::new(TimeScalingSettings::default());
        for _ in 0..100 {
            c.step(0.0, 0.01, motion(&[2.0, 0.0], &FREE), true);
        }
        assert_eq!(
            c.step(0.0, 0.01, motion(&[2.0, 0.0], &FREE), true).1,
            MIN_RATE
        );
        let mut c = TimeScaling::new(TimeScalingSettings::default());
        assert_eq!(
            c.step(0.0, 0.01, motion(&[2.0, 0.0], &[true, false]), true)
                .1,
            1.0
        );
    }

    #[test]
    fn a_reference_at_rest_runs_on_time_and_keeps_its_lag() {
        let mut c = TimeScaling::new(TimeScalingSettings::default());
        // Before the reference starts, a busy command does not slow it.
        assert_eq!(
            c.step(0.0, 0.01, motion(&[2.0, 0.0], &FREE), false),
            (0.0, 1.0)
        );
        let (tau, rate) = c.step(0.01, 0.01, motion(&[2.0, 0.0], &FREE), true);
        assert_eq!((tau, rate), (0.01, 0.7));
        // At rest again: rate 1, the lag of 0.003 s kept.
        let (tau, rate) = c.step(0.02, 0.01, motion(&[2.0, 0.0], &FREE), false);
        assert!((tau - 0.017).abs() < 1e-15 && rate == 1.0);
        assert!((c.time(0.03) - 0.027).abs() < 1e-15);
    }

    #[test]
    fn a_disabled_clock_is_the_run_time() {
        let settings = TimeScalingSettings {
            enabled: false,
            ..TimeScalingSettings::default()
        };
        let mut c = TimeScaling::new(settings);
        assert_eq!(
            c.step(2.5, 0.01, motion(&[2.0, 10.0], &FREE), true),
            (2.5, 1.0)
        );
    }
}
