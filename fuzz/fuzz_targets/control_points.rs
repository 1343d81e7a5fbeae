//! Fuzz target `control_points`: see `fuzz/src/entry.rs` (`Target::ControlPoints`) and docs/fuzzing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    aquatint_fuzz::fuzz(aquatint_fuzz::entry::Target::ControlPoints, data);
});
