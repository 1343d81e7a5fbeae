//! 8-bit sRGB PNG output.

use super::{OutputError, write_atomically};
use crate::composite::DisplayImage;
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
}
