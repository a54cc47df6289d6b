//! The error of every SPD operation.

/// Why an SPD operation refused its input. Matrix elements are named zero-based
/// `(row, col)`; the callers (learning, control, human) add the file, row or time step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpdError {
    /// The matrix is not square, or is empty.
    #[error("expected a non-empty square matrix, got {rows} x {cols}")]
    NotSquare {
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
    },
    /// Two matrices (or a matrix and a vector) of one operation have different sizes.
    #[error("dimension mismatch: expected {expected}, got {got}")]
    DimensionMismatch {
        /// The size the operation expected.
        expected: usize,
        /// The size it was given.
        got: usize,
    },
    /// An element is NaN or infinite.
    #[error("element ({row}, {col}) is not finite ({value})")]
    NonFinite {
        /// Row of the element.
        row: usize,
        /// Column of the element.
        col: usize,
        /// Its value.
        value: f64,
    },
    /// `|a_ij - a_ji|` exceeds the symmetry tolerance.
    #[error(
        "matrix is not symmetric: elements ({row}, {col}) and ({col}, {row}) differ by {difference:e}"
    )]
    NotSymmetric {
        /// Row of the first offending element (upper triangle).
        row: usize,
        /// Column of the first offending element.
        col: usize,
        /// `|a_ij - a_ji|`.
        difference: f64,
    },
    /// The smallest eigenvalue is zero or negative.
    #[error("matrix is not positive definite: smallest eigenvalue {eigenvalue:e}")]
    NotPositiveDefinite {
        /// The smallest eigenvalue.
        eigenvalue: f64,
    },
    /// The symmetric eigen-solver did not converge.
    #[error("symmetric eigendecomposition did not converge")]
    NoConvergence,
    /// The result overflowed (for example the exponential of a huge tangent vector).
    #[error("the result of {operation} is not finite (overflow)")]
    Overflow {
        /// The operation that overflowed.
        operation: &'static str,
    },
    /// A Mandel vector whose length is not `D (D + 1) / 2` for any (or the expected) D.
    #[error("a Mandel vector of length {len} does not match a {dim} x {dim} matrix")]
    MandelLength {
        /// Length of the vector.
        len: usize,
        /// The matrix size that was asked for (0 when none fits).
        dim: usize,
    },
    /// An operation on a set of matrices was given too few of them.
    #[error("{operation} needs at least {needed} matrices, got {got}")]
    TooFewSamples {
        /// The operation.
        operation: &'static str,
        /// Minimum count.
        needed: usize,
        /// Count given.
        got: usize,
    },
    /// Weights that are negative, not finite, of the wrong count, or that do not sum to one.
    #[error("invalid weights: {reason}")]
    InvalidWeights {
        /// What is wrong with them.
        reason: String,
    },
    /// A set operation refused one of its matrices.
    #[error("sample {index}: {source}")]
    Sample {
        /// Zero-based index of the sample in the set.
        index: usize,
        /// Why it was refused.
        #[source]
        source: Box<SpdError>,
    },
}

impl SpdError {
    /// Wraps `self` as the error of sample `index` of a set.
    pub fn at_sample(self, index: usize) -> SpdError {
        SpdError::Sample {
            index,
            source: Box::new(self),
        }
    }
}
