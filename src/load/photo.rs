//! A site photograph for a montage or a calibration: JPEG, PNG or TIFF at 8 or 16 bits per
//! channel, with its EXIF orientation applied and its EXIF camera tags read.
//!
//! * **Untrusted input.** The `image` crate warns that its decoders may panic on hostile
//!   input, and its `max_alloc` limit is not enforced on the `into_decoder` path we need for
//!   the orientation (image-rs/image#3081). So the side lengths are checked against
//!   [`PhotoLimits`] from the header, the decoder's `total_bytes()` is compared with the
//!   memory budget before any pixel is decoded, and decoding and EXIF parsing run behind
//!   `catch_unwind`.
//! * **Orientation.** `decode()` does not apply EXIF orientation; a portrait phone photo
//!   would arrive sideways and a calibration would fit a rotated camera without an error.
//!   The orientation is applied here, so every pixel coordinate (control points, polygons,
//!   masks) is in the oriented photo: origin at the top-left corner, x right, y down.
//! * **Samples kept as coded.** [`Photo::codes`] holds the file's own integer codes, so a
//!   montage can write the untouched pixels back bit-identical; linear light is computed on
//!   demand ([`Photo::linear_rgb`]) with the sRGB curve.
//! * **Colour.** No ICC profile is applied. A profile is recognised as sRGB by its
//!   description tag (`desc`) containing "sRGB"; any other profile, or one whose description
//!   cannot be read, gives a warning that the photo is read as sRGB although it may not be.
//! * **EXIF** (kamadak-exif) is only a first guess at the camera: digital zoom, cropping and
//!   resizing invalidate its focal length tags (docs/montage.md).

use super::{image_guard, paths};
use crate::budget::{BudgetError, MemoryBudget};
use exif::{In, Tag, Value};
use image::{DynamicImage, ImageDecoder, ImageFormat, ImageReader};
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// How large a photo may be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PhotoLimits {
    /// Longest side in pixels (the renderer's own limit, `camera::MAX_IMAGE_SIDE`).
    pub max_side: u32,
    /// Largest decoded image, in bytes as the decoder lays it out (`total_bytes()`).
    pub max_decoded_bytes: u64,
}

impl Default for PhotoLimits {
    /// 32768 pixels a side and 1 GiB decoded: a 50 MP RGB16 TIFF (300 MB) fits, and so does
    /// its linear f32 copy (600 MB) beside it.
    fn default() -> Self {
        PhotoLimits {
            max_side: crate::camera::MAX_IMAGE_SIDE,
            max_decoded_bytes: 1 << 30,
        }
    }
}

/// The capture time as the camera wrote it: EXIF `DateTimeOriginal` (local time,
/// "YYYY:MM:DD HH:MM:SS") and, when present, `OffsetTimeOriginal` ("+02:00").
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CaptureTime {
    pub local: String,
    pub offset: Option<String>,
}

impl std::fmt::Display for CaptureTime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.offset {
            Some(offset) => write!(f, "{} {offset}", self.local),
            None => write!(f, "{} (no time zone recorded)", self.local),
        }
    }
}

/// The EXIF tags a montage or a calibration starts from. Every field is `None` when the tag
/// is missing, zero or unreadable.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PhotoExif {
    /// `FocalLength` [mm], the lens's real focal length.
    pub focal_mm: Option<f64>,
    /// `FocalLengthIn35mmFilm` [mm]: the focal length a 36 × 24 mm frame would need for
    /// the same diagonal field of view.
    pub focal_35mm_mm: Option<f64>,
    pub capture_time: Option<CaptureTime>,
    /// The EXIF orientation code 1–8 that was applied (1 when the file has none).
    pub orientation: u8,
}

/// A decoded photo, oriented, with its samples as the file coded them.
#[derive(Clone, Debug, PartialEq)]
pub struct Photo {
    pub path: PathBuf,
    pub width: u32,
    pub height: u32,
    /// 8 or 16: the codes lie in [0, 2^bits − 1].
    pub bits_per_channel: u32,
    /// RGB codes, row-major from the top-left pixel of the oriented photo. Grey photos are
    /// repeated into the three channels; alpha is dropped (with a warning if not opaque).
    pub codes: Vec<u16>,
    pub exif: PhotoExif,
    /// Things the reader could live with, each naming the file: a non-sRGB ICC profile, an
    /// unreadable EXIF block, a transparent pixel.
    pub warnings: Vec<String>,
}

impl Photo {
    /// The largest code: 255 or 65535.
    pub fn max_code(&self) -> u16 {
        ((1u32 << self.bits_per_channel) - 1) as u16
    }

    /// The codes of pixel (x, y).
    pub fn code_at(&self, x: u32, y: u32) -> [u16; 3] {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.codes[i], self.codes[i + 1], self.codes[i + 2]]
    }

    /// Linear-light RGB of every pixel (the sRGB curve undone; 1.0 = the largest code).
    pub fn linear_rgb(&self) -> Vec<[f32; 3]> {
        use rayon::prelude::*;
        let scale = 1.0 / f32::from(self.max_code());
        let eight_bit = self.bits_per_channel == 8;
        self.codes
            .par_chunks_exact(3)
            .map(|p| {
                [p[0], p[1], p[2]].map(|c| {
                    if eight_bit {
                        crate::srgb::decode_u8(c as u8)
                    } else {
                        crate::srgb::decode(f32::from(c) * scale)
                    }
                })
            })
            .collect()
    }
}

/// Why a photo could not be read; every message starts with the path.
#[derive(Debug, thiserror::Error)]
pub enum PhotoError {
    #[error("{path}: cannot read the photo: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: not a JPEG, PNG or TIFF photo (the format is detected from the file's bytes)")]
    UnsupportedFormat { path: PathBuf },
    #[error("{path}: the photo is {width} × {height} pixels; each side may be at most {max_side}")]
    TooLarge {
        path: PathBuf,
        width: u32,
        height: u32,
        max_side: u32,
    },
    #[error(
        "{path}: decoding the photo would take {bytes} bytes, more than the budget of {budget} bytes"
    )]
    OverBudget {
        path: PathBuf,
        bytes: u64,
        budget: u64,
    },
    #[error("{path}: the photo has zero width or height")]
    Empty { path: PathBuf },
    #[error(transparent)]
    Input(paths::InputError),
    #[error("{path}: {source}")]
    Budget {
        path: PathBuf,
        #[source]
        source: BudgetError,
    },
    #[error(
        "{path}: the photo has floating-point samples; a montage needs integer codes (8 or 16 bits)"
    )]
    FloatSamples { path: PathBuf },
    #[error("{path}: cannot decode the photo: {message}")]
    Decode { path: PathBuf, message: String },
}

/// Reads the photo at `path` under the default limits, charging `budget`.
pub fn read_photo(path: &Path, budget: &MemoryBudget) -> Result<Photo, PhotoError> {
    read_photo_with_limits(path, &PhotoLimits::default(), budget)
}

/// Reads the photo at `path` (format from its bytes, not its name), oriented.
pub fn read_photo_with_limits(
    path: &Path,
    limits: &PhotoLimits,
    budget: &MemoryBudget,
) -> Result<Photo, PhotoError> {
    // A compressed file is smaller than its pixels, so a file over the per-photo limit would
    // decode over it too; refuse it before reading it into memory.
    let bytes = read_photo_file(path, limits, budget)?;
    read_photo_bytes(path, bytes, limits, budget)
}

fn read_photo_file(
    path: &Path,
    limits: &PhotoLimits,
    budget: &MemoryBudget,
) -> Result<Vec<u8>, PhotoError> {
    let input = paths::Input::named("the photo", limits.max_decoded_bytes);
    paths::read_input(path, &input, budget).map_err(|e| match e {
        paths::InputError::TooLarge { size, limit, .. } => PhotoError::OverBudget {
            path: path.to_owned(),
            bytes: size,
            budget: limit,
        },
        e => PhotoError::Input(e),
    })
}

/// What a photo's header says: its size after the EXIF orientation, and its EXIF tags.
#[derive(Clone, Debug, PartialEq)]
pub struct PhotoHeader {
    pub width: u32,
    pub height: u32,
    pub exif: PhotoExif,
    /// A damaged EXIF block, each naming the file.
    pub warnings: Vec<String>,
}

/// The photo's oriented size and EXIF tags, from its header: no pixel is decoded, so a
/// calibration never pays for the pixels it does not look at.
pub fn read_photo_header(path: &Path, budget: &MemoryBudget) -> Result<PhotoHeader, PhotoError> {
    let limits = PhotoLimits::default();
    let bytes = read_photo_file(path, &limits, budget)?;
    let probe = probe_photo(path, &bytes, &limits)?;
    let mut warnings = Vec::new();
    let raw_exif = match probe.format {
        ImageFormat::Tiff => Some(bytes.clone()),
        _ => {
            let reader = ImageReader::with_format(std::io::Cursor::new(&bytes[..]), probe.format);
            let exif = panic::catch_unwind(AssertUnwindSafe(|| {
                reader
                    .into_decoder()
                    .ok()
                    .and_then(|mut d| d.exif_metadata().ok().flatten())
            }));
            exif.ok().flatten()
        }
    };
    let mut exif = PhotoExif {
        orientation: 0,
        ..Default::default()
    };
    if let Some(raw) = raw_exif {
        read_exif_into(path, probe.format, None, raw, &mut exif, &mut warnings);
    }
    if exif.orientation == 0 {
        exif.orientation = 1;
    }
    let orientation = exif.orientation;
    let (width, height) = if (5..=8).contains(&orientation) {
        (probe.height, probe.width)
    } else {
        (probe.width, probe.height)
    };
    Ok(PhotoHeader {
        width,
        height,
        exif,
        warnings,
    })
}

/// Decodes a photo held in memory; `path` only names it in errors and warnings.
pub fn read_photo_bytes(
    path: &Path,
    bytes: Vec<u8>,
    limits: &PhotoLimits,
    budget: &MemoryBudget,
) -> Result<Photo, PhotoError> {
    let guarded = panic::catch_unwind(AssertUnwindSafe(|| decode(path, bytes, limits, budget)));
    guarded.map_err(|payload| PhotoError::Decode {
        path: path.to_owned(),
        message: format!(
            "the decoder failed unexpectedly: {}",
            super::panic_message(payload.as_ref())
        ),
    })?
}

/// The header of a photo, checked against the limits: no pixel decoded yet.
fn probe_photo(
    path: &Path,
    bytes: &[u8],
    limits: &PhotoLimits,
) -> Result<image_guard::Probe, PhotoError> {
    let probe = image_guard::probe(
        path,
        bytes,
        &[ImageFormat::Jpeg, ImageFormat::Png, ImageFormat::Tiff],
        "a JPEG, PNG or TIFF photo",
    )
    .map_err(|e| guard_error(path, e))?;
    if probe.width == 0 || probe.height == 0 {
        return Err(PhotoError::Empty {
            path: path.to_owned(),
        });
    }
    if probe.width > limits.max_side || probe.height > limits.max_side {
        return Err(PhotoError::TooLarge {
            path: path.to_owned(),
            width: probe.width,
            height: probe.height,
            max_side: limits.max_side,
        });
    }
    if probe.decoded_bytes > limits.max_decoded_bytes {
        return Err(PhotoError::OverBudget {
            path: path.to_owned(),
            bytes: probe.decoded_bytes,
            budget: limits.max_decoded_bytes,
        });
    }
    Ok(probe)
}

fn guard_error(path: &Path, e: image_guard::ImageGuardError) -> PhotoError {
    use image_guard::ImageGuardError as G;
    match e {
        G::UnsupportedFormat { .. } => PhotoError::UnsupportedFormat {
            path: path.to_owned(),
        },
        G::Empty { .. } => PhotoError::Empty {
            path: path.to_owned(),
        },
        G::Budget { source, .. } => PhotoError::Budget {
            path: path.to_owned(),
            source,
        },
        G::TooLarge { width, height, .. } => PhotoError::TooLarge {
            path: path.to_owned(),
            width,
            height,
            max_side: crate::camera::MAX_IMAGE_SIDE,
        },
        G::Decode { message, .. } => PhotoError::Decode {
            path: path.to_owned(),
            message,
        },
    }
}

/// Bytes per pixel the photo keeps after decoding: three 16-bit codes.
const CODE_BYTES_PER_PIXEL: u64 = 6;

fn decode(
    path: &Path,
    bytes: Vec<u8>,
    limits: &PhotoLimits,
    budget: &MemoryBudget,
) -> Result<Photo, PhotoError> {
    let probe = probe_photo(path, &bytes, limits)?;
    // The decoder's buffer and the codes kept: charged before any pixel is decoded.
    probe
        .admit(
            path,
            "photo",
            &image_guard::ImageLimits {
                max_side: limits.max_side,
                max_pixels: u64::MAX,
            },
            CODE_BYTES_PER_PIXEL,
            budget,
        )
        .map_err(|e| guard_error(path, e))?;
    let decoded =
        image_guard::decode(path, &bytes, &probe, "photo").map_err(|e| guard_error(path, e))?;
    let mut warnings = decoded.warnings;
    let orientation = decoded.orientation;
    let icc = decoded.icc_profile;
    if let Some(warning) = icc.as_deref().and_then(icc_warning) {
        warnings.push(format!("{}: {warning}", path.display()));
    }
    let mut image = decoded.image;
    image.apply_orientation(orientation);
    // The TIFF decoder does not hand out its EXIF block, but a TIFF file *is* a TIFF
    // structure that kamadak-exif reads whole.
    let raw_exif = match probe.format {
        ImageFormat::Tiff => Some(bytes),
        _ => {
            drop(bytes);
            decoded.exif
        }
    };
    let mut exif = PhotoExif {
        orientation: orientation.to_exif(),
        ..Default::default()
    };
    if let Some(raw) = raw_exif {
        read_exif_into(
            path,
            probe.format,
            Some(icc.is_some()),
            raw,
            &mut exif,
            &mut warnings,
        );
    }
    let (width, height) = (image.width(), image.height());
    let (bits_per_channel, codes, transparent) = codes_of(path, image)?;
    if transparent {
        warnings.push(format!(
            "{}: the photo has transparent pixels; the alpha channel is ignored",
            path.display()
        ));
    }
    Ok(Photo {
        path: path.to_owned(),
        width,
        height,
        bits_per_channel,
        codes,
        exif,
        warnings,
    })
}

/// Reads the EXIF tags into `exif`, with a warning for a damaged or unreadable block.
/// `has_icc` is whether the photo embeds an ICC profile (`None`: not known, from a header
/// read), for the "uncalibrated colour space" hint. When the block carries an orientation
/// and `exif.orientation` is still unset (a header read), it is taken from the block.
fn read_exif_into(
    path: &Path,
    format: ImageFormat,
    has_icc: Option<bool>,
    raw: Vec<u8>,
    exif: &mut PhotoExif,
    warnings: &mut Vec<String>,
) {
    let guarded = panic::catch_unwind(AssertUnwindSafe(|| read_exif_tags(raw)));
    let Ok(result) = guarded else {
        warnings.push(format!(
            "{}: the EXIF block cannot be read (the parser failed); no focal length or capture time from it",
            path.display()
        ));
        return;
    };
    match result {
        Ok((tags, damage)) => {
            exif.focal_mm = tags.focal_mm;
            exif.focal_35mm_mm = tags.focal_35mm_mm;
            exif.capture_time = tags.capture_time;
            if exif.orientation == 0 {
                exif.orientation = tags.orientation.unwrap_or(1);
            }
            // A TIFF's own structure is read as EXIF too; its damage is the decoder's
            // business, not a word about EXIF.
            if let Some(damage) = damage.filter(|_| format != ImageFormat::Tiff) {
                warnings.push(format!(
                    "{}: the EXIF block is damaged ({damage}); only the tags before the \
                     damage are used",
                    path.display()
                ));
            }
            if tags.colour_space_uncalibrated && has_icc == Some(false) {
                warnings.push(format!(
                    "{}: EXIF ColorSpace says \"uncalibrated\" (often Adobe RGB) and no ICC \
                     profile is embedded; the photo is read as sRGB",
                    path.display()
                ));
            }
        }
        // A TIFF without EXIF tags is normal; an unreadable EXIF block elsewhere is
        // worth a word, since the focal length was expected from it.
        Err(_) if format == ImageFormat::Tiff => {}
        Err(e) => warnings.push(format!(
            "{}: the EXIF block cannot be read ({e}); no focal length or capture time from it",
            path.display()
        )),
    }
}

/// Of an oriented `width × height` photo, the side that lay along the sensor's width: the
/// orientations 5–8 turn the image by a quarter turn.
fn side_along_sensor_width(width: u32, height: u32, orientation: u8) -> u32 {
    if (5..=8).contains(&orientation) {
        height
    } else {
        width
    }
}

/// Bits per channel, RGB codes and whether any pixel was not opaque.
fn codes_of(path: &Path, image: DynamicImage) -> Result<(u32, Vec<u16>, bool), PhotoError> {
    fn rgb<const N: usize, T: Copy + Into<u16>>(samples: &[T], max: u16) -> (Vec<u16>, bool) {
        let mut transparent = false;
        let mut codes = Vec::with_capacity(samples.len() / N * 3);
        for p in samples.chunks_exact(N) {
            match N {
                1 | 2 => codes.extend([p[0].into(); 3]),
                _ => codes.extend([p[0].into(), p[1].into(), p[2].into()]),
            }
            if (N == 2 || N == 4) && p[N - 1].into() != max {
                transparent = true;
            }
        }
        (codes, transparent)
    }
    let (bits, (codes, transparent)) = match &image {
        DynamicImage::ImageLuma8(i) => (8, rgb::<1, u8>(i.as_raw(), 255)),
        DynamicImage::ImageLumaA8(i) => (8, rgb::<2, u8>(i.as_raw(), 255)),
        DynamicImage::ImageRgb8(i) => (8, rgb::<3, u8>(i.as_raw(), 255)),
        DynamicImage::ImageRgba8(i) => (8, rgb::<4, u8>(i.as_raw(), 255)),
        DynamicImage::ImageLuma16(i) => (16, rgb::<1, u16>(i.as_raw(), u16::MAX)),
        DynamicImage::ImageLumaA16(i) => (16, rgb::<2, u16>(i.as_raw(), u16::MAX)),
        DynamicImage::ImageRgb16(i) => (16, rgb::<3, u16>(i.as_raw(), u16::MAX)),
        DynamicImage::ImageRgba16(i) => (16, rgb::<4, u16>(i.as_raw(), u16::MAX)),
        _ => {
            return Err(PhotoError::FloatSamples {
                path: path.to_owned(),
            });
        }
    };
    Ok((bits, codes, transparent))
}

/// The EXIF tags [`PhotoExif`] keeps, and one colour hint.
struct ExifTags {
    focal_mm: Option<f64>,
    focal_35mm_mm: Option<f64>,
    capture_time: Option<CaptureTime>,
    colour_space_uncalibrated: bool,
    /// The Orientation tag (1–8), where present and valid.
    orientation: Option<u8>,
}

/// Parses a raw EXIF (TIFF-structured) block. A partly damaged block still gives the tags
/// that could be read, with the first problem met.
fn read_exif_tags(raw: Vec<u8>) -> Result<(ExifTags, Option<String>), exif::Error> {
    let reader = {
        let mut r = exif::Reader::new();
        r.continue_on_error(true);
        r
    };
    let (exif, damage) = match reader.read_raw(raw) {
        Ok(exif) => (exif, None),
        Err(exif::Error::PartialResult(partial)) => {
            let (exif, errors) = partial.into_inner();
            (exif, errors.first().map(ToString::to_string))
        }
        Err(e) => return Err(e),
    };
    let field = |tag| exif.get_field(tag, In::PRIMARY).map(|f| &f.value);
    let positive = |v: f64| (v.is_finite() && v > 0.0).then_some(v);
    let focal_mm = match field(Tag::FocalLength) {
        Some(Value::Rational(v)) if !v.is_empty() && v[0].denom != 0 => positive(v[0].to_f64()),
        _ => None,
    };
    // Zero means "unknown" (EXIF 2.3, FocalLengthIn35mmFilm).
    let focal_35mm_mm = field(Tag::FocalLengthIn35mmFilm)
        .and_then(|v| v.get_uint(0))
        .and_then(|v| positive(f64::from(v)));
    let ascii = |tag| match field(tag) {
        Some(Value::Ascii(v)) if !v.is_empty() => {
            let text = String::from_utf8_lossy(&v[0]).trim().to_owned();
            (!text.is_empty()).then_some(text)
        }
        _ => None,
    };
    let capture_time = ascii(Tag::DateTimeOriginal).map(|local| CaptureTime {
        local,
        offset: ascii(Tag::OffsetTimeOriginal),
    });
    let colour_space_uncalibrated =
        field(Tag::ColorSpace).and_then(|v| v.get_uint(0)) == Some(0xFFFF);
    let orientation = field(Tag::Orientation)
        .and_then(|v| v.get_uint(0))
        .filter(|o| (1..=8).contains(o))
        .map(|o| o as u8);
    Ok((
        ExifTags {
            focal_mm,
            focal_35mm_mm,
            capture_time,
            colour_space_uncalibrated,
            orientation,
        },
        damage,
    ))
}

/// The warning for an embedded ICC profile, or `None` when its description names sRGB.
fn icc_warning(profile: &[u8]) -> Option<String> {
    match icc_description(profile) {
        Some(d) if d.to_ascii_lowercase().contains("srgb") => None,
        Some(d) => Some(format!(
            "the photo carries the ICC profile \"{d}\", which is not sRGB; it is not applied, so \
             colours are read as if sRGB (convert the photo to sRGB first for a faithful montage)"
        )),
        None => Some(
            "the photo carries an ICC profile whose description cannot be read, so it is not \
             verified to be sRGB; it is not applied"
                .to_owned(),
        ),
    }
}

/// The text of an ICC profile's description tag (`desc`): ICC v2's `textDescriptionType`
/// (ASCII) or ICC v4's `multiLocalizedUnicodeType` (`mluc`, UTF-16BE, first record).
/// ICC.1:2010 §7.3 (tag table: count at byte 128, then 12-byte entries) and §10.13.
pub fn icc_description(profile: &[u8]) -> Option<String> {
    let be32 = |at: usize| -> Option<usize> {
        let b = profile.get(at..at.checked_add(4)?)?;
        Some(u32::from_be_bytes([b[0], b[1], b[2], b[3]]) as usize)
    };
    let count = be32(128)?;
    let (offset, size) = (0..count.min(1024)).find_map(|i| {
        let entry = 132 + 12 * i;
        (profile.get(entry..entry + 4)? == b"desc")
            .then(|| Some((be32(entry + 4)?, be32(entry + 8)?)))?
    })?;
    let tag = profile.get(offset..offset.checked_add(size)?)?;
    let text = match tag.get(0..4)? {
        b"desc" => {
            let length = be32(offset + 8)?;
            let ascii = tag.get(12..12usize.checked_add(length)?)?;
            String::from_utf8_lossy(ascii)
                .trim_end_matches('\0')
                .to_owned()
        }
        b"mluc" => {
            let records = be32(offset + 8)?;
            if records == 0 {
                return None;
            }
            let length = be32(offset + 16 + 4)?;
            let start = be32(offset + 16 + 8)?;
            let utf16 = tag.get(start..start.checked_add(length)?)?;
            let units: Vec<u16> = utf16
                .chunks_exact(2)
                .map(|c| u16::from_be_bytes([c[0], c[1]]))
                .collect();
            String::from_utf16_lossy(&units)
                .trim_end_matches('\0')
                .to_owned()
        }
        _ => return None,
    };
    let text = text.trim().to_owned();
    (!text.is_empty()).then_some(text)
}

/// The focal length in pixels that the EXIF tags suggest for a `width × height` oriented
/// photo, as a starting value for a calibration:
///
/// * with the sensor width: f_px = f_mm · W_sensor_px / sensor_width_mm, where W_sensor_px
///   is the side that lay along the sensor's width (the oriented height after a quarter
///   turn, orientations 5–8);
/// * else from the 35 mm equivalent, defined on the diagonal (43.27 mm for 36 × 24 mm):
///   f_px = f35 · hypot(W, H) / 43.27, which needs no sensor size and is invariant to the
///   orientation.
///
/// `None` when the tags needed are missing. Digital zoom, cropping and resizing all make
/// these values wrong (docs/montage.md): they are a first guess, never the answer.
pub fn photo_focal_px(
    exif: &PhotoExif,
    width: u32,
    height: u32,
    sensor_width_mm: Option<f64>,
) -> Option<f64> {
    const FULL_FRAME_DIAGONAL_MM: f64 = 43.266_615_305_567_87; // hypot(36, 24)
    if let (Some(f_mm), Some(sensor)) = (exif.focal_mm, sensor_width_mm)
        && sensor.is_finite()
        && sensor > 0.0
    {
        let along_sensor_width = side_along_sensor_width(width, height, exif.orientation);
        return Some(f_mm * f64::from(along_sensor_width) / sensor);
    }
    exif.focal_35mm_mm
        .map(|f35| f35 * f64::from(width).hypot(f64::from(height)) / FULL_FRAME_DIAGONAL_MM)
}

#[cfg(test)]
mod tests {
    use super::*;
    use exif::experimental::Writer;
    use exif::{Field, Rational};
    use image::codecs::jpeg::JpegEncoder;
    use image::codecs::png::PngEncoder;
    use image::{ExtendedColorType, ImageBuffer, ImageEncoder, Rgb};

    fn exif_block(fields: &[Field]) -> Vec<u8> {
        let mut writer = Writer::new();
        for f in fields {
            writer.push_field(f);
        }
        let mut out = std::io::Cursor::new(Vec::new());
        writer.write(&mut out, false).unwrap();
        out.into_inner()
    }

    fn field(tag: Tag, value: Value) -> Field {
        Field {
            tag,
            ifd_num: In::PRIMARY,
            value,
        }
    }

    fn orientation_field(code: u16) -> Field {
        field(Tag::Orientation, Value::Short(vec![code]))
    }

    /// A 3 × 2 RGB8 image whose every pixel differs: (x, y) → (10 + 40x, 100 + 50y, 7).
    fn asymmetric() -> ImageBuffer<Rgb<u8>, Vec<u8>> {
        ImageBuffer::from_fn(3, 2, |x, y| Rgb([10 + 40 * x as u8, 100 + 50 * y as u8, 7]))
    }

    fn png_with(
        image: &ImageBuffer<Rgb<u8>, Vec<u8>>,
        exif: Option<Vec<u8>>,
        icc: Option<Vec<u8>>,
    ) -> Vec<u8> {
        let mut bytes = Vec::new();
        let mut encoder = PngEncoder::new(&mut bytes);
        if let Some(e) = exif {
            encoder.set_exif_metadata(e).unwrap();
        }
        if let Some(p) = icc {
            encoder.set_icc_profile(p).unwrap();
        }
        encoder
            .write_image(
                image.as_raw(),
                image.width(),
                image.height(),
                ExtendedColorType::Rgb8,
            )
            .unwrap();
        bytes
    }

    fn read(name: &str, bytes: Vec<u8>) -> Result<Photo, PhotoError> {
        read_photo_bytes(
            Path::new(name),
            bytes,
            &PhotoLimits::default(),
            &MemoryBudget::new(1 << 30),
        )
    }

    #[test]
    fn eight_bit_png_keeps_its_codes() {
        let image = asymmetric();
        let photo = read("p.png", png_with(&image, None, None)).unwrap();
        assert_eq!(
            (photo.width, photo.height, photo.bits_per_channel),
            (3, 2, 8)
        );
        let expected: Vec<u16> = image.as_raw().iter().map(|&c| u16::from(c)).collect();
        assert_eq!(photo.codes, expected);
        assert_eq!(photo.exif.orientation, 1);
        assert!(photo.warnings.is_empty(), "{:?}", photo.warnings);
        // Linear light is the sRGB curve of code / 255.
        let linear = photo.linear_rgb();
        assert_eq!(linear[5][0], crate::srgb::decode(90.0 / 255.0));
    }

    #[test]
    fn sixteen_bit_tiff_keeps_its_codes() {
        let image: ImageBuffer<Rgb<u16>, Vec<u16>> = ImageBuffer::from_fn(4, 3, |x, y| {
            Rgb([1 + 1000 * x as u16, 65535 - y as u16, 12345])
        });
        let mut bytes = Vec::new();
        DynamicImage::ImageRgb16(image.clone())
            .write_to(&mut std::io::Cursor::new(&mut bytes), ImageFormat::Tiff)
            .unwrap();
        let photo = read("p.tif", bytes).unwrap();
        assert_eq!(
            (photo.width, photo.height, photo.bits_per_channel),
            (4, 3, 16)
        );
        assert_eq!(photo.codes, image.as_raw().clone());
        assert_eq!(photo.max_code(), 65535);
        let linear = photo.linear_rgb();
        assert_eq!(linear[0][1], 1.0);
    }

    /// A TIFF carries its EXIF tags in its own structure, and its orientation in the main
    /// IFD: a 2 × 1 RGB8 strip written by kamadak-exif's writer, turned by 180° (code 3).
    #[test]
    fn tiff_exif_tags_and_orientation_are_read_from_the_file_itself() {
        let tiff_fields = [
            field(Tag::ImageWidth, Value::Long(vec![2])),
            field(Tag::ImageLength, Value::Long(vec![1])),
            field(Tag::BitsPerSample, Value::Short(vec![8, 8, 8])),
            field(Tag::Compression, Value::Short(vec![1])),
            field(Tag::PhotometricInterpretation, Value::Short(vec![2])),
            field(Tag::SamplesPerPixel, Value::Short(vec![3])),
            field(Tag::RowsPerStrip, Value::Long(vec![1])),
            field(Tag::PlanarConfiguration, Value::Short(vec![1])),
            orientation_field(3),
            field(
                Tag::FocalLength,
                Value::Rational(vec![Rational { num: 50, denom: 1 }]),
            ),
        ];
        let strip: &[u8] = &[200, 10, 20, 30, 40, 250];
        let strips = [strip];
        let mut writer = Writer::new();
        for f in &tiff_fields {
            writer.push_field(f);
        }
        writer.set_strips(&strips, In::PRIMARY);
        let mut out = std::io::Cursor::new(Vec::new());
        writer.write(&mut out, true).unwrap();
        let photo = read("site.tif", out.into_inner()).unwrap();
        assert_eq!(
            (photo.width, photo.height, photo.exif.orientation),
            (2, 1, 3)
        );
        assert_eq!(photo.exif.focal_mm, Some(50.0));
        assert_eq!(photo.codes, vec![30, 40, 250, 200, 10, 20]);
        assert!(photo.warnings.is_empty(), "{:?}", photo.warnings);
    }

    #[test]
    fn grey_png_is_repeated_into_rgb() {
        let grey: ImageBuffer<image::Luma<u16>, Vec<u16>> =
            ImageBuffer::from_fn(2, 1, |x, _| image::Luma([if x == 0 { 3 } else { 60000 }]));
        let mut bytes = Vec::new();
        DynamicImage::ImageLuma16(grey)
            .write_to(&mut std::io::Cursor::new(&mut bytes), ImageFormat::Png)
            .unwrap();
        let photo = read("g.png", bytes).unwrap();
        assert_eq!(photo.codes, vec![3, 3, 3, 60000, 60000, 60000]);
    }

    /// EXIF orientation 6 ("rotate 90° clockwise to view"): stored pixel (x, y) of a W × H
    /// image lands at (H − 1 − y, x) of the H × W oriented photo.
    #[test]
    fn exif_orientation_six_turns_the_photo_clockwise() {
        let image = asymmetric();
        let exif = exif_block(&[orientation_field(6)]);
        let photo = read("turned.png", png_with(&image, Some(exif), None)).unwrap();
        assert_eq!((photo.width, photo.height), (2, 3));
        assert_eq!(photo.exif.orientation, 6);
        for y in 0..2 {
            for x in 0..3 {
                let stored = image.get_pixel(x, y).0.map(u16::from);
                assert_eq!(photo.code_at(1 - y, x), stored, "stored ({x}, {y})");
            }
        }
    }

    #[test]
    fn exif_orientation_eight_turns_a_jpeg_counter_clockwise() {
        // Flat colour blocks survive JPEG's loss: left half red, right half blue, 32 × 16.
        let image: ImageBuffer<Rgb<u8>, Vec<u8>> = ImageBuffer::from_fn(32, 16, |x, _| {
            if x < 16 {
                Rgb([220, 20, 20])
            } else {
                Rgb([20, 20, 220])
            }
        });
        let mut bytes = Vec::new();
        let mut encoder = JpegEncoder::new_with_quality(&mut bytes, 95);
        encoder
            .set_exif_metadata(exif_block(&[orientation_field(8)]))
            .unwrap();
        encoder
            .write_image(image.as_raw(), 32, 16, ExtendedColorType::Rgb8)
            .unwrap();
        let photo = read("p.jpg", bytes).unwrap();
        assert_eq!(
            (photo.width, photo.height, photo.exif.orientation),
            (16, 32, 8)
        );
        // Orientation 8 (rotate 90° counter-clockwise to view): the stored left half ends up
        // at the bottom.
        let bottom = photo.code_at(8, 28);
        let top = photo.code_at(8, 3);
        assert!(bottom[0] > 180 && bottom[2] < 60, "{bottom:?}");
        assert!(top[2] > 180 && top[0] < 60, "{top:?}");
    }

    #[test]
    fn exif_focal_lengths_and_capture_time_are_read() {
        let fields = [
            field(
                Tag::FocalLength,
                Value::Rational(vec![Rational {
                    num: 245,
                    denom: 10,
                }]),
            ),
            field(Tag::FocalLengthIn35mmFilm, Value::Short(vec![36])),
            field(
                Tag::DateTimeOriginal,
                Value::Ascii(vec![b"2026:06:14 10:22:03".to_vec()]),
            ),
            field(
                Tag::OffsetTimeOriginal,
                Value::Ascii(vec![b"+02:00".to_vec()]),
            ),
        ];
        let photo = read(
            "e.png",
            png_with(&asymmetric(), Some(exif_block(&fields)), None),
        )
        .unwrap();
        assert_eq!(photo.exif.focal_mm, Some(24.5));
        assert_eq!(photo.exif.focal_35mm_mm, Some(36.0));
        let time = photo.exif.capture_time.clone().unwrap();
        assert_eq!(time.local, "2026:06:14 10:22:03");
        assert_eq!(time.offset.as_deref(), Some("+02:00"));
        assert_eq!(time.to_string(), "2026:06:14 10:22:03 +02:00");
    }

    #[test]
    fn a_zero_35mm_focal_length_means_unknown() {
        let fields = [field(Tag::FocalLengthIn35mmFilm, Value::Short(vec![0]))];
        let photo = read(
            "z.png",
            png_with(&asymmetric(), Some(exif_block(&fields)), None),
        )
        .unwrap();
        assert_eq!(photo.exif.focal_35mm_mm, None);
    }

    #[test]
    fn damaged_exif_is_a_warning_not_an_error() {
        let photo = read(
            "d.png",
            png_with(&asymmetric(), Some(b"MM\0*garbage".to_vec()), None),
        )
        .unwrap();
        assert_eq!(photo.exif.focal_mm, None);
        assert_eq!(photo.warnings.len(), 1, "{:?}", photo.warnings);
        assert!(
            photo.warnings[0].starts_with("d.png: the EXIF block"),
            "{:?}",
            photo.warnings
        );
    }

    /// A minimal ICC profile: header, a one-entry tag table, and a `desc` tag in the v2
    /// (`textDescriptionType`) or v4 (`mluc`) layout.
    fn icc_profile(description: &str, v4: bool) -> Vec<u8> {
        let mut tag = Vec::new();
        if v4 {
            let utf16: Vec<u8> = description
                .encode_utf16()
                .flat_map(u16::to_be_bytes)
                .collect();
            tag.extend(b"mluc\0\0\0\0");
            tag.extend(1u32.to_be_bytes()); // one record
            tag.extend(12u32.to_be_bytes()); // record size
            tag.extend(b"enUS");
            tag.extend((utf16.len() as u32).to_be_bytes());
            tag.extend(28u32.to_be_bytes()); // offset from the tag's start
            tag.extend(utf16);
        } else {
            tag.extend(b"desc\0\0\0\0");
            tag.extend((description.len() as u32 + 1).to_be_bytes());
            tag.extend(description.as_bytes());
            tag.push(0);
        }
        let mut profile = vec![0u8; 128];
        profile.extend(1u32.to_be_bytes());
        profile.extend(b"desc");
        profile.extend(144u32.to_be_bytes());
        profile.extend((tag.len() as u32).to_be_bytes());
        profile.extend(tag);
        let size = profile.len() as u32;
        profile[0..4].copy_from_slice(&size.to_be_bytes());
        profile[36..40].copy_from_slice(b"acsp");
        profile
    }

    #[test]
    fn icc_descriptions_are_read_in_both_layouts() {
        assert_eq!(
            icc_description(&icc_profile("sRGB IEC61966-2.1", false)).as_deref(),
            Some("sRGB IEC61966-2.1")
        );
        assert_eq!(
            icc_description(&icc_profile("Display P3", true)).as_deref(),
            Some("Display P3")
        );
        assert_eq!(icc_description(&[0u8; 100]), None);
        assert_eq!(icc_description(&icc_profile("x", false)[..150]), None);
    }

    #[test]
    fn a_non_srgb_profile_is_reported_and_an_srgb_one_is_not() {
        let p3 = read(
            "p3.png",
            png_with(&asymmetric(), None, Some(icc_profile("Display P3", true))),
        )
        .unwrap();
        assert_eq!(p3.warnings.len(), 1, "{:?}", p3.warnings);
        assert!(p3.warnings[0].starts_with("p3.png: ") && p3.warnings[0].contains("Display P3"));
        let srgb = read(
            "s.png",
            png_with(
                &asymmetric(),
                None,
                Some(icc_profile("sRGB built-in", false)),
            ),
        )
        .unwrap();
        assert!(srgb.warnings.is_empty(), "{:?}", srgb.warnings);
    }

    #[test]
    fn limits_refuse_from_the_header() {
        let image: ImageBuffer<Rgb<u8>, Vec<u8>> = ImageBuffer::from_pixel(40, 10, Rgb([1, 2, 3]));
        let bytes = png_with(&image, None, None);
        let narrow = PhotoLimits {
            max_side: 32,
            ..Default::default()
        };
        let err = read_photo_bytes(
            Path::new("wide.png"),
            bytes.clone(),
            &narrow,
            &MemoryBudget::new(1 << 30),
        )
        .unwrap_err();
        assert!(
            matches!(
                err,
                PhotoError::TooLarge {
                    width: 40,
                    height: 10,
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().starts_with("wide.png: "));
        // 40 × 10 RGB8 decodes to 1200 bytes.
        let small = PhotoLimits {
            max_decoded_bytes: 1199,
            ..Default::default()
        };
        let err = read_photo_bytes(
            Path::new("big.png"),
            bytes.clone(),
            &small,
            &MemoryBudget::new(1 << 30),
        )
        .unwrap_err();
        assert!(
            matches!(err, PhotoError::OverBudget { bytes: 1200, .. }),
            "{err}"
        );
        let exact = PhotoLimits {
            max_decoded_bytes: 1200,
            ..Default::default()
        };
        assert!(
            read_photo_bytes(
                Path::new("ok.png"),
                bytes,
                &exact,
                &MemoryBudget::new(1 << 30)
            )
            .is_ok()
        );
    }

    #[test]
    fn bad_files_are_errors_naming_the_file() {
        let err = read("notes.txt", b"hello, not a photo".to_vec()).unwrap_err();
        assert!(matches!(err, PhotoError::UnsupportedFormat { .. }), "{err}");
        assert!(err.to_string().starts_with("notes.txt: "));
        let mut cut = png_with(
            &ImageBuffer::from_pixel(64, 64, Rgb([9u8, 9, 9])),
            None,
            None,
        );
        cut.truncate(cut.len() / 2);
        let err = read("cut.png", cut).unwrap_err();
        assert!(err.to_string().starts_with("cut.png: "), "{err}");
        let err = read_photo(
            Path::new("/nonexistent/site.jpg"),
            &MemoryBudget::new(1 << 30),
        )
        .unwrap_err();
        assert!(err.to_string().contains("does not exist"), "{err}");
        let float = DynamicImage::ImageRgb32F(ImageBuffer::from_pixel(2, 2, Rgb([0.5f32; 3])));
        let mut tiff = Vec::new();
        float
            .write_to(&mut std::io::Cursor::new(&mut tiff), ImageFormat::Tiff)
            .unwrap();
        let err = read("float.tif", tiff).unwrap_err();
        assert!(matches!(err, PhotoError::FloatSamples { .. }), "{err}");
    }

    #[test]
    fn focal_px_from_the_sensor_width_and_from_the_35mm_equivalent() {
        let exif = PhotoExif {
            focal_mm: Some(24.0),
            focal_35mm_mm: Some(36.0),
            orientation: 1,
            ..Default::default()
        };
        // 24 mm on a 36 mm wide sensor over 6000 px: 4000 px.
        let f = photo_focal_px(&exif, 6000, 4000, Some(36.0)).unwrap();
        assert!((f - 4000.0).abs() < 1e-9);
        // The 35 mm equivalent over the diagonal: 36 · hypot(6000, 4000) / hypot(36, 24) =
        // 6000 · 36/36 = 6000 px exactly, since 6000 × 4000 has the 36 × 24 shape.
        let f = photo_focal_px(&exif, 6000, 4000, None).unwrap();
        assert!((f - 6000.0).abs() < 1e-9);
        // A quarter-turned photo: the sensor's width is the oriented height.
        let turned = PhotoExif {
            orientation: 6,
            ..exif.clone()
        };
        let f = photo_focal_px(&turned, 4000, 6000, Some(36.0)).unwrap();
        assert!((f - 4000.0).abs() < 1e-9);
        assert_eq!(
            photo_focal_px(&PhotoExif::default(), 100, 100, Some(36.0)),
            None
        );
    }
}
