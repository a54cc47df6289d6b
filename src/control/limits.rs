//! Joint limits in the command: velocity bounds from the position and velocity limits, and
//! the saturation of joints in the null space of the whole hierarchy, which keeps the
//! command consistent (method.md section 6: clamping single joints afterwards breaks it).

use nalgebra::DVector;

/// Lower and upper bounds of one joint's velocity over the next control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityBounds {
    /// Smallest allowed velocity (rad/s or m/s).
    pub lower: f64,
    /// Largest allowed velocity.
    pub upper: f64,
}

/// The joint velocity bounds that keep `q + qdot dt` within `[lower + margin, upper -
/// margin]` and `|qdot| <= vmax`, written into `out` (one per joint): `lo = max(-vmax,
/// (lower + margin - q) / dt)`, `hi = min(vmax, (upper - margin - q) / dt)`. A joint already
/// past a margin may only move back (at most at `vmax`). Infinite position limits
/// (continuous joints) bound only the speed.
pub fn joint_velocity_bounds(
    q: &[f64],
    lower: &[f64],
    upper: &[f64],
    vmax: &[f64],
    dt: f64,
    margin: f64,
    out: &mut Vec<VelocityBounds>,
) {
    out.clear();
    out.extend(q.iter().enumerate().map(|(i, &qi)| {
        let v = vmax[i].abs();
        let mut lo = ((lower[i] + margin - qi) / dt).max(-v);
        let mut hi = ((upper[i] - margin - qi) / dt).min(v);
        lo = lo.min(v);
        hi = hi.max(-v);
        if lo > hi {
            let mid = 0.5 * (lo + hi);
            lo = mid;
            hi = mid;
        }
        VelocityBounds {
            lower: lo,
            upper: hi,
        }
    }));
}

/// Saturation in the null space: a prioritized problem solved under joint velocity bounds.
/// `solve(held, nu_held, nu)` must write into `nu` the generalized velocity of the problem
/// with the coordinates where `held` is true kept at their velocities in `nu_held` (zero
/// elsewhere). While some joint `j` (generalized index `offset + j`) leaves its bounds, the
/// joint that overshoots most (relative to its commanded velocity) is held at its bound and
/// the problem is solved again for the others, so every task sees the held joint's motion
/// and compensates with the remaining ones. Joints with `lower == upper`, such as frozen
/// joints, are held from the start. If holding joints cannot remove the violations (all
/// held or the bounds conflict), the last command is scaled as a whole into the bounds
/// ([`scale_into_bounds`]). The buffers are reused from call to call.
#[derive(Debug, Clone, Default)]
pub struct Saturation {
    mask: Vec<bool>,
    held_velocity: DVector<f64>,
    held: Vec<usize>,
    nu: DVector<f64>,
}

impl Saturation {
    /// Solves the problem of dimension `dim` under `bounds` (see [`Saturation`]).
    pub fn solve(
        &mut self,
        dim: usize,
        offset: usize,
        bounds: &[VelocityBounds],
        mut solve: impl FnMut(&[bool], &DVector<f64>, &mut DVector<f64>),
    ) {
        self.mask.clear();
        self.mask.resize(dim, false);
        if self.held_velocity.len() != dim {
            self.held_velocity = DVector::zeros(dim);
            self.nu = DVector::zeros(dim);
        } else {
            self.held_velocity.fill(0.0);
        }
        self.held.clear();
        // Joints whose bounds leave a single velocity (frozen joints, joints pushed back
        // from a limit) are held from the start.
        for (j, b) in bounds.iter().enumerate() {
            if b.lower == b.upper {
                self.held.push(j);
                self.mask[offset + j] = true;
                self.held_velocity[offset + j] = b.lower;
            }
        }
        loop {
            solve(&self.mask, &self.held_velocity, &mut self.nu);
            if self.held.len() == bounds.len() {
                scale_into_bounds(&mut self.nu, offset, bounds);
                return;
            }
            let nu = &self.nu;
            let mask = &self.mask;
            let worst = bounds
                .iter()
                .enumerate()
                .filter(|(j, _)| !mask[offset + j])
                .filter_map(|(j, b)| {
                    let v = nu[offset + j];
                    let excess = if v > b.upper {
                        v - b.upper
                    } else if v < b.lower {
                        b.lower - v
                    } else {
                        return None;
                    };
                    Some((j, excess / v.abs().max(1e-12), v.clamp(b.lower, b.upper)))
                })
                .max_by(|a, b| a.1.total_cmp(&b.1));
            match worst {
                None => return,
                Some((j, _, clamped)) => {
                    self.held.push(j);
                    self.mask[offset + j] = true;
                    self.held_velocity[offset + j] = clamped;
                }
            }
        }
    }

    /// The generalized velocity of the last solve.
    pub fn velocity(&self) -> &DVector<f64> {
        &self.nu
    }

    /// The joints held at a bound by the last solve (indices into the joint vector), in
    /// the order they were held.
    pub fn held(&self) -> &[usize] {
        &self.held
    }
}

/// Scales the joint part of `nu` (and with it the base part) by the largest factor in
/// `[0, 1]` that brings every joint velocity into its bounds, keeping the direction of the
/// command. Bounds that exclude zero are met as closely as the scaling allows.
pub fn scale_into_bounds(nu: &mut DVector<f64>, offset: usize, bounds: &[VelocityBounds]) {
    let mut s: f64 = 1.0;
    for (j, b) in bounds.iter().enumerate() {
        let v = nu[offset + j];
        if v > b.upper && b.upper >= 0.0 {
            s = s.min(b.upper / v);
        } else if v < b.lower && b.lower <= 0.0 {
            s = s.min(b.lower / v);
        }
    }
    *nu *= s.max(0.0);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::rtp::RecursiveTaskPriority;
    use crate::control::task::Task;
    use nalgebra::DMatrix;

    #[test]
    fn bounds_come_from_positions_speeds_and_margins() {
        let mut b = Vec::new();
        joint_velocity_bounds(
            &[0.0, 0.95, 2.0, 0.0],
            &[-1.0, -1.0, -1.0, f64::NEG_INFINITY],
            &[1.0, 1.0, 1.0, f64::INFINITY],
            &[5.0, 5.0, 5.0, 3.0],
            0.01,
            0.02,
            &mut b,
        );
        assert_eq!(
            b[0],
            VelocityBounds {
                lower: -5.0,
                upper: 5.0
            }
        );
        assert!((b[1].upper - 3.0).abs() < 1e-9 && b[1].lower == -5.0);
        // Beyond the upper limit: it may only move back, at most at full speed.
        assert_eq!(
            b[2],
            VelocityBounds {
                lower: -5.0,
                upper: -5.0
            }
        );
        assert_eq!(
            b[3],
            VelocityBounds {
                lower: -3.0,
                upper: 3.0
            }
        );
    }

    #[test]
    fn a_saturated_joint_is_compensated_by_the_others() {
        // Generalized velocity [base, j0, j1]; the task wants base + j0 + j1 = 3 while
        // the base is held still by a higher task.
        let base = Task::new(
            DMatrix::from_row_slice(1, 3, &[1.0, 0.0, 0.0]),
            DVector::from_vec(vec![0.0]),
        );
        let task = Task::new(
            DMatrix::from_row_slice(1, 3, &[1.0, 1.0, 1.0]),
            DVector::from_vec(vec![3.0]),
        );
        let bounds = [
            VelocityBounds {
                lower: -1.0,
                upper: 1.0,
            },
            VelocityBounds {
                lower: -5.0,
                upper: 5.0,
            },
        ];
        let mut solver = RecursiveTaskPriority::new();
        let mut saturation = Saturation::default();
        saturation.solve(3, 1, &bounds, |held, nu_held, nu| {
            nu.copy_from(solver.solve(&[&base, &task], held, nu_held, &[1e-6, 1e-6]));
        });
        let (nu, held) = (saturation.velocity().clone(), saturation.held().to_vec());
        assert_eq!(held, vec![0]);
        assert!((nu[1] - 1.0).abs() < 1e-9);
        assert!((nu[2] - 2.0).abs() < 1e-9);
        assert!(task.residual(&nu).norm() < 1e-9);
        assert!(base.residual(&nu).norm() < 1e-9);
    }

    #[test]
    fn scaling_keeps_the_direction() {
        let nu = DVector::from_vec(vec![1.0, 4.0, -2.0]);
        let b = [
            VelocityBounds {
                lower: -1.0,
                upper: 2.0,
            },
            VelocityBounds {
                lower: -3.0,
                upper: 3.0,
            },
        ];
        let mut s = nu;
        scale_into_bounds(&mut s, 1, &b);
        assert!((s - DVector::from_vec(vec![0.5, 2.0, -1.0])).norm() < 1e-12);
    }
}
