//! The per-sample integrator: asks optics and sky for the radiance each G-buffer sample sends
//! toward the camera. Linear RGB, no clamping (the sun's reflection is ~10⁵ × the sky).

pub mod frame;
pub mod reflection;
pub mod sky_lobes;
pub mod spectral;
pub mod sun_pixels;
pub mod surface;
pub mod water;
pub mod water_upward;

use crate::camera::PinholeCamera;
use crate::radiometry::{Radiance, Rgb};
use crate::raster::SunShadows;
use crate::raster::gbuffer::{GBuffer, SurfaceKind};
pub use frame::FrameLighting;
pub use reflection::{MirrorView, ReflectedMesh};
pub use sky_lobes::PixelSkyLobes;
pub use spectral::SpectralLighting;

/// The share of a pixel's view that a bump-mapped facet takes, relative to the flat surface
/// it is painted on: a facet of normal n covers 1/(n·z) of the plane's area per unit plane
/// area, and is seen from the camera (unit direction −view) at (n·v)/(n·z), against the
/// plane's z·v. Bump mapping keeps the flat geometry, so without this factor facets turned
/// toward the camera would count as little as those turned away — a bias that grew the
/// more waves a finer pixel resolved (the sun's glitter lost 3 % per halving of the pixel).
/// Unclamped, its mean over a periodic surface is exactly 1 (∫(n·v)/(n·z) dA is the
/// surface's projected area, the plane's), and it is 1 for flat water. Facets turned away
/// from the camera are clamped (here at 0, and by the normal's facing fix in
/// `wave_normals`), which lifts the mean slightly above 1 where resolved slopes approach the
/// view's elevation, at grazing views; the self-shadowing (masking) of resolved waves is not
/// modelled.
#[inline]
pub fn bumped_area_weight(normal: DVec3, view: DVec3) -> f32 {
    let to_camera = -view;
    let plane = to_camera.z;
    if normal.z >= 1.0 || plane <= 0.0 {
        return 1.0;
    }
    ((normal.dot(to_camera) / (normal.z * plane)).max(0.0)) as f32
}

/// How a frame's water reflects the sun.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SunOnWater {
    /// Still water: a mirror, the sun's disk where the mirror direction meets it.
    #[default]
    Mirror,
    /// Waves: the glint lobe of each sample's unresolved slopes widened by the sun's disk.
    Glint,
    /// As `Glint`, and the sky's reflection blurred by the same lobe
    /// (`sky::rough_reflection`; `render --sky-reflection lobe`, the default). The sky
    /// rides on the sun's setting because one lobe serves both.
    Lobe,
}

/// A frame's lighting: RGB (the default) or spectral bands converted to RGB.
#[derive(Clone, Debug)]
pub enum Lighting {
    Rgb(Box<FrameLighting>),
    Spectral(SpectralLighting),
}

impl Lighting {
    #[inline]
    pub fn water(&self, view: DVec3, normal: DVec3, depth_m: f64) -> Radiance {
        match self {
            Lighting::Rgb(f) => water::water_radiance(f, view, normal, depth_m),
            Lighting::Spectral(s) => s.water(view, normal, depth_m),
        }
    }

    /// As [`Self::water`], with the sun reflected as `sun` says and, when given, the
    /// bottom's linear RGB albedo at the point seen instead of the frame's.
    #[inline]
    pub fn water_with(
        &self,
        view: DVec3,
        normal: DVec3,
        depth_m: f64,
        sun: water::SunReflection,
        bottom_albedo: Option<Rgb>,
    ) -> Radiance {
        match self {
            Lighting::Rgb(f) => {
                water::water_radiance_with(f, view, normal, depth_m, sun, bottom_albedo)
            }
            Lighting::Spectral(s) => s.water_with(view, normal, depth_m, sun, bottom_albedo),
        }
    }

    /// As [`Self::water_with`], with the meshes' shadow and reflection.
    #[inline]
    pub fn water_occluded(
        &self,
        view: DVec3,
        normal: DVec3,
        depth_m: f64,
        sun: water::SunReflection,
        bottom_albedo: Option<Rgb>,
        occlusion: water::Occlusion,
    ) -> Radiance {
        match self {
            Lighting::Rgb(f) => {
                water::water_terms_occluded(f, view, normal, depth_m, sun, bottom_albedo, occlusion)
                    .total()
            }
            Lighting::Spectral(s) => {
                s.water_occluded(view, normal, depth_m, sun, bottom_albedo, occlusion)
            }
        }
    }

    /// The pixel's reflection through the lobe of unresolved mean-square slope
    /// `slope_variance`, for its samples to share: RGB lighting only (spectral band groups
    /// each reflect their own sky, per sample); `None` for a mirror.
    pub fn sky_through_lobe(
        &self,
        view: DVec3,
        normal: DVec3,
        slope_variance: f64,
    ) -> Option<sky_lobes::SkyThroughLobe> {
        match self {
            Lighting::Rgb(f) => water::sky_through_lobe(f, view, normal, slope_variance),
            Lighting::Spectral(_) => None,
        }
    }

    /// As [`Self::surface`], with the meshes' shadows: `shadows`' sun visibility at the
    /// render-space `position` and at the water point (`level_render` high) that mirrors the
    /// sun onto it.
    #[inline]
    pub fn surface_lit(
        &self,
        position: Vec3,
        normal: DVec3,
        albedo: Rgb,
        shadows: &SunShadows,
        level_render: f32,
    ) -> Radiance {
        let sun_visibility = shadows.sun_visibility(position, normal.as_vec3()) as f64;
        let water_sun_visibility = self
            .first_frame()
            .water_upward()
            .sun_source(position.as_dvec3(), f64::from(level_render))
            .map_or(0.0, |p| shadows.sun_visibility(p.as_vec3(), Vec3::Z) as f64);
        match self {
            Lighting::Rgb(f) => surface::lambertian_radiance_lit(
                f,
                normal,
                albedo,
                sun_visibility,
                water_sun_visibility,
            ),
            Lighting::Spectral(s) => {
                s.surface_lit(normal, albedo, sun_visibility, water_sun_visibility)
            }
        }
    }

    /// The unit direction toward the sun, when it is above the horizon.
    pub fn sun_direction(&self) -> Option<DVec3> {
        let sun = match self {
            Lighting::Rgb(f) => &f.sun,
            Lighting::Spectral(s) => &s.first_frame().sun,
        };
        sun.is_above_horizon().then(|| sun.direction())
    }

    /// The frame of the water's optics and the refracted sun (every spectral band group
    /// shares the refractive index, hence the refracted directions).
    fn first_frame(&self) -> &FrameLighting {
        match self {
            Lighting::Rgb(f) => f,
            Lighting::Spectral(s) => s.first_frame(),
        }
    }

    /// Gives every frame the density of the explicit waves' unresolved slopes.
    pub fn set_explicit_slopes(
        &mut self,
        density: std::sync::Arc<crate::waves::slope_density::UnresolvedSlopeDensity>,
    ) {
        match self {
            Lighting::Rgb(f) => f.explicit_slopes = Some(density),
            Lighting::Spectral(s) => {
                for f in s.frames_mut() {
                    f.explicit_slopes = Some(density.clone());
                }
            }
        }
    }

    /// Adds a note on a term the frame skips.
    pub fn add_note(&mut self, note: String) {
        match self {
            Lighting::Rgb(f) => f.notes.push(note),
            Lighting::Spectral(s) => s.add_note(note),
        }
    }

    #[inline]
    pub fn surface(&self, normal: DVec3, albedo: Rgb) -> Radiance {
        match self {
            Lighting::Rgb(f) => surface::lambertian_radiance(f, normal, albedo),
            Lighting::Spectral(s) => s.surface(normal, albedo),
        }
    }

    #[inline]
    pub fn environment(&self, direction: DVec3) -> Radiance {
        match self {
            Lighting::Rgb(f) => f.environment(direction),
            Lighting::Spectral(s) => s.environment(direction),
        }
    }

    /// The sky's radiance from `direction`, without the sun's disk.
    #[inline]
    pub fn sky_radiance(&self, direction: DVec3) -> Radiance {
        match self {
            Lighting::Rgb(f) => f.sky_radiance(direction),
            Lighting::Spectral(s) => s.sky_radiance(direction),
        }
    }

    /// The mean radiance of a pixel whose share of the sun's disk is `covered`
    /// (`sun_pixels::SunPixels::share`).
    #[inline]
    pub fn sun_covered_radiance(&self, covered: f64) -> Radiance {
        match self {
            Lighting::Rgb(f) => f.sun.covered_radiance(covered),
            Lighting::Spectral(s) => s.sun_covered_radiance(covered),
        }
    }

    /// Terms the frame skips, and why.
    pub fn notes(&self) -> &[String] {
        match self {
            Lighting::Rgb(f) => &f.notes,
            Lighting::Spectral(s) => s.notes(),
        }
    }
}
use glam::{DVec2, DVec3, Vec2, Vec3};
use rayon::prelude::*;

/// Adds `weight` × the radiance of every sample of `gbuffer` into `accumulator` (row-major,
/// one RGB per pixel). Rows are shaded in parallel; each pixel is written by one thread.
/// `sample_offset` is where in each pixel the G-buffer was sampled; sky samples need it to
/// find their ray. `sun_on_water` is how water samples reflect the sun: a mirror for still
/// water, the glint lobe of each sample's unresolved slope variance when there are waves
/// (and, with `Lobe`, the sky through that lobe too).
pub fn shade_into(
    gbuffer: &GBuffer,
    camera: &PinholeCamera,
    sample_offset: Vec2,
    lighting: &Lighting,
    sun_on_water: SunOnWater,
    weight: f32,
    accumulator: &mut [[f32; 3]],
) {
    shade_into_with(
        gbuffer,
        camera,
        sample_offset,
        lighting,
        sun_on_water,
        &MeshLight::NONE,
        None,
        weight,
        accumulator,
    );
}

/// The share of the sun reaching the bottom point that the surface point `water` (render
/// coordinates) shows along the unit view `view`, `depth_m` below it: the surface's
/// visibility at the point where the refracted sun ray to that bottom point entered the
/// water. The bottom point is taken on the flat surface's refracted ray, r = z_d/μ (the
/// waves' tilt moves it by a fraction of the depth); the entry point is z_d/μ₀′ back along
/// the refracted sun. `None` where there is no bottom to light (infinite depth, no sun in
/// the water).
fn bottom_sun_visibility(
    shadows: &SunShadows,
    frame: &FrameLighting,
    water: Vec3,
    view: DVec3,
    depth_m: f64,
) -> Option<f64> {
    if !depth_m.is_finite() || frame.mu_sun_refracted <= 0.0 {
        return None;
    }
    let refracted =
        crate::optics::fresnel::refract(view, DVec3::Z, frame.water.refractive_index())?;
    let bottom = water.as_dvec3() + refracted * (depth_m / (-refracted.z).max(1e-6));
    let entry = bottom - frame.sun_refracted * (depth_m / frame.mu_sun_refracted);
    Some(shadows.sun_visibility(entry.as_vec3(), Vec3::Z) as f64)
}

/// What the meshes do to the light of a pass: their shadows and, for the water, their
/// mirrored view.
#[derive(Clone, Copy, Default)]
pub struct MeshLight<'a> {
    pub shadows: Option<&'a SunShadows>,
    pub reflection: Option<&'a MirrorView<'a>>,
    /// The water level in render coordinates, where the shadows are tested for the sun's
    /// image the water sends up (`shade::water_upward`).
    pub level_render: f32,
}

impl MeshLight<'_> {
    pub const NONE: MeshLight<'static> = MeshLight {
        shadows: None,
        reflection: None,
        level_render: 0.0,
    };
}

/// As [`shade_into`], with the meshes' shadows on every surface and their reflection in the
/// water.
#[allow(clippy::too_many_arguments)]
pub fn shade_into_with(
    gbuffer: &GBuffer,
    camera: &PinholeCamera,
    sample_offset: Vec2,
    lighting: &Lighting,
    sun_on_water: SunOnWater,
    meshes: &MeshLight,
    sky_lobes: Option<&PixelSkyLobes>,
    weight: f32,
    accumulator: &mut [[f32; 3]],
) {
    let width = gbuffer.width as usize;
    let y0 = gbuffer.y0 as usize;
    // The sun's disk as each pixel's mean (`sun_pixels`), over this pass's rows: seen
    // directly by the sky samples, and mirrored by calm water's. `None`: point-sampled.
    let rows = gbuffer.y0..gbuffer.y0 + gbuffer.height;
    let sun_direction = lighting.sun_direction();
    let direct_sun = sun_direction
        .and_then(|s| sun_pixels::SunPixels::new(camera, s, gbuffer.width, rows.clone()));
    let mirrored_sun = sun_direction
        .filter(|_| sun_on_water == SunOnWater::Mirror)
        .and_then(|s| {
            sun_pixels::SunPixels::new(
                camera,
                sun_pixels::mirror_image_direction(s),
                gbuffer.width,
                rows,
            )
        });
    accumulator
        .par_chunks_mut(width)
        .zip(gbuffer.samples.par_chunks(width))
        .enumerate()
        .for_each(|(row_index, (out_row, samples))| {
            let y = y0 + row_index;
            for (x, (out, g)) in out_row.iter_mut().zip(samples).enumerate() {
                let view = g.position.as_dvec3().normalize_or_zero();
                let radiance = match g.kind {
                    SurfaceKind::Sky => None,
                    SurfaceKind::Opaque => {
                        let albedo = Rgb(g.albedo.as_dvec3().to_array());
                        Some(match meshes.shadows {
                            None => lighting.surface(g.normal.as_dvec3(), albedo),
                            Some(s) => lighting.surface_lit(
                                g.position,
                                g.normal.as_dvec3(),
                                albedo,
                                s,
                                meshes.level_render,
                            ),
                        })
                    }
                    SurfaceKind::Water => {
                        let normal = g.normal.as_dvec3();
                        let sun = match sun_on_water {
                            // Only a level facet mirrors the sun where `mirrored_sun` has it.
                            SunOnWater::Mirror => match &mirrored_sun {
                                Some(m) if normal == DVec3::Z => {
                                    water::SunReflection::MirrorCovered {
                                        sun_covered: m.share(x as u32, y as u32),
                                    }
                                }
                                _ => water::SunReflection::Mirror,
                            },
                            SunOnWater::Glint => water::SunReflection::Glint {
                                slope_variance: g.slope_variance as f64,
                                footprint_m: g.footprint_m as f64,
                            },
                            SunOnWater::Lobe => water::SunReflection::Lobe {
                                slope_variance: g.slope_variance as f64,
                                footprint_m: g.footprint_m as f64,
                                pixel_lobe: sky_lobes.and_then(|l| l.get(x as u32, y as u32)),
                            },
                        };
                        let bottom_albedo =
                            (g.albedo.x >= 0.0).then(|| Rgb(g.albedo.as_dvec3().to_array()));
                        // The shadow is looked up on the flat surface: the waves only bump
                        // the normal, the geometry stays at the water level.
                        let sun_visibility = meshes
                            .shadows
                            .map_or(1.0, |s| s.sun_visibility(g.position, Vec3::Z) as f64);
                        let occlusion = water::Occlusion {
                            sun_visibility,
                            sun_visibility_bottom: meshes.shadows.map_or(1.0, |s| {
                                bottom_sun_visibility(
                                    s,
                                    lighting.first_frame(),
                                    g.position,
                                    view,
                                    g.water_depth_m as f64,
                                )
                                .unwrap_or(sun_visibility)
                            }),
                            reflected_mesh: meshes.reflection.and_then(|r| {
                                r.reflected_mesh(
                                    x as u32,
                                    y as u32,
                                    g.position,
                                    view,
                                    normal,
                                    g.slope_variance as f64,
                                )
                            }),
                        };
                        let radiance = if occlusion == water::Occlusion::NONE {
                            lighting.water_with(
                                view,
                                normal,
                                g.water_depth_m as f64,
                                sun,
                                bottom_albedo,
                            )
                        } else {
                            lighting.water_occluded(
                                view,
                                normal,
                                g.water_depth_m as f64,
                                sun,
                                bottom_albedo,
                                occlusion,
                            )
                        };
                        Some(radiance * bumped_area_weight(normal, view) as f64)
                    }
                };
                let radiance = radiance.unwrap_or_else(|| {
                    let pixel = DVec2::new(
                        x as f64 + sample_offset.x as f64,
                        y as f64 + sample_offset.y as f64,
                    );
                    let direction = camera.ray_direction(pixel);
                    match &direct_sun {
                        None => lighting.environment(direction),
                        Some(sun) => {
                            // The sample's share of the pixel's mean from the disk: every
                            // sky sample adds it, so the pixel gets it times its sky share.
                            let covered = sun.share(x as u32, y as u32);
                            let sky = lighting.sky_radiance(direction);
                            if covered > 0.0 {
                                sky + lighting.sun_covered_radiance(covered)
                            } else {
                                sky
                            }
                        }
                    }
                });
                for (o, v) in out.iter_mut().zip(radiance.rgb().to_f32()) {
                    *o += weight * v;
                }
            }
        });
}
