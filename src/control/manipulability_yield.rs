//! The manipulability task's yield: while it is the lowest level, its demand is scaled
//! down where, through the joint-limit saturation, it would raise the residual of a level
//! above it (method.md section 6.17).

/// Settings of the [`ManipulabilityYield`] (a scenario's `control.manipulability_yield`).
///
/// The saturation (method.md 6.8) holds the joint that overshoots most, whatever level
/// asked for the overshoot, and solves every level again without it: a lowest level that
/// drives a joint into its bound takes that joint from the balance and the hand task too.
/// The yield compares the command with the one the levels above give alone (the same
/// bounds, the lowest level left out). Where the command leaves the balance's or the hand
/// task's residual more than `tolerance` above theirs, the manipulability task's desired
/// velocity is scaled by the largest of `c/2, c/4, c/8` that does not (`c` the scale's
/// ceiling), or left out for the step. The ceiling returns to 1 over `recovery`, so the
/// task comes back without a jump. The trade-off: a smaller `tolerance` protects the upper
/// levels more and lets the task act less near the joint limits; a longer `recovery` gives
/// a smoother command and a task that stays weaker for longer after it yielded.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct YieldSettings {
    /// Off: the lowest level acts as the saturation lets it.
    pub enabled: bool,
    /// How far the lowest level may raise an upper level's residual (the Euclidean norm
    /// over its rows, m/s and rad/s as the rows define them) before it yields.
    pub tolerance: f64,
    /// Time over which the scale's ceiling returns from 0 to 1 (s).
    pub recovery: f64,
}

impl Default for YieldSettings {
    fn default() -> Self {
        YieldSettings {
            enabled: true,
            tolerance: 1e-4,
            recovery: 0.2,
        }
    }
}

/// The scales tried, as fractions of the ceiling, before the task is left out for a step.
pub const YIELD_FRACTIONS: [f64; 3] = [0.5, 0.25, 0.125];

/// The scale of the manipulability task's desired velocity from one control step to the
/// next: `s_k` in `[0, 1]`, with the ceiling `c_k = min(1, s_{k-1} + dt / recovery)`.
#[derive(Debug, Clone)]
pub struct ManipulabilityYield {
    settings: YieldSettings,
    scale: f64,
}

impl ManipulabilityYield {
    /// A yield at scale 1.
    pub fn new(settings: YieldSettings) -> Self {
        ManipulabilityYield {
            settings,
            scale: 1.0,
        }
    }

    /// The settings.
    pub fn settings(&self) -> YieldSettings {
        self.settings
    }

    /// The ceiling of this step's scale, `dt` after the last step:
    /// `min(1, s_{k-1} + dt / recovery)`.
    pub fn ceiling(&self, dt: f64) -> f64 {
        (self.scale + dt / self.settings.recovery).min(1.0)
    }

    /// Records the scale the step used.
    pub fn set(&mut self, scale: f64) {
        self.scale = scale;
    }

    /// The scale of the last step.
    pub fn scale(&self) -> f64 {
        self.scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ceiling_returns_over_the_recovery_and_stops_at_one() {
        let mut y = ManipulabilityYield::new(YieldSettings::default());
        assert_eq!(y.ceiling(0.01), 1.0);
        y.set(0.0);
        // 0.2 s recovery: 0.05 per 10 ms step, so 1 after 20 steps.
        assert!((y.ceiling(0.01) - 0.05).abs() < 1e-15);
        for k in 1..=20 {
            let c = y.ceiling(0.01);
            assert!(
                (c - (0.05 * k as f64).min(1.0)).abs() < 1e-12,
                "step {k}: {c}"
            );
            y.set(c);
        }
        assert_eq!(y.ceiling(0.01), 1.0);
        assert_eq!(y.scale(), 1.0);
    }
}
