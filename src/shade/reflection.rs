//! The meshes seen in the water: the lookup of a water sample's reflected radiance in the
//! mirrored view, shaded like the direct one (docs/reflections.md).
//!
//! The mirrored G-buffer (`raster::mirror`: the meshes above the water mirrored about its
//! level, scan-converted by the real camera at the same sample offset) holds, at pixel p,
//! what a flat water sample at p reflects. A wave-tilted sample reflects along another
//! direction r. Its lookup follows r from the water point W to the distance t of the mirrored
//! geometry and projects the point reached, W + r_m·t (r_m: r through the mirror), into the
//! mirrored image: for flat water that point is the mirrored geometry at p itself, so the
//! flat mirror is exact, and for waves the offset in the image grows with the distance of the
//! reflected object, as a tilted mirror's does, instead of being a fixed multiple of the
//! tilt (the usual screen-space offset, which is right at one distance only). t is not known
//! before the lookup: it starts at the distance of what the flat mirror sees at p (far away
//! when that is sky) and is refined once with the distance at the pixel found; a surface
//! found counts only if it lies on the reflected ray (within two pixel footprints), since
//! the image may show there a surface the ray passes by. Where the lookup leaves the image
//! or lands on no mesh, the sample reflects the sky, as without meshes. A ray below the
//! horizon is reflected once more by the mean surface ahead ([`continued_above_water`]), and
//! a surface found from the side the reflected camera does not see is passed by, so that no
//! facet reflects black where its ray grazes the shore.

use crate::camera::PinholeCamera;
use crate::optics::fresnel;
use crate::radiometry::{Radiance, Rgb};
use crate::raster::gbuffer::{GBuffer, GSample, SurfaceKind};
use crate::raster::mirror::{mirror_direction, mirror_point};
use crate::raster::{Coverage, SunShadows};
use glam::{DVec3, Vec2, Vec3};

use super::Lighting;
use super::water::MIRROR_SLOPE_VARIANCE;
use crate::sky::rough_reflection::lobe_rays;

/// The distance a reflected ray is followed when the flat mirror at its pixel sees the sky
/// [m]: far enough that the point reached projects where the direction's vanishing point is.
const FAR_M: f64 = 1.0e5;

/// How far from the reflected ray, in pixel footprints at the surface found, a hit of the
/// lookup may lie: the lookup snaps to the nearest sample, half a pixel either way, and its
/// one refinement of the distance leaves about as much again.
const RAY_TOLERANCE_PX: f64 = 2.0;

/// A mesh seen in the water: its mean radiance over the reflected rays that meet one, and
/// the share of the water's reflection those rays carry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReflectedMesh {
    pub radiance: Radiance,
    pub share: f64,
}

/// A reflected ray `reflected` (unit) as it continues above the water, and the share of its
/// radiance that comes back along it. A ray that points up is as it is (share 1). One that
/// points below the horizon (a facet tilted away from the camera by more than half the
/// view's depression) meets the water again just ahead; over the mean surface there it is
/// reflected once more, to (r_x, r_y, −r_z), with Fresnel's reflectance R(|r_z|) at its
/// grazing cosine. R → 1 as r_z → 0, so what a facet reflects is continuous where its ray
/// crosses the horizon: the far shore seen just above the horizon stays the far shore just
/// below it, where before the ray jumped to the horizon sky. The light the second facet lets
/// through from the water (1 − R) is not added: near the horizon, where it matters for
/// continuity, it vanishes.
fn continued_above_water(reflected: DVec3, refractive_index: f64) -> (DVec3, f64) {
    if reflected.z >= 0.0 {
        return (reflected, 1.0);
    }
    let share = fresnel::reflectance(-reflected.z, refractive_index);
    (DVec3::new(reflected.x, reflected.y, -reflected.z), share)
}

/// The mirrored view of one sample offset, shaded where a water sample looks it up.
pub struct MirrorView<'a> {
    /// The mirrored G-buffer (positions in mirrored render coordinates), over the rows of
    /// the tile being shaded and `reach_rows` more on each side (within the frame).
    pub gbuffer: &'a GBuffer,
    /// Which samples of `gbuffer` hold a mesh (all of them opaque: the mirrored scene has no
    /// water), asked before the G-buffer itself is read.
    pub drawn: &'a Coverage,
    pub camera: &'a PinholeCamera,
    pub sample_offset: Vec2,
    pub lighting: &'a Lighting,
    pub shadows: Option<&'a SunShadows>,
    /// The water level in render coordinates.
    pub level_render: f32,
    /// How many rows from its own a water sample's lookup may land: further, it sees the
    /// sky. The frame sets it from its waves' steepest slope, so that no lookup is cut by
    /// it but the mirrored pass of a tile need not cover the whole frame (a bound the
    /// frame chooses, not the tile: the image does not depend on the tiles).
    pub reach_rows: u32,
}

impl MirrorView<'_> {
    /// What a water sample at pixel (`x`, `y`), at render position `water`, reflects of the
    /// meshes: the view `view` (unit) reflected about the unit normal `normal`, spread by the
    /// facets of mean-square slope `slope_variance` the pixel does not resolve; `None` where
    /// it sees only the sky.
    ///
    /// Why the spread: the sky is reflected through the glint lobe of those facets
    /// (`sky::rough_reflection`), blurred, while a mesh looked up along the one mirror ray
    /// was either wholly there or not. Where the rays of a band of resolved slopes graze a
    /// far, dark shore, the water showed it as sharp one-pixel rings (issue #18's evening:
    /// each ring the contour of the slopes whose mirror rays meet the shore 1° above the
    /// horizon), where the facets inside each pixel reflect part shore, part sky. The mesh
    /// is looked up along the lobe's own rule (`rough_reflection::lobe_rays`: eight rays,
    /// weighted by the visible facets' density, their Fresnel reflectance and the masking
    /// of the reflected rays), so it is blurred exactly as the sky is; its share of the
    /// lobe's albedo and its mean radiance over the rays that meet it replace the sky's. For
    /// σ → 0 the lookup is the mirror ray's, and the flat mirror is exact.
    pub fn reflected_mesh(
        &self,
        x: u32,
        y: u32,
        water: Vec3,
        view: DVec3,
        normal: DVec3,
        slope_variance: f64,
    ) -> Option<ReflectedMesh> {
        let reflect = |m: DVec3| view - m * (2.0 * view.dot(m));
        // A NaN variance (none in practice) takes the mirror ray too.
        if slope_variance.is_nan() || slope_variance <= MIRROR_SLOPE_VARIANCE {
            return self
                .reflected_radiance(x, y, water, reflect(normal))
                .map(|radiance| ReflectedMesh {
                    radiance,
                    share: 1.0,
                });
        }
        let eta = self.lighting.first_frame().water.refractive_index();
        let rays = lobe_rays(view, normal, slope_variance, eta);
        let total: f64 = rays.iter().map(|r| r.1).sum();
        let mut sum = Radiance::ZERO;
        let mut seen = 0.0;
        for (direction, weight) in rays {
            if weight <= 0.0 {
                continue;
            }
            if let Some(r) = self.reflected_radiance(x, y, water, direction.normalize()) {
                sum += r * weight;
                seen += weight;
            }
        }
        (seen > 0.0 && total > 0.0).then(|| ReflectedMesh {
            radiance: sum * (1.0 / seen),
            share: (seen / total).min(1.0),
        })
    }

    /// The radiance a water sample at pixel (`x`, `y`), at render position `water`, sees
    /// along the unit reflected direction `reflected`, or `None` where it sees the sky.
    pub fn reflected_radiance(
        &self,
        x: u32,
        y: u32,
        water: Vec3,
        reflected: DVec3,
    ) -> Option<Radiance> {
        let (reflected, second_bounce) = continued_above_water(
            reflected,
            self.lighting.first_frame().water.refractive_index(),
        );
        let along = mirror_direction(reflected.as_vec3()).as_dvec3();
        let w = water.as_dvec3();
        let distance_to =
            |g: &crate::raster::gbuffer::GSample| (g.position.as_dvec3() - w).length();
        // The coverage mask first: most lookups of wave-tilted rays land on the sky, and the
        // mask answers those from cache where the G-buffer would miss.
        let t0 = if self.drawn.is_drawn(x, y) {
            distance_to(self.gbuffer.at(x, y))
        } else {
            FAR_M
        };
        let first = self.nearest_sample(y, w + along * t0)?;
        if !self.drawn.is_drawn(first.0, first.1) {
            return None;
        }
        let hit = self.gbuffer.at(first.0, first.1);
        debug_assert_eq!(hit.kind, SurfaceKind::Opaque);
        // Refined with the distance of the geometry found.
        let refined = self.nearest_sample(y, w + along * distance_to(hit));
        // The image holds one surface per pixel, not the scene: a pixel found this way can
        // hold a surface the reflected ray does not meet (one in front of or behind it, seen
        // past the ray's end). A hit counts only where its point lies on the ray, within
        // `RAY_TOLERANCE_PX` pixel footprints of it; otherwise the ray is taken to leave
        // for the sky.
        let on_ray = |(i, j): (u32, u32)| {
            if !self.drawn.is_drawn(i, j) {
                return false;
            }
            let g = self.gbuffer.at(i, j);
            let d = g.position.as_dvec3() - w;
            let s = d.dot(along);
            let footprint = g.position.as_dvec3().length() / self.camera.focal_px();
            s > 0.0 && (d - along * s).length() <= RAY_TOLERANCE_PX * footprint
        };
        let found = refined
            .filter(|&q| on_ray(q))
            .or_else(|| Some(first).filter(|&q| on_ray(q)))?;
        let g = self.gbuffer.at(found.0, found.1);
        // The mirrored G-buffer turned each normal toward the real camera, i.e. (mirrored
        // back) toward the reflected camera: the same side as the water point's for the flat
        // mirror (the reflected camera, the water point and the point reached are on one
        // line), but a wave-tilted ray can land on a surface the reflected camera sees from
        // behind (a low shore just past the waterline, which the reflected camera, below the
        // ground there, sees from underneath), and shaded from that side it would face away
        // from sun and sky: black. A ray that would meet a surface from the side the
        // reflected camera does not see passes it by (a ray from the water meets a height
        // field from above), so it goes on to the sky. (In issue #18's evening scene this
        // rule changed no pixel's count of near-black ones; it keeps the answer defined.)
        let real_normal = mirror_direction(g.normal);
        if real_normal.dot(water - mirror_point(g.position, self.level_render)) <= 0.0 {
            return None;
        }
        Some(self.shade(g) * second_bounce)
    }

    /// A mirrored opaque sample shaded like the direct view (Lambertian under the sun and the
    /// sky, in the sun's shadow where the maps say so). The point is the mirror image of a
    /// real one, so it is shaded at the real position with the real normal. Shading only the
    /// samples a water sample finds, when it finds them, skips the mirrored surfaces that no
    /// water sees (most of the mirrored terrain, behind the real one).
    fn shade(&self, g: &GSample) -> Radiance {
        let position = mirror_point(g.position, self.level_render);
        let normal = mirror_direction(g.normal);
        let albedo = Rgb(g.albedo.as_dvec3().to_array());
        let r = match self.shadows {
            None => self.lighting.surface(normal.as_dvec3(), albedo),
            Some(s) => {
                self.lighting
                    .surface_lit(position, normal.as_dvec3(), albedo, s, self.level_render)
            }
        };
        // The direct view keeps its radiance in f32: so does the mirrored one, so that a flat
        // mirror reflects exactly the pole the image shows.
        Radiance(Rgb(r.rgb().to_f32().map(f64::from)))
    }

    /// The pixel whose sample point (pixel corner + the pass's sample offset) is nearest to
    /// where the render-space point `p` projects, or `None` outside the image, behind the
    /// camera, or further than `reach_rows` from the looking sample's row `from_row`.
    fn nearest_sample(&self, from_row: u32, p: DVec3) -> Option<(u32, u32)> {
        let (pixel, _) = self.camera.project(self.camera.position_site() + p)?;
        let at = (pixel - self.sample_offset.as_dvec2()).round();
        let inside = at.x >= 0.0
            && at.y >= 0.0
            && at.x < self.camera.width() as f64
            && at.y < self.camera.height() as f64
            && (at.y - f64::from(from_row)).abs() <= f64::from(self.reach_rows);
        if !inside {
            return None;
        }
        let (i, j) = (at.x as u32, at.y as u32);
        debug_assert!(
            self.gbuffer.rows().contains(&j),
            "the frame's mirrored pass covers every lookup's reach"
        );
        self.gbuffer.rows().contains(&j).then_some((i, j))
    }
}
