//! A film that writes the frame as a PNG while it renders: each finished tile is exposed,
//! tone mapped, encoded to sRGB codes and handed to the PNG stream, then dropped. The frame
//! is never whole in memory, so a 30000 × 20000 print needs the memory of its tiles in
//! flight (`render::frame::working_bytes`) and a few rows of the encoder.
//!
//! Only for a linear camera: a lens with distortion resamples the finished frame
//! (`render::lens_warp`), which needs all of it.

use super::OutputError;
use super::png::PngRowWriter;
use crate::composite::tone::{ToneMap, display_codes, display_codes_16bit};
use crate::render::film::{Film, RadianceTile};
use std::path::Path;

/// The frame's display image, streamed to a PNG file row band by row band.
pub struct PngFilm {
    writer: PngRowWriter,
    width: u32,
    bits: u8,
    exposure_ev100: f64,
    tone_map: ToneMap,
}

impl PngFilm {
    /// Starts the PNG `path` (written under a temporary name until [`PngFilm::finish`]) for
    /// a `width` × `height` frame at `bits` (8 or 16) per channel.
    pub fn create(
        path: &Path,
        (width, height): (u32, u32),
        bits: u8,
        exposure_ev100: f64,
        tone_map: ToneMap,
    ) -> Result<PngFilm, OutputError> {
        Ok(PngFilm {
            writer: PngRowWriter::create(path, width, height, bits)?,
            width,
            bits,
            exposure_ev100,
            tone_map,
        })
    }

    /// Ends the file and gives it its name; fails if the frame's rows were not all written.
    pub fn finish(self) -> Result<(), OutputError> {
        self.writer.finish()
    }
}

impl Film for PngFilm {
    type Tile = RadianceTile;
    type Error = OutputError;

    fn tile(&self, rows: std::ops::Range<u32>) -> RadianceTile {
        RadianceTile::new(self.width, rows)
    }

    fn merge(&mut self, tile: RadianceTile) -> Result<(), OutputError> {
        match self.bits {
            16 => self.writer.write_rows16(&display_codes_16bit(
                &tile.pixels,
                self.exposure_ev100,
                self.tone_map,
            )),
            _ => self.writer.write_rows(&display_codes(
                &tile.pixels,
                self.exposure_ev100,
                self.tone_map,
            )),
        }
    }
}
