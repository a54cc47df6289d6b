//! cargo-fuzz target: `tests/entry_points` `demonstrations` (no panic, a located error).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    mantra_fuzz::entry_points::demonstrations(data);
});
