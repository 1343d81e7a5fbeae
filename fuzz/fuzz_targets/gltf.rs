//! Fuzz target `gltf`: see `fuzz/src/entry.rs` (`Target::Gltf`) and docs/fuzzing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    aquatint_fuzz::fuzz(aquatint_fuzz::entry::Target::Gltf, data);
});
