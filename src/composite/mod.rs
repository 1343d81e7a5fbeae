//! From linear radiance to display values: exposure, tone map, sRGB encoding; and the photo
//! montage (coverage masks, compositing over the photo, the exposure match). Colour encoding
//! happens once, here; everything before is linear light.

pub mod mask;
pub mod montage;
pub mod tone;

/// A linear-light RGB image (radiance per pixel, cd m⁻² luminance scale).
#[derive(Clone, Debug, PartialEq)]
pub struct HdrImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 3]>,
}

impl HdrImage {
    pub fn new(width: u32, height: u32) -> HdrImage {
        HdrImage {
            width,
            height,
            pixels: vec![[0.0; 3]; (width * height) as usize],
        }
    }

    pub fn at(&self, x: u32, y: u32) -> [f32; 3] {
        self.pixels[(y * self.width + x) as usize]
    }
}

/// An 8-bit sRGB image, row-major RGB.
#[derive(Clone, Debug, PartialEq)]
pub struct DisplayImage {
    pub width: u32,
    pub height: u32,
    pub rgb8: Vec<u8>,
}

/// A 16-bit sRGB image, row-major RGB: the same encoding with 257 times finer steps, for
/// golden images and for printing.
#[derive(Clone, Debug, PartialEq)]
pub struct DisplayImage16 {
    pub width: u32,
    pub height: u32,
    pub rgb16: Vec<u16>,
}
