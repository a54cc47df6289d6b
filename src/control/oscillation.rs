//! The oscillation guard: more damping for the manipulability task while the joint command
//! alternates from step to step (method.md section 6.14).

use nalgebra::DVector;

/// Settings of the [`OscillationGuard`] (a scenario's `control.oscillation_guard`).
///
/// A period-2 oscillation of the command is the discrete controller's sign that a lower
/// level's damped inverse overreaches: its step goes past what its linearization predicts
/// and the next step comes back. Raising the manipulability task's damping (the task whose
/// goal the posture often cannot give, and the one that oscillates on the reach map) shortens
/// its step, as
/// Levenberg-Marquardt shortens a step that failed. The trade-off: a larger `damping` stops
/// the oscillation sooner and tracks less closely while it acts; a shorter `release` gives
/// the tracking back sooner and lets an oscillation that is not over start again. A
/// scenario's `control.oscillation_guard` map has these fields; a missing one keeps its
/// default.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OscillationSettings {
    /// Off: the manipulability task's threshold stays as given at every step.
    pub enabled: bool,
    /// Smallest change of the joint command between two steps (Euclidean norm, rad/s) that
    /// counts towards an oscillation.
    pub reversal: f64,
    /// Consecutive reversals (a change opposite to the one before, cosine below -1/2, both
    /// above `reversal`) that make an oscillation.
    pub count: usize,
    /// The manipulability task's damping threshold while the guard acts fully.
    pub damping: f64,
    /// Time over which the raised threshold returns to the task's own after the last
    /// oscillating step (s).
    pub release: f64,
}

impl Default for OscillationSettings {
    fn default() -> Self {
        OscillationSettings {
            enabled: true,
            reversal: 0.3,
            count: 1,
            damping: 0.1,
            release: 1.0,
        }
    }
}

/// Watches the joint command from step to step and says how much of the raised damping
/// the manipulability task gets: weight `w` in `[0, 1]`, threshold `t + w (damping - t)`
/// where that is larger than `t`. `w` is 1 from a step that completes an oscillation and
/// falls linearly to 0 over `release` after it.
#[derive(Debug, Clone)]
pub struct OscillationGuard {
    settings: OscillationSettings,
    last: DVector<f64>,
    last_change: DVector<f64>,
    /// Buffer of the current change (reused, so that a step allocates nothing).
    change: DVector<f64>,
    reversals: usize,
    weight: f64,
    /// Control steps at which an oscillation was detected.
    detections: usize,
}

impl OscillationGuard {
    /// A guard that has seen no command.
    pub fn new(settings: OscillationSettings) -> Self {
        OscillationGuard {
            settings,
            last: DVector::zeros(0),
            last_change: DVector::zeros(0),
            change: DVector::zeros(0),
            reversals: 0,
            weight: 0.0,
            detections: 0,
        }
    }

    /// The manipulability task's threshold `t` under the current weight.
    pub fn threshold(&self, t: f64) -> f64 {
        t.max(t + self.weight * (self.settings.damping - t))
    }

    /// The current weight of the raised damping.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// Control steps so far at which an oscillation was detected.
    pub fn detections(&self) -> usize {
        self.detections
    }

    /// Takes the joint command of a step sent `dt` after the previous one and updates the
    /// weight for the next step.
    pub fn observe(&mut self, joints: &[f64], dt: f64) {
        let s = self.settings;
        if !s.enabled {
            return;
        }
        if self.last.len() != joints.len() {
            self.last = DVector::from_column_slice(joints);
            self.last_change = DVector::zeros(joints.len());
            self.change = DVector::zeros(joints.len());
            return;
        }
        for ((c, &q), &last) in self.change.iter_mut().zip(joints).zip(self.last.iter()) {
            *c = q - last;
        }
        let (a, b) = (self.change.norm(), self.last_change.norm());
        let reversed =
            a > s.reversal && b > s.reversal && self.change.dot(&self.last_change) < -0.5 * a * b;
        self.reversals = if reversed { self.reversals + 1 } else { 0 };
        if self.reversals >= s.count {
            self.weight = 1.0;
            self.detections += 1;
        } else if s.release > 0.0 {
            self.weight = (self.weight - dt / s.release).max(0.0);
        } else {
            self.weight = 0.0;
        }
        self.last.copy_from_slice(joints);
        std::mem::swap(&mut self.last_change, &mut self.change);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two reversals of at least 0.1 rad/s make an oscillation.
    fn guard() -> OscillationGuard {
        OscillationGuard::new(OscillationSettings {
            reversal: 0.1,
            count: 2,
            ..OscillationSettings::default()
        })
    }

    #[test]
    fn an_alternating_command_raises_the_damping_and_it_falls_back_linearly() {
        let mut g = guard();
        // Changes +1, -1, +1 (rad/s): the second reversal completes an oscillation.
        for (k, v) in [0.0, 1.0, 0.0].iter().enumerate() {
            g.observe(&[*v, 0.0], 0.01);
            assert_eq!(g.weight(), 0.0, "step {k}");
        }
        g.observe(&[1.0, 0.0], 0.01);
        assert_eq!((g.weight(), g.detections()), (1.0, 1));
        assert!((g.threshold(0.045) - 0.1).abs() < 1e-15);
        // Held still: the weight falls by dt / release per step.
        g.observe(&[1.0, 0.0], 0.01);
        g.observe(&[1.0, 0.0], 0.01);
        assert!((g.weight() - 0.98).abs() < 1e-12, "{}", g.weight());
        assert!((g.threshold(0.045) - (0.045 + 0.98 * 0.055)).abs() < 1e-12);
        // A level whose own threshold is above the raised one keeps its own.
        assert_eq!(g.threshold(0.2), 0.2);
        for _ in 0..200 {
            g.observe(&[1.0, 0.0], 0.01);
        }
        assert_eq!(g.weight(), 0.0);
    }

    #[test]
    fn smooth_small_or_single_reversals_do_not_count() {
        // A ramp (changes all alike), a reversal below the size, and one isolated reversal.
        for commands in [
            vec![0.0, 1.0, 2.0, 3.0, 4.0],
            vec![0.0, 0.05, 0.0, 0.05, 0.0, 0.05],
            vec![0.0, 1.0, 2.0, 1.0, 0.0, -1.0],
        ] {
            let mut g = guard();
            for v in &commands {
                g.observe(&[*v], 0.01);
            }
            assert_eq!(g.detections(), 0, "{commands:?}");
        }
    }

    #[test]
    fn by_default_one_reversal_above_0_3_rad_s_is_an_oscillation() {
        for (step, detections) in [(1.0, 1), (0.25, 0)] {
            let mut g = OscillationGuard::new(OscillationSettings::default());
            for v in [0.0, step, 0.0] {
                g.observe(&[v], 0.01);
            }
            assert_eq!(g.detections(), detections, "{step}");
        }
    }

    #[test]
    fn a_disabled_guard_never_acts() {
        let mut g = OscillationGuard::new(OscillationSettings {
            enabled: false,
            ..OscillationSettings::default()
        });
        for v in [0.0, 1.0, 0.0, 1.0, 0.0, 1.0] {
            g.observe(&[v], 0.01);
        }
        assert_eq!((g.weight(), g.detections()), (0.0, 0));
    }
}
