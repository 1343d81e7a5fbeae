//! Decoding of base-colour textures (PNG, JPEG) into linear-light [`Texture`]s.
//!
//! Base-colour images are sRGB-encoded (glTF says so; for OBJ it is what every tool
//! writes), and the renderer works in linear light, so texels are decoded once here. The
//! `image` crate warns that its decoders may panic on malicious input and that its
//! allocation limit has holes, so the size is checked from the header before any pixel is
//! decoded — against the per-image limit, the total over the model's textures and the
//! run's memory budget — and the decode runs behind `catch_unwind`.

use super::LoadOptions;
use super::image_guard;
use crate::budget::{BudgetError, MemoryBudget};
use crate::geometry::{Texture, Wrap};
use crate::srgb;
use image::{DynamicImage, ImageFormat};
use std::panic::{self, AssertUnwindSafe};

/// Bytes a decoded texel keeps for the run: linear f32 RGB.
const KEPT_BYTES_PER_TEXEL: u64 = 12;

/// Why a texture was not decoded. The loaders turn this into a warning naming the file: a
/// model without its texture still has geometry and a base colour worth drawing, so a
/// texture over a limit or the budget is skipped, as an oversized one always was, rather
/// than failing the render.
#[derive(Debug, thiserror::Error)]
pub(crate) enum TextureError {
    #[error("unrecognised image format (PNG and JPEG are supported)")]
    UnknownFormat,
    #[error("image is {width} × {height} texels, more than the limit of {limit} texels")]
    TooLarge { width: u32, height: u32, limit: u64 },
    #[error(
        "image is {width} × {height} texels, and the model's textures already hold {}; \
         together more than the limit of {} texels for all of one model's textures",
        super::error::group(*.used),
        super::error::group(*.limit)
    )]
    TotalTooLarge {
        width: u32,
        height: u32,
        used: u64,
        limit: u64,
    },
    #[error("{0}")]
    Budget(#[from] BudgetError),
    #[error("image has zero width or height")]
    Empty,
    #[error("cannot decode image: {0}")]
    Decode(String),
    #[error("image decoder failed unexpectedly: {0}")]
    Panic(String),
}

/// Decodes the textures of one model under its limits: per image, in total over the
/// model, and the run's memory budget, each checked from the image header before a pixel
/// is decoded.
pub(crate) struct TextureDecoder<'a> {
    budget: &'a MemoryBudget,
    max_pixels: u64,
    max_total_pixels: u64,
    total_pixels: u64,
    /// What the decoder could live with (a JPEG cut short), each naming the texture; the
    /// loaders pass them on as the model's warnings.
    warnings: Vec<String>,
}

impl<'a> TextureDecoder<'a> {
    pub(crate) fn new(options: &LoadOptions, budget: &'a MemoryBudget) -> Self {
        TextureDecoder {
            budget,
            max_pixels: options.max_texture_pixels,
            max_total_pixels: options.max_total_texture_pixels,
            total_pixels: 0,
            warnings: Vec::new(),
        }
    }

    /// The warnings of the textures decoded since the last call.
    pub(crate) fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// Decodes an encoded PNG or JPEG into a linear RGB texture (alpha is dropped:
    /// materials are opaque Lambertian surfaces). `name` says what the texture is in a
    /// budget refusal ("texture wood.png").
    pub(crate) fn decode(
        &mut self,
        name: &str,
        encoded: &[u8],
        wrap_u: Wrap,
        wrap_v: Wrap,
    ) -> Result<Texture, TextureError> {
        let texture = panic::catch_unwind(AssertUnwindSafe(|| {
            self.decode_unguarded(name, encoded, wrap_u, wrap_v)
        }))
        .map_err(|payload| TextureError::Panic(super::panic_message(payload.as_ref())))??;
        Ok(texture)
    }

    fn decode_unguarded(
        &mut self,
        name: &str,
        encoded: &[u8],
        wrap_u: Wrap,
        wrap_v: Wrap,
    ) -> Result<Texture, TextureError> {
        // The one guarded decoder (`image_guard`): the header first, nothing decoded yet.
        let path = std::path::Path::new(name);
        let probe = image_guard::probe(
            path,
            encoded,
            &[ImageFormat::Png, ImageFormat::Jpeg],
            "a PNG or JPEG image",
        )
        .map_err(guard_error)?;
        let (width, height) = (probe.width, probe.height);
        if width == 0 || height == 0 {
            return Err(TextureError::Empty);
        }
        let texels = u64::from(width) * u64::from(height);
        if texels > self.max_pixels {
            return Err(TextureError::TooLarge {
                width,
                height,
                limit: self.max_pixels,
            });
        }
        if self.total_pixels.saturating_add(texels) > self.max_total_pixels {
            return Err(TextureError::TotalTooLarge {
                width,
                height,
                used: self.total_pixels,
                limit: self.max_total_pixels,
            });
        }
        // The linear texels stay for the run; the decoder's own buffer (its native layout)
        // only while converting. Both are held before decoding; once the texture exists,
        // only the linear texels stay charged.
        let kept = texels * KEPT_BYTES_PER_TEXEL;
        let working = self.budget.reserve(
            || {
                format!(
                    "decoding the {name} ({width} × {height} texels, {} bytes while \
                     decoding, {KEPT_BYTES_PER_TEXEL} per texel kept)",
                    crate::budget::ByteSize(probe.decoded_bytes)
                )
            },
            kept.saturating_add(probe.decoded_bytes),
        )?;
        let decoded = image_guard::decode(path, encoded, &probe, "texture").map_err(guard_error)?;
        self.warnings.extend(decoded.warnings);
        let image = decoded.image;
        let texels = linear_texels(&image);
        drop(image);
        drop(working);
        self.budget.charge(
            || format!("the {name} ({width} × {height} texels as linear RGB)"),
            kept,
        )?;
        self.total_pixels += u64::from(width) * u64::from(height);
        Ok(Texture {
            width: width as usize,
            height: height as usize,
            texels,
            wrap_u,
            wrap_v,
        })
    }
}

/// The guard's error as a texture's: the loaders name the texture themselves, so the guard's
/// leading "name: " is dropped.
fn guard_error(e: image_guard::ImageGuardError) -> TextureError {
    use image_guard::ImageGuardError as G;
    match e {
        G::UnsupportedFormat { .. } => TextureError::UnknownFormat,
        G::Empty { .. } => TextureError::Empty,
        G::Budget { source, .. } => TextureError::Budget(source),
        G::TooLarge { .. } => TextureError::Decode(e.to_string()),
        G::Decode { message, .. } if message.starts_with("the decoder failed unexpectedly") => {
            TextureError::Panic(message)
        }
        G::Decode { message, .. } => TextureError::Decode(message),
    }
}

/// sRGB-encoded samples → linear RGB, keeping 16-bit precision where the file has it, read
/// from the decoder's own layout (no second, converted copy of the image).
fn linear_texels(image: &DynamicImage) -> Vec<[f32; 3]> {
    let decode16 = |c: u16| srgb::decode(f32::from(c) / 65535.0);
    match image {
        DynamicImage::ImageLuma8(b) => b.pixels().map(|p| [srgb::decode_u8(p.0[0]); 3]).collect(),
        DynamicImage::ImageLumaA8(b) => b.pixels().map(|p| [srgb::decode_u8(p.0[0]); 3]).collect(),
        DynamicImage::ImageRgb8(b) => b.pixels().map(|p| p.0.map(srgb::decode_u8)).collect(),
        DynamicImage::ImageRgba8(b) => b
            .pixels()
            .map(|p| [p.0[0], p.0[1], p.0[2]].map(srgb::decode_u8))
            .collect(),
        DynamicImage::ImageLuma16(b) => b.pixels().map(|p| [decode16(p.0[0]); 3]).collect(),
        DynamicImage::ImageLumaA16(b) => b.pixels().map(|p| [decode16(p.0[0]); 3]).collect(),
        DynamicImage::ImageRgb16(b) => b.pixels().map(|p| p.0.map(decode16)).collect(),
        DynamicImage::ImageRgba16(b) => b
            .pixels()
            .map(|p| [p.0[0], p.0[1], p.0[2]].map(decode16))
            .collect(),
        // Float layouts do not come out of PNG or JPEG; convert like any other.
        other => other
            .to_rgb8()
            .pixels()
            .map(|p| p.0.map(srgb::decode_u8))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{ImageBuffer, ImageFormat, Rgb};

    fn decode_texture(
        encoded: &[u8],
        max_pixels: u64,
        wrap_u: Wrap,
        wrap_v: Wrap,
    ) -> Result<Texture, TextureError> {
        let options = LoadOptions {
            max_texture_pixels: max_pixels,
            ..LoadOptions::default()
        };
        TextureDecoder::new(&options, &MemoryBudget::new(1 << 30)).decode(
            "texture t.png",
            encoded,
            wrap_u,
            wrap_v,
        )
    }

    fn png(image: &DynamicImage) -> Vec<u8> {
        let mut bytes = Vec::new();
        image
            .write_to(&mut std::io::Cursor::new(&mut bytes), ImageFormat::Png)
            .expect("encode test PNG");
        bytes
    }

    #[test]
    fn eight_bit_png_is_linearised_top_row_first() {
        let img = ImageBuffer::from_fn(2, 2, |_, y| Rgb([if y == 0 { 255u8 } else { 128 }; 3]));
        let bytes = png(&DynamicImage::ImageRgb8(img));
        let t = decode_texture(&bytes, 16, Wrap::Repeat, Wrap::ClampToEdge).expect("decodes");
        assert_eq!((t.width, t.height), (2, 2));
        assert_eq!(t.texels[0], [1.0; 3]);
        assert!((t.texels[2][0] - srgb::decode_u8(128)).abs() < 1e-7);
        assert_eq!(t.wrap_v, Wrap::ClampToEdge);
    }

    #[test]
    fn sixteen_bit_png_keeps_its_precision() {
        let img = ImageBuffer::from_fn(1, 1, |_, _| Rgb([32768u16, 0, 65535]));
        let bytes = png(&DynamicImage::ImageRgb16(img));
        let t = decode_texture(&bytes, 16, Wrap::Repeat, Wrap::Repeat).expect("decodes");
        assert!((t.texels[0][0] - srgb::decode(32768.0 / 65535.0)).abs() < 1e-6);
        assert_eq!(t.texels[0][2], 1.0);
    }

    #[test]
    fn oversized_and_garbage_images_are_refused() {
        let img = ImageBuffer::from_fn(4, 4, |_, _| Rgb([0u8; 3]));
        let bytes = png(&DynamicImage::ImageRgb8(img));
        let err = decode_texture(&bytes, 15, Wrap::Repeat, Wrap::Repeat).unwrap_err();
        assert!(matches!(err, TextureError::TooLarge { .. }), "{err}");
        let err = decode_texture(b"not an image", 15, Wrap::Repeat, Wrap::Repeat).unwrap_err();
        assert!(matches!(err, TextureError::UnknownFormat), "{err}");
        let truncated = &bytes[..bytes.len() / 2];
        assert!(decode_texture(truncated, 64, Wrap::Repeat, Wrap::Repeat).is_err());
    }

    /// Reproducer 7 of issue #15: the limits applied per image only, so three maximal
    /// textures took 3.2 GB. The total over a model and the run's budget bound them now.
    #[test]
    fn textures_are_bounded_in_total_and_by_the_budget() {
        let img = ImageBuffer::from_fn(8, 8, |_, _| Rgb([9u16; 3]));
        let bytes = png(&DynamicImage::ImageRgb16(img));
        let options = LoadOptions {
            max_texture_pixels: 64,
            max_total_texture_pixels: 128,
            ..LoadOptions::default()
        };
        let budget = MemoryBudget::new(1 << 20);
        let mut decoder = TextureDecoder::new(&options, &budget);
        for _ in 0..2 {
            decoder
                .decode("texture a.png", &bytes, Wrap::Repeat, Wrap::Repeat)
                .expect("within the total");
        }
        // Only the linear texels stay charged, not the decoder's working buffer.
        assert_eq!(budget.used(), 2 * 64 * KEPT_BYTES_PER_TEXEL);
        let err = decoder
            .decode("texture c.png", &bytes, Wrap::Repeat, Wrap::Repeat)
            .unwrap_err();
        assert!(
            matches!(err, TextureError::TotalTooLarge { used: 128, .. }),
            "{err}"
        );

        // The budget, over all textures: room for the first texture's texels and working
        // buffer, not for a second one's.
        let budget = MemoryBudget::new(64 * KEPT_BYTES_PER_TEXEL + 64 * 6 + 100);
        let mut decoder = TextureDecoder::new(&LoadOptions::default(), &budget);
        decoder
            .decode("texture a.png", &bytes, Wrap::Repeat, Wrap::Repeat)
            .expect("fits");
        let err = decoder
            .decode("texture b.png", &bytes, Wrap::Repeat, Wrap::Repeat)
            .unwrap_err();
        let text = err.to_string();
        assert!(matches!(err, TextureError::Budget(_)), "{text}");
        assert!(
            text.contains("texture b.png") && text.contains("--memory-limit"),
            "{text}"
        );
    }
}
