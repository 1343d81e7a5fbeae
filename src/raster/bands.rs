//! Scan conversion over screen tiles in parallel.
//!
//! The tiles are full-width bands of BAND_ROWS rows. Each band is a contiguous slice of the
//! target buffer, so rayon can hand bands to threads with `par_chunks_mut`: every pixel is
//! owned by exactly one thread, no locks, no copy-back. Triangles are binned to bands in
//! submission order and each band draws its triangles in that order, so depth ties resolve the
//! same way on any number of threads.

use super::setup::{FIXED_ONE, TriangleSetup};
use glam::Vec3;
use rayon::prelude::*;

/// Rows per tile.
pub const BAND_ROWS: usize = 16;

/// One covered sample of one triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// Source triangle index.
    pub source: u32,
    /// Perspective-correct barycentrics in the source triangle.
    pub bary: Vec3,
    /// 1/w at the sample (w = depth along the viewing direction).
    pub inv_w: f32,
}

/// For each band of the frame rows `y0 .. y0 + height` (bands of [`BAND_ROWS`] from `y0`),
/// the indices of the set-up triangles overlapping it, in submission order.
pub fn bin(setups: &[TriangleSetup], y0: u32, height: u32) -> Vec<Vec<u32>> {
    let bands = (height as usize).div_ceil(BAND_ROWS);
    let mut bins = vec![Vec::new(); bands];
    let (top, bottom) = (i64::from(y0), i64::from(y0) + i64::from(height) - 1);
    for (i, t) in setups.iter().enumerate() {
        if t.py_max < top || t.py_min > bottom {
            continue;
        }
        let first = (t.py_min.max(top) - top) as usize / BAND_ROWS;
        let last = (t.py_max.min(bottom) - top) as usize / BAND_ROWS;
        for bin in &mut bins[first..=last] {
            bin.push(i as u32);
        }
    }
    bins
}

/// Calls `visit(pixel, fragment)` for every covered sample, band by band in parallel.
/// `buffer` is the row-major target of `width` entries per row over the frame rows from
/// `y0` (the bins' rows: [`bin`]); `sample_offset` is the
/// sample point's offset inside each pixel in fixed point (FIXED_ONE/2 = the pixel centre).
/// `after_band` runs once per finished band (for progress reports).
#[allow(clippy::too_many_arguments)]
pub fn scan_convert<P, F>(
    setups: &[TriangleSetup],
    bins: &[Vec<u32>],
    width: u32,
    y0: u32,
    sample_offset: (i64, i64),
    buffer: &mut [P],
    visit: F,
    after_band: &(dyn Fn() + Sync),
) where
    P: Send,
    F: Fn(&mut P, &Fragment) + Sync,
{
    let width = width as usize;
    buffer
        .par_chunks_mut(width * BAND_ROWS)
        .zip(bins.par_iter())
        .enumerate()
        .for_each(|(band, (rows, triangles))| {
            let band_y0 = i64::from(y0) + (band * BAND_ROWS) as i64;
            let band_y1 = band_y0 + (rows.len() / width) as i64 - 1;
            for &index in triangles {
                draw_in_band(
                    &setups[index as usize],
                    band_y0,
                    band_y1,
                    width,
                    sample_offset,
                    rows,
                    &visit,
                );
            }
            after_band();
        });
}

#[inline]
fn draw_in_band<P, F>(
    t: &TriangleSetup,
    band_y0: i64,
    band_y1: i64,
    width: usize,
    (ox, oy): (i64, i64),
    rows: &mut [P],
    visit: &F,
) where
    F: Fn(&mut P, &Fragment),
{
    let y0 = t.py_min.max(band_y0);
    let y1 = t.py_max.min(band_y1);
    if y0 > y1 {
        return;
    }
    let edges = t.edges();
    let inv_area = 1.0 / t.area as f64;
    let sample_x0 = t.px_min * FIXED_ONE + ox;
    for py in y0..=y1 {
        let sy = py * FIXED_ONE + oy;
        let mut e = edges.map(|edge| edge.at(sample_x0, sy));
        let step = edges.map(|edge| edge.a * FIXED_ONE);
        let row = &mut rows[(py - band_y0) as usize * width..][..width];
        for px in t.px_min..=t.px_max {
            let inside = (e[0] + edges[0].bias) | (e[1] + edges[1].bias) | (e[2] + edges[2].bias);
            if inside >= 0 {
                let lambda = e.map(|v| v as f64 * inv_area);
                let weighted = [
                    lambda[0] * t.inv_w[0] as f64,
                    lambda[1] * t.inv_w[1] as f64,
                    lambda[2] * t.inv_w[2] as f64,
                ];
                let inv_w = weighted[0] + weighted[1] + weighted[2];
                let bary = (t.source_bary[0] * weighted[0] as f32
                    + t.source_bary[1] * weighted[1] as f32
                    + t.source_bary[2] * weighted[2] as f32)
                    / inv_w as f32;
                visit(
                    &mut row[px as usize],
                    &Fragment {
                        source: t.source,
                        bary,
                        inv_w: inv_w as f32,
                    },
                );
            }
            e[0] += step[0];
            e[1] += step[1];
            e[2] += step[2];
        }
    }
}
