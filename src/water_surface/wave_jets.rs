//! The filtered wave slope evaluated once per pixel, at the point where the pixel's centre
//! ray meets the water, with its Hessian, so that every sample of the pixel takes its slope
//! from the first-order Taylor expansion instead of summing the wave components again.
//!
//! Why this is accurate enough: a sample lies at most about half a footprint L from the
//! pixel's centre point, and a wave component enters the normal only once λ > 4L (weight 0
//! there, 1 from 8L: `waves::footprint`). The first term dropped by the expansion is
//! ½ (k·δ)² of the component's slope amplitude, k·δ ≤ 2π·½L/λ: 0.39 rad, so 7.7 % of that
//! component's slope, at the shortest fully resolved wave (λ = 8L), 31 % at 4L where its
//! weight is 0, and it falls as (L/λ)² for longer waves. On the lake's wind sea the
//! extrapolated normals differ from the per-sample sums by the figures in docs/waves.md
//! (`tests/waves_render.rs` bounds the frame's difference). The unresolved slope variance,
//! which depends only on the footprint, is the pixel's for all its samples.
//!
//! Cost: one sum with curvature per pixel (about 1.3 times a slope-only sum) instead of one
//! per sample; at 4 samples per pixel the waves' share of the frame falls to about a third
//! (docs/performance.md).

use super::water_spans::WaterSpans;
use super::wave_normals::{
    bumped_normal, footprint_m, footprint_spread, unresolved_slope_variance,
};
use crate::camera::PinholeCamera;
use crate::raster::gbuffer::{GBuffer, SurfaceKind};
use crate::waves::frame_waves::FrameWaves;
use glam::{DVec2, DVec3, Vec2};
use rayon::prelude::*;

/// One pixel's expansion point and the filtered slope's value and gradient there.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct WaveJet {
    /// Where the centre ray meets the water, in render coordinates (x, y) [m].
    centre: Vec2,
    /// The filtered slope ∇η at `centre`.
    slope: Vec2,
    /// ∇∇η at `centre`: xx, xy, yy [m⁻¹].
    hessian: [f32; 3],
    /// The slope variance of what the pixel does not resolve, for the glint lobe.
    slope_variance: f32,
    /// False where the centre ray does not reach the water (sky, horizon): those pixels'
    /// samples sum the components themselves.
    valid: bool,
}

// Every pass reads the frame's jets: they are kept small.
const _: () = assert!(std::mem::size_of::<WaveJet>() == 36);

/// The slope of what a sample's pixel resolves, and the variance of the rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleSlope {
    pub gradient: DVec2,
    pub slope_variance: f64,
    /// The footprint [m] the variance was split at.
    pub footprint_m: f64,
    /// ∇∇η of the resolved slope there: xx, xy, yy [m⁻¹].
    pub hessian: [f64; 3],
}

/// A frame's per-pixel wave jets, over the water's spans of its first pass (the rows'
/// stretches from their first water pixel to their last: `water_surface::water_spans`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PixelWaveJets {
    spans: WaterSpans,
    jets: Vec<WaveJet>,
    /// The water plane's height in render coordinates and the focal length [px]: what
    /// gives a jet's footprint back from its centre.
    level_render: f64,
    focal_px: f64,
}

impl PixelWaveJets {
    /// The jets of `waves` for the pixels whose sample in `gbuffer` is water, for the water
    /// plane z = `water_level_m` (the flat plane, or the TIN's water faces, which lie in it).
    /// Other pixels get none: their samples that see water sum the components themselves.
    pub fn compute(
        gbuffer: &GBuffer,
        camera: &PinholeCamera,
        water_level_m: f64,
        waves: &FrameWaves,
        wind_slope_variance: Option<f64>,
    ) -> PixelWaveJets {
        let camera_site = camera.position_site();
        let level_render = water_level_m - camera_site.z;
        let focal_px = camera.focal_px();
        let spans = WaterSpans::of_water(gbuffer);
        let mut jets = vec![WaveJet::default(); spans.len()];
        spans.rows_mut(&mut jets).into_par_iter().for_each(|row| {
            let y = row.y;
            for (k, jet) in row.values.iter_mut().enumerate() {
                let x = row.first_x + k as u32;
                if gbuffer.at(x, y).kind != SurfaceKind::Water {
                    continue;
                }
                let pixel = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let direction = camera.ray_direction(pixel);
                if direction.z >= 0.0 || level_render >= 0.0 {
                    continue;
                }
                let centre = direction * (level_render / direction.z);
                let footprint = footprint_m(centre, focal_px);
                let plan = DVec2::new(camera_site.x + centre.x, camera_site.y + centre.y);
                let slopes = waves.filtered_jet(footprint, plan);
                let slope = slopes.swell.gradient + slopes.sea.gradient;
                let hessian = [slopes.hessian.xx, slopes.hessian.xy, slopes.hessian.yy];
                *jet = WaveJet {
                    centre: Vec2::new(centre.x as f32, centre.y as f32),
                    slope: slope.as_vec2(),
                    hessian: hessian.map(|h| h as f32),
                    slope_variance: unresolved_slope_variance(
                        &slopes.swell,
                        &slopes.sea,
                        wind_slope_variance,
                    ) as f32,
                    valid: true,
                };
            }
        });
        PixelWaveJets {
            spans,
            jets,
            level_render,
            focal_px,
        }
    }

    /// Jet `index`'s (in the spans' dense order) expansion point (render coordinates, the
    /// camera at the origin), its bumped normal there and its unresolved slope variance, or
    /// None where its pixel has no jet.
    pub fn centre(&self, index: usize, level_render: f64) -> Option<(DVec3, DVec3, f64)> {
        let jet = self.jets.get(index).filter(|j| j.valid)?;
        let point = DVec3::new(jet.centre.x as f64, jet.centre.y as f64, level_render);
        // The normal is made from the stored slope, as the samples' normals are: storing it
        // too would make the frame's jets a third larger (48 bytes a pixel, not 36), and they
        // are read by every pass.
        let normal = bumped_normal(jet.slope.as_dvec2(), point);
        // The pixel's one sky lobe stands for the whole pixel: its slopes spread over all of
        // its footprint.
        let spread = footprint_spread(jet.hessian.map(f64::from), point, self.focal_px, 1);
        Some((point, normal, jet.slope_variance as f64 + spread))
    }

    /// The pixels the jets are kept for.
    pub fn spans(&self) -> &WaterSpans {
        &self.spans
    }

    /// The number of jets' places (the spans' pixels, with a jet or not).
    pub fn len(&self) -> usize {
        self.jets.len()
    }

    pub fn is_empty(&self) -> bool {
        self.jets.is_empty()
    }

    /// The slope at the water sample of pixel (`x`, `y`) at render-frame plan position
    /// `plan`, or None where the pixel has no jet.
    pub fn slope_at(&self, x: u32, y: u32, plan: Vec2) -> Option<SampleSlope> {
        let jet = self.jets.get(self.spans.index(x, y)?).filter(|j| j.valid)?;
        let d = plan - jet.centre;
        let [xx, xy, yy] = jet.hessian;
        let gradient = jet.slope + Vec2::new(xx * d.x + xy * d.y, xy * d.x + yy * d.y);
        let centre = DVec3::new(jet.centre.x as f64, jet.centre.y as f64, self.level_render);
        Some(SampleSlope {
            gradient: gradient.as_dvec2(),
            slope_variance: jet.slope_variance as f64,
            footprint_m: footprint_m(centre, self.focal_px),
            hessian: [xx, xy, yy].map(f64::from),
        })
    }
}
