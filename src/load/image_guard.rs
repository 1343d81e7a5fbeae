//! The one guarded decoder of every image the program reads: photo, mask, texture, albedo
//! map, and the pictures `diff` compares.
//!
//! A few hundred bytes of header can claim 16384 × 16384 pixels, and an EXR can declare a
//! huge display window around a one-pixel data window. So an image is never decoded on the
//! word of its size alone:
//!
//! 1. [`probe`] reads only the header: the format (from the bytes, not the name), the size
//!    (an EXR's *data window*, the pixels it actually holds) and the bytes the decoder will
//!    allocate;
//! 2. [`Probe::admit`] checks the sides and the pixel count against [`ImageLimits`] and
//!    charges the run's [`MemoryBudget`] for the decoder's buffer *and* what the caller will
//!    keep per pixel after converting it — before any pixel is decoded;
//! 3. [`decode`] decodes behind `catch_unwind` (the `image` crate warns that its decoders may
//!    panic on hostile input), EXR through the `exr` crate over its data window only, and
//!    reports a JPEG cut short, which the decoder silently fills with grey.

use crate::budget::{BudgetError, MemoryBudget};
use image::{DynamicImage, ImageDecoder, ImageFormat, ImageReader, Limits};
use std::io::Cursor;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// Why an image was not decoded. Every message starts with the path.
#[derive(Debug, thiserror::Error)]
pub enum ImageGuardError {
    /// The bytes are none of the formats accepted here.
    #[error("{path}: not {expected} (the format is detected from the file's bytes)")]
    UnsupportedFormat {
        path: PathBuf,
        /// "a PNG or OpenEXR image", …
        expected: &'static str,
    },
    #[error("{path}: the image has zero width or height")]
    Empty { path: PathBuf },
    #[error("{path}: the {what} is {width} × {height} pixels; {limit}")]
    TooLarge {
        path: PathBuf,
        what: &'static str,
        width: u32,
        height: u32,
        /// The limit in words: "each side may be at most 16384 pixels", …
        limit: String,
    },
    #[error("{path}: {source}")]
    Budget {
        path: PathBuf,
        #[source]
        source: BudgetError,
    },
    #[error("{path}: cannot decode the {what}: {message}")]
    Decode {
        path: PathBuf,
        what: &'static str,
        message: String,
    },
}

/// Size limits of one kind of image, checked from the header.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ImageLimits {
    /// Longest side in pixels.
    pub max_side: u32,
    /// Most pixels (width × height).
    pub max_pixels: u64,
}

impl ImageLimits {
    /// The renderer's own limits: a side of `camera::MAX_IMAGE_SIDE`, any pixel count (the
    /// memory budget decides).
    pub const fn renderer() -> Self {
        ImageLimits {
            max_side: crate::camera::MAX_IMAGE_SIDE,
            max_pixels: u64::MAX,
        }
    }
}

/// What the header of an image says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Probe {
    pub format: ImageFormat,
    /// Width and height as stored (before any EXIF orientation); an EXR's data window.
    pub width: u32,
    pub height: u32,
    /// Bytes the decoder allocates for the pixels.
    pub decoded_bytes: u64,
}

impl Probe {
    /// Pixels in the image.
    pub fn pixels(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }

    /// Checks the size against `limits` and charges `budget` for the decoded pixels plus
    /// `kept_bytes_per_pixel` that the caller keeps after converting them, for the run.
    /// `what` names the image in messages ("photo", "texture", …).
    pub fn admit(
        &self,
        path: &Path,
        what: &'static str,
        limits: &ImageLimits,
        kept_bytes_per_pixel: u64,
        budget: &MemoryBudget,
    ) -> Result<(), ImageGuardError> {
        if self.width == 0 || self.height == 0 {
            return Err(ImageGuardError::Empty {
                path: path.to_owned(),
            });
        }
        let too_large = |limit: String| ImageGuardError::TooLarge {
            path: path.to_owned(),
            what,
            width: self.width,
            height: self.height,
            limit,
        };
        if self.width > limits.max_side || self.height > limits.max_side {
            return Err(too_large(format!(
                "each side may be at most {} pixels",
                limits.max_side
            )));
        }
        if self.pixels() > limits.max_pixels {
            return Err(too_large(format!(
                "it may have at most {} pixels",
                limits.max_pixels
            )));
        }
        let bytes = self
            .decoded_bytes
            .saturating_add(self.pixels().saturating_mul(kept_bytes_per_pixel));
        budget
            .charge(
                || {
                    format!(
                        "decoding the {what} ({} × {} pixels)",
                        self.width, self.height
                    )
                },
                bytes,
            )
            .map_err(|source| ImageGuardError::Budget {
                path: path.to_owned(),
                source,
            })
    }
}

/// Reads the header of the image in `bytes`, which must be one of `accepted` (`expected`
/// says which in words, for the error). No pixel is decoded.
pub fn probe(
    path: &Path,
    bytes: &[u8],
    accepted: &[ImageFormat],
    expected: &'static str,
) -> Result<Probe, ImageGuardError> {
    let unsupported = || ImageGuardError::UnsupportedFormat {
        path: path.to_owned(),
        expected,
    };
    let format = image::guess_format(bytes).map_err(|_| unsupported())?;
    if !accepted.contains(&format) {
        return Err(unsupported());
    }
    let guarded = panic::catch_unwind(AssertUnwindSafe(|| probe_format(bytes, format)));
    match guarded {
        Ok(Ok(probe)) => Ok(probe),
        Ok(Err(message)) => Err(ImageGuardError::Decode {
            path: path.to_owned(),
            what: "image header",
            message,
        }),
        Err(payload) => Err(ImageGuardError::Decode {
            path: path.to_owned(),
            what: "image header",
            message: format!(
                "the decoder failed unexpectedly: {}",
                super::panic_message(payload.as_ref())
            ),
        }),
    }
}

fn probe_format(bytes: &[u8], format: ImageFormat) -> Result<Probe, String> {
    if format == ImageFormat::OpenExr {
        let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false)
            .map_err(|e| e.to_string())?;
        // The layer the decoder reads (`first_valid_layer`: the first flat one with R, G and
        // B), so the size checked is the size allocated; a multi-part file cannot pass a small
        // first part and have a huge second one decoded.
        let has = |h: &exr::meta::header::Header, name: &str| {
            h.channels.list.iter().any(|c| c.name.eq(name))
        };
        let header = meta
            .headers
            .iter()
            .find(|h| !h.deep && has(h, "R") && has(h, "G") && has(h, "B"))
            .ok_or("the file has no layer with R, G and B channels")?;
        let size = header.layer_size;
        let width = u32::try_from(size.width()).map_err(|_| "the data window is too wide")?;
        let height = u32::try_from(size.height()).map_err(|_| "the data window is too tall")?;
        // The exr crate's RGBA f32 buffer: 16 bytes per pixel.
        return Ok(Probe {
            format,
            width,
            height,
            decoded_bytes: u64::from(width) * u64::from(height) * 16,
        });
    }
    // `image`'s default limits (512 MiB) for what the header itself holds (ICC profiles,
    // text chunks); the pixels are not decoded here.
    let reader = ImageReader::with_format(Cursor::new(bytes), format);
    let decoder = reader.into_decoder().map_err(|e| e.to_string())?;
    let (width, height) = decoder.dimensions();
    Ok(Probe {
        format,
        width,
        height,
        decoded_bytes: decoder.total_bytes(),
    })
}

/// A decoded image and what the decoder could not say by failing.
pub struct Decoded {
    pub image: DynamicImage,
    /// The EXIF orientation (1 when absent); not applied.
    pub orientation: image::metadata::Orientation,
    pub icc_profile: Option<Vec<u8>>,
    /// The raw EXIF block, where the decoder hands one out (not for TIFF).
    pub exif: Option<Vec<u8>>,
    /// "the JPEG ends before its end-of-image marker: …", …
    pub warnings: Vec<String>,
}

/// Decodes an image that [`Probe::admit`] has let through.
pub fn decode(
    path: &Path,
    bytes: &[u8],
    probe: &Probe,
    what: &'static str,
) -> Result<Decoded, ImageGuardError> {
    let failed = |message: String| ImageGuardError::Decode {
        path: path.to_owned(),
        what,
        message,
    };
    let guarded = panic::catch_unwind(AssertUnwindSafe(|| decode_format(bytes, probe)));
    let mut decoded = match guarded {
        Ok(result) => result.map_err(failed)?,
        Err(payload) => {
            return Err(failed(format!(
                "the decoder failed unexpectedly: {}",
                super::panic_message(payload.as_ref())
            )));
        }
    };
    if probe.format == ImageFormat::Jpeg && !jpeg_is_complete(bytes) {
        decoded.warnings.push(format!(
            "{}: the {what} is a JPEG cut short (no end-of-image marker); the decoder \
             filled the missing part, so some pixels are not the photo's",
            path.display()
        ));
    }
    Ok(decoded)
}

fn decode_format(bytes: &[u8], probe: &Probe) -> Result<Decoded, String> {
    if probe.format == ImageFormat::OpenExr {
        return decode_exr(bytes, probe).map(|image| Decoded {
            image,
            orientation: image::metadata::Orientation::NoTransforms,
            icc_profile: None,
            exif: None,
            warnings: Vec::new(),
        });
    }
    let mut reader = ImageReader::with_format(Cursor::new(bytes), probe.format);
    // The budget has been charged from the header; `image`'s own limit is a second fence
    // at exactly that size (it is not enforced on every path: image-rs/image#3081).
    let mut limits = Limits::default();
    limits.max_alloc = Some(probe.decoded_bytes.max(1 << 20));
    reader.limits(limits);
    let mut decoder = reader.into_decoder().map_err(|e| e.to_string())?;
    if decoder.dimensions() != (probe.width, probe.height) {
        return Err("the header changed between two reads".to_owned());
    }
    let orientation = decoder
        .orientation()
        .unwrap_or(image::metadata::Orientation::NoTransforms);
    let icc_profile = decoder.icc_profile().unwrap_or(None);
    let exif = match probe.format {
        ImageFormat::Tiff => None,
        _ => decoder.exif_metadata().unwrap_or(None),
    };
    let image = DynamicImage::from_decoder(decoder).map_err(|e| e.to_string())?;
    Ok(Decoded {
        image,
        orientation,
        icc_profile,
        exif,
        warnings: Vec::new(),
    })
}

/// The first RGBA layer of an EXR over its data window, as RGBA f32 (alpha 1 when absent).
fn decode_exr(bytes: &[u8], probe: &Probe) -> Result<DynamicImage, String> {
    use exr::prelude::*;
    let (width, height) = (probe.width, probe.height);
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |size, _channels| {
                // Only the size the probe admitted is allocated; any other layer gets an
                // empty buffer and the read is refused below.
                if (size.width(), size.height()) == (width as usize, height as usize) {
                    image::Rgba32FImage::new(width, height)
                } else {
                    image::Rgba32FImage::new(0, 0)
                }
            },
            |buffer, position, (r, g, b, a): (f32, f32, f32, f32)| {
                let (x, y) = (position.x() as u32, position.y() as u32);
                if x < buffer.width() && y < buffer.height() {
                    buffer.put_pixel(x, y, image::Rgba([r, g, b, a]));
                }
            },
        )
        .first_valid_layer()
        .all_attributes()
        .non_parallel()
        .from_buffered(Cursor::new(bytes))
        .map_err(|e| e.to_string())?;
    let pixels = image.layer_data.channel_data.pixels;
    if pixels.dimensions() != (width, height) {
        return Err("the data window changed between two reads".to_owned());
    }
    Ok(DynamicImage::ImageRgba32F(pixels))
}

/// Whether a JPEG's bytes end with its end-of-image marker (FF D9), allowing trailing
/// padding that some writers add.
fn jpeg_is_complete(bytes: &[u8]) -> bool {
    let tail = &bytes[bytes.len().saturating_sub(4096)..];
    tail.windows(2).any(|w| w == [0xFF, 0xD9])
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{ImageBuffer, Rgb};

    fn encoded(image: &DynamicImage, format: ImageFormat) -> Vec<u8> {
        let mut bytes = Vec::new();
        image
            .write_to(&mut Cursor::new(&mut bytes), format)
            .expect("encode test image");
        bytes
    }

    const ALL: &[ImageFormat] = &[
        ImageFormat::Png,
        ImageFormat::Jpeg,
        ImageFormat::Tiff,
        ImageFormat::OpenExr,
    ];

    /// A small real JPEG whose SOF0 header is patched to claim `width × height`: the
    /// 600-byte reproducer of a photo that would decode to gigabytes.
    pub(crate) fn jpeg_header_claiming(width: u16, height: u16) -> Vec<u8> {
        let img = DynamicImage::ImageRgb8(ImageBuffer::from_fn(8, 8, |_, _| Rgb([9u8; 3])));
        let mut b = encoded(&img, ImageFormat::Jpeg);
        let sof = b
            .windows(2)
            .position(|w| w == [0xFF, 0xC0])
            .expect("baseline JPEG");
        b[sof + 5..sof + 7].copy_from_slice(&height.to_be_bytes());
        b[sof + 7..sof + 9].copy_from_slice(&width.to_be_bytes());
        b
    }

    #[test]
    fn a_huge_jpeg_header_is_refused_before_decoding() {
        let bytes = jpeg_header_claiming(16384, 16384);
        assert!(bytes.len() < 1000);
        let path = Path::new("huge.jpg");
        let p = probe(path, &bytes, ALL, "an image").unwrap();
        assert_eq!((p.width, p.height), (16384, 16384));
        let budget = MemoryBudget::new(256 << 20);
        let err = p
            .admit(path, "photo", &ImageLimits::renderer(), 6, &budget)
            .unwrap_err();
        assert!(matches!(err, ImageGuardError::Budget { .. }), "{err}");
        assert!(err.to_string().contains("--memory-limit"), "{err}");
        assert_eq!(budget.used(), 0);
        let limits = ImageLimits {
            max_side: 8192,
            max_pixels: u64::MAX,
        };
        let err = p.admit(path, "photo", &limits, 6, &budget).unwrap_err();
        assert!(err.to_string().contains("at most 8192"), "{err}");
    }

    #[test]
    fn an_exr_is_sized_by_its_data_window() {
        // A 2 × 1 EXR written by the exr crate with a display window of 16384².
        use exr::prelude::*;
        let layer = Layer::new(
            (2, 1),
            LayerAttributes::default(),
            Encoding::FAST_LOSSLESS,
            SpecificChannels::rgb(|_pos: Vec2<usize>| (1.0f32, 0.5f32, 0.25f32)),
        );
        let mut img = Image::from_layer(layer);
        img.attributes.display_window = IntegerBounds::new((0, 0), (16384, 16384));
        let mut bytes = Vec::new();
        img.write().to_buffered(Cursor::new(&mut bytes)).unwrap();
        let path = Path::new("window.exr");
        let p = probe(path, &bytes, ALL, "an image").unwrap();
        assert_eq!((p.width, p.height), (2, 1));
        let budget = MemoryBudget::new(1 << 20);
        p.admit(path, "picture", &ImageLimits::renderer(), 12, &budget)
            .unwrap();
        let d = decode(path, &bytes, &p, "picture").unwrap();
        assert_eq!((d.image.width(), d.image.height()), (2, 1));
        let rgb = d.image.to_rgb32f();
        assert_eq!(rgb.get_pixel(1, 0).0, [1.0, 0.5, 0.25]);
    }

    #[test]
    fn a_multi_part_exr_is_sized_by_the_layer_decoded() {
        // Part 0 has no colour (one depth channel, 1 × 1); part 1 is the RGB image, 3 × 2:
        // the probe must size the file by part 1, the one the decoder reads.
        use exr::prelude::*;
        let depth = Layer::new(
            (1, 1),
            LayerAttributes::named("depth"),
            Encoding::UNCOMPRESSED,
            AnyChannels::sort(SmallVec::from_vec(vec![AnyChannel::new(
                "Z",
                FlatSamples::F32(vec![1.0]),
            )])),
        );
        let colour = Layer::new(
            (3, 2),
            LayerAttributes::named("colour"),
            Encoding::UNCOMPRESSED,
            AnyChannels::sort(SmallVec::from_vec(vec![
                AnyChannel::new("B", FlatSamples::F32(vec![0.25; 6])),
                AnyChannel::new("G", FlatSamples::F32(vec![0.5; 6])),
                AnyChannel::new("R", FlatSamples::F32(vec![1.0; 6])),
            ])),
        );
        let img = Image::from_layers(
            ImageAttributes::new(IntegerBounds::from_dimensions((3, 2))),
            SmallVec::from_vec(vec![depth, colour]),
        );
        let mut bytes = Vec::new();
        img.write().to_buffered(Cursor::new(&mut bytes)).unwrap();
        let path = Path::new("parts.exr");
        let p = probe(path, &bytes, ALL, "an image").unwrap();
        assert_eq!((p.width, p.height), (3, 2));
        let d = decode(path, &bytes, &p, "picture").unwrap();
        assert_eq!((d.image.width(), d.image.height()), (3, 2));
        assert_eq!(d.image.to_rgb32f().get_pixel(2, 1).0, [1.0, 0.5, 0.25]);
    }

    #[test]
    fn a_truncated_jpeg_decodes_with_a_warning() {
        let img = DynamicImage::ImageRgb8(ImageBuffer::from_fn(64, 64, |x, y| {
            Rgb([(x * 4) as u8, (y * 4) as u8, 90])
        }));
        let mut bytes = encoded(&img, ImageFormat::Jpeg);
        bytes.truncate(bytes.len() * 2 / 3);
        let path = Path::new("cut.jpg");
        let p = probe(path, &bytes, ALL, "an image").unwrap();
        p.admit(
            path,
            "photo",
            &ImageLimits::renderer(),
            0,
            &MemoryBudget::new(1 << 30),
        )
        .unwrap();
        match decode(path, &bytes, &p, "photo") {
            Ok(d) => assert!(
                d.warnings.iter().any(|w| w.contains("cut short")),
                "{:?}",
                d.warnings
            ),
            // A decoder that refuses the truncated file is fine too: no silent grey.
            Err(e) => assert!(e.to_string().starts_with("cut.jpg: "), "{e}"),
        }
        let whole = encoded(&img, ImageFormat::Jpeg);
        let p = probe(path, &whole, ALL, "an image").unwrap();
        assert!(
            decode(path, &whole, &p, "photo")
                .unwrap()
                .warnings
                .is_empty()
        );
    }

    #[test]
    fn formats_outside_the_accepted_list_are_refused() {
        let img = DynamicImage::ImageRgb8(ImageBuffer::from_fn(1, 1, |_, _| Rgb([0u8; 3])));
        let jpeg = encoded(&img, ImageFormat::Jpeg);
        let err = probe(
            Path::new("a.jpg"),
            &jpeg,
            &[ImageFormat::Png],
            "a PNG image",
        )
        .unwrap_err();
        assert!(err.to_string().contains("not a PNG image"), "{err}");
        let err = probe(Path::new("b.bin"), b"garbage", ALL, "an image").unwrap_err();
        assert!(matches!(err, ImageGuardError::UnsupportedFormat { .. }));
    }
}
