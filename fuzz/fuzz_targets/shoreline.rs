//! Fuzz target `shoreline`: see `fuzz/src/entry.rs` (`Target::Shoreline`) and docs/fuzzing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    aquatint_fuzz::fuzz(aquatint_fuzz::entry::Target::Shoreline, data);
});
