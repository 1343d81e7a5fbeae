//! Decoding of base-colour textures (PNG, JPEG) into linear-light [`Texture`]s.
//!
//! Base-colour images are sRGB-encoded (glTF says so; for OBJ it is what every tool
//! writes), and the renderer works in linear light, so texels are decoded once here. The
//! `image` crate warns that its decoders may panic on malicious input and that its
//! allocation limit has holes, so the size is checked from the header before any pixel is
//! decoded, and the decode runs behind `catch_unwind`.

use crate::geometry::{Texture, Wrap};
use crate::srgb;
use image::{DynamicImage, ImageDecoder, ImageReader, Limits};
use std::io::Cursor;
use std::panic::{self, AssertUnwindSafe};

/// Why a texture was not decoded. The loaders turn this into a warning naming the file: a
/// model without its texture still has geometry and a base colour worth drawing.
#[derive(Debug, thiserror::Error)]
pub(crate) enum TextureError {
    #[error("unrecognised image format (PNG and JPEG are supported)")]
    UnknownFormat,
    #[error("image is {width} × {height} texels, more than the limit of {limit} texels")]
    TooLarge { width: u32, height: u32, limit: u64 },
    #[error("image has zero width or height")]
    Empty,
    #[error("cannot decode image: {0}")]
    Decode(#[from] image::ImageError),
    #[error("image decoder failed unexpectedly: {0}")]
    Panic(String),
}

/// Decodes an encoded PNG or JPEG into a linear RGB texture (alpha is dropped: materials
/// are opaque Lambertian surfaces).
///
/// `max_pixels` bounds width × height, checked from the image header before decoding.
pub(crate) fn decode_texture(
    encoded: &[u8],
    max_pixels: u64,
    wrap_u: Wrap,
    wrap_v: Wrap,
) -> Result<Texture, TextureError> {
    let decoded = panic::catch_unwind(AssertUnwindSafe(|| decode_image(encoded, max_pixels)))
        .map_err(|payload| TextureError::Panic(super::panic_message(payload.as_ref())))??;
    let width = decoded.width() as usize;
    let height = decoded.height() as usize;
    let texels = linear_texels(&decoded);
    Ok(Texture {
        width,
        height,
        texels,
        wrap_u,
        wrap_v,
    })
}

fn decode_image(encoded: &[u8], max_pixels: u64) -> Result<DynamicImage, TextureError> {
    let mut reader = ImageReader::new(Cursor::new(encoded))
        .with_guessed_format()
        .map_err(image::ImageError::IoError)?;
    if reader.format().is_none() {
        return Err(TextureError::UnknownFormat);
    }
    let mut limits = Limits::default();
    // RGBA16 is the widest layout PNG or JPEG decode to: 8 bytes per texel.
    limits.max_alloc = Some(max_pixels.saturating_mul(8).max(1 << 20));
    reader.limits(limits);
    let decoder = reader.into_decoder()?;
    let (width, height) = decoder.dimensions();
    if width == 0 || height == 0 {
        return Err(TextureError::Empty);
    }
    if u64::from(width) * u64::from(height) > max_pixels {
        return Err(TextureError::TooLarge {
            width,
            height,
            limit: max_pixels,
        });
    }
    Ok(DynamicImage::from_decoder(decoder)?)
}

/// sRGB-encoded samples → linear RGB, keeping 16-bit precision where the file has it.
fn linear_texels(image: &DynamicImage) -> Vec<[f32; 3]> {
    let sixteen_bit = matches!(
        image,
        DynamicImage::ImageLuma16(_)
            | DynamicImage::ImageLumaA16(_)
            | DynamicImage::ImageRgb16(_)
            | DynamicImage::ImageRgba16(_)
    );
    if sixteen_bit {
        image
            .to_rgb16()
            .pixels()
            .map(|p| p.0.map(|c| srgb::decode(f32::from(c) / 65535.0)))
            .collect()
    } else {
        image
            .to_rgb8()
            .pixels()
            .map(|p| p.0.map(srgb::decode_u8))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{ImageBuffer, ImageFormat, Rgb};

    fn png(image: &DynamicImage) -> Vec<u8> {
        let mut bytes = Vec::new();
        image
            .write_to(&mut Cursor::new(&mut bytes), ImageFormat::Png)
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
}
