//! Fuzz target `scene`: see `fuzz/src/entry.rs` (`Target::Scene`) and docs/fuzzing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    aquatint_fuzz::fuzz(aquatint_fuzz::entry::Target::Scene, data);
});
