//! sRGB PNG output, 8 or 16 bits per channel.

use super::{OutputError, write_atomically};
use crate::composite::{DisplayImage, DisplayImage16};
use image::ImageEncoder;
use std::path::Path;

pub fn write_png(path: &Path, image: &DisplayImage) -> Result<(), OutputError> {
    write_atomically(path, |w| {
        image::codecs::png::PngEncoder::new(w)
            .write_image(
                &image.rgb8,
                image.width,
                image.height,
                image::ExtendedColorType::Rgb8,
            )
            .map_err(|e| e.to_string())
    })
}

/// Writes a 16-bit PNG (the encoder takes native-endian samples and stores them big-endian).
pub fn write_png16(path: &Path, image: &DisplayImage16) -> Result<(), OutputError> {
    let bytes: Vec<u8> = image.rgb16.iter().flat_map(|v| v.to_ne_bytes()).collect();
    write_atomically(path, |w| {
        image::codecs::png::PngEncoder::new(w)
            .write_image(
                &bytes,
                image.width,
                image.height,
                image::ExtendedColorType::Rgb16,
            )
            .map_err(|e| e.to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_no_file_behind() {
        let dir = std::env::temp_dir().join(format!("aquatint-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("out.png");
        // A zero-size image cannot be encoded: the write fails after the temporary is created.
        let bad = DisplayImage {
            width: 0,
            height: 0,
            rgb8: vec![],
        };
        assert!(write_png(&target, &bad).is_err());
        assert!(!target.exists());
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            0,
            "temporary removed"
        );
        let good = DisplayImage {
            width: 2,
            height: 1,
            rgb8: vec![255, 0, 0, 0, 0, 255],
        };
        write_png(&target, &good).unwrap();
        let back = image::open(&target).unwrap().to_rgb8();
        assert_eq!(back.as_raw(), &good.rgb8);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn sixteen_bit_samples_read_back_exactly() {
        let dir = std::env::temp_dir().join(format!("aquatint-png16-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("out16.png");
        let image = DisplayImage16 {
            width: 2,
            height: 1,
            rgb16: vec![0, 1, 256, 65535, 32768, 4660],
        };
        write_png16(&target, &image).unwrap();
        let back = image::open(&target).unwrap().to_rgb16();
        assert_eq!(back.as_raw(), &image.rgb16);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
