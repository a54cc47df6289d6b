//! Traces, summaries and comparison against stored traces.
//!
//! - [`Trace`]: the per-step table `mantra run` writes as `trace.csv`;
//! - [`Summary`]: `summary.json`, with [`ErrorStats`] of every error column;
//! - [`compare`], [`golden`], [`regression`]: runs side by side and checks against stored traces.

pub mod compare;
pub mod error;
pub mod figure6;
pub mod golden;
pub mod regression;
pub mod summary;
pub mod table;

pub use error::TraceError;
pub use summary::{ErrorStats, Failure, RunInfo, RunStatus, Summary};
pub use table::{
    Cell, ELLIPSOID_SUFFIXES, ERROR_COLUMNS, PRIORITY_COLUMN, Priority, STANDARD_COLUMNS,
    StepRecord, TIME_COLUMN, Trace,
};
