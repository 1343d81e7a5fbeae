//! One bit per sample of a raster pass: whether scan conversion drew a surface there.
//!
//! The G-buffer answers the same question through each sample's `kind`, but a sample is
//! 68 bytes, and a 1080p G-buffer is 141 MB: a read at a scattered pixel costs a cache and
//! a TLB miss. The water's lookups into the mirrored view are scattered that way (each wave
//! tilts its sample's reflected ray elsewhere), and most of them land on the sky. Asked
//! first, this mask (260 KB at 1080p, within a core's L2) turns those away without touching
//! the G-buffer. In the mirrored pass, drawn means opaque: the mirrored scene has no water
//! faces (`RasterScene::mirrored_about`) and is rendered without the water plane
//! (`render::render_passes`).

use super::gbuffer::VisSample;
use rayon::prelude::*;

const WORD_BITS: usize = u64::BITS as usize;

/// The samples drawn by one scan conversion, row-major, one bit each.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    width: u32,
    height: u32,
    /// The frame row of the mask's first row.
    y0: u32,
    words: Vec<u64>,
}

impl Coverage {
    /// An empty mask (nothing drawn) of `width` × `height` samples.
    pub fn new(width: u32, height: u32) -> Coverage {
        Coverage::for_rows(width, 0, height)
    }

    /// An empty mask over the frame rows `y0 .. y0 + height`.
    pub fn for_rows(width: u32, y0: u32, height: u32) -> Coverage {
        let samples = width as usize * height as usize;
        Coverage {
            width,
            height,
            y0,
            words: vec![0; samples.div_ceil(WORD_BITS)],
        }
    }

    /// Sets the mask from a visibility buffer of the same size: a sample is drawn where a
    /// triangle survived its depth test.
    pub fn fill_from(&mut self, visibility: &[VisSample]) {
        assert_eq!(
            visibility.len(),
            self.width as usize * self.height as usize,
            "a coverage mask is filled from a visibility buffer of its own size"
        );
        self.words
            .par_iter_mut()
            .zip(visibility.par_chunks(WORD_BITS))
            .for_each(|(word, samples)| {
                *word = samples
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.source != VisSample::NONE)
                    .fold(0, |w, (bit, _)| w | (1 << bit));
            });
    }

    /// Whether the sample at frame pixel (`x`, `y`) (inside the mask) holds a surface.
    pub fn is_drawn(&self, x: u32, y: u32) -> bool {
        debug_assert!(x < self.width && y >= self.y0 && y < self.y0 + self.height);
        let i = (y - self.y0) as usize * self.width as usize + x as usize;
        self.words[i / WORD_BITS] >> (i % WORD_BITS) & 1 == 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn a_sample_is_drawn_exactly_where_its_visibility_has_a_source() {
        // 13 × 11 = 143 samples: two whole words and a partial one.
        let (width, height) = (13, 11);
        let drawn = |x: u32, y: u32| (x * 7 + y * 3).is_multiple_of(5) || (x == 12 && y == 10);
        let visibility: Vec<VisSample> = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| {
                if drawn(x, y) {
                    VisSample {
                        inv_w: 1.0,
                        source: x + y,
                        bary: Vec3::X,
                    }
                } else {
                    VisSample::EMPTY
                }
            })
            .collect();
        let mut mask = Coverage::new(width, height);
        mask.fill_from(&visibility);
        for y in 0..height {
            for x in 0..width {
                assert_eq!(mask.is_drawn(x, y), drawn(x, y), "sample ({x}, {y})");
            }
        }
        // Refilled from an empty pass, nothing is left drawn.
        mask.fill_from(&vec![VisSample::EMPTY; (width * height) as usize]);
        assert!((0..height).all(|y| (0..width).all(|x| !mask.is_drawn(x, y))));
    }
}
