//! The paper's literal composition of the balance task and the two secondary tasks (eqs.
//! 10-12), kept beside the recursive form for comparison (method.md section 6.7).

use nalgebra::{DMatrix, DVector};

use super::pinv::{damped_pinv, row_space_projector};
use super::task::Task;

/// The paper's literal composition (eqs. 10-12) of a balance task and two secondary tasks:
/// `qdot_N = A_1^+ xdot_1 + (I - A_1^+ A_1) A_2^+ xdot_2` (eq. 11 or 12, computed without
/// the balance task), then `nu = J_b^+ xdot_b + (I - J_b^+ J_b) qdot_N` (eq. 10); the
/// projectors `I - A^+ A` are the exact ones ([`row_space_projector`]).
/// Coordinates outside the selection `p0` are zeroed in the result (`nu <- P0 nu`). Each
/// inverse is damped below its task's threshold, `thresholds = [balance, first, second]`.
pub fn literal_composition(
    balance: &Task,
    first: &Task,
    second: &Task,
    p0: &DMatrix<f64>,
    thresholds: [f64; 3],
) -> DVector<f64> {
    let dim = p0.nrows();
    let identity = DMatrix::<f64>::identity(dim, dim);
    let a1 = &first.jacobian * p0;
    let a2 = &second.jacobian * p0;
    let ab = &balance.jacobian * p0;
    let ab_inv = damped_pinv(&ab, thresholds[0]);
    let a1_inv = damped_pinv(&a1, thresholds[1]);
    let a2_inv = damped_pinv(&a2, thresholds[2]);
    let qdot_n = &a1_inv * &first.velocity
        + (&identity - row_space_projector(&a1)) * (&a2_inv * &second.velocity);
    let nu = &ab_inv * &balance.velocity + (&identity - row_space_projector(&ab)) * qdot_n;
    p0 * nu
}
