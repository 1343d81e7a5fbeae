//! The plan view of the water as it looks from straight above under the scene's sun and sky:
//! depth resampled from the TIN on a regular grid, and the colour of each cell from the same
//! radiative transfer as the perspective render (the view down the vertical through a flat
//! surface, so the colour depends on the depth alone), with the legend's colours from the
//! same function. Map furniture is `map`'s; files are the CLI's.

use crate::bathymetry::{BathymetryError, DepthGrid, Tin, grid_covering, resample};
use crate::composite::HdrImage;
use crate::composite::tone::{ToneMap, to_display};
use crate::map::LegendStop;
use crate::shade::Lighting;
use glam::DVec3;
use rayon::prelude::*;

/// Nodes of the colour-over-depth table. The radiance is a smooth function of depth (sums of
/// exponentials in it), so linear interpolation on 4096 nodes is far below an 8-bit step.
const DEPTH_NODES: usize = 4096;

/// Legend stops from the surface to the deepest point.
const LEGEND_STOPS: usize = 65;

/// Largest side of a plan view, in cells.
pub const MAX_SIDE_CELLS: usize = 16384;

/// Why a plan view cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum PlanViewError {
    #[error("the bathymetry has no water faces to map")]
    NoWater,
    #[error(
        "a {width} × {height} grid at {cell_m} m cells exceeds {MAX_SIDE_CELLS} cells a side; choose a coarser --resolution-m"
    )]
    TooLarge {
        width: usize,
        height: usize,
        cell_m: f64,
    },
    #[error("--resolution-m {0}: must be a finite number > 0")]
    Resolution(f64),
    #[error("{0}; or choose a coarser --resolution-m")]
    Budget(crate::budget::BudgetError),
    #[error(transparent)]
    Resample(#[from] BathymetryError),
}

/// A plan view ready for `map::compose_map`.
pub struct PlanView {
    pub grid: DepthGrid,
    /// sRGB per cell, north up (land cells black; the map paints them).
    pub plan_rgb: Vec<[u8; 3]>,
    pub legend: Vec<LegendStop>,
    pub deepest_m: f64,
}

/// A cell size that gives about `target_cells` along the water's longer side, rounded to
/// 1, 2 or 5 × 10ⁿ m.
pub fn default_cell_m(tin: &Tin, target_cells: usize) -> f64 {
    let (_, w, h) = grid_covering(tin, 1.0);
    let extent = w.max(h).max(1) as f64;
    let raw = extent / target_cells.max(1) as f64;
    let decade = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&c| c >= raw)
        .unwrap_or(10.0 * decade)
}

/// A contour interval of 1, 2 or 5 × 10ⁿ m giving about ten contours down to `deepest_m`.
pub fn default_contour_interval_m(deepest_m: f64) -> f64 {
    let raw = (deepest_m / 10.0).max(0.1);
    let decade = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&c| c >= raw * 0.999)
        .unwrap_or(10.0 * decade)
}

/// Bytes the map keeps per grid cell until it is written: the depth (f32), its radiance
/// (3 × f32), the plan's colours (3 × u8), the composed sheet with its margins (RGBA, about
/// 1.5 × the plan) and the encoders' buffers, rounded up.
pub const BYTES_PER_CELL: u64 = 64;

/// The depth grid at `cell_m` over the water's bounding box, and its colours; the grid's
/// memory is charged to `budget` before it is allocated.
pub fn plan_view(
    tin: &Tin,
    lighting: &Lighting,
    cell_m: f64,
    exposure_ev100: f64,
    tone_map: ToneMap,
    budget: &crate::budget::MemoryBudget,
) -> Result<PlanView, PlanViewError> {
    if !(cell_m.is_finite() && cell_m > 0.0) {
        return Err(PlanViewError::Resolution(cell_m));
    }
    if tin.water_triangles.is_empty() {
        return Err(PlanViewError::NoWater);
    }
    let (north_west, width, height) = grid_covering(tin, cell_m);
    if width > MAX_SIDE_CELLS || height > MAX_SIDE_CELLS || width == 0 || height == 0 {
        return Err(PlanViewError::TooLarge {
            width,
            height,
            cell_m,
        });
    }
    budget
        .charge(
            || format!("a {width} × {height} depth map at {cell_m} m cells"),
            (width as u64)
                .saturating_mul(height as u64)
                .saturating_mul(BYTES_PER_CELL),
        )
        .map_err(PlanViewError::Budget)?;
    let grid = resample(tin, north_west, cell_m, width, height)?;
    let deepest_m = grid
        .depth_m
        .iter()
        .filter(|d| d.is_finite())
        .fold(0.0f64, |m, &d| m.max(d as f64))
        .max(1e-3);
    // Radiance toward a viewer straight above, per depth node.
    let down = DVec3::NEG_Z;
    let step = deepest_m / (DEPTH_NODES - 1) as f64;
    let table: Vec<[f32; 3]> = (0..DEPTH_NODES)
        .into_par_iter()
        .map(|k| {
            lighting
                .water(down, DVec3::Z, k as f64 * step)
                .rgb()
                .to_f32()
        })
        .collect();
    let radiance_at = |depth: f64| -> [f32; 3] {
        let x = (depth / step).clamp(0.0, (DEPTH_NODES - 1) as f64);
        let k = (x as usize).min(DEPTH_NODES - 2);
        let f = (x - k as f64) as f32;
        std::array::from_fn(|c| table[k][c] + (table[k + 1][c] - table[k][c]) * f)
    };
    let hdr = HdrImage {
        width: width as u32,
        height: height as u32,
        pixels: grid
            .depth_m
            .par_iter()
            .map(|&d| {
                if d.is_finite() {
                    radiance_at(d as f64)
                } else {
                    [0.0; 3]
                }
            })
            .collect(),
    };
    let display = to_display(&hdr, exposure_ev100, tone_map);
    let plan_rgb = display
        .rgb8
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    let legend_hdr = HdrImage {
        width: LEGEND_STOPS as u32,
        height: 1,
        pixels: (0..LEGEND_STOPS)
            .map(|k| radiance_at(deepest_m * k as f64 / (LEGEND_STOPS - 1) as f64))
            .collect(),
    };
    let legend_display = to_display(&legend_hdr, exposure_ev100, tone_map);
    let legend = legend_display
        .rgb8
        .chunks_exact(3)
        .enumerate()
        .map(|(k, p)| LegendStop {
            depth_m: deepest_m * k as f64 / (LEGEND_STOPS - 1) as f64,
            rgb: [p[0], p[1], p[2]],
        })
        .collect();
    Ok(PlanView {
        grid,
        plan_rgb,
        legend,
        deepest_m,
    })
}
