//! The smallest value of a least-squares residual over a box with equality constraints
//! (method.md section 13.2): `min 1/2 |r(x)|^2` subject to `c(x) = 0` and
//! `lower <= x <= upper`, by a projected Levenberg-Marquardt method with an active set.
//!
//! Each iteration solves, over the variables not held at a bound, the damped and
//! linearized problem `min 1/2 |r + R dx|^2 + mu/2 |dx|^2` subject to `c + C dx = 0`
//! through its KKT system, holds a variable at its bound when the step would leave the
//! box there, and accepts the clamped step when it lowers the merit
//! `1/2 |r|^2 + nu |c|` (`nu` at least twice the multipliers' norm); otherwise the damping
//! `mu` grows and the step is tried again.

use nalgebra::{DMatrix, DVector};

/// A residual and constraints of `n` variables, with their Jacobians.
pub trait Problem {
    /// What an evaluation can fail with.
    type Error;

    /// Evaluates at `x` into `out`: the residual `r(x)`, its Jacobian `dr/dx`, the
    /// constraint `c(x)` and its Jacobian `dc/dx` (both with zero rows when unconstrained).
    fn evaluate(&mut self, x: &DVector<f64>, out: &mut Linearization) -> Result<(), Self::Error>;
}

/// What [`Problem::evaluate`] fills in.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// `r(x)`.
    pub residual: DVector<f64>,
    /// `dr/dx` (rows of `r`, one column per variable).
    pub residual_jacobian: DMatrix<f64>,
    /// `c(x)`.
    pub constraint: DVector<f64>,
    /// `dc/dx`.
    pub constraint_jacobian: DMatrix<f64>,
}

impl Linearization {
    /// A zero linearization of `residuals` residuals, `constraints` constraints and
    /// `variables` variables.
    pub fn zeros(residuals: usize, constraints: usize, variables: usize) -> Linearization {
        Linearization {
            residual: DVector::zeros(residuals),
            residual_jacobian: DMatrix::zeros(residuals, variables),
            constraint: DVector::zeros(constraints),
            constraint_jacobian: DMatrix::zeros(constraints, variables),
        }
    }

    fn merit(&self, nu: f64) -> f64 {
        0.5 * self.residual.norm_squared() + nu * self.constraint.norm()
    }
}

/// When [`minimize`] stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Most iterations (accepted or refused steps).
    pub max_iterations: usize,
    /// Converged when an accepted step is at most this long (infinity norm).
    pub step_tolerance: f64,
    /// A result whose constraint norm is above this is reported as not feasible.
    pub constraint_tolerance: f64,
}

impl Default for Settings {
    /// 300 iterations, steps of 1e-10, constraints met to 1e-8.
    fn default() -> Settings {
        Settings {
            max_iterations: 300,
            step_tolerance: 1e-10,
            constraint_tolerance: 1e-8,
        }
    }
}

/// What [`minimize`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// The best point, inside the box.
    pub x: DVector<f64>,
    /// `|r(x)|` there.
    pub value: f64,
    /// `|c(x)|` there.
    pub constraint: f64,
    /// Iterations taken.
    pub iterations: usize,
    /// Whether the last accepted step was below the step tolerance.
    pub converged: bool,
}

impl Optimum {
    /// Whether the constraints hold within `settings.constraint_tolerance`.
    pub fn feasible(&self, settings: &Settings) -> bool {
        self.constraint <= settings.constraint_tolerance
    }
}

/// The step over the free variables: the KKT system
/// `[R^T R + mu I, C^T; C, -eps I] [dx; -l] = [-R^T r; -c]` (the small `eps` keeps it
/// solvable where C loses rank), and the multipliers' norm.
fn damped_step(lin: &Linearization, free: &[bool], mu: f64) -> Option<(DVector<f64>, f64)> {
    let index: Vec<usize> = (0..free.len()).filter(|&i| free[i]).collect();
    let (n, m) = (index.len(), lin.constraint.len());
    let mut kkt = DMatrix::zeros(n + m, n + m);
    let mut rhs = DVector::zeros(n + m);
    let (r, jr, jc) = (
        &lin.residual,
        &lin.residual_jacobian,
        &lin.constraint_jacobian,
    );
    for (a, &i) in index.iter().enumerate() {
        for (b, &j) in index.iter().enumerate() {
            kkt[(a, b)] = jr.column(i).dot(&jr.column(j));
        }
        kkt[(a, a)] += mu;
        rhs[a] = -jr.column(i).dot(r);
        for k in 0..m {
            kkt[(n + k, a)] = jc[(k, i)];
            kkt[(a, n + k)] = jc[(k, i)];
        }
    }
    for k in 0..m {
        kkt[(n + k, n + k)] = -1e-12 * (1.0 + mu);
        rhs[n + k] = -lin.constraint[k];
    }
    let solution = kkt.lu().solve(&rhs)?;
    let mut dx = DVector::zeros(free.len());
    for (a, &i) in index.iter().enumerate() {
        dx[i] = solution[a];
    }
    let multipliers = solution.rows(n, m).norm();
    Some((dx, multipliers))
}

/// The step with the active set: variables at a bound that the step would push out of the
/// box are held (and the step solved again) until none is.
fn step_in_box(
    lin: &Linearization,
    x: &DVector<f64>,
    lower: &[f64],
    upper: &[f64],
    mu: f64,
) -> Option<(DVector<f64>, f64)> {
    let mut free = vec![true; x.len()];
    loop {
        let (dx, multipliers) = damped_step(lin, &free, mu)?;
        let mut held = false;
        for i in 0..x.len() {
            let at_lower = x[i] <= lower[i] && dx[i] < 0.0;
            let at_upper = x[i] >= upper[i] && dx[i] > 0.0;
            if free[i] && (at_lower || at_upper) {
                free[i] = false;
                held = true;
            }
        }
        if !held {
            return Some((dx, multipliers));
        }
    }
}

fn clamp(x: &DVector<f64>, lower: &[f64], upper: &[f64]) -> DVector<f64> {
    DVector::from_fn(x.len(), |i, _| x[i].clamp(lower[i], upper[i]))
}

/// Moves `x` onto the constraints `c(x) = 0` within the box: minimum-norm Gauss-Newton
/// steps `C dx = -c` (with the active set), halved until `|c|` decreases; stops when `|c|`
/// is a thousandth of the tolerance or no step lowers it. `lin` is kept the evaluation at
/// `x`.
fn restore<P: Problem>(
    problem: &mut P,
    x: &mut DVector<f64>,
    lin: &mut Linearization,
    lower: &[f64],
    upper: &[f64],
    settings: &Settings,
) {
    let mut trial = lin.clone();
    for _ in 0..100 {
        let gap = lin.constraint.norm();
        if gap <= 1e-3 * settings.constraint_tolerance {
            return;
        }
        let mut feasibility = lin.clone();
        feasibility.residual.fill(0.0);
        feasibility.residual_jacobian.fill(0.0);
        let Some((dx, _)) = step_in_box(&feasibility, x, lower, upper, 1e-9) else {
            return;
        };
        let mut alpha = 1.0;
        let accepted = loop {
            let candidate = clamp(&(&*x + &dx * alpha), lower, upper);
            let evaluated = problem.evaluate(&candidate, &mut trial).is_ok();
            if evaluated && trial.constraint.norm() < gap {
                *x = candidate;
                std::mem::swap(lin, &mut trial);
                break true;
            }
            alpha *= 0.5;
            if alpha < 1e-6 {
                break false;
            }
        };
        if !accepted {
            return;
        }
    }
}

/// A point of the box where the constraints hold (to `settings.constraint_tolerance`),
/// found from `start` by [`restore`] alone, or `None` when the steps stall before (the
/// constraints may be infeasible in the box, or only from this start).
pub fn feasible_point<P: Problem>(
    problem: &mut P,
    start: &DVector<f64>,
    lower: &[f64],
    upper: &[f64],
    settings: &Settings,
) -> Result<Option<DVector<f64>>, P::Error> {
    let mut x = clamp(start, lower, upper);
    let mut lin = Linearization::zeros(0, 0, x.len());
    problem.evaluate(&x, &mut lin)?;
    restore(problem, &mut x, &mut lin, lower, upper, settings);
    Ok((lin.constraint.norm() <= settings.constraint_tolerance).then_some(x))
}

/// Minimizes `|r(x)|` over the box `lower <= x <= upper` subject to `c(x) = 0`, from
/// `start` (clamped into the box): first onto the constraints ([`restore`]), then
/// Levenberg-Marquardt steps on the merit, then onto the constraints again (the merit's
/// steps stall a little off them near the optimum). Deterministic: the same problem and
/// start give the same optimum. Errors only when the problem cannot be evaluated at the
/// start.
pub fn minimize<P: Problem>(
    problem: &mut P,
    start: &DVector<f64>,
    lower: &[f64],
    upper: &[f64],
    settings: &Settings,
) -> Result<Optimum, P::Error> {
    let mut x = clamp(start, lower, upper);
    let mut lin = Linearization::zeros(0, 0, x.len());
    problem.evaluate(&x, &mut lin)?;
    restore(problem, &mut x, &mut lin, lower, upper, settings);
    let mut trial = lin.clone();
    let mut mu = 1e-4;
    let mut nu: f64 = 1.0;
    let mut converged = false;
    let mut iterations = 0;
    while iterations < settings.max_iterations && !converged {
        iterations += 1;
        let Some((dx, multipliers)) = step_in_box(&lin, &x, lower, upper, mu) else {
            mu *= 10.0;
            continue;
        };
        nu = nu.max(2.0 * multipliers);
        let candidate = clamp(&(&x + &dx), lower, upper);
        // A candidate the problem cannot evaluate (a singular posture) is refused like
        // one that does not lower the merit.
        let evaluated = problem.evaluate(&candidate, &mut trial).is_ok();
        if evaluated && trial.merit(nu) < lin.merit(nu) {
            let moved = (&candidate - &x).amax();
            x = candidate;
            std::mem::swap(&mut lin, &mut trial);
            mu = (mu / 3.0).max(1e-12);
            converged = moved <= settings.step_tolerance;
        } else {
            mu *= 4.0;
            // No step of any damping lowers the merit: x is stationary to rounding.
            converged = mu > 1e12;
        }
    }
    restore(problem, &mut x, &mut lin, lower, upper, settings);
    Ok(Optimum {
        value: lin.residual.norm(),
        constraint: lin.constraint.norm(),
        x,
        iterations,
        converged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spd::{logm, mandel3};
    use nalgebra::{Matrix2, Matrix3, Vector2};
    use std::f64::consts::{FRAC_PI_4, PI};

    /// A planar two-link arm with `l1 = sqrt 2`, `l2 = 1` (isotropic at `q2 = +-3 pi / 4`,
    /// where `J J^T = I`), with a fixed unit column along z so that its 3 x 3 ellipsoid
    /// is SPD; residual `vec(logm(M))` against `M_hat = I`, optionally with the constraint
    /// `|p|^2 = rho^2` on the hand's distance from the shoulder.
    struct TwoLink {
        rho: Option<f64>,
    }

    const L1: f64 = std::f64::consts::SQRT_2;
    const L2: f64 = 1.0;

    fn jacobian(q: &DVector<f64>) -> Matrix2<f64> {
        let (s1, c1, s12, c12) = (
            q[0].sin(),
            q[0].cos(),
            (q[0] + q[1]).sin(),
            (q[0] + q[1]).cos(),
        );
        Matrix2::new(-L1 * s1 - L2 * s12, -L2 * s12, L1 * c1 + L2 * c12, L2 * c12)
    }

    fn hand(q: &DVector<f64>) -> Vector2<f64> {
        let (a, b) = (q[0], q[0] + q[1]);
        Vector2::new(L1 * a.cos() + L2 * b.cos(), L1 * a.sin() + L2 * b.sin())
    }

    fn residual(q: &DVector<f64>) -> DVector<f64> {
        let j = jacobian(q);
        let mut m = Matrix3::identity();
        m.fixed_view_mut::<2, 2>(0, 0)
            .copy_from(&(j * j.transpose()));
        DVector::from_column_slice(mandel3(&logm(&m).unwrap()).as_slice())
    }

    impl Problem for TwoLink {
        type Error = ();
        fn evaluate(&mut self, x: &DVector<f64>, out: &mut Linearization) -> Result<(), ()> {
            let m = usize::from(self.rho.is_some());
            *out = Linearization::zeros(6, m, 2);
            out.residual = residual(x);
            let h = 1e-6;
            for i in 0..2 {
                let mut e = DVector::zeros(2);
                e[i] = h;
                let d = (residual(&(x + &e)) - residual(&(x - &e))) / (2.0 * h);
                out.residual_jacobian.set_column(i, &d);
            }
            if let Some(rho) = self.rho {
                let p = hand(x);
                out.constraint[0] = p.norm_squared() - rho * rho;
                let j = jacobian(x);
                for i in 0..2 {
                    out.constraint_jacobian[(0, i)] = 2.0 * p.dot(&j.column(i));
                }
            }
            Ok(())
        }
    }

    /// `d(M, I)` of the two-link arm in closed form at elbow angle `q2`: the eigenvalues of
    /// `J J^T` have sum `l1^2 + 2 l2^2 + 2 l1 l2 cos q2` and product `(l1 l2 sin q2)^2`.
    fn closed_form_distance(q2: f64) -> f64 {
        let trace = L1 * L1 + 2.0 * L2 * L2 + 2.0 * L1 * L2 * q2.cos();
        let det = (L1 * L2 * q2.sin()).powi(2);
        let root = (trace * trace / 4.0 - det).max(0.0).sqrt();
        let (a, b) = (trace / 2.0 + root, trace / 2.0 - root);
        (a.ln().powi(2) + b.ln().powi(2)).sqrt()
    }

    fn solve(rho: Option<f64>, start: [f64; 2], lower: [f64; 2], upper: [f64; 2]) -> Optimum {
        let settings = Settings::default();
        let x0 = DVector::from_column_slice(&start);
        minimize(&mut TwoLink { rho }, &x0, &lower, &upper, &settings).unwrap()
    }

    /// Free elbow: the optimizer finds the isotropic posture, `d = 0` at `q2 = 3 pi / 4`.
    #[test]
    fn finds_the_isotropic_posture() {
        let o = solve(None, [0.3, 1.0], [-PI, -PI], [PI, PI]);
        assert!(o.converged && o.value < 1e-9, "{o:?}");
        assert!((o.x[1] - 3.0 * FRAC_PI_4).abs() < 1e-6, "{o:?}");
    }

    /// Elbow limited to [0.5, 1.5]: the optimum is on the upper bound, with the closed-form
    /// distance there, and no posture of a 20 001-point scan of the box does better.
    #[test]
    fn stops_on_the_bound_with_the_closed_form_value() {
        let o = solve(None, [0.3, 0.7], [-PI, 0.5], [PI, 1.5]);
        assert_eq!(o.x[1], 1.5, "{o:?}");
        assert!((o.value - closed_form_distance(1.5)).abs() < 1e-9, "{o:?}");
        let scan = (0..=20_000)
            .map(|k| closed_form_distance(0.5 + k as f64 * 1.0 / 20_000.0))
            .fold(f64::INFINITY, f64::min);
        assert!(o.value <= scan + 1e-12, "{} vs {scan}", o.value);
    }

    /// The hand held at distance `rho` from the shoulder fixes the elbow
    /// (`cos q2 = (rho^2 - l1^2 - l2^2) / (2 l1 l2)`): the constrained optimum has that
    /// elbow and its closed-form distance, the constraint met to 1e-9.
    #[test]
    fn meets_the_constraint_at_the_closed_form_optimum() {
        let q2: f64 = 2.0;
        let rho = (L1 * L1 + L2 * L2 + 2.0 * L1 * L2 * q2.cos()).sqrt();
        let o = solve(Some(rho), [0.3, 1.0], [-PI, 0.0], [PI, PI]);
        assert!(
            o.feasible(&Settings::default()) && o.constraint < 1e-9,
            "{o:?}"
        );
        assert!((o.x[1] - q2).abs() < 1e-6, "{o:?}");
        assert!((o.value - closed_form_distance(q2)).abs() < 1e-9, "{o:?}");
    }
}
