//! cargo-fuzz target: `tests/entry_points` `mvnx` (no panic, a located error).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    mantra_fuzz::entry_points::mvnx(data);
});
