//! The one error type of the mesh loaders. Every variant carries the path of the file being
//! loaded and prints it first, so a message read in a log or a terminal says which of the
//! scene's many files is at fault without any context from the caller.

use super::paths::InputError;
use crate::budget::BudgetError;
use std::path::PathBuf;

/// Why a model file could not be loaded.
///
/// Problems the loaders can live with (a missing MTL file, an undecodable texture, skipped
/// line primitives) are not errors: they end up in [`crate::geometry::Model::warnings`].
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file, or a file it refers to (a glTF buffer), could not be read.
    #[error("{path}: cannot read {what}: {source}")]
    Io {
        path: PathBuf,
        /// What was being read: "the file", "buffer 0 (scene.bin)", …
        what: String,
        #[source]
        source: std::io::Error,
    },

    /// The model file itself was refused by the input policy (`load::paths`): missing, a
    /// directory or device, too large, or over the run's memory budget. The policy's message
    /// starts with the path.
    #[error(transparent)]
    Input(InputError),

    /// A file the model refers to (a glTF buffer) was refused by the input policy: outside
    /// the model's folder (also through a symlink), not a regular file, too large.
    #[error("{path}: {source}")]
    Referenced {
        path: PathBuf,
        #[source]
        source: InputError,
    },

    /// What the file declares would take more memory than the run's budget has left.
    // The budget's message is printed in full here, so it is not also given as the source
    // (the CLI would print it twice, once as "caused by").
    #[error("{path}: {error}")]
    Budget { path: PathBuf, error: BudgetError },

    /// More geometry after instancing than one run draws, whatever the memory budget.
    #[error(
        "{path}: the model places {} {what} after instancing ({detail}), more than the limit \
         of {} {what} per model; this limit is fixed (the renderer's vertex indices are 32-bit) \
         and {} does not raise it: simplify the model or split it",
        group(*.count),
        group(*.limit),
        crate::budget::FLAG
    )]
    TooMuchGeometry {
        path: PathBuf,
        /// "triangles" or "vertices"
        what: &'static str,
        count: u64,
        limit: u64,
        /// "3 instances of mesh 0 …", where the count comes from.
        detail: String,
    },

    /// The extension is none of the formats the loaders know.
    #[error(
        "{path}: unsupported model format; supported extensions are .obj, .gltf and .glb \
         (case does not matter)"
    )]
    UnsupportedFormat { path: PathBuf },

    /// An OBJ (or an MTL it names) failed to parse. `line` is 1-based.
    #[error("{path} line {line}: {problem}")]
    ObjSyntax {
        path: PathBuf,
        line: usize,
        problem: String,
    },

    /// The glTF JSON, the GLB container or the glTF validation rejected the file.
    #[error("{path}: {problem}")]
    GltfSyntax { path: PathBuf, problem: String },

    /// The file requires a glTF extension the loader cannot read. The message says what to
    /// do about it, since the usual cause is a compression step in an export pipeline.
    #[error(
        "{path}: requires the glTF extension {extension}, which aquatint cannot read; {}",
        extension_advice(.extension)
    )]
    UnsupportedExtension { path: PathBuf, extension: String },

    /// A glTF buffer or image URI that the loader refuses to follow (absolute path, `..`
    /// escaping the model's folder, a network scheme, bad percent-encoding, bad data URI).
    #[error("{path}: {what} has URI {uri:?}, which is refused: {reason}")]
    RefusedUri {
        path: PathBuf,
        /// "buffer 0", "image 2"
        what: String,
        uri: String,
        reason: String,
    },

    /// A glTF buffer holds fewer bytes than its declared `byteLength`.
    #[error("{path}: buffer {buffer} holds {actual} bytes but declares byteLength {declared}")]
    BufferTooShort {
        path: PathBuf,
        buffer: usize,
        declared: usize,
        actual: usize,
    },

    /// Geometry that would make the renderer misbehave: non-finite coordinates, indices out
    /// of range, accessors reaching outside their buffers, a cyclic node hierarchy.
    #[error("{path}: {mesh}: {problem}")]
    BadGeometry {
        path: PathBuf,
        /// The mesh (or node) concerned, as the file names it where it does.
        mesh: String,
        problem: String,
    },

    /// The file parsed but contains no triangles to draw.
    #[error("{path}: contains no triangles{detail}")]
    NoTriangles {
        path: PathBuf,
        /// Extra explanation, starting with "; " when not empty.
        detail: String,
    },

    /// A dependency panicked on this input. The loaders validate their input so that this
    /// should never happen; the guard exists so that a bug shows as an error, not a crash.
    #[error("{path}: the loader failed unexpectedly on this file ({message}); please report it")]
    Internal { path: PathBuf, message: String },
}

/// A count with thin groups of three digits, "22 369 620", readable at a glance.
pub(crate) fn group(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// What a user can do about a required extension, for the common ones.
fn extension_advice(extension: &str) -> &'static str {
    match extension {
        "KHR_draco_mesh_compression" => {
            "the meshes are Draco-compressed: re-export the model without Draco compression"
        }
        "EXT_meshopt_compression" => {
            "the meshes are meshopt-compressed: re-export the model without meshopt \
             compression (for gltfpack, leave out -c and -cc)"
        }
        "KHR_mesh_quantization" => {
            "the vertex data is quantized: re-export the model without quantization \
             (for gltfpack, pass -noq)"
        }
        _ => "re-export the model without this extension",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_start_with_the_path() {
        let e = LoadError::UnsupportedFormat {
            path: PathBuf::from("site/house.fbx"),
        };
        let text = e.to_string();
        assert!(text.starts_with("site/house.fbx: "), "{text}");
        assert!(text.contains(".obj") && text.contains(".gltf") && text.contains(".glb"));
    }

    #[test]
    fn counts_are_grouped_by_thousands() {
        assert_eq!(group(0), "0");
        assert_eq!(group(999), "999");
        assert_eq!(group(1000), "1 000");
        assert_eq!(group(22_369_620), "22 369 620");
    }

    #[test]
    fn quantization_advice_names_the_gltfpack_flag() {
        let e = LoadError::UnsupportedExtension {
            path: PathBuf::from("a.glb"),
            extension: "KHR_mesh_quantization".to_owned(),
        };
        let text = e.to_string();
        assert!(
            text.contains("KHR_mesh_quantization") && text.contains("-noq"),
            "{text}"
        );
    }
}
