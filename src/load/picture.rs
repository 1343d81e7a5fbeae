//! Reading a finished image back for comparison (`aquatint diff`, the golden-image suite):
//! PNG at 8 or 16 bits per channel, and OpenEXR.
//!
//! A PNG holds display-referred, sRGB-encoded values; an EXR holds scene-referred linear
//! light. The two are compared by different metrics (LDR- against HDR-FLIP, ΔE2000 only for
//! display images), so the picture keeps which one it is. Samples stay as the file encodes
//! them: PNG codes scaled to [0, 1] (not linearised), EXR values as they are.
//!
//! Decoding goes through `image_guard`: the size from the header (an EXR's data window),
//! the budget charged before any pixel is decoded, the decoder behind `catch_unwind`.

use super::{image_guard, paths};
use crate::budget::{BudgetError, MemoryBudget};
use crate::composite::{DisplayImage, DisplayImage16};
use image::{DynamicImage, ImageFormat};
use std::path::{Path, PathBuf};

/// What the samples of a [`Picture`] mean.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// sRGB-encoded display values in [0, 1] (PNG).
    DisplaySrgb,
    /// Linear light, any non-negative value (EXR).
    LinearLight,
}

/// An image read for comparison: RGB, row-major from the top-left pixel, alpha dropped.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub encoding: Encoding,
    /// Bits per channel of the samples: 8 or 16 for PNG, 32 for EXR (the decoder gives f32
    /// whatever the file stores).
    pub bits_per_channel: u32,
    pub rgb: Vec<[f32; 3]>,
}

impl From<&DisplayImage> for Picture {
    /// The picture `read_picture` would give for this image written as an 8-bit PNG.
    fn from(image: &DisplayImage) -> Picture {
        Picture {
            width: image.width,
            height: image.height,
            encoding: Encoding::DisplaySrgb,
            bits_per_channel: 8,
            rgb: image
                .rgb8
                .chunks_exact(3)
                .map(|p| [p[0], p[1], p[2]].map(|c| f32::from(c) / 255.0))
                .collect(),
        }
    }
}

impl From<&DisplayImage16> for Picture {
    /// The picture `read_picture` would give for this image written as a 16-bit PNG.
    fn from(image: &DisplayImage16) -> Picture {
        Picture {
            width: image.width,
            height: image.height,
            encoding: Encoding::DisplaySrgb,
            bits_per_channel: 16,
            rgb: image
                .rgb16
                .chunks_exact(3)
                .map(|p| [p[0], p[1], p[2]].map(|c| f32::from(c) / 65535.0))
                .collect(),
        }
    }
}

/// Largest picture read, in pixels: 16384 × 16384 (3 GiB as f32 RGB). Larger images are
/// refused from their header, before any pixel is decoded.
pub const MAX_PICTURE_PIXELS: u64 = 16_384 * 16_384;

/// Why a picture could not be read; every message starts with the path.
#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    #[error(transparent)]
    Input(paths::InputError),
    #[error("{path}: {source}")]
    Budget {
        path: PathBuf,
        #[source]
        source: BudgetError,
    },
    #[error("{path}: not a PNG or OpenEXR image (the format is detected from the file's bytes)")]
    UnsupportedFormat { path: PathBuf },
    #[error(
        "{path}: the image is {width} × {height} pixels, more than the limit of {limit} pixels"
    )]
    TooLarge {
        path: PathBuf,
        width: u32,
        height: u32,
        limit: u64,
    },
    #[error("{path}: the image has zero width or height")]
    Empty { path: PathBuf },
    #[error("{path}: cannot decode: {message}")]
    Decode { path: PathBuf, message: String },
    #[error("{path}: pixel ({x}, {y}) holds a value that is not a finite number")]
    NotFinite { path: PathBuf, x: u32, y: u32 },
}

/// The width and height of the PNG or EXR at `path` from its header (an EXR's data
/// window), no pixel decoded: to check a comparison's cost before reading the images.
pub fn read_picture_size(path: &Path, budget: &MemoryBudget) -> Result<(u32, u32), PictureError> {
    let input = paths::Input::named("the image", paths::limits::IMAGE);
    let bytes = paths::read_input(path, &input, budget).map_err(PictureError::Input)?;
    let probe = image_guard::probe(
        path,
        &bytes,
        &[ImageFormat::Png, ImageFormat::OpenExr],
        "a PNG or OpenEXR image",
    )
    .map_err(|e| guard_error(path, e))?;
    Ok((probe.width, probe.height))
}

/// Reads the PNG or EXR at `path` (format from the file's contents, not its name) under the
/// machine's default memory budget.
pub fn read_picture(path: &Path) -> Result<Picture, PictureError> {
    read_picture_within(path, &MemoryBudget::for_machine())
}

/// [`read_picture`], charging the file and its decoded pixels to `budget`.
pub fn read_picture_within(path: &Path, budget: &MemoryBudget) -> Result<Picture, PictureError> {
    let input = paths::Input::named("the image", paths::limits::IMAGE);
    let bytes = paths::read_input(path, &input, budget).map_err(PictureError::Input)?;
    read_picture_bytes(path, &bytes, budget)
}

/// Bytes per pixel a [`Picture`] keeps: RGB f32.
const PICTURE_BYTES_PER_PIXEL: u64 = 12;

/// Decodes a PNG or EXR held in memory; `path` only names it in errors.
pub fn read_picture_bytes(
    path: &Path,
    bytes: &[u8],
    budget: &MemoryBudget,
) -> Result<Picture, PictureError> {
    let probe = image_guard::probe(
        path,
        bytes,
        &[ImageFormat::Png, ImageFormat::OpenExr],
        "a PNG or OpenEXR image",
    )
    .map_err(|e| guard_error(path, e))?;
    let limits = image_guard::ImageLimits {
        max_side: u32::MAX,
        max_pixels: MAX_PICTURE_PIXELS,
    };
    probe
        .admit(path, "image", &limits, PICTURE_BYTES_PER_PIXEL, budget)
        .map_err(|e| guard_error(path, e))?;
    let decoded =
        image_guard::decode(path, bytes, &probe, "image").map_err(|e| guard_error(path, e))?;
    let (image, format) = (decoded.image, probe.format);
    let encoding = match format {
        ImageFormat::OpenExr => Encoding::LinearLight,
        _ => Encoding::DisplaySrgb,
    };
    let bits_per_channel = match &image {
        DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => 32,
        DynamicImage::ImageLuma16(_)
        | DynamicImage::ImageLumaA16(_)
        | DynamicImage::ImageRgb16(_)
        | DynamicImage::ImageRgba16(_) => 16,
        _ => 8,
    };
    // Integer codes scaled to [0, 1] without linearising, which is what `DisplaySrgb` means;
    // float (EXR) samples pass through unchanged. Converted straight from the decoder's
    // layout: going through `to_rgb32f` would hold a second full-size f32 copy.
    let (width, height) = (image.width(), image.height());
    let rgb = rgb_f32(&image);
    drop(image);
    if let Some(i) = rgb.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
        return Err(PictureError::NotFinite {
            path: path.to_owned(),
            x: (i % width as usize) as u32,
            y: (i / width as usize) as u32,
        });
    }
    Ok(Picture {
        width,
        height,
        encoding,
        bits_per_channel,
        rgb,
    })
}

/// The pixels as RGB f32: integer codes over their largest value, floats as they are, grey
/// repeated, alpha dropped.
fn rgb_f32(image: &DynamicImage) -> Vec<[f32; 3]> {
    fn convert<const N: usize, T: Copy>(samples: &[T], value: impl Fn(T) -> f32) -> Vec<[f32; 3]> {
        samples
            .chunks_exact(N)
            .map(|p| match N {
                1 | 2 => [value(p[0]); 3],
                _ => [value(p[0]), value(p[1]), value(p[2])],
            })
            .collect()
    }
    let u8s = |c: u8| f32::from(c) / 255.0;
    let u16s = |c: u16| f32::from(c) / 65535.0;
    let f32s = |c: f32| c;
    match image {
        DynamicImage::ImageLuma8(i) => convert::<1, _>(i.as_raw(), u8s),
        DynamicImage::ImageLumaA8(i) => convert::<2, _>(i.as_raw(), u8s),
        DynamicImage::ImageRgb8(i) => convert::<3, _>(i.as_raw(), u8s),
        DynamicImage::ImageRgba8(i) => convert::<4, _>(i.as_raw(), u8s),
        DynamicImage::ImageLuma16(i) => convert::<1, _>(i.as_raw(), u16s),
        DynamicImage::ImageLumaA16(i) => convert::<2, _>(i.as_raw(), u16s),
        DynamicImage::ImageRgb16(i) => convert::<3, _>(i.as_raw(), u16s),
        DynamicImage::ImageRgba16(i) => convert::<4, _>(i.as_raw(), u16s),
        DynamicImage::ImageRgb32F(i) => convert::<3, _>(i.as_raw(), f32s),
        DynamicImage::ImageRgba32F(i) => convert::<4, _>(i.as_raw(), f32s),
        other => other.to_rgb32f().pixels().map(|p| p.0).collect(),
    }
}

fn guard_error(path: &Path, e: image_guard::ImageGuardError) -> PictureError {
    use image_guard::ImageGuardError as G;
    match e {
        G::UnsupportedFormat { .. } => PictureError::UnsupportedFormat {
            path: path.to_owned(),
        },
        G::Empty { .. } => PictureError::Empty {
            path: path.to_owned(),
        },
        G::TooLarge { width, height, .. } => PictureError::TooLarge {
            path: path.to_owned(),
            width,
            height,
            limit: MAX_PICTURE_PIXELS,
        },
        G::Budget { source, .. } => PictureError::Budget {
            path: path.to_owned(),
            source,
        },
        G::Decode { message, .. } => PictureError::Decode {
            path: path.to_owned(),
            message,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{ImageBuffer, Rgb};
    use std::io::Cursor;

    fn budget() -> MemoryBudget {
        MemoryBudget::new(1 << 30)
    }

    fn encoded(image: &DynamicImage, format: ImageFormat) -> Vec<u8> {
        let mut bytes = Vec::new();
        image
            .write_to(&mut Cursor::new(&mut bytes), format)
            .expect("encode test image");
        bytes
    }

    #[test]
    fn eight_bit_png_reads_as_display_codes_over_255() {
        let img = ImageBuffer::from_fn(2, 1, |x, _| Rgb([if x == 0 { 51u8 } else { 255 }, 0, 0]));
        let bytes = encoded(&DynamicImage::ImageRgb8(img), ImageFormat::Png);
        let p = read_picture_bytes(Path::new("a.png"), &bytes, &budget()).unwrap();
        assert_eq!((p.width, p.height, p.bits_per_channel), (2, 1, 8));
        assert_eq!(p.encoding, Encoding::DisplaySrgb);
        assert_eq!(p.rgb, vec![[0.2, 0.0, 0.0], [1.0, 0.0, 0.0]]);
    }

    #[test]
    fn sixteen_bit_png_keeps_its_precision() {
        let img = ImageBuffer::from_fn(1, 1, |_, _| Rgb([1u16, 32768, 65535]));
        let bytes = encoded(&DynamicImage::ImageRgb16(img), ImageFormat::Png);
        let p = read_picture_bytes(Path::new("a.png"), &bytes, &budget()).unwrap();
        assert_eq!(p.bits_per_channel, 16);
        assert!((p.rgb[0][0] - 1.0 / 65535.0).abs() < 1e-9);
        assert!((p.rgb[0][1] - 32768.0 / 65535.0).abs() < 1e-7);
    }

    #[test]
    fn exr_reads_as_linear_light_beyond_one() {
        let img = ImageBuffer::from_fn(1, 2, |_, y| Rgb([4.5f32, 0.25, y as f32]));
        let bytes = encoded(&DynamicImage::ImageRgb32F(img), ImageFormat::OpenExr);
        let p = read_picture_bytes(Path::new("a.exr"), &bytes, &budget()).unwrap();
        assert_eq!(p.encoding, Encoding::LinearLight);
        assert_eq!(p.rgb, vec![[4.5, 0.25, 0.0], [4.5, 0.25, 1.0]]);
    }

    #[test]
    fn other_formats_and_garbage_are_errors_naming_the_file() {
        let img = ImageBuffer::from_fn(1, 1, |_, _| Rgb([0u8; 3]));
        let jpeg = encoded(&DynamicImage::ImageRgb8(img), ImageFormat::Jpeg);
        let err = read_picture_bytes(Path::new("photo.jpg"), &jpeg, &budget()).unwrap_err();
        assert!(matches!(err, PictureError::UnsupportedFormat { .. }));
        assert!(err.to_string().starts_with("photo.jpg: "));
        let mut png = encoded(
            &DynamicImage::ImageRgb8(ImageBuffer::from_fn(8, 8, |_, _| Rgb([9u8; 3]))),
            ImageFormat::Png,
        );
        png.truncate(png.len() / 2);
        let err = read_picture_bytes(Path::new("cut.png"), &png, &budget()).unwrap_err();
        assert!(err.to_string().starts_with("cut.png: "), "{err}");
        let err = read_picture(Path::new("/nonexistent/x.png")).unwrap_err();
        assert!(err.to_string().contains("does not exist"), "{err}");
    }
}
