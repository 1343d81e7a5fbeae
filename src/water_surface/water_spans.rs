//! The pixels of a frame's first pass that see water, as one span per row (from the row's
//! first water pixel to its last), for the per-pixel data kept only there: the wave jets
//! (`water_surface::wave_jets`) and the sky's lobes (`shade::sky_lobes`).
//!
//! Why not one entry per pixel of the image: a frame allocates those arrays afresh, and the
//! water covers a third of a shore view. Over every pixel, the 1080p lake-wind frame's jets
//! and lobes took 125 MB; over the spans (the water and what interrupts it, a pier, a boat)
//! 42 MB, and the run 20 000 fewer page faults (159 000 instead of 179 000, `/usr/bin/time
//! -f %R`). Its wall time did not change measurably; the memory is what a 4K frame, or two
//! renders side by side, gains.

use crate::raster::gbuffer::{GBuffer, GSample, SurfaceKind};
use rayon::prelude::*;

/// One row's span: its pixels `first..end` are stored from `start` in the dense order.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct RowSpan {
    start: usize,
    first: u32,
    end: u32,
}

/// Each row's span of water pixels, and their dense order (row by row).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WaterSpans {
    /// The frame row of `rows[0]`.
    y0: u32,
    rows: Vec<RowSpan>,
    len: usize,
}

/// One row's part of a dense array: the row, its span's first pixel and its values.
pub struct SpanRow<'a, T> {
    pub y: u32,
    pub first_x: u32,
    pub values: &'a mut [T],
}

impl WaterSpans {
    /// The spans of the samples of `gbuffer` that see water.
    pub fn of_water(gbuffer: &GBuffer) -> WaterSpans {
        // Each row's first and last water pixel in parallel (the scan reads the whole
        // G-buffer), then the rows' starts in the dense order.
        let is_water = |g: &GSample| g.kind == SurfaceKind::Water;
        let bounds: Vec<(u32, u32)> = gbuffer
            .samples
            .par_chunks(gbuffer.width as usize)
            .map(|row| match row.iter().position(is_water) {
                Some(first) => {
                    let last = row.iter().rposition(is_water).unwrap_or(first);
                    (first as u32, last as u32 + 1)
                }
                None => (0, 0),
            })
            .collect();
        let mut len = 0;
        let rows = bounds
            .into_iter()
            .map(|(first, end)| {
                let span = RowSpan {
                    start: len,
                    first,
                    end,
                };
                len += (end - first) as usize;
                span
            })
            .collect();
        WaterSpans {
            y0: gbuffer.y0,
            rows,
            len,
        }
    }

    /// The number of pixels in the spans (water or not).
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Pixel (`x`, `y`)'s place in the dense order, or `None` outside the spans.
    #[inline]
    pub fn index(&self, x: u32, y: u32) -> Option<usize> {
        let row = self.rows.get(y.checked_sub(self.y0)? as usize)?;
        (row.first..row.end)
            .contains(&x)
            .then(|| row.start + (x - row.first) as usize)
    }

    /// `values` (one per pixel of the spans, in the dense order) split into its rows, for
    /// filling them in parallel.
    pub fn rows_mut<'a, T>(&self, values: &'a mut [T]) -> Vec<SpanRow<'a, T>> {
        assert_eq!(values.len(), self.len, "one value per pixel of the spans");
        let mut rest = values;
        self.rows
            .iter()
            .enumerate()
            .map(|(y, row)| {
                let (values, tail) =
                    std::mem::take(&mut rest).split_at_mut((row.end - row.first) as usize);
                rest = tail;
                SpanRow {
                    y: self.y0 + y as u32,
                    first_x: row.first,
                    values,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 7 × 4 G-buffer: row 0 no water, row 1 water at 2..5 with land at 3, row 2 water at
    /// 0 and 6 only, row 3 all water.
    fn gbuffer() -> GBuffer {
        let (width, height) = (7u32, 4u32);
        let water = |x: u32, y: u32| match y {
            0 => false,
            1 => (2..5).contains(&x) && x != 3,
            2 => x == 0 || x == 6,
            _ => true,
        };
        let samples = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| GSample {
                kind: if water(x, y) {
                    SurfaceKind::Water
                } else {
                    SurfaceKind::Opaque
                },
                ..GSample::SKY
            })
            .collect();
        GBuffer {
            width,
            height,
            y0: 0,
            samples,
        }
    }

    #[test]
    fn every_water_pixel_has_its_own_place_and_the_rows_split_the_same_way() {
        let g = gbuffer();
        let spans = WaterSpans::of_water(&g);
        // Spans: row 1 = 2..5 (3 pixels, the land between kept), row 2 = 0..7, row 3 = 0..7.
        assert_eq!(spans.len(), 3 + 7 + 7);
        let mut seen = vec![false; spans.len()];
        for y in 0..g.height {
            for x in 0..g.width {
                let index = spans.index(x, y);
                if g.at(x, y).kind == SurfaceKind::Water {
                    let i = index.expect("a water pixel lies in its row's span");
                    assert!(!seen[i], "({x}, {y}) shares place {i}");
                    seen[i] = true;
                }
                if let Some(i) = index {
                    seen[i] = true;
                }
            }
        }
        assert!(seen.iter().all(|&s| s), "every place belongs to a pixel");
        assert_eq!(spans.index(0, 0), None);
        assert_eq!(spans.index(1, 1), None);
        assert_eq!(spans.index(0, 9), None, "a row outside the image");

        // The rows' slices are the same places.
        let mut values = vec![(u32::MAX, u32::MAX); spans.len()];
        for row in spans.rows_mut(&mut values) {
            for (k, v) in row.values.iter_mut().enumerate() {
                *v = (row.first_x + k as u32, row.y);
            }
        }
        for (i, &(x, y)) in values.iter().enumerate() {
            assert_eq!(spans.index(x, y), Some(i));
        }
    }
}
