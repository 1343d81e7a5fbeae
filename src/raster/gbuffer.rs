//! The visibility buffer written by scan conversion and the G-buffer resolved from it.
//!
//! Scan conversion stores only what the depth test needs (triangle id, barycentrics, 1/w);
//! attributes are interpolated once per sample afterwards, for the surviving triangle only.

use super::scene::RasterScene;
use glam::{Vec2, Vec3};
use rayon::prelude::*;

/// The nearest fragment of one sample so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VisSample {
    /// 1/w of the nearest fragment; 0 where nothing was drawn (w = ∞).
    pub inv_w: f32,
    pub source: u32,
    pub bary: Vec3,
}

impl VisSample {
    pub const NONE: u32 = u32::MAX;
    pub const EMPTY: VisSample = VisSample {
        inv_w: 0.0,
        source: VisSample::NONE,
        bary: Vec3::ZERO,
    };
}

/// What a sample sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[repr(u8)]
pub enum SurfaceKind {
    /// Nothing: the sky.
    #[default]
    Sky,
    /// An opaque mesh (terrain, building).
    Opaque,
    /// The water surface.
    Water,
}

/// One G-buffer sample.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GSample {
    pub kind: SurfaceKind,
    /// Depth along the viewing direction [m] (∞ for sky).
    pub view_depth_m: f32,
    /// Position in render coordinates (site axes, camera at the origin) [m].
    pub position: Vec3,
    /// Unit shading normal, turned toward the camera.
    pub normal: Vec3,
    pub uv: Vec2,
    /// Linear albedo: material colour × texture × vertex colour. For water samples, the
    /// bottom's albedo at the point the view reaches when an albedo map gives it, else
    /// [`GSample::FRAME_BOTTOM_ALBEDO`] (the frame's one bottom albedo applies).
    pub albedo: Vec3,
    /// Material index (u32::MAX for water and sky).
    pub material: u32,
    /// Source triangle index (u32::MAX for water and sky).
    pub triangle: u32,
    /// Depth of water below the surface point [m] (water samples only).
    pub water_depth_m: f32,
    /// Mean-square slope of the waves the sample's footprint does not resolve (water samples
    /// of a scene with waves; 0 otherwise).
    pub slope_variance: f32,
    /// The footprint [m] the slope variance was split at (`water_surface::wave_normals`), for
    /// the glint's density of the explicit waves' unresolved slopes (`waves::slope_density`).
    pub footprint_m: f32,
}

impl GSample {
    /// The water sample's marker for "the frame's constant bottom albedo".
    pub const FRAME_BOTTOM_ALBEDO: Vec3 = Vec3::splat(-1.0);

    pub const SKY: GSample = GSample {
        kind: SurfaceKind::Sky,
        view_depth_m: f32::INFINITY,
        position: Vec3::ZERO,
        normal: Vec3::ZERO,
        uv: Vec2::ZERO,
        albedo: Vec3::ZERO,
        material: u32::MAX,
        triangle: u32::MAX,
        water_depth_m: 0.0,
        slope_variance: 0.0,
        footprint_m: 0.0,
    };
}

/// Row-major G-buffer of one sample per pixel, over the frame's rows `y0 .. y0 + height` (a
/// tile of the frame, or all of it).
#[derive(Clone, Debug, PartialEq)]
pub struct GBuffer {
    pub width: u32,
    pub height: u32,
    /// The frame row of the buffer's first row.
    pub y0: u32,
    pub samples: Vec<GSample>,
}

impl GBuffer {
    /// The sample of frame pixel (`x`, `y`), which must lie in the buffer's rows.
    pub fn at(&self, x: u32, y: u32) -> &GSample {
        debug_assert!(y >= self.y0 && y < self.y0 + self.height);
        &self.samples[((y - self.y0) as usize) * self.width as usize + x as usize]
    }

    /// The frame rows the buffer holds.
    pub fn rows(&self) -> std::ops::Range<u32> {
        self.y0..self.y0 + self.height
    }
}

/// Interpolates the surviving triangle's attributes for every sample, into an existing
/// G-buffer of the same size (no allocation per pass).
pub fn resolve_into(visibility: &[VisSample], scene: &RasterScene, gbuffer: &mut GBuffer) {
    gbuffer
        .samples
        .par_iter_mut()
        .zip(visibility.par_iter())
        .for_each(|(out, v)| {
            *out = if v.source == VisSample::NONE {
                GSample::SKY
            } else {
                resolve_sample(v, scene)
            };
        });
}

fn resolve_sample(v: &VisSample, scene: &RasterScene) -> GSample {
    let triangle = &scene.triangles[v.source as usize];
    let [i0, i1, i2] = triangle.vertices.map(|i| i as usize);
    let b = v.bary;
    let interpolate3 = |a: &[Vec3]| a[i0] * b.x + a[i1] * b.y + a[i2] * b.z;
    let position = interpolate3(&scene.positions);
    if triangle.water {
        // A face of the water surface: flat, and the depth below it interpolated from the
        // TIN's vertices.
        let d = &scene.water_depths;
        return GSample {
            kind: super::gbuffer::SurfaceKind::Water,
            view_depth_m: 1.0 / v.inv_w,
            position,
            normal: Vec3::Z,
            uv: Vec2::ZERO,
            albedo: GSample::FRAME_BOTTOM_ALBEDO,
            material: u32::MAX,
            triangle: v.source,
            water_depth_m: (d[i0] * b.x + d[i1] * b.y + d[i2] * b.z).max(0.0),
            slope_variance: 0.0,
            footprint_m: 0.0,
        };
    }
    let mut face_normal = (scene.positions[i1] - scene.positions[i0])
        .cross(scene.positions[i2] - scene.positions[i0])
        .normalize_or_zero();
    let mut normal = if triangle.smooth {
        interpolate3(&scene.normals).normalize_or(face_normal)
    } else {
        face_normal
    };
    // Two-sided surfaces: the side facing the camera (at the render origin, so −position
    // points at it) is decided by the *geometric* normal, and the shading normal follows it.
    // Deciding by the interpolated normal would flip it downward wherever a smooth surface is
    // seen at a grazing angle, blackening the terrain along every silhouette.
    if face_normal.dot(position) > 0.0 {
        face_normal = -face_normal;
        normal = -normal;
    }
    if triangle.smooth && normal.dot(face_normal) < 0.0 {
        // A shading normal on the far side of its own face (bad vertex normals): use the face.
        normal = face_normal;
    }
    let uv = scene.uvs[i0] * b.x + scene.uvs[i1] * b.y + scene.uvs[i2] * b.z;
    let material = &scene.materials[triangle.material as usize];
    let mut albedo = material.base_colour * interpolate3(&scene.colours);
    if let Some(texture) = &material.base_colour_texture {
        albedo *= texture.sample(uv);
    }
    GSample {
        kind: super::gbuffer::SurfaceKind::Opaque,
        view_depth_m: 1.0 / v.inv_w,
        position,
        normal,
        uv,
        albedo,
        material: triangle.material,
        triangle: v.source,
        water_depth_m: 0.0,
        slope_variance: 0.0,
        footprint_m: 0.0,
    }
}
