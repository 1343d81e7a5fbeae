//! The render's sample passes sorted per pixel into layers: the averaged image (the same
//! bytes `render::render` gives), the montage layers (the samples that see water and those
//! that see proposed construction), and the G-buffer channels an EXR carries.

use crate::composite::HdrImage;
use crate::composite::montage::MontageLayers;
use crate::output::exr::GBufferChannels;
use crate::raster::gbuffer::{GSample, SurfaceKind};
use crate::raster::sample_offsets;
use crate::render::frame::{Tiling, render_frame, setup_frame};
use crate::render::lens_warp::distort;
use crate::render::{Film, FilmTile, Pass, PreparedScene, RenderSettings};
use glam::Vec2;

/// Everything one render gives.
pub struct LayeredRender {
    pub beauty: HdrImage,
    pub montage: MontageLayers,
    pub channels: GBufferChannels,
}

/// One pixel's running sums.
#[derive(Clone, Copy, Default)]
struct Accumulator {
    beauty: [f32; 3],
    water: [f32; 3],
    water_cover: f32,
    model: [f32; 3],
    model_cover: f32,
}

/// The index of the pass whose offset is nearest the pixel centre (the centre itself for an
/// odd number of samples): the G-buffer channels are that pass's, since depth and normals
/// averaged across a silhouette would describe no surface.
pub fn channel_pass(samples_per_pixel: u32) -> usize {
    let offsets = sample_offsets(samples_per_pixel);
    let centre = Vec2::splat(0.5);
    (0..offsets.len())
        .min_by(|&a, &b| {
            offsets[a]
                .distance_squared(centre)
                .total_cmp(&offsets[b].distance_squared(centre))
        })
        .unwrap_or(0)
}

/// The film of [`render_layers`]: every pixel's sums over the whole frame.
pub struct LayersFilm {
    width: u32,
    sums: Vec<Accumulator>,
    channels: GBufferChannels,
    /// The pass whose G-buffer gives the channels (`channel_pass`).
    chosen: usize,
    proposed: Vec<std::ops::Range<u32>>,
}

/// One tile's sums, and its channel pass's G-buffer values.
pub struct LayersTile {
    rows: std::ops::Range<u32>,
    sums: Vec<Accumulator>,
    channels: GBufferChannels,
    chosen: usize,
    proposed: Vec<std::ops::Range<u32>>,
}

impl LayersFilm {
    /// The bytes the film keeps per pixel (the sums and the channels).
    pub const BYTES_PER_PIXEL: u64 = std::mem::size_of::<Accumulator>() as u64 + 24;

    pub fn new(prepared: &PreparedScene, settings: &RenderSettings) -> LayersFilm {
        let (width, height) = (prepared.camera.width(), prepared.camera.height());
        LayersFilm {
            width,
            sums: vec![Accumulator::default(); width as usize * height as usize],
            channels: GBufferChannels::new(width, height),
            chosen: channel_pass(settings.samples_per_pixel),
            proposed: prepared.proposed_triangles.clone(),
        }
    }
}

// A frame's tiles are charged 68 bytes per sample for the film's tile
// (`render::frame::TILE_BYTES_PER_SAMPLE`).
const _: () = assert!(LayersFilm::BYTES_PER_PIXEL <= 68);

impl Film for LayersFilm {
    type Tile = LayersTile;
    type Error = std::convert::Infallible;

    fn tile(&self, rows: std::ops::Range<u32>) -> LayersTile {
        let n = self.width as usize * rows.len();
        LayersTile {
            sums: vec![Accumulator::default(); n],
            channels: GBufferChannels::new(self.width, rows.len() as u32),
            rows,
            chosen: self.chosen,
            proposed: self.proposed.clone(),
        }
    }

    fn merge(&mut self, tile: LayersTile) -> Result<(), Self::Error> {
        let start = tile.rows.start as usize * self.width as usize;
        let end = start + tile.sums.len();
        self.sums[start..end].copy_from_slice(&tile.sums);
        let (c, t) = (&mut self.channels, &tile.channels);
        c.depth_m[start..end].copy_from_slice(&t.depth_m);
        c.normal[start..end].copy_from_slice(&t.normal);
        c.water_depth_m[start..end].copy_from_slice(&t.water_depth_m);
        Ok(())
    }
}

impl FilmTile for LayersTile {
    fn add_pass(&mut self, pass: &Pass) {
        let w = pass.weight;
        let proposed = &self.proposed;
        let is_proposed = |g: &GSample| {
            g.kind == SurfaceKind::Opaque && proposed.iter().any(|r| r.contains(&g.triangle))
        };
        for ((acc, g), radiance) in self
            .sums
            .iter_mut()
            .zip(&pass.gbuffer.samples)
            .zip(pass.radiance)
        {
            // The same `+= w · v` per channel as `render::render`: identical bytes.
            let add = |sum: &mut [f32; 3]| {
                for (s, v) in sum.iter_mut().zip(radiance) {
                    *s += w * v;
                }
            };
            add(&mut acc.beauty);
            if g.kind == SurfaceKind::Water {
                add(&mut acc.water);
                acc.water_cover += w;
            } else if is_proposed(g) {
                add(&mut acc.model);
                acc.model_cover += w;
            }
        }
        if pass.index == self.chosen {
            self.channels.fill_from(pass.gbuffer);
        }
    }
}

/// Renders `prepared` once and sorts every sample into the layers.
pub fn render_layers(
    prepared: &PreparedScene,
    settings: &RenderSettings,
    progress: &(dyn Fn() + Sync),
) -> LayeredRender {
    render_layers_tiled(prepared, settings, prepared.tiling, progress)
}

/// As [`render_layers`], with the frame cut into tiles as `tiling` says (the layers do not
/// depend on it).
pub fn render_layers_tiled(
    prepared: &PreparedScene,
    settings: &RenderSettings,
    tiling: Tiling,
    progress: &(dyn Fn() + Sync),
) -> LayeredRender {
    // The passes' pixels: the undistorted cover's when the lens has distortion.
    let (width, height) = (prepared.camera.width(), prepared.camera.height());
    let setup = setup_frame(prepared, settings, tiling);
    let mut film = LayersFilm::new(prepared, settings);
    let Ok(()) = render_frame(prepared, &setup, &mut film, progress);
    let LayersFilm {
        sums, mut channels, ..
    } = film;
    for (mask, acc) in channels.water_mask.iter_mut().zip(&sums) {
        *mask = acc.water_cover;
    }
    let mut montage = MontageLayers::new(width, height);
    montage.water_radiance = sums.iter().map(|a| a.water).collect();
    montage.water_cover = sums.iter().map(|a| a.water_cover).collect();
    montage.model_radiance = sums.iter().map(|a| a.model).collect();
    montage.model_cover = sums.iter().map(|a| a.model_cover).collect();
    let beauty = HdrImage {
        width,
        height,
        pixels: sums.iter().map(|a| a.beauty).collect(),
    };
    let layers = LayeredRender {
        beauty,
        montage,
        channels,
    };
    if prepared.photo_camera.is_linear() {
        layers
    } else {
        to_photo_pixels(prepared, &layers)
    }
}

/// The layers resampled from the undistorted cover to the photo camera's pixels: colour and
/// coverage bilinearly in linear light (as `render` does), so that the montage's rendered
/// share and the beauty image stay consistent; the G-buffer channels from the nearest
/// cover pixel, since depths and normals blended across a silhouette describe no surface.
fn to_photo_pixels(prepared: &PreparedScene, layers: &LayeredRender) -> LayeredRender {
    let (cover, photo) = (&prepared.camera, &prepared.photo_camera);
    let (cw, ch) = (cover.width(), cover.height());
    let warp = |pixels: Vec<[f32; 3]>| {
        distort(
            &HdrImage {
                width: cw,
                height: ch,
                pixels,
            },
            cover,
            photo,
        )
        .pixels
    };
    let m = &layers.montage;
    let covers = warp(
        m.water_cover
            .iter()
            .zip(&m.model_cover)
            .zip(&layers.channels.water_mask)
            .map(|((&w, &c), &mask)| [w, c, mask])
            .collect(),
    );
    let (w, h) = (photo.width(), photo.height());
    let mut montage = MontageLayers::new(w, h);
    montage.water_radiance = warp(m.water_radiance.clone());
    montage.model_radiance = warp(m.model_radiance.clone());
    montage.water_cover = covers.iter().map(|c| c[0]).collect();
    montage.model_cover = covers.iter().map(|c| c[1]).collect();
    let mut channels = GBufferChannels::new(w, h);
    let shift = cover.principal_point_px() - photo.principal_point_px();
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let centre = glam::DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
            let source = photo.undistorted_pixel(centre).unwrap_or(centre) + shift;
            let sx = (source.x.floor().max(0.0) as u32).min(cw - 1);
            let sy = (source.y.floor().max(0.0) as u32).min(ch - 1);
            let j = (sy * cw + sx) as usize;
            channels.depth_m[i] = layers.channels.depth_m[j];
            channels.normal[i] = layers.channels.normal[j];
            channels.water_depth_m[i] = layers.channels.water_depth_m[j];
            channels.water_mask[i] = covers[i][2];
        }
    }
    LayeredRender {
        beauty: distort(&layers.beauty, cover, photo),
        montage,
        channels,
    }
}
