//! cargo-fuzz target: `tests/entry_points` `scenario_set` (no panic, a located error).
#![no_main]

// One entry point of the shared module per target: the others are unused here.
#[allow(dead_code)]
#[path = "../../tests/entry_points/mod.rs"]
mod entry_points;

use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    entry_points::scenario_set(&root(), data);
});
