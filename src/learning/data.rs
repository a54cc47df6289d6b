//! Training data: demonstrations as sequences of time-stamped SPD matrices (method.md
//! section 5.1). A demonstration file becomes training data through
//! `human::Demonstrations::training_data`.

use std::path::PathBuf;

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, DimDiff, DimSub, OMatrix, U1};

/// One data point `(t_n, M_n)`: a normalized time and an SPD matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedSample<D: DimSub<U1>>
where
    DefaultAllocator: Allocator<D, D>,
{
    /// Normalized time, in [0, 1] over the demonstration.
    pub t: f64,
    /// The SPD matrix (a manipulability ellipsoid).
    pub m: OMatrix<f64, D, D>,
}

/// The training set: one sample sequence per demonstration (trial), in time order, and the
/// actions they were taken from (empty when unknown or all).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingData<D: DimSub<U1>>
where
    DefaultAllocator: Allocator<D, D>,
{
    /// One entry per demonstration.
    pub demonstrations: Vec<Vec<TimedSample<D>>>,
    /// The actions the samples belong to, in the task's order (recorded in the model).
    pub actions: Vec<String>,
    /// The file the samples were read from, if any (for error messages).
    pub source: Option<PathBuf>,
    /// `lines[d][i]`: the file line of sample i of demonstration d (empty when unknown).
    pub lines: Vec<Vec<usize>>,
}

impl<D: DimSub<U1>> TrainingData<D>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<DimDiff<D, U1>>,
{
    /// Training data built in memory: no actions, no source file.
    pub fn new(demonstrations: Vec<Vec<TimedSample<D>>>) -> Self {
        TrainingData {
            demonstrations,
            actions: Vec::new(),
            source: None,
            lines: Vec::new(),
        }
    }

    /// Total number of samples.
    pub fn len(&self) -> usize {
        self.demonstrations.iter().map(Vec::len).sum()
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Where sample `sample` of demonstration `demo` came from, for error messages:
    /// `"<file>: line <n> (demonstration d, sample i)"` when known.
    pub fn locate(&self, demo: usize, sample: usize) -> String {
        let here = format!("demonstration {demo}, sample {sample}");
        match (
            &self.source,
            self.lines.get(demo).and_then(|l| l.get(sample)),
        ) {
            (Some(path), Some(line)) => format!("{}: line {line} ({here})", path.display()),
            _ => here,
        }
    }
}
