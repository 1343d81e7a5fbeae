//! The bottom point Q seen through each water sample: the refracted view ray from the
//! surface point P is followed to where it really meets the bottom, instead of assuming the
//! bottom flat under P (r = z_d/μ).
//!
//! Every term of the corrected model depends on the bottom only through the path length r
//! from P to Q and the depth of Q: the QSS column integrates along the view ray from P to Q
//! with the sun attenuated by the depth of each scattering point (s·μ at distance s, whatever
//! the bottom does), the bottom's irradiance is the light at Q's depth z_Q, and the bottom's
//! radiance is attenuated over r. Under a horizontal layer of water z_Q = r·μ, so the sample's
//! depth replaced by z_Q makes the flat-bottom closed forms exact for any bottom shape
//! (eqs. 8 and 13–15 corrected, with r in place of z_d/μ). What stays approximate is the
//! bottom's tilt: Q is treated as a horizontal Lambertian patch under the slab's light field.

use crate::camera::PinholeCamera;
use crate::optics::fresnel;
use crate::raster::gbuffer::{GBuffer, SurfaceKind};
use glam::{DVec2, DVec3, Vec3};
use rayon::prelude::*;

/// Longest refracted path followed [m]; beyond it the bottom cannot be seen in any water.
pub const MAX_BOTTOM_PATH_M: f64 = 2.0e4;

/// How a G-buffer pass finds each water sample's bottom point Q.
pub struct BottomLookup<'a> {
    /// `first_hit(origin_site, direction)`: the distance to the bottom along a unit
    /// direction, or `None` when the ray leaves the surveyed bottom. Without it the bottom is
    /// taken as flat under each sample (r = z_d/μ).
    pub first_hit: Option<&'a (dyn Fn(DVec3, DVec3) -> Option<f64> + Sync)>,
    /// The bottom's linear albedo at a plan position, where a map gives one.
    pub albedo_at: Option<&'a (dyn Fn(DVec2) -> Option<[f32; 3]> + Sync)>,
}

/// For each water sample: with `first_hit`, replaces its depth by the depth z_Q = r·μ of the
/// bottom point its refracted view ray reaches (samples whose ray leaves the survey keep the
/// depth under P); with `albedo_at`, stores the bottom's albedo at Q in the sample.
/// `refractive_index` is the water's.
pub fn trace_bottom_points(
    gbuffer: &mut GBuffer,
    camera: &PinholeCamera,
    refractive_index: f64,
    lookup: &BottomLookup,
) {
    if lookup.first_hit.is_none() && lookup.albedo_at.is_none() {
        return;
    }
    let camera_site = camera.position_site();
    gbuffer.samples.par_iter_mut().for_each(|g| {
        if g.kind != SurfaceKind::Water || g.water_depth_m <= 0.0 {
            return;
        }
        let position = g.position.as_dvec3();
        let view = position.normalize_or_zero();
        let Some(refracted) = fresnel::refract(view, g.normal.as_dvec3(), refractive_index) else {
            return;
        };
        let mu = -refracted.z;
        if mu <= 0.0 {
            return;
        }
        let surface = camera_site + position;
        let mut path = g.water_depth_m as f64 / mu;
        if let Some(first_hit) = lookup.first_hit
            && let Some(r) = first_hit(surface, refracted)
        {
            g.water_depth_m = (r * mu).max(0.0) as f32;
            path = r;
        }
        if let Some(albedo_at) = lookup.albedo_at
            && path.is_finite()
        {
            let bottom = surface + refracted * path;
            if let Some(albedo) = albedo_at(DVec2::new(bottom.x, bottom.y)) {
                g.albedo = Vec3::from_array(albedo);
            }
        }
    });
}
