//! How well a run met its top priority level (the balance task), and how much of what it
//! missed the lower levels caused (method.md section 6.12).

use serde::{Deserialize, Serialize};

/// The top level's residual `|xdot_b - J_b nu|` over a run's control steps (the norm over
/// the level's rows, m/s and rad/s as the rows define them): under the commands sent
/// (`mean`, `max`), for the top level solved alone within the same joint bounds
/// (`alone_mean`, `alone_max`), and the part the lower levels add,
/// `from_lower = max(0, residual - alone)` per step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TopLevelResidual {
    /// Mean residual under the commands sent, `1/N sum_n r_n`.
    pub mean: f64,
    /// Largest residual under the commands sent.
    pub max: f64,
    /// Mean residual of the top level solved alone.
    pub alone_mean: f64,
    /// Largest residual of the top level solved alone.
    pub alone_max: f64,
    /// Mean of the part the lower levels add, `1/N sum_n max(0, r_n - a_n)`.
    pub from_lower_mean: f64,
    /// Largest part the lower levels add.
    pub from_lower_max: f64,
    /// The lower levels' share of the residual, `sum_n max(0, r_n - a_n) / sum_n r_n` (0
    /// when the residual is 0 throughout).
    pub from_lower_share: f64,
}

/// Collects [`TopLevelResidual`] step by step.
#[derive(Debug, Clone, Default)]
pub struct TopLevelAccumulator {
    steps: usize,
    sum: [f64; 3],
    max: [f64; 3],
}

impl TopLevelAccumulator {
    /// Adds one control step: the residual under the command sent and the residual of the
    /// top level solved alone. Non-finite values are ignored (a diverging step fails the
    /// run elsewhere).
    pub fn push(&mut self, residual: f64, alone: f64) {
        if !(residual.is_finite() && alone.is_finite()) {
            return;
        }
        let values = [residual, alone, (residual - alone).max(0.0)];
        self.steps += 1;
        for (i, v) in values.into_iter().enumerate() {
            self.sum[i] += v;
            self.max[i] = self.max[i].max(v);
        }
    }

    /// The statistics of the steps pushed, or `None` when there were none.
    pub fn finish(&self) -> Option<TopLevelResidual> {
        let n = self.steps as f64;
        (self.steps > 0).then(|| TopLevelResidual {
            mean: self.sum[0] / n,
            max: self.max[0],
            alone_mean: self.sum[1] / n,
            alone_max: self.max[1],
            from_lower_mean: self.sum[2] / n,
            from_lower_max: self.max[2],
            from_lower_share: if self.sum[0] > 0.0 {
                self.sum[2] / self.sum[0]
            } else {
                0.0
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_of_three_steps() {
        let mut a = TopLevelAccumulator::default();
        assert_eq!(a.finish(), None);
        a.push(0.3, 0.1);
        a.push(0.1, 0.2);
        a.push(f64::NAN, 0.0);
        a.push(0.2, 0.2);
        let r = a.finish().unwrap();
        assert!((r.mean - 0.2).abs() < 1e-15);
        assert_eq!(r.max, 0.3);
        assert!((r.alone_mean - 0.5 / 3.0).abs() < 1e-15);
        assert_eq!(r.alone_max, 0.2);
        // Only the first step has a part from the lower levels (0.2); the second's alone
        // residual is larger and counts as 0.
        assert!((r.from_lower_mean - 0.2 / 3.0).abs() < 1e-15);
        assert!((r.from_lower_max - 0.2).abs() < 1e-15);
        assert!((r.from_lower_share - 0.2 / 0.6).abs() < 1e-15);
    }
}
