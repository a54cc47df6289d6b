//! cargo-fuzz target: `tests/entry_points` `demonstrations` (no panic, a located error).
#![no_main]

// One entry point of the shared module per target: the others are unused here.
#[allow(dead_code)]
#[path = "../../tests/entry_points/mod.rs"]
mod entry_points;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    entry_points::demonstrations(data);
});
