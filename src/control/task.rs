//! The velocity task `A nu = xdot`, the unit every level of the controller is made of.

use nalgebra::{DMatrix, DVector};

/// A velocity task `A nu = xdot`: a Jacobian `A` (m x (6 + n)) and a desired task velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// The task Jacobian.
    pub jacobian: DMatrix<f64>,
    /// The desired task velocity (feed-forward plus gain times error).
    pub velocity: DVector<f64>,
}

impl Task {
    /// A task from its Jacobian and desired velocity (their row counts must agree).
    pub fn new(jacobian: DMatrix<f64>, velocity: DVector<f64>) -> Task {
        debug_assert_eq!(jacobian.nrows(), velocity.len());
        Task { jacobian, velocity }
    }

    /// The residual `xdot - A nu` of a generalized velocity.
    pub fn residual(&self, nu: &DVector<f64>) -> DVector<f64> {
        &self.velocity - &self.jacobian * nu
    }

    /// Sets every entry to zero with `rows` rows and `dim` columns, reallocating only when
    /// the shape changes (so that a task rebuilt every control step allocates nothing).
    pub fn reset(&mut self, rows: usize, dim: usize) {
        if self.jacobian.shape() != (rows, dim) {
            self.jacobian = DMatrix::zeros(rows, dim);
        } else {
            self.jacobian.fill(0.0);
        }
        if self.velocity.len() != rows {
            self.velocity = DVector::zeros(rows);
        } else {
            self.velocity.fill(0.0);
        }
    }
}
