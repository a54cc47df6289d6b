//! Traces, summaries and comparison against stored traces.
