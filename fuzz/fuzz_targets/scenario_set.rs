//! cargo-fuzz target: `tests/entry_points` `scenario_set` (no panic, a located error).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    mantra_fuzz::entry_points::scenario_set(&mantra_fuzz::repository(), data);
});
