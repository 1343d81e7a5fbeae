//! Benchmarks for aquatint live in `benches/`; this crate exists so that `cargo test` in the
//! main crate never builds criterion.
