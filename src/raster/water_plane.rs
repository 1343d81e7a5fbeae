//! The water surface as the plane z = level, scan-converted analytically: each sample's ray
//! is intersected with the plane, and the water wins wherever no opaque surface is nearer.

use super::gbuffer::{GBuffer, GSample, SurfaceKind};
use crate::camera::PinholeCamera;
use glam::{DVec2, Vec2, Vec3};
use rayon::prelude::*;

/// The flat water surface of the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterPlane {
    /// Water level in the site frame [m].
    pub level_m: f64,
    /// Depth of the bottom below the surface [m] (may be ∞).
    pub depth_m: f32,
}

/// Writes water samples into `gbuffer` where the plane is the nearest surface.
/// `sample_offset` is the sample point inside each pixel (½, ½ = centre).
pub fn fill_water(
    gbuffer: &mut GBuffer,
    camera: &PinholeCamera,
    sample_offset: Vec2,
    water: &WaterPlane,
) {
    let width = gbuffer.width as usize;
    let y0 = gbuffer.y0 as usize;
    let level_render = water.level_m - camera.position_site().z;
    let forward = camera.forward();
    gbuffer
        .samples
        .par_chunks_mut(width)
        .enumerate()
        .for_each(|(row_index, row)| {
            let y = y0 + row_index;
            for (x, sample) in row.iter_mut().enumerate() {
                let pixel = DVec2::new(
                    x as f64 + sample_offset.x as f64,
                    y as f64 + sample_offset.y as f64,
                );
                let d = camera.ray_direction(pixel);
                if d.z >= 0.0 || level_render >= 0.0 {
                    continue;
                }
                let t = level_render / d.z;
                let depth = (t * d.dot(forward)) as f32;
                if sample.kind == SurfaceKind::Sky || depth < sample.view_depth_m {
                    *sample = GSample {
                        kind: SurfaceKind::Water,
                        view_depth_m: depth,
                        position: (d * t).as_vec3(),
                        normal: Vec3::Z,
                        uv: Vec2::ZERO,
                        albedo: GSample::FRAME_BOTTOM_ALBEDO,
                        material: u32::MAX,
                        triangle: u32::MAX,
                        water_depth_m: water.depth_m,
                        slope_variance: 0.0,
                        footprint_m: 0.0,
                    };
                }
            }
        });
}
