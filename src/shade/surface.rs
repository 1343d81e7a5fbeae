//! Opaque shore and construction surfaces: Lambertian under the sun, the sky and the light
//! the water sends up.
//!
//! Sky light on a tilted surface uses the isotropic view factor (1 + n_z)/2 of the diffuse
//! horizontal irradiance; the water below fills the rest of the view, (1 − n_z)/2 of its
//! diffuse upward irradiance, and sends the sun's mirror image as a beam
//! (`shade::water_upward`): without them the underside of a deck, which sees no sky,
//! was black, directly and in the water's reflection. Cast shadows come from the sun's
//! shadow maps (`raster::shadow_map`) as a sun visibility in [0, 1] that scales the sun's
//! term only (a shadow keeps the sky's light), and the sun's image by the visibility at the
//! water point it comes from. The sky's own occlusion by nearby meshes (a courtyard sees
//! less sky, the space under a deck less water) is not modelled.

use super::frame::FrameLighting;
use crate::radiometry::{Radiance, Rgb};
use glam::DVec3;

#[inline]
pub fn lambertian_radiance(frame: &FrameLighting, normal: DVec3, albedo: Rgb) -> Radiance {
    lambertian_radiance_lit(frame, normal, albedo, 1.0, 1.0)
}

/// As [`lambertian_radiance`], with `sun_visibility` of the sun reaching the point and
/// `water_sun_visibility` of it reaching the water point that mirrors it onto the point.
#[inline]
pub fn lambertian_radiance_lit(
    frame: &FrameLighting,
    normal: DVec3,
    albedo: Rgb,
    sun_visibility: f64,
    water_sun_visibility: f64,
) -> Radiance {
    let sun = frame.sun.irradiance_on(normal) * sun_visibility;
    let sky = frame
        .sky
        .irradiance_on(normal, frame.sky_horizontal_irradiance);
    let water = frame
        .water_upward()
        .irradiance_on(normal, water_sun_visibility);
    (sun + sky + water).lambertian_radiance(albedo)
}
