//! Operational ranges: joint ranges narrower than the URDF's that the controller keeps
//! (`operational_ranges:` in `robot.yaml`, docs/method.md section 6.13).

use std::collections::BTreeMap;

/// The range a joint is kept in, within its URDF range.
#[derive(Debug, Clone, PartialEq)]
pub struct OperationalRange {
    /// The joint.
    pub joint: String,
    /// Smallest position kept, rad or m.
    pub lower: f64,
    /// Largest position kept.
    pub upper: f64,
}

impl OperationalRange {
    /// The ranges of a `robot.yaml` map (joint -> `[lower, upper]`), in joint-name order.
    pub(super) fn from_map(map: BTreeMap<String, [f64; 2]>) -> Vec<OperationalRange> {
        map.into_iter()
            .map(|(joint, [lower, upper])| OperationalRange {
                joint,
                lower,
                upper,
            })
            .collect()
    }

    /// Why the range does not fit a joint whose URDF range is `[urdf_lower, urdf_upper]`:
    /// both ends finite, `lower < upper`, and within the URDF range.
    pub(super) fn misfit(&self, urdf_lower: f64, urdf_upper: f64) -> Option<String> {
        let (lo, hi) = (self.lower, self.upper);
        if !(lo.is_finite() && hi.is_finite()) {
            return Some(format!("the range [{lo}, {hi}] must be finite"));
        }
        if lo >= hi {
            return Some(format!(
                "the range [{lo}, {hi}] is empty: its lower end must be below its upper end"
            ));
        }
        if lo < urdf_lower || hi > urdf_upper {
            return Some(format!(
                "the range [{lo}, {hi}] leaves the URDF's range [{urdf_lower}, {urdf_upper}]: an operational range is narrower"
            ));
        }
        None
    }

    /// `q` moved into the range, `margin` inside its nearer end when it was outside (the
    /// margin is capped at a quarter of the range's width); `None` when `q` is inside.
    pub fn moved_inside(&self, q: f64, margin: f64) -> Option<f64> {
        let inset = margin.min(0.25 * (self.upper - self.lower));
        if q < self.lower {
            Some(self.lower + inset)
        } else if q > self.upper {
            Some(self.upper - inset)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range(lower: f64, upper: f64) -> OperationalRange {
        OperationalRange {
            joint: "knee".into(),
            lower,
            upper,
        }
    }

    #[test]
    fn a_range_fits_inside_the_urdf_range_only() {
        assert_eq!(range(0.8, 2.4).misfit(-2.4, 2.4), None);
        assert_eq!(
            range(-2.5, -0.8).misfit(-2.4, 2.4).unwrap(),
            "the range [-2.5, -0.8] leaves the URDF's range [-2.4, 2.4]: an operational range is narrower"
        );
        assert!(
            range(1.0, 1.0)
                .misfit(-2.0, 2.0)
                .unwrap()
                .contains("is empty")
        );
        assert!(
            range(f64::NAN, 1.0)
                .misfit(-2.0, 2.0)
                .unwrap()
                .contains("finite")
        );
    }

    #[test]
    fn a_position_outside_moves_to_the_nearer_end_plus_the_margin() {
        let r = range(1.0, 2.4);
        assert_eq!(r.moved_inside(1.5, 0.02), None);
        assert_eq!(r.moved_inside(0.05, 0.02), Some(1.02));
        assert_eq!(r.moved_inside(2.5, 0.02), Some(2.38));
        // A narrow range caps the margin at a quarter of its width.
        assert_eq!(range(0.0, 0.04).moved_inside(-1.0, 0.02), Some(0.01));
    }
}
