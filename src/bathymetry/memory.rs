//! What a triangulation costs per point, charged to the run's [`MemoryBudget`] before the
//! points are merged, so that a grid of 8192² cells is refused with a message instead of
//! aborting on a failed allocation inside the hash grid or spade (issue #15, reproducer 6).
//!
//! Per merged point (sounding or shoreline vertex), with about 3 edges and 2 faces per
//! vertex in a planar triangulation:
//!
//! | stage | bytes |
//! |---|---|
//! | depth points (`DepthPoint`) | 32 |
//! | merging: kept vertex 40, depth sum 8, hash-grid entry ≈ 28 (load factor 7/8), chain 4, position 16 | 96 |
//! | Morton order: positions 16, order and new index 8, reordered vertices 40 | 64 |
//! | spade: vertex with its data 64; 3 edges × (2 half-edges of 4 handles + flag) 108; 2 faces × 8 = 16 | 188 |
//! | copied out of spade: position 16, depth 8, origin 16; 2 faces × (vertices 12, neighbours 12, constraint flags 3, slot 4) | 102 |
//! | classification, 2 faces × 8 | 16 |
//!
//! That is 498, rounded to [`WORKING_BYTES_PER_POINT`] = 512, held while `build_tin` runs.
//! What stays for the render, [`KEPT_BYTES_PER_POINT`] = 192: the TIN (position 16, depth 8,
//! 2 faces × 12 = 48) and its copies in the renderer (the water-surface or terrain mesh at 24
//! per vertex and 2 × 12 per face, the raster scene at 48 per vertex and 2 × 20 per face).

use super::error::BathymetryError;
use crate::budget::{MemoryBudget, Reservation};
use std::path::Path;

/// Working memory of the triangulation per point, released when the TIN is built.
pub const WORKING_BYTES_PER_POINT: u64 = 512;
/// Memory per point that the TIN and the renderer's copies of it keep for the run.
pub const KEPT_BYTES_PER_POINT: u64 = 192;
/// Both: what a point costs at the peak of the triangulation.
pub const BYTES_PER_POINT: u64 = WORKING_BYTES_PER_POINT + KEPT_BYTES_PER_POINT;

/// Charges `points` points to `budget`: the kept part for the run, the working part until
/// the returned reservation is dropped. `path` is the soundings file the error names.
pub(crate) fn charge_triangulation<'b>(
    path: &Path,
    points: usize,
    budget: &'b MemoryBudget,
) -> Result<Reservation<'b>, BathymetryError> {
    let points = points as u64;
    let error = |source| BathymetryError::Budget {
        path: path.to_path_buf(),
        error: source,
    };
    let what = || format!("the triangulation of {points} points");
    budget
        .charge(what, points.saturating_mul(KEPT_BYTES_PER_POINT))
        .map_err(error)?;
    budget
        .reserve(what, points.saturating_mul(WORKING_BYTES_PER_POINT))
        .map_err(error)
}
