//! Traces, summaries and comparison against stored traces.
//!
//! - [`Trace`]: the per-step table `mantra run` writes as `trace.csv`;
//! - [`Summary`]: `summary.json`, with [`ErrorStats`] of every error column;
//! - [`write_atomic`]: how every output file is written;
//! - [`plotting`]: the bundled font shared by every figure.

pub mod atomic;
pub mod compare;
pub mod error;
pub mod figure6;
pub mod golden;
pub mod plotting;
pub mod regression;
pub mod summary;
pub mod table;

pub use atomic::write_atomic;
pub use error::TraceError;
pub use summary::{ErrorStats, Failure, RunInfo, RunStatus, Summary};
pub use table::{
    Cell, ELLIPSOID_SUFFIXES, ERROR_COLUMNS, PRIORITY_COLUMN, Priority, STANDARD_COLUMNS,
    StepRecord, TIME_COLUMN, Trace,
};
