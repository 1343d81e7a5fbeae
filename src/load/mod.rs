//! Mesh loaders: OBJ (+ MTL) and glTF 2.0 (`.gltf`, `.glb`) files into a [`Model`] in site
//! axes (z up); finished images (PNG, EXR) read back for comparison ([`picture`]); site
//! photographs (JPEG, PNG, TIFF), oriented, with their EXIF camera tags ([`photo`]); and the
//! survey inputs of the bathymetry: soundings (XYZ/CSV text or a GeoTIFF grid) and
//! shorelines (CSV rings or GeoJSON), with their own error type [`SurveyLoadError`].
//!
//! One file per format. Each loader reads the bytes itself and hands the parsing to a crate
//! (`tobj`, `gltf`), but does everything that touches the filesystem or trusts the file on
//! its own: material libraries, buffer and image URIs, texture decoding under a size limit,
//! and the bounds of every index and accessor. User input must never panic, so each call
//! into a dependency is checked beforehand and, as a last resort, fenced with
//! `catch_unwind`.

pub mod albedo_map;
pub mod control_points;
mod delimited;
mod error;
pub mod geotiff;
mod gltf;
pub mod image_guard;
mod obj;
pub mod paths;
pub mod photo;
pub mod picture;
mod shoreline;
mod soundings;
mod survey_error;
mod texture;

pub use control_points::load_control_points;
pub use error::LoadError;
pub use geotiff::{GeoTiffGrid, RasterType, load_geotiff_grid};
pub use shoreline::load_shoreline;
pub use soundings::{FIRST_NON_FINITE_KEPT, load_soundings};
pub use survey_error::SurveyLoadError;

use crate::geometry::Model;
use crate::geometry::transform::UpAxis;
use std::path::Path;

/// Choices the file formats leave open.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoadOptions {
    /// Which axis of an OBJ file points up. OBJ has no convention; glTF is always +Y up.
    pub obj_up_axis: UpAxis,
    /// Largest base-colour texture decoded, in texels (width × height). Larger textures are
    /// skipped with a warning, so that one oversized image cannot exhaust memory: at linear
    /// f32 RGB a texel costs 12 bytes.
    pub max_texture_pixels: u64,
}

impl Default for LoadOptions {
    /// Z up for OBJ (site axes), and textures up to 8192 × 8192 (64 Mi texels, 768 MiB as
    /// linear f32).
    fn default() -> Self {
        LoadOptions {
            obj_up_axis: UpAxis::default(),
            max_texture_pixels: 8192 * 8192,
        }
    }
}

/// Loads the OBJ or glTF file at `path`, choosing the format by its extension (`.obj`,
/// `.gltf`, `.glb`, any case).
pub fn load_model(path: &Path, options: &LoadOptions) -> Result<Model, LoadError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("obj") => obj::load_obj(path, options),
        Some("gltf" | "glb") => self::gltf::load_gltf(path, options),
        _ => Err(LoadError::UnsupportedFormat {
            path: path.to_path_buf(),
        }),
    }
}

/// Turns a panic payload into text for [`LoadError::Internal`].
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a non-text payload".to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_extension_names_file_and_formats() {
        let err = load_model(Path::new("scene/house.FBX"), &LoadOptions::default())
            .expect_err("fbx is not supported");
        let text = err.to_string();
        assert!(matches!(err, LoadError::UnsupportedFormat { .. }));
        assert!(
            text.contains("scene/house.FBX") && text.contains(".glb"),
            "{text}"
        );
    }

    #[test]
    fn extension_match_ignores_case() {
        // A missing file with an upper-case extension reaches the OBJ loader (an I/O error),
        // not the unsupported-format error.
        let err = load_model(
            Path::new("/nonexistent/aquatint/HOUSE.OBJ"),
            &LoadOptions::default(),
        )
        .expect_err("file does not exist");
        assert!(matches!(err, LoadError::Io { .. }), "{err}");
    }
}
