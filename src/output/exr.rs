//! Linear-light OpenEXR output: the render before exposure and tone mapping, in the
//! renderer's luminance scale (cd m⁻²), as 32-bit float RGB, optionally with G-buffer
//! channels beside it ([`write_exr_with_channels`]). Scanlines with ZIP compression
//! (`SMALL_LOSSLESS`): the `exr` crate's default (RLE in 64 × 64 tiles) is the layout that
//! some viewers fail to open (exrs#153).

use super::{OutputError, write_atomically};
use crate::composite::HdrImage;
use crate::raster::gbuffer::{GBuffer, SurfaceKind};
use exr::prelude::{
    AnyChannel, AnyChannels, Encoding, FlatSamples, Image, Layer, LayerAttributes, SmallVec,
    SpecificChannels, Vec2, WritableImage,
};
use std::path::Path;

/// Per-pixel G-buffer values written as EXR channels beside the colour, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct GBufferChannels {
    pub width: u32,
    pub height: u32,
    /// `Z`: depth along the viewing direction [m]; +∞ where the pixel sees sky.
    pub depth_m: Vec<f32>,
    /// `water.mask`: the share of the pixel's samples that see the water surface, [0, 1].
    pub water_mask: Vec<f32>,
    /// `N.X`, `N.Y`, `N.Z`: the unit shading normal in site axes (x east, y north, z up),
    /// the waves' bumped normal on water; 0 on sky.
    pub normal: Vec<[f32; 3]>,
    /// `water.depth`: depth of water below the surface point [m]; 0 off the water.
    pub water_depth_m: Vec<f32>,
}

impl GBufferChannels {
    pub fn new(width: u32, height: u32) -> GBufferChannels {
        let n = width as usize * height as usize;
        GBufferChannels {
            width,
            height,
            depth_m: vec![f32::INFINITY; n],
            water_mask: vec![0.0; n],
            normal: vec![[0.0; 3]; n],
            water_depth_m: vec![0.0; n],
        }
    }

    /// Depth, normal and water depth from one pass's G-buffer (the water mask is the
    /// caller's: a share over all passes), for the channels' first rows.
    pub fn fill_from(&mut self, gbuffer: &GBuffer) {
        for (i, g) in gbuffer.samples.iter().enumerate() {
            let sky = g.kind == SurfaceKind::Sky;
            self.depth_m[i] = if sky { f32::INFINITY } else { g.view_depth_m };
            self.normal[i] = if sky { [0.0; 3] } else { g.normal.to_array() };
            self.water_depth_m[i] = if g.kind == SurfaceKind::Water {
                g.water_depth_m
            } else {
                0.0
            };
        }
    }
}

/// The EXR channel names of [`write_exr_with_channels`], in the order written (the file
/// sorts them by name).
pub const CHANNEL_NAMES: [&str; 9] = [
    "R",
    "G",
    "B",
    "Z",
    "N.X",
    "N.Y",
    "N.Z",
    "water.mask",
    "water.depth",
];

/// Writes the colour as `R`, `G`, `B` and the G-buffer channels (see [`GBufferChannels`]),
/// all 32-bit float, scanlines with ZIP.
pub fn write_exr_with_channels(
    path: &Path,
    image: &HdrImage,
    channels: &GBufferChannels,
) -> Result<(), OutputError> {
    assert_eq!(
        (image.width, image.height),
        (channels.width, channels.height)
    );
    let colour = |c: usize| image.pixels.iter().map(|p| p[c]).collect::<Vec<f32>>();
    let normal = |c: usize| channels.normal.iter().map(|n| n[c]).collect::<Vec<f32>>();
    let data = [
        colour(0),
        colour(1),
        colour(2),
        channels.depth_m.clone(),
        normal(0),
        normal(1),
        normal(2),
        channels.water_mask.clone(),
        channels.water_depth_m.clone(),
    ];
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = CHANNEL_NAMES
        .iter()
        .zip(data)
        .map(|(name, samples)| AnyChannel::new(*name, FlatSamples::F32(samples)))
        .collect();
    let layer = Layer::new(
        (image.width as usize, image.height as usize),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(list),
    );
    let exr_image = Image::from_layer(layer);
    write_atomically(path, |w| {
        exr_image.write().to_buffered(w).map_err(|e| e.to_string())
    })
}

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

    #[test]
    fn the_gbuffer_channels_read_back_with_the_values_written() {
        use exr::prelude::{Blocks, Compression, ReadChannels, ReadLayers, read};
        let dir = std::env::temp_dir().join(format!("aquatint-exr-ch-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("layers.exr");
        let (w, h) = (4u32, 3u32);
        let n = (w * h) as usize;
        let image = HdrImage {
            width: w,
            height: h,
            pixels: (0..n)
                .map(|i| [i as f32, 0.5 * i as f32, 1e4 + i as f32])
                .collect(),
        };
        let channels = GBufferChannels {
            width: w,
            height: h,
            depth_m: (0..n)
                .map(|i| {
                    if i == 5 {
                        f32::INFINITY
                    } else {
                        10.0 + i as f32 * 0.25
                    }
                })
                .collect(),
            water_mask: (0..n).map(|i| (i % 5) as f32 / 4.0).collect(),
            normal: (0..n).map(|i| [0.1 * i as f32, -0.2, 0.9]).collect(),
            water_depth_m: (0..n).map(|i| 3.0 - 0.1 * i as f32).collect(),
        };
        write_exr_with_channels(&path, &image, &channels).unwrap();
        let back = read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .first_valid_layer()
            .all_attributes()
            .from_file(&path)
            .unwrap();
        let layer = &back.layer_data;
        assert_eq!(layer.encoding.compression, Compression::ZIP16);
        assert_eq!(layer.encoding.blocks, Blocks::ScanLines);
        let get = |name: &str| -> Vec<f32> {
            let channel = layer
                .channel_data
                .list
                .iter()
                .find(|c| c.name.to_string() == name)
                .unwrap_or_else(|| panic!("no channel {name}"));
            channel.sample_data.values_as_f32().collect()
        };
        assert_eq!(layer.channel_data.list.len(), CHANNEL_NAMES.len());
        assert_eq!(
            get("G"),
            image.pixels.iter().map(|p| p[1]).collect::<Vec<_>>()
        );
        assert_eq!(get("Z"), channels.depth_m);
        assert_eq!(get("water.mask"), channels.water_mask);
        assert_eq!(get("water.depth"), channels.water_depth_m);
        assert_eq!(
            get("N.X"),
            channels.normal.iter().map(|v| v[0]).collect::<Vec<_>>()
        );
        assert_eq!(get("N.Z"), vec![0.9; n]);
        // The colour still reads as an ordinary RGB image.
        let rgb = read_picture(&path).unwrap();
        assert_eq!(rgb.rgb, image.pixels);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
