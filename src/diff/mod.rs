//! Image comparison: exact metrics (RMSE, PSNR, largest difference, share of pixels over a
//! tolerance), the perceptual ones (FLIP, CIEDE2000) and heat maps, for `aquatint diff` and
//! the golden-image suite. Pure: pictures in, numbers and maps out; reading and writing the
//! files is `load::picture`'s and `output`'s.
//!
//! Display images (PNG) are compared as the viewer sees them: the exact metrics on the
//! sRGB-encoded values in [0, 1], LDR-FLIP, and ΔE2000 in CIELAB (D65). Linear-light images
//! (EXR) get the exact metrics on the linear values and HDR-FLIP; ΔE2000 is not defined for
//! them, since CIELAB needs a display white.

mod colour_difference;
mod exact;
mod flip;
mod heatmap;

pub use colour_difference::{De2000Summary, de2000_map};
pub use exact::{ExactMetrics, WorstPixel, exact_metrics};
pub use flip::{flip_fits, flip_map};
pub use heatmap::{HeatmapScale, heatmap};

use crate::load::picture::{Encoding, Picture};

/// The viewing condition FLIP assumes, in pixels per degree of visual angle: NVIDIA's default,
/// a 0.7 m wide 3840-pixel monitor seen from 0.7 m.
pub const DEFAULT_PIXELS_PER_DEGREE: f32 = flip_rs::DEFAULT_PPD;

/// Why two pictures cannot be compared.
#[derive(Debug, thiserror::Error)]
pub enum DiffError {
    #[error(
        "the images differ in size: A is {a_width} × {a_height} pixels, B is \
         {b_width} × {b_height}; compare images of the same size"
    )]
    SizeMismatch {
        a_width: u32,
        a_height: u32,
        b_width: u32,
        b_height: u32,
    },
    #[error(
        "A is {a} and B is {b}: a display image (PNG) and a linear-light image (EXR) cannot be \
         compared; convert one of them first"
    )]
    EncodingMismatch { a: &'static str, b: &'static str },
    #[error("FLIP: {0}")]
    Flip(String),
}

/// What to compare with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompareOptions {
    /// A pixel counts as "over tolerance" when any channel differs by more than this (in the
    /// picture's units: encoded [0, 1] for PNG, linear for EXR).
    pub pixel_tolerance: f64,
    /// FLIP's viewing condition.
    pub pixels_per_degree: f32,
    /// Whether to compute FLIP (its map costs several full-size f32 planes); when false,
    /// `flip` is empty and `flip_mean` NaN.
    pub flip: bool,
    /// Whether to compute ΔE2000 (display images only).
    pub de2000: bool,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            pixel_tolerance: 0.0,
            pixels_per_degree: DEFAULT_PIXELS_PER_DEGREE,
            flip: true,
            de2000: true,
        }
    }
}

/// Bytes per pixel a comparison allocates beside the two pictures, by metric: the exact
/// metrics' per-pixel map is one f32; ΔE2000's map one f32 and its sorted copy for the 95th
/// percentile; FLIP copies both pictures into its own RGB f32 images and keeps about ten f32
/// planes per image while filtering, plus its map. Checked against peak memory on two
/// 2048² PNGs (`/usr/bin/time -f %M aquatint diff --metric M`): FLIP took 84 bytes a pixel
/// more than `rmse`, ΔE2000 8.
pub const EXACT_BYTES_PER_PIXEL: u64 = 4;
pub const DE2000_BYTES_PER_PIXEL: u64 = 8;
pub const FLIP_BYTES_PER_PIXEL: u64 = 2 * 12 + 2 * 10 * 4 + 4;

/// The working memory [`compare`] needs for `width × height` pictures with `options`.
pub fn working_bytes(width: u32, height: u32, options: &CompareOptions) -> u64 {
    let per_pixel = EXACT_BYTES_PER_PIXEL
        + if options.flip {
            FLIP_BYTES_PER_PIXEL
        } else {
            0
        }
        + if options.de2000 {
            DE2000_BYTES_PER_PIXEL
        } else {
            0
        };
    u64::from(width) * u64::from(height) * per_pixel
}

/// Every metric of one comparison of A (the reference) with B (the test image), with the
/// per-pixel maps the heat maps are drawn from.
#[derive(Clone, Debug)]
pub struct Comparison {
    pub width: u32,
    pub height: u32,
    pub encoding: Encoding,
    pub exact: ExactMetrics,
    /// FLIP per pixel, in [0, 1] (LDR-FLIP for display images, HDR-FLIP for linear light);
    /// empty when not asked for.
    pub flip: Vec<f32>,
    /// Mean of `flip`, pooled as NVIDIA's tool does (f32, row-major); NaN when not asked for.
    pub flip_mean: f64,
    /// ΔE2000 per pixel and its statistics; `None` for linear-light images and when not
    /// asked for.
    pub de2000: Option<(Vec<f32>, De2000Summary)>,
}

/// Compares `b` against the reference `a`.
pub fn compare(
    a: &Picture,
    b: &Picture,
    options: &CompareOptions,
) -> Result<Comparison, DiffError> {
    if (a.width, a.height) != (b.width, b.height) {
        return Err(DiffError::SizeMismatch {
            a_width: a.width,
            a_height: a.height,
            b_width: b.width,
            b_height: b.height,
        });
    }
    if a.encoding != b.encoding {
        return Err(DiffError::EncodingMismatch {
            a: encoding_name(a.encoding),
            b: encoding_name(b.encoding),
        });
    }
    let exact = exact_metrics(a, b, options.pixel_tolerance);
    let (flip, flip_mean) = if options.flip {
        flip_map(a, b, options.pixels_per_degree)?
    } else {
        (Vec::new(), f64::NAN)
    };
    let de2000 = match a.encoding {
        Encoding::DisplaySrgb if options.de2000 => Some(de2000_map(a, b)),
        _ => None,
    };
    Ok(Comparison {
        width: a.width,
        height: a.height,
        encoding: a.encoding,
        exact,
        flip,
        flip_mean,
        de2000,
    })
}

/// "display sRGB (PNG)" or "linear light (EXR)", for messages.
pub fn encoding_name(encoding: Encoding) -> &'static str {
    match encoding {
        Encoding::DisplaySrgb => "display sRGB (PNG)",
        Encoding::LinearLight => "linear light (EXR)",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn picture(width: u32, height: u32, encoding: Encoding, value: f32) -> Picture {
        Picture {
            width,
            height,
            encoding,
            bits_per_channel: 8,
            rgb: vec![[value; 3]; (width * height) as usize],
        }
    }

    #[test]
    fn different_sizes_are_refused_with_both_sizes_named() {
        let a = picture(4, 3, Encoding::DisplaySrgb, 0.5);
        let b = picture(3, 4, Encoding::DisplaySrgb, 0.5);
        let err = compare(&a, &b, &CompareOptions::default()).unwrap_err();
        let text = err.to_string();
        assert!(text.contains("4 × 3") && text.contains("3 × 4"), "{text}");
    }

    #[test]
    fn png_against_exr_is_refused() {
        let a = picture(2, 2, Encoding::DisplaySrgb, 0.5);
        let b = picture(2, 2, Encoding::LinearLight, 0.5);
        let err = compare(&a, &b, &CompareOptions::default()).unwrap_err();
        assert!(matches!(err, DiffError::EncodingMismatch { .. }));
    }

    #[test]
    fn identical_pictures_have_no_difference_by_any_metric() {
        let a = Picture {
            width: 3,
            height: 2,
            encoding: Encoding::DisplaySrgb,
            bits_per_channel: 8,
            rgb: vec![
                [0.1, 0.2, 0.3],
                [0.9, 0.5, 0.0],
                [1.0, 1.0, 1.0],
                [0.0, 0.0, 0.0],
                [0.4, 0.4, 0.8],
                [0.7, 0.1, 0.2],
            ],
        };
        let c = compare(&a, &a.clone(), &CompareOptions::default()).unwrap();
        assert_eq!(c.exact.rmse, 0.0);
        assert_eq!(c.exact.max_abs, 0.0);
        assert_eq!(c.exact.psnr_db, None);
        assert_eq!(c.exact.percent_over_tolerance, 0.0);
        assert_eq!(c.flip_mean, 0.0);
        let (_, de) = c.de2000.unwrap();
        assert_eq!((de.mean, de.p95, de.max), (0.0, 0.0, 0.0));
    }

    #[test]
    fn metrics_not_asked_for_are_not_computed() {
        let a = picture(4, 4, Encoding::DisplaySrgb, 0.5);
        let b = picture(4, 4, Encoding::DisplaySrgb, 0.6);
        let options = CompareOptions {
            flip: false,
            de2000: false,
            ..CompareOptions::default()
        };
        let c = compare(&a, &b, &options).unwrap();
        assert!(c.flip.is_empty() && c.flip_mean.is_nan() && c.de2000.is_none());
        assert!((c.exact.max_abs - 0.1).abs() < 1e-6);
    }

    #[test]
    fn linear_light_pictures_have_no_de2000() {
        let a = picture(2, 2, Encoding::LinearLight, 2.0);
        let b = picture(2, 2, Encoding::LinearLight, 2.5);
        let c = compare(&a, &b, &CompareOptions::default()).unwrap();
        assert!(c.de2000.is_none());
        assert!((c.exact.max_abs - 0.5).abs() < 1e-12);
        assert!(c.flip_mean > 0.0);
    }
}
