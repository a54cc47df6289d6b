//! The hand references of a run: a minimum-jerk path from the hands' first positions to
//! their goals (method.md section 6.4).

use nalgebra::Vector3;

use crate::minimum_jerk::minimum_jerk;

/// Where the hands go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HandGoal {
    /// Every hand stays where it starts.
    Hold,
    /// Every hand goes to this world point.
    Point(Vector3<f64>),
}

/// The path of the hand references: minimum-jerk (`x_ref(t)`, eq. 6.4) from the first
/// positions to the goals over `length` seconds, starting at `begin`.
#[derive(Debug, Clone, PartialEq)]
pub struct HandReferences {
    start: Vec<Vector3<f64>>,
    goal: Vec<Vector3<f64>>,
    begin: f64,
    length: f64,
}

impl HandReferences {
    /// The path from the hands at `start` to `goal`, over `[begin, begin + length]`.
    pub fn new(start: &[Vector3<f64>], goal: HandGoal, begin: f64, length: f64) -> Self {
        let goal = match goal {
            HandGoal::Hold => start.to_vec(),
            HandGoal::Point(p) => vec![p; start.len()],
        };
        HandReferences {
            start: start.to_vec(),
            goal,
            begin,
            length,
        }
    }

    /// The goals, one per hand.
    pub fn goals(&self) -> &[Vector3<f64>] {
        &self.goal
    }

    /// Whether some hand's reference moves at `t` (inside its path, towards a goal that is
    /// not its start).
    pub fn moving(&self, t: f64) -> bool {
        t >= self.begin && t < self.begin + self.length && self.start != self.goal
    }

    /// The reference positions and velocities at `t`, into `positions` and `velocities`.
    pub fn at(&self, t: f64, positions: &mut [Vector3<f64>], velocities: &mut [Vector3<f64>]) {
        for (h, (a, b)) in self.start.iter().zip(&self.goal).enumerate() {
            (positions[h], velocities[h]) = minimum_jerk(a, b, t - self.begin, self.length);
        }
    }
}
