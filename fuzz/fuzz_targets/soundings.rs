//! Fuzz target `soundings`: see `fuzz/src/entry.rs` (`Target::Soundings`) and docs/fuzzing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    aquatint_fuzz::fuzz(aquatint_fuzz::entry::Target::Soundings, data);
});
