//! Traces, summaries and comparison against stored traces.

pub mod atomic;

pub use atomic::write_atomic;
