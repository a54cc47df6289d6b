//! Traces, summaries and comparison against stored traces.
//!
//! - [`Trace`]: the per-step table `mantra run` writes as `trace.csv`;
//! - [`Summary`]: `summary.json`, with [`ErrorStats`] of every error column;
//! - [`compare`], [`golden`]: runs side by side, and checks against stored (golden) traces;
//!
//! Their figures are drawn in `figures`.

pub mod compare;
pub mod error;
pub mod golden;
pub mod reach_map;
pub mod summary;
pub mod table;
pub mod top_level;

pub use error::TraceError;
pub use summary::{
    AttainableSummary, EarlyStop, ErrorStats, JointGap, RaisedDamping, RunInfo, RunStatus,
    SlowedReference, Summary, WheelHeading, YieldedManipulability,
};
pub use table::{
    Cell, ELLIPSOID_SUFFIXES, ERROR_COLUMNS, PRIORITY_COLUMN, Priority, STANDARD_COLUMNS,
    TIME_COLUMN, Trace, TraceRow,
};
pub use top_level::{TopLevelAccumulator, TopLevelResidual};
