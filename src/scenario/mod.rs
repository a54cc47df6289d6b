//! The YAML scenario schema, its validation and sweep expansion.
