//! A georeferenced image of the bottom's albedo: a PNG or JPEG with the world file GIS tools
//! write beside it (`.pgw`/`.pngw` for PNG, `.jgw`/`.jpgw` for JPEG, or `.wld`). The image's
//! sRGB values are taken as the bottom's reflectance (a photo of dry sand at the right
//! exposure, or a class map painted with one colour per substrate class), decoded to linear
//! once here.

use super::survey_error::SurveyLoadError;
use super::{image_guard, paths};
use crate::budget::MemoryBudget;
use glam::DVec2;
use std::path::{Path, PathBuf};

/// Largest albedo image decoded, in pixels (at 12 bytes per linear texel, 768 MiB).
pub const MAX_ALBEDO_PIXELS: u64 = 8192 * 8192;

/// A north-up albedo image on the site's plan.
#[derive(Clone, Debug, PartialEq)]
pub struct AlbedoMap {
    pub source: PathBuf,
    pub width: usize,
    pub height: usize,
    /// Linear RGB reflectance, row-major, row 0 north.
    pub texels: Vec<[f32; 3]>,
    /// Plan position of the centre of pixel (0, 0) [m], and the pixel size (x, −y) [m].
    pub first_centre_m: DVec2,
    pub pixel_m: DVec2,
}

impl AlbedoMap {
    /// The albedo at a plan position, bilinear between pixel centres (clamped at the image's
    /// edge); `None` outside the image.
    pub fn sample(&self, position: DVec2) -> Option<[f32; 3]> {
        let u = (position.x - self.first_centre_m.x) / self.pixel_m.x;
        let v = (position.y - self.first_centre_m.y) / self.pixel_m.y;
        let (w, h) = (self.width as f64, self.height as f64);
        if !(u >= -0.5 && u <= w - 0.5 && v >= -0.5 && v <= h - 0.5) {
            return None;
        }
        let u = u.clamp(0.0, w - 1.0);
        let v = v.clamp(0.0, h - 1.0);
        let (x0, y0) = (u.floor() as usize, v.floor() as usize);
        let (x1, y1) = ((x0 + 1).min(self.width - 1), (y0 + 1).min(self.height - 1));
        let (fx, fy) = ((u - x0 as f64) as f32, (v - y0 as f64) as f32);
        let at = |x: usize, y: usize| self.texels[y * self.width + x];
        Some(std::array::from_fn(|c| {
            let top = at(x0, y0)[c] + (at(x1, y0)[c] - at(x0, y0)[c]) * fx;
            let bottom = at(x0, y1)[c] + (at(x1, y1)[c] - at(x0, y1)[c]) * fx;
            top + (bottom - top) * fy
        }))
    }
}

/// Reads the image and its world file.
pub fn load_albedo_map(path: &Path, budget: &MemoryBudget) -> Result<AlbedoMap, SurveyLoadError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let world_extensions: &[&str] = match extension.as_deref() {
        Some("png") => &["pgw", "pngw", "wld"],
        Some("jpg" | "jpeg") => &["jgw", "jpgw", "wld"],
        _ => {
            return Err(SurveyLoadError::UnsupportedFormat {
                path: path.to_owned(),
                what: "bottom albedo map",
                supported: ".png and .jpg (with a world file beside them)",
            });
        }
    };
    let world_path = world_extensions
        .iter()
        .map(|e| path.with_extension(e))
        .find(|p| p.is_file())
        .ok_or_else(|| SurveyLoadError::Grid {
            path: path.to_owned(),
            problem: format!(
                "no world file beside it ({}): the image must be georeferenced",
                world_extensions
                    .iter()
                    .map(|e| format!(".{e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })?;
    let (first_centre_m, pixel_m) = read_world_file(&world_path)?;
    let grid = |problem: String| SurveyLoadError::Grid {
        path: path.to_owned(),
        problem,
    };
    let input = paths::Input::named("the bottom albedo map", paths::limits::IMAGE);
    let bytes = paths::read_input(path, &input, budget)
        .map_err(|e| grid(without_path(path, e.to_string())))?;
    let guard = |e: image_guard::ImageGuardError| grid(without_path(path, e.to_string()));
    let probe = image_guard::probe(
        path,
        &bytes,
        &[image::ImageFormat::Png, image::ImageFormat::Jpeg],
        "a PNG or JPEG image",
    )
    .map_err(guard)?;
    let limits = image_guard::ImageLimits {
        max_side: u32::MAX,
        max_pixels: MAX_ALBEDO_PIXELS,
    };
    // The RGB f32 copy and the linear texels, 12 bytes each per pixel.
    probe
        .admit(path, "albedo map", &limits, 24, budget)
        .map_err(guard)?;
    let decoded = image_guard::decode(path, &bytes, &probe, "albedo map")
        .map_err(guard)?
        .image;
    let (width, height) = (decoded.width() as usize, decoded.height() as usize);
    let rgb = decoded.to_rgb32f();
    let texels = rgb
        .pixels()
        .map(|p| p.0.map(|v| crate::srgb::decode(v.clamp(0.0, 1.0))))
        .collect();
    Ok(AlbedoMap {
        source: path.to_owned(),
        width,
        height,
        texels,
        first_centre_m,
        pixel_m,
    })
}

/// A message without the path it starts with (the grid error prints the path itself).
fn without_path(path: &Path, text: String) -> String {
    let prefix = format!("{}: ", path.display());
    text.strip_prefix(&prefix)
        .map(str::to_owned)
        .unwrap_or(text)
}

/// The six numbers of a world file: A (pixel width), D, B (rotations), E (pixel height,
/// negative for north-up), C, F (centre of the upper-left pixel). Rotated images are refused.
fn read_world_file(path: &Path) -> Result<(DVec2, DVec2), SurveyLoadError> {
    // Six numbers: anything past a few kilobytes is not a world file.
    const MAX_WORLD_FILE_BYTES: u64 = 64 << 10;
    let input = paths::Input::named("the world file", MAX_WORLD_FILE_BYTES);
    let text = paths::read_input_text(path, &input, &MemoryBudget::new(MAX_WORLD_FILE_BYTES))
        .map_err(|e| SurveyLoadError::Grid {
            path: path.to_owned(),
            problem: without_path(path, e.to_string()),
        })?;
    let mut numbers = Vec::with_capacity(6);
    for (index, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let value: f64 = line.parse().map_err(|_| SurveyLoadError::Line {
            path: path.to_owned(),
            line: index + 1,
            problem: format!("\"{line}\" is not a number"),
        })?;
        if !value.is_finite() {
            return Err(SurveyLoadError::Line {
                path: path.to_owned(),
                line: index + 1,
                problem: format!("{value} is not a finite number"),
            });
        }
        numbers.push((index + 1, value));
    }
    if numbers.len() != 6 {
        return Err(SurveyLoadError::Grid {
            path: path.to_owned(),
            problem: format!(
                "a world file has six numbers (A, D, B, E, C, F), this one has {}",
                numbers.len()
            ),
        });
    }
    let [a, d, b, e, c, f] = std::array::from_fn(|i| numbers[i]);
    for (line, value) in [d, b] {
        if value != 0.0 {
            return Err(SurveyLoadError::Line {
                path: path.to_owned(),
                line,
                problem: format!("rotation term {value}: rotated images are not supported"),
            });
        }
    }
    if a.1 <= 0.0 || e.1 >= 0.0 {
        return Err(SurveyLoadError::Line {
            path: path.to_owned(),
            line: if a.1 <= 0.0 { a.0 } else { e.0 },
            problem: format!(
                "pixel size ({}, {}): the image must be north-up (A > 0, E < 0)",
                a.1, e.1
            ),
        });
    }
    Ok((DVec2::new(c.1, f.1), DVec2::new(a.1, e.1)))
}
