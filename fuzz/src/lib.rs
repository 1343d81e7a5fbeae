//! The fuzz crate's library: the entry points shared with the corpus replay in `cargo test`
//! (`tests/fuzz_corpus.rs`), and what every target does with an input.

pub mod entry;

use aquatint::budget::{GIB, MemoryBudget};
use std::sync::{Once, OnceLock};

/// Runs one fuzz input through `target`, under a budget of its own of 1 GiB (the replay
/// test's), as if each input were one run of the program.
///
/// A crash is what libFuzzer sees: a panic no loader caught, an abort, a timeout, memory over
/// `-rss_limit_mb`. A loader's caught panic or an error that names no input file is a defect
/// but not a crash; the replay test asserts the naming, and `AQUATINT_FUZZ_STRICT=1` makes
/// both fatal here, to hunt for them.
pub fn fuzz(target: entry::Target, data: &[u8]) {
    static HOOK: Once = Once::new();
    // libfuzzer-sys installs a panic hook that aborts at once, even for a panic the loader's
    // `catch_unwind` would turn into an error. Outside strict mode the default hook is put
    // back, so only a panic that escapes the loader aborts (libfuzzer-sys still aborts on
    // it); in strict mode a guarded panic aborts where it happens, with its stack.
    HOOK.call_once(|| {
        if !strict() {
            drop(std::panic::take_hook());
        }
    });
    let outcome = entry::run(target, data, &MemoryBudget::new(GIB));
    if strict() {
        let unnamed = outcome.unnamed_errors();
        assert!(
            unnamed.is_empty(),
            "errors not naming the input: {unnamed:?}"
        );
        let caught = outcome.caught_panics();
        assert!(
            caught.is_empty(),
            "a loader's panic guard fired: {caught:?}"
        );
    }
}

fn strict() -> bool {
    static STRICT: OnceLock<bool> = OnceLock::new();
    *STRICT.get_or_init(|| std::env::var_os("AQUATINT_FUZZ_STRICT").is_some_and(|v| v == "1"))
}
