//! The fuzz targets' entry points: one function per target that turns arbitrary bytes into
//! files in a scratch folder and hands them to the library's public loader, exactly as a user
//! would by naming the file.
//!
//! This one file is shared by the libFuzzer targets (`fuzz/fuzz_targets/*.rs`, through the
//! fuzz crate's lib) and by the corpus replay of `cargo test` (`tests/fuzz_corpus.rs`, through
//! `#[path]`), so a corpus file replays through the very code the fuzzer ran. It may therefore
//! use only `std` and `aquatint`.
//!
//! **Multi-file inputs.** An OBJ names its MTL and the MTL a texture; a glTF names buffers and
//! images; a scene may include a camera file. One fuzz input carries them all: it is split on
//! [`PART_MARKER`] into a main file and up to [`MAX_PARTS`]` - 1` referenced files, written
//! under the fixed names of [`Target::part_names`] (`a.mtl`, `a.png`, …), which the seeds name.
//! An input without the marker is one plain file, so real files are corpus entries as they are.
//!
//! **Format by content.** Where one target covers several formats the extension is chosen from
//! the bytes (the glTF magic, a TIFF byte-order mark, a leading `{`), as the loaders choose
//! the parser by extension: a mutation can then move an input from one format to the other.

use aquatint::budget::MemoryBudget;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Splits one input into its files. A line of its own, so a text file keeps its last line;
/// short, so the fuzzer keeps it intact when it mutates around it.
pub const PART_MARKER: &[u8] = b"\n--8<--\n";

/// Most files one input is split into (main file included); further markers stay in the last
/// part.
pub const MAX_PARTS: usize = 3;

/// One fuzz target: a family of input files and the loader that reads them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// A scene file (`scene::load_scene`), with an included camera file.
    Scene,
    /// An OBJ with its MTL and one texture (`load::load_model`).
    Obj,
    /// A glTF (JSON) or GLB with one buffer and one image (`load::load_model`).
    Gltf,
    /// Soundings: XYZ/CSV text or a GeoTIFF grid (`load::load_soundings`).
    Soundings,
    /// A shoreline: CSV rings or GeoJSON (`load::load_shoreline`).
    Shoreline,
    /// Control points (`load::load_control_points`), then a calibration from them.
    ControlPoints,
    /// An image as a site photo (`load::photo::read_photo_with_limits`) and as a picture for
    /// `diff` (`load::picture::read_picture`): PNG, JPEG, TIFF, EXR.
    ImageHeader,
}

impl Target {
    pub const ALL: [Target; 7] = [
        Target::Scene,
        Target::Obj,
        Target::Gltf,
        Target::Soundings,
        Target::Shoreline,
        Target::ControlPoints,
        Target::ImageHeader,
    ];

    /// The target's name: its fuzz binary and its folder under `fuzz/corpus/`.
    pub fn name(self) -> &'static str {
        match self {
            Target::Scene => "scene",
            Target::Obj => "obj",
            Target::Gltf => "gltf",
            Target::Soundings => "soundings",
            Target::Shoreline => "shoreline",
            Target::ControlPoints => "control_points",
            Target::ImageHeader => "image_header",
        }
    }

    /// The file names of the parts after the main one, in order.
    pub fn part_names(self) -> &'static [&'static str] {
        match self {
            Target::Scene => &["camera.toml"],
            Target::Obj => &["a.mtl", "a.png"],
            Target::Gltf => &["a.bin", "a.png"],
            _ => &[],
        }
    }

    /// The main file's name, chosen from its bytes where the target has several formats.
    fn main_name(self, main: &[u8]) -> &'static str {
        match self {
            Target::Scene => "scene.toml",
            Target::Obj => "model.obj",
            Target::Gltf if main.starts_with(b"glTF") => "model.glb",
            Target::Gltf => "model.gltf",
            Target::Soundings if is_tiff(main) => "soundings.tif",
            Target::Soundings if first_line(main).contains(&b',') => "soundings.csv",
            Target::Soundings => "soundings.xyz",
            Target::Shoreline if starts_json(main) => "shoreline.geojson",
            Target::Shoreline => "shoreline.csv",
            Target::ControlPoints => "control.csv",
            Target::ImageHeader => image_name(main),
        }
    }
}

/// Files a scene may name that the scene loader only checks for existence: written empty
/// beside every scene input, so a seed gets past them to the fields after.
pub const SCENE_PLACEHOLDERS: [&str; 7] = [
    "mesh.obj",
    "mesh.gltf",
    "photo.png",
    "mask.png",
    "soundings.xyz",
    "shoreline.csv",
    "albedo.png",
];

/// Image size a calibration from fuzzed control points assumes (that of the survey example).
const CALIBRATION_SIZE: (u32, u32) = (1280, 720);

/// What one input did.
#[derive(Debug)]
pub struct Outcome {
    /// The files written for the input (they are deleted when [`run`] returns).
    pub files: Vec<PathBuf>,
    /// Per loader called, in order: its name and `Ok`, or its error message.
    pub results: Vec<(&'static str, Result<(), String>)>,
}

impl Outcome {
    /// Error messages of file loaders that name none of the input's files: the house rule
    /// is that every loader error starts with the path of the file it is about.
    pub fn unnamed_errors(&self) -> Vec<&str> {
        let names: Vec<String> = self.files.iter().map(|f| f.display().to_string()).collect();
        self.results
            .iter()
            .filter(|(loader, _)| !loader.starts_with("calibrate"))
            .filter_map(|(_, r)| r.as_ref().err())
            .filter(|m| !names.iter().any(|n| m.contains(n.as_str())))
            .map(String::as_str)
            .collect()
    }

    /// Errors of a loader's panic guard: a dependency panicked and was caught. Not a crash,
    /// but a defect (the loader should have checked first).
    pub fn caught_panics(&self) -> Vec<&str> {
        self.results
            .iter()
            .filter_map(|(_, r)| r.as_ref().err())
            .filter(|m| m.contains("failed unexpectedly"))
            .map(String::as_str)
            .collect()
    }
}

/// Runs one input through `target`'s loader under `budget`.
///
/// The budget is the run's: today it bounds the photo's decoded size; as the loaders take a
/// `&MemoryBudget` (issue #15) it is handed to each of them.
pub fn run(target: Target, data: &[u8], budget: &MemoryBudget) -> Outcome {
    let scratch = Scratch::new();
    let parts = split_parts(data);
    let main = scratch.write(target.main_name(parts[0]), parts[0]);
    let mut files = vec![main.clone()];
    for (name, part) in target.part_names().iter().zip(&parts[1..]) {
        files.push(scratch.write(name, part));
    }
    if target == Target::Scene {
        for name in SCENE_PLACEHOLDERS {
            scratch.write(name, b"");
        }
    }
    let results = load(target, &main, budget);
    Outcome { files, results }
}

fn load(
    target: Target,
    path: &Path,
    budget: &MemoryBudget,
) -> Vec<(&'static str, Result<(), String>)> {
    use aquatint::load;
    fn done<T, E: std::fmt::Display>(r: Result<T, E>) -> Result<(), String> {
        r.map(drop).map_err(|e| e.to_string())
    }
    match target {
        Target::Scene => vec![(
            "load_scene",
            done(aquatint::scene::load_scene_with_budget(path, budget)),
        )],
        Target::Obj | Target::Gltf => vec![(
            "load_model",
            done(load::load_model(
                path,
                &load::LoadOptions::default(),
                budget,
            )),
        )],
        Target::Soundings => vec![("load_soundings", done(load::load_soundings(path, budget)))],
        Target::Shoreline => vec![("load_shoreline", done(load::load_shoreline(path, budget)))],
        Target::ControlPoints => {
            let points = load::load_control_points(path, budget);
            let mut results = vec![("load_control_points", done(points.as_ref()))];
            if let Ok(points) = points {
                use aquatint::camera::calibrate::{CalibrationOptions, calibrate};
                let (width, height) = CALIBRATION_SIZE;
                let options = CalibrationOptions::default();
                results.push((
                    "calibrate",
                    done(calibrate(&points, width, height, &options)),
                ));
            }
            results
        }
        Target::ImageHeader => {
            let limits = load::photo::PhotoLimits {
                max_decoded_bytes: budget.limit(),
                ..Default::default()
            };
            vec![
                (
                    "read_photo",
                    done(load::photo::read_photo_with_limits(path, &limits, budget)),
                ),
                (
                    "read_picture",
                    done(load::picture::read_picture_within(path, budget)),
                ),
            ]
        }
    }
}

/// Splits `data` on [`PART_MARKER`] into at most [`MAX_PARTS`] parts.
pub fn split_parts(data: &[u8]) -> Vec<&[u8]> {
    let mut parts = Vec::new();
    let mut rest = data;
    while parts.len() + 1 < MAX_PARTS {
        let Some(at) = find(rest, PART_MARKER) else {
            break;
        };
        parts.push(&rest[..at]);
        rest = &rest[at + PART_MARKER.len()..];
    }
    parts.push(rest);
    parts
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

fn is_tiff(bytes: &[u8]) -> bool {
    bytes.starts_with(b"II*\0") || bytes.starts_with(b"MM\0*")
}

fn first_line(bytes: &[u8]) -> &[u8] {
    bytes.split(|&b| b == b'\n').next().unwrap_or(bytes)
}

fn starts_json(bytes: &[u8]) -> bool {
    matches!(
        bytes.iter().find(|b| !b.is_ascii_whitespace()),
        Some(b'{' | b'[')
    )
}

/// An image's name with the extension its magic number implies (the readers go by the
/// bytes, but a user's file would carry it).
fn image_name(bytes: &[u8]) -> &'static str {
    if bytes.starts_with(b"\x89PNG") {
        "image.png"
    } else if bytes.starts_with(b"\xff\xd8") {
        "image.jpg"
    } else if is_tiff(bytes) {
        "image.tif"
    } else if bytes.starts_with(b"\x76\x2f\x31\x01") {
        "image.exr"
    } else {
        "image.img"
    }
}

/// A folder of its own for one input, in memory where the machine has `/dev/shm` (a fuzzer
/// writes thousands of inputs a second), removed when dropped.
struct Scratch {
    dir: PathBuf,
}

impl Scratch {
    fn new() -> Scratch {
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let shm = Path::new("/dev/shm");
        let base = if shm.is_dir() {
            shm.to_path_buf()
        } else {
            std::env::temp_dir()
        };
        let name = format!(
            "aquatint-fuzz-{}-{}",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        );
        let dir = base.join(name);
        // The harness's own folder, not user input: failing to make it is a broken machine.
        std::fs::create_dir_all(&dir)
            .unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
        // Canonical, so that the messages of loaders that canonicalise still contain it.
        let dir = dir.canonicalize().unwrap_or(dir);
        Scratch { dir }
    }

    fn write(&self, name: &str, bytes: &[u8]) -> PathBuf {
        let path = self.dir.join(name);
        std::fs::write(&path, bytes)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
