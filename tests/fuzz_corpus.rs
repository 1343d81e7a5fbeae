//! The fuzz corpus replayed in `cargo test`, so a regression on any seed or committed
//! reproducer fails CI without the nightly toolchain (docs/fuzzing.md).
//!
//! Every file of `fuzz/corpus/<target>/` runs through the very entry point its fuzz target
//! runs (`fuzz/src/entry.rs`), under a memory budget of 1 GiB, and must:
//! - not panic, not even behind a loader's `catch_unwind` guard (the guards are a last
//!   resort; a dependency that panics on a file is a defect to fix before it);
//! - give `Ok`, or errors that name the input file (the house rule for loader errors);
//! - if it is a valid seed (a name not starting with `bad-` or `repro-`), be read by at least
//!   one of the target's loaders, so that the seeds keep reaching past the first check.
//!
//! `AQUATINT_FUZZ_CORPUS=<folder>` replays `<folder>/<target>/` instead, e.g. a fuzzer's
//! working corpus, to triage what it found.

#[path = "../fuzz/src/entry.rs"]
mod entry;

use aquatint::budget::{GIB, MemoryBudget};
use entry::Target;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

const COMMITTED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/corpus");

/// The corpus to replay, and whether it is the committed one (whose file names say which
/// inputs are valid seeds; a fuzzer's files are named by their hash).
fn corpus_root() -> (PathBuf, bool) {
    match std::env::var_os("AQUATINT_FUZZ_CORPUS") {
        Some(folder) => (PathBuf::from(folder), false),
        None => (PathBuf::from(COMMITTED), true),
    }
}

/// What is wrong with one corpus file's run, if anything.
fn check(target: Target, name: Option<&str>, data: &[u8]) -> Option<String> {
    let outcome = match catch_unwind(AssertUnwindSafe(|| {
        entry::run(target, data, &MemoryBudget::new(GIB))
    })) {
        Ok(outcome) => outcome,
        Err(_) => return Some("panicked".to_owned()),
    };
    let caught = outcome.caught_panics();
    if !caught.is_empty() {
        return Some(format!("a loader's panic guard fired: {caught:?}"));
    }
    let unnamed = outcome.unnamed_errors();
    if !unnamed.is_empty() {
        let files: Vec<_> = outcome.files.iter().map(|f| f.display()).collect();
        return Some(format!(
            "errors naming none of the input files {files:?}: {unnamed:?}"
        ));
    }
    let seed = name.is_some_and(|n| !(n.starts_with("bad-") || n.starts_with("repro-")));
    if seed && outcome.results.iter().all(|(_, r)| r.is_err()) {
        return Some(format!("a valid seed is refused: {:?}", outcome.results));
    }
    None
}

fn replay(target: Target) {
    let (root, committed) = corpus_root();
    let folder = root.join(target.name());
    let mut files: Vec<PathBuf> = std::fs::read_dir(&folder)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", folder.display()))
        .map(|entry| entry.expect("corpus folder entry").path())
        .filter(|path| path.is_file())
        .collect();
    // In name order, so a failure list reads the same on every machine.
    files.sort();
    assert!(!files.is_empty(), "{} holds no inputs", folder.display());
    let failures: Vec<String> = files
        .iter()
        .filter_map(|path| {
            let data = std::fs::read(path)
                .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
            let name = path.file_name()?.to_string_lossy().into_owned();
            let seed_name = committed.then_some(name.as_str());
            check(target, seed_name, &data).map(|problem| format!("{name}: {problem}"))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} inputs of {} fail:\n{}",
        failures.len(),
        files.len(),
        folder.display(),
        failures.join("\n")
    );
}

#[test]
fn scene() {
    replay(Target::Scene);
}

#[test]
fn obj() {
    replay(Target::Obj);
}

#[test]
fn gltf() {
    replay(Target::Gltf);
}

#[test]
fn soundings() {
    replay(Target::Soundings);
}

#[test]
fn shoreline() {
    replay(Target::Shoreline);
}

#[test]
fn control_points() {
    replay(Target::ControlPoints);
}

#[test]
fn image_header() {
    replay(Target::ImageHeader);
}

/// Every folder of the corpus is a target's, so no seed sits where nothing replays it.
#[test]
fn every_corpus_folder_is_a_target() {
    let root = PathBuf::from(COMMITTED);
    let mut folders: Vec<String> = std::fs::read_dir(&root)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", root.display()))
        .map(|entry| {
            entry
                .expect("corpus entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    folders.sort();
    let mut targets: Vec<String> = Target::ALL.iter().map(|t| t.name().to_owned()).collect();
    targets.sort();
    assert_eq!(folders, targets);
}

/// The split of a multi-file input: the marker separates the parts, the last part keeps any
/// marker past the part count, and an input without a marker is one whole file.
#[test]
fn inputs_split_on_the_marker() {
    let m = entry::PART_MARKER;
    assert_eq!(entry::split_parts(b"abc"), vec![&b"abc"[..]]);
    let joined = [&b"obj"[..], m, b"mtl", m, b"png", m, b"tail"].concat();
    let mut last = b"png".to_vec();
    last.extend_from_slice(m);
    last.extend_from_slice(b"tail");
    assert_eq!(
        entry::split_parts(&joined),
        vec![&b"obj"[..], &b"mtl"[..], &last[..]]
    );
}
