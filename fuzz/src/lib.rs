//! What the cargo-fuzz targets share: the entry points of `tests/entry_points` (compiled
//! here once, so that a target names only the one it fuzzes) and the repository folder the
//! file-reading entry points resolve relative paths from.

use std::path::PathBuf;

#[path = "../../tests/entry_points/mod.rs"]
pub mod entry_points;

/// The repository's folder (the parent of `fuzz/`): the shipped scenarios and robot are
/// found from it.
pub fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}
