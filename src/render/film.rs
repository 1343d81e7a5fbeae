//! The seam between the frame's passes and what is made of them: a [`Film`] receives the
//! frame tile by tile, each tile sample pass by sample pass, and keeps what its product
//! needs (the averaged image, the montage's layers, the EXR's G-buffer channels, rows for a
//! streamed file). The design follows pbrt-v4's film and Mitsuba's image blocks: the
//! integrator knows nothing of the outputs, and a film never sees more than a tile at once.

use crate::composite::HdrImage;
use crate::raster::gbuffer::GBuffer;
use glam::Vec2;
use std::ops::Range;

/// One finished sample pass over a tile: its G-buffer and the radiance of each of its
/// samples, over the tile's rows of the rendered camera (the undistorted cover when the
/// lens has distortion).
pub struct Pass<'a> {
    /// The sample offset inside the pixel, in [0, 1)².
    pub offset: Vec2,
    /// The pass's index in the frame's sample offsets (`raster::sample_offsets`).
    pub index: usize,
    /// The pass's share of the pixel (1 / number of passes).
    pub weight: f32,
    /// The tile's G-buffer (`gbuffer.y0` is the tile's first frame row).
    pub gbuffer: &'a GBuffer,
    /// One linear RGB radiance per sample of `gbuffer`.
    pub radiance: &'a [[f32; 3]],
}

/// What one tile of a film gathers from the tile's passes.
pub trait FilmTile: Send {
    /// Adds one sample pass (called once per pass, in the order of the frame's offsets).
    fn add_pass(&mut self, pass: &Pass);
}

/// A frame's product, filled tile by tile.
pub trait Film {
    type Tile: FilmTile;
    type Error;
    /// An empty tile over the frame rows `rows`, for the passes to fill.
    fn tile(&self, rows: Range<u32>) -> Self::Tile;
    /// Takes a finished tile. Tiles arrive in row order, each once, covering the frame.
    fn merge(&mut self, tile: Self::Tile) -> Result<(), Self::Error>;
}

/// The beauty image: each pixel the mean of its samples' radiance.
pub struct HdrFilm {
    pub image: HdrImage,
}

impl HdrFilm {
    pub fn new(width: u32, height: u32) -> HdrFilm {
        HdrFilm {
            image: HdrImage::new(width, height),
        }
    }

    /// The bytes the film keeps per pixel.
    pub const BYTES_PER_PIXEL: u64 = 12;
}

/// A tile of summed radiance.
pub struct RadianceTile {
    pub rows: Range<u32>,
    pub pixels: Vec<[f32; 3]>,
}

impl RadianceTile {
    pub fn new(width: u32, rows: Range<u32>) -> RadianceTile {
        RadianceTile {
            pixels: vec![[0.0; 3]; width as usize * rows.len()],
            rows,
        }
    }
}

impl FilmTile for RadianceTile {
    fn add_pass(&mut self, pass: &Pass) {
        // `sum += w · v` per channel in the order of the passes: every film that averages
        // gives the same bits.
        for (out, radiance) in self.pixels.iter_mut().zip(pass.radiance) {
            for (o, v) in out.iter_mut().zip(radiance) {
                *o += pass.weight * v;
            }
        }
    }
}

impl Film for HdrFilm {
    type Tile = RadianceTile;
    type Error = std::convert::Infallible;

    fn tile(&self, rows: Range<u32>) -> RadianceTile {
        RadianceTile::new(self.image.width, rows)
    }

    fn merge(&mut self, tile: RadianceTile) -> Result<(), Self::Error> {
        let width = self.image.width as usize;
        let start = tile.rows.start as usize * width;
        self.image.pixels[start..start + tile.pixels.len()].copy_from_slice(&tile.pixels);
        Ok(())
    }
}
