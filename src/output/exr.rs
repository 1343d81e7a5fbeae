//! Linear-light OpenEXR output: the render before exposure and tone mapping, in the
//! renderer's luminance scale (cd m⁻²), as 32-bit float RGB. Scanlines with ZIP compression
//! (`SMALL_LOSSLESS`): the `exr` crate's default (RLE in 64 × 64 tiles) is the layout that
//! some viewers fail to open (exrs#153).

use super::{OutputError, write_atomically};
use crate::composite::HdrImage;
use exr::prelude::{Encoding, Image, SpecificChannels, Vec2, WritableImage};
use std::path::Path;

pub fn write_exr(path: &Path, image: &HdrImage) -> Result<(), OutputError> {
    let width = image.width as usize;
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let [r, g, b] = image.pixels[y * width + x];
        (r, g, b)
    });
    let exr_image = Image::from_encoded_channels(
        (width, image.height as usize),
        Encoding::SMALL_LOSSLESS,
        channels,
    );
    write_atomically(path, |w| {
        exr_image.write().to_buffered(w).map_err(|e| e.to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::picture::{Encoding as PictureEncoding, read_picture};

    #[test]
    fn the_linear_values_read_back_exactly() {
        let dir = std::env::temp_dir().join(format!("aquatint-exr-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("out.exr");
        let image = HdrImage {
            width: 3,
            height: 2,
            pixels: vec![
                [0.0, 1.0, 2.5],
                [1e4, 3.25e-3, 7.0],
                [0.5; 3],
                [1.0; 3],
                [123.456, 0.0, 1.0],
                [9.0, 8.0, 7.0],
            ],
        };
        write_exr(&path, &image).unwrap();
        let back = read_picture(&path).unwrap();
        assert_eq!(back.encoding, PictureEncoding::LinearLight);
        assert_eq!((back.width, back.height), (3, 2));
        assert_eq!(back.rgb, image.pixels);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
