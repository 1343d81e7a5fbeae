//! The sky's reflection through the glint lobe (`sky::rough_reflection`), evaluated once per
//! pixel, at the point where the pixel's centre ray meets the water, with the normal and
//! the unresolved slope variance of its wave jet there (`water_surface::wave_jets`), and shared by
//! the pixel's samples.
//!
//! Why: the lobe takes eight sky lookups where the mirror takes one, and at 4 samples per
//! pixel evaluating it per sample added about 80 % to the lake-wind frame (measured once,
//! with a build that did so: docs/waves.md §6). The sky blurred by the lobe changes slowly across a pixel: the
//! resolved waves' normals vary within a pixel by a fraction of their slope (a component is
//! resolved only from 4 footprints long), and the lobe averages the sky over slopes of the
//! unresolved σ, which the pixel's samples share. The samples' offsets are point-symmetric
//! about the pixel's centre, so the centre's lobe differs from the samples' mean by terms of
//! second order in the offsets; a lobe taken at one sample instead was first order, and
//! visibly shifted the wave pattern's reflection. Every other term (the sun's glint, the light
//! from the water, a mesh's reflection looked up along the sample's own lobe rays) stays per
//! sample. The frame's difference from per-sample lobes is bounded in tests/waves_render.rs.
//!
//! Only RGB lighting keeps the pixels' lobes; spectral lighting, whose band groups each
//! reflect their own sky, evaluates the lobe per sample.

use super::Lighting;
use crate::water_surface::water_spans::WaterSpans;
use crate::water_surface::wave_jets::PixelWaveJets;
use rayon::prelude::*;

/// One pixel's reflection through the lobe, per unit of incident radiance (f32, as the
/// G-buffer): the sky's reflected radiance, the lobe's albedo, the facets' mean Fresnel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyThroughLobe {
    pub sky: [f32; 3],
    pub albedo: f32,
    pub facet_reflectance: f32,
}

/// The frame's pixels' lobes, one per pixel with a wave jet, kept over the jets' spans.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PixelSkyLobes {
    spans: WaterSpans,
    lobes: Vec<Option<SkyThroughLobe>>,
}

impl PixelSkyLobes {
    /// Every pixel's lobe where `jets` has its centre; `None` with spectral lighting.
    pub fn compute(
        jets: &PixelWaveJets,
        lighting: &Lighting,
        level_render: f64,
    ) -> Option<PixelSkyLobes> {
        if !matches!(lighting, Lighting::Rgb(_)) {
            return None;
        }
        let lobes = (0..jets.len())
            .into_par_iter()
            .map(|index| {
                let (point, normal, slope_variance) = jets.centre(index, level_render)?;
                lighting.sky_through_lobe(point.normalize(), normal, slope_variance)
            })
            .collect();
        Some(PixelSkyLobes {
            spans: jets.spans().clone(),
            lobes,
        })
    }

    /// Pixel (`x`, `y`)'s lobe, if it has one.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Option<SkyThroughLobe> {
        self.lobes.get(self.spans.index(x, y)?).copied().flatten()
    }

    /// How many pixels hold a lobe (of all the frame's pixels).
    pub fn filled(&self) -> usize {
        self.lobes.iter().filter(|l| l.is_some()).count()
    }
}
