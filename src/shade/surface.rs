//! Opaque shore and construction surfaces: Lambertian under the sun and the sky.
//!
//! Sky light on a tilted surface uses the isotropic view factor (1 + n_z)/2 of the diffuse
//! horizontal irradiance. There are no cast shadows yet (a shadow map is planned with the
//! photo montage), so a slope facing the sun is lit even behind a hill.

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
