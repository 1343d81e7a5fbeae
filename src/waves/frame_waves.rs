//! The wave field of one frame as the shading reads it: the filtered slope at a point for a
//! footprint, from the near-field grid where the frame has one and reads it there
//! (`near_field`), else from the filter banks' direct sums.

use super::filter_bank::{FilterBank, SymmetricHessian};
use super::near_field::{NearFieldGrid, WaveSlopes};
use glam::DVec2;

pub struct FrameWaves<'a> {
    /// The scene's `[[waves]]`, and the wind's components, laid out for the direct sums.
    pub explicit: &'a FilterBank,
    pub wind: &'a FilterBank,
    /// The near field's baked large waves, when the frame has them.
    pub near_field: Option<NearFieldGrid>,
    pub time_s: f64,
    /// Samples per pixel: each sample stands for this share of its pixel's footprint, over
    /// which its resolved slopes spread (`water_surface::wave_normals::footprint_spread`).
    pub samples_per_pixel: u32,
}

impl FrameWaves<'_> {
    /// No components at all: the water stays flat.
    pub fn is_flat(&self) -> bool {
        self.explicit.is_empty() && self.wind.is_empty()
    }

    /// The filtered slopes of each source at site plan `position` for `footprint_m`, with the
    /// Hessian of their sum.
    pub fn filtered_jet(&self, footprint_m: f64, position: DVec2) -> WaveSlopes {
        if let Some(near) = self
            .near_field
            .as_ref()
            .and_then(|grid| grid.filtered_jet(footprint_m, position, self.time_s))
        {
            return near;
        }
        let swell = self
            .explicit
            .filtered_jet(footprint_m, position, self.time_s);
        let sea = self.wind.filtered_jet(footprint_m, position, self.time_s);
        WaveSlopes {
            swell: swell.slope,
            sea: sea.slope,
            hessian: SymmetricHessian {
                xx: swell.hessian.xx + sea.hessian.xx,
                xy: swell.hessian.xy + sea.hessian.xy,
                yy: swell.hessian.yy + sea.hessian.yy,
            },
        }
    }

    /// As `filtered_jet`, without the Hessian where the direct sums need not form it.
    pub fn filtered_slopes(&self, footprint_m: f64, position: DVec2) -> WaveSlopes {
        if let Some(near) = self
            .near_field
            .as_ref()
            .and_then(|grid| grid.filtered_slopes(footprint_m, position, self.time_s))
        {
            return near;
        }
        WaveSlopes {
            swell: self
                .explicit
                .filtered_slope(footprint_m, position, self.time_s),
            sea: self.wind.filtered_slope(footprint_m, position, self.time_s),
            hessian: SymmetricHessian::default(),
        }
    }
}
