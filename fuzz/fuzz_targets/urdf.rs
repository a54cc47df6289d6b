//! cargo-fuzz target: `tests/entry_points` `urdf` (no panic, a located error).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    mantra_fuzz::entry_points::urdf(data);
});
