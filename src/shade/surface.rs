//! Opaque shore and construction surfaces: Lambertian under the sun and the sky.
//!
//! Sky light on a tilted surface uses the isotropic view factor (1 + n_z)/2 of the diffuse
//! horizontal irradiance. Cast shadows come from the sun's shadow maps
//! (`raster::shadow_map`) as a sun visibility in [0, 1] that scales the sun's term only: a
//! shadow keeps the sky's light. The sky's own occlusion by nearby meshes (a courtyard sees
//! less sky) is not modelled.

use super::frame::FrameLighting;
use crate::radiometry::{Radiance, Rgb};
use glam::DVec3;

#[inline]
pub fn lambertian_radiance(frame: &FrameLighting, normal: DVec3, albedo: Rgb) -> Radiance {
    let sun = frame.sun.irradiance_on(normal);
    let sky = frame
        .sky
        .irradiance_on(normal, frame.sky_horizontal_irradiance);
    (sun + sky).lambertian_radiance(albedo)
}

/// As [`lambertian_radiance`], with `sun_visibility` of the sun reaching the point.
#[inline]
pub fn lambertian_radiance_lit(
    frame: &FrameLighting,
    normal: DVec3,
    albedo: Rgb,
    sun_visibility: f64,
) -> Radiance {
    let sun = frame.sun.irradiance_on(normal) * sun_visibility;
    let sky = frame
        .sky
        .irradiance_on(normal, frame.sky_horizontal_irradiance);
    (sun + sky).lambertian_radiance(albedo)
}
