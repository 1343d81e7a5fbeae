//! Shadows of the opaque meshes from the sun: orthographic depth maps along the sun's
//! direction, fitted to the surfaces the frame sees, with a slope-scaled depth bias and
//! percentage-closer filtering (Reeves et al. 1987).
//!
//! One map over a shore scene would spend its texels on kilometres of far water and terrain
//! and blur the shadow of a pier near the camera into a few texels, so the receivers are cut
//! by their distance from the camera into [`CASCADES`] ranges in geometric progression
//! (cascaded shadow maps, the "logarithmic split"), and each range gets its own map fitted
//! to the light-space bounds of its receivers, intersected with those of the casters (a
//! receiver outside every caster's shadow volume is lit, and needs no texels). The receivers
//! are the samples of the frame's G-buffers, so the maps cover exactly what is seen; a
//! sample of a later sample offset that falls outside its cascade's map tries the next
//! cascade, and is lit if no map holds it.
//!
//! The depth test runs on the exact light-space depth (f64 at the receiver, f32 in the map),
//! every texel centre inside a caster triangle takes its nearest depth: the minimum does not
//! depend on the order, so the maps are the same on any thread count.

use super::scene::RasterScene;
use glam::{DVec2, DVec3, Vec3};
use rayon::prelude::*;

/// Number of distance ranges, each with its own map.
pub const CASCADES: usize = 8;
/// Texels added around each cascade's bounds: the PCF kernel's reach.
const BORDER_TEXELS: f64 = 4.0;
/// The share of a cascade's extent added on each side of its receivers' bounds, for the
/// samples of later sample offsets (up to a pixel's footprint beyond those of the first).
const MARGIN: f64 = 0.03;
/// Rows of a map rasterized by one task.
const BAND_ROWS: usize = 16;

/// The light-space frame of the sun: `u`, `v` across the beam, `w` along the light's travel
/// (away from the sun), so a larger `w` is further from the sun.
#[derive(Clone, Copy, Debug, PartialEq)]
struct LightFrame {
    u: DVec3,
    v: DVec3,
    w: DVec3,
}

impl LightFrame {
    fn new(to_sun: DVec3) -> LightFrame {
        let w = -to_sun.normalize();
        let across = to_sun.cross(DVec3::Z);
        let u = if across.length() > 1e-6 {
            across.normalize()
        } else {
            DVec3::X
        };
        LightFrame {
            u,
            v: w.cross(u),
            w,
        }
    }

    #[inline]
    fn across(&self, p: DVec3) -> DVec2 {
        DVec2::new(p.dot(self.u), p.dot(self.v))
    }
}

/// One cascade: a depth map over a light-space rectangle.
#[derive(Clone, Debug, PartialEq)]
struct Cascade {
    origin: DVec2,
    texel_m: f64,
    columns: usize,
    rows: usize,
    /// Nearest caster depth per texel (∞ where no caster covers it), row-major.
    depth: Vec<f32>,
}

impl Cascade {
    /// The continuous texel coordinates of a light-space point.
    #[inline]
    fn texel_of(&self, across: DVec2) -> DVec2 {
        (across - self.origin) / self.texel_m
    }

    fn contains(&self, t: DVec2) -> bool {
        t.x >= 0.0 && t.y >= 0.0 && t.x < self.columns as f64 && t.y < self.rows as f64
    }
}

/// The sun's shadow maps of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct SunShadows {
    frame: LightFrame,
    /// Distance of the nearest receiver [m] and ln(far/near)/CASCADES, for the cascade index.
    near_m: f64,
    log_step: f64,
    /// The squared distance where each range after the first starts:
    /// (near·e^{k·step})², k = 1 … CASCADES − 1.
    starts_sq: Vec<f64>,
    /// Per distance range; `None` where no receiver of the range can be shadowed.
    cascades: Vec<Option<Cascade>>,
    /// The casters' light-space bounds widened by the filter's reach in the coarsest
    /// cascade: a point outside is lit in every map (every texel its filter reads lies
    /// outside the casters, at depth ∞), and is answered without a map read. Most of a
    /// shore view lies outside a pier's shadow.
    shadowed_within: Bounds,
}

impl SunShadows {
    /// Builds the maps for the sun in direction `to_sun` (unit, site axes), the opaque
    /// triangles of `casters` (render coordinates), and the receivers the frame sees
    /// (render coordinates, camera at the origin). `resolution` is the side of each map in
    /// texels. `None` when nothing can be shadowed (the sun below the horizon, no caster, no
    /// receiver under a caster).
    pub fn build(
        to_sun: DVec3,
        casters: &RasterScene,
        receivers: &[Vec3],
        resolution: usize,
    ) -> Option<SunShadows> {
        let mut census = ShadowReceivers::new(to_sun, casters)?;
        for &p in receivers {
            census.add(p);
        }
        SunShadows::from_receivers(casters, &census, resolution)
    }

    /// As [`SunShadows::build`], from the census of the receivers (gathered tile by tile).
    pub fn from_receivers(
        casters: &RasterScene,
        receivers: &ShadowReceivers,
        resolution: usize,
    ) -> Option<SunShadows> {
        let frame = receivers.frame;
        let filled = || receivers.bins.iter().filter(|b| !b.bounds.is_empty());
        let near_m = filled()
            .map(|b| b.near_m)
            .fold(f64::INFINITY, f64::min)
            .max(0.1);
        if !near_m.is_finite() {
            return None;
        }
        let far_m = filled()
            .map(|b| b.far_m)
            .fold(0.0, f64::max)
            .max(near_m * 1.0001);
        let mut shadows = SunShadows {
            frame,
            near_m,
            log_step: (far_m / near_m).ln() / CASCADES as f64,
            starts_sq: Vec::new(),
            cascades: Vec::new(),
            shadowed_within: receivers.caster_bounds,
        };
        shadows.starts_sq = (1..CASCADES)
            .map(|k| (near_m * (k as f64 * shadows.log_step).exp()).powi(2))
            .collect();
        // A census bin lies in the cascades from that of its nearest receiver to that of its
        // farthest: its bounds join each (bins are 1/32 octave, so one that straddles a
        // cascade's start widens the next cascade by a sliver, never leaves a receiver out).
        let mut bounds = [Bounds::EMPTY; CASCADES];
        for bin in filled() {
            let (first, last) = (
                shadows.cascade_index(bin.near_m),
                shadows.cascade_index(bin.far_m),
            );
            for b in &mut bounds[first..=last] {
                *b = b.join(&bin.bounds);
            }
        }
        // Light-space triangles of the casters, once for every cascade.
        let triangles: Vec<[DVec3; 3]> = casters
            .triangles
            .iter()
            .filter(|t| !t.water)
            .map(|t| {
                t.vertices.map(|v| {
                    let p = casters.positions[v as usize].as_dvec3();
                    let a = frame.across(p);
                    DVec3::new(a.x, a.y, p.dot(frame.w))
                })
            })
            .collect();
        shadows.cascades = bounds
            .iter()
            .map(|b| (!b.is_empty()).then(|| rasterize_cascade(&triangles, b, resolution.max(16))))
            .collect();
        // The filter reads the 3 × 3 texels around the point's: their centres lie within
        // two texels of it.
        let reach = 2.0
            * shadows
                .cascades
                .iter()
                .flatten()
                .map(|c| c.texel_m)
                .fold(0.0, f64::max);
        let b = &mut shadows.shadowed_within;
        (b.min, b.max) = (b.min - DVec2::splat(reach), b.max + DVec2::splat(reach));
        shadows
            .cascades
            .iter()
            .any(Option::is_some)
            .then_some(shadows)
    }

    /// The distance range of a receiver at `distance_m` from the camera:
    /// ⌊ln(d/near) / step⌋, found by comparing the squared distance with the ranges' squared
    /// starts (no logarithm, no square root per lookup).
    fn cascade_index(&self, distance_m: f64) -> usize {
        self.cascade_index_sq(distance_m * distance_m)
    }

    fn cascade_index_sq(&self, distance_sq: f64) -> usize {
        self.starts_sq
            .iter()
            .take_while(|&&s| distance_sq >= s)
            .count()
    }

    /// The share of the sun that reaches the surface point `position` (render coordinates)
    /// of unit normal `normal`: 1 lit, 0 in shadow, between over a shadow's edge. The filter
    /// is percentage-closer over a tent of radius 1.5 texels (four bilinear-weighted 2 × 2
    /// comparisons half a texel either side, 3 × 3 texels in all): the bilinear weights make
    /// the visibility continuous in the position, where a box of whole texels steps and
    /// speckles a shadow edge that crosses a surface at a slant. The depth bias grows with
    /// the tangent of the sun's angle to the surface: across the kernel's reach of ±1.5
    /// texels a plane tilted by θ to the beam changes its light-space depth by
    /// 1.5·texel·tan θ, which the bias must exceed to keep a surface from shadowing itself
    /// ("acne").
    pub fn sun_visibility(&self, position: Vec3, normal: Vec3) -> f32 {
        let p = position.as_dvec3();
        let across = self.frame.across(p);
        if !self.shadowed_within.contains(across) {
            return 1.0;
        }
        let depth = p.dot(self.frame.w);
        let cos = (-normal.as_dvec3().dot(self.frame.w)).clamp(0.0, 1.0);
        let tan = (1.0 - cos * cos).sqrt() / cos.max(0.2);
        let first = self.cascade_index_sq(p.length_squared());
        for cascade in self.cascades[first..].iter().flatten() {
            let t = cascade.texel_of(across);
            if !cascade.contains(t) {
                continue;
            }
            let bias = cascade.texel_m * (1.0 + 1.5 * tan);
            // The four bilinear cells half a texel either side share one fraction and cover
            // the 3 × 3 texels around the one holding the point: their mean is the separable
            // tent of weights ((1 − f)/2, 1/2, f/2) on each axis, f the point's fraction.
            let (ci, cj) = (t.x.floor() as i64, t.y.floor() as i64);
            let (fx, fy) = (t.x - t.x.floor(), t.y - t.y.floor());
            let mut lit = [[false; 3]; 3];
            let mut count = 0;
            for (b, row) in lit.iter_mut().enumerate() {
                let j = cj - 1 + b as i64;
                for (a, texel_lit) in row.iter_mut().enumerate() {
                    let i = ci - 1 + a as i64;
                    let inside = i >= 0
                        && j >= 0
                        && (i as usize) < cascade.columns
                        && (j as usize) < cascade.rows;
                    *texel_lit = !inside
                        || cascade.depth[j as usize * cascade.columns + i as usize] as f64
                            >= depth - bias;
                    count += *texel_lit as u32;
                }
            }
            if count == 9 {
                return 1.0;
            }
            if count == 0 {
                return 0.0;
            }
            let wx = [(1.0 - fx) / 2.0, 0.5, fx / 2.0];
            let wy = [(1.0 - fy) / 2.0, 0.5, fy / 2.0];
            let mut sum = 0.0;
            for b in 0..3 {
                for a in 0..3 {
                    if lit[b][a] {
                        sum += wx[a] * wy[b];
                    }
                }
            }
            return sum as f32;
        }
        1.0
    }
}

/// An axis-aligned rectangle in light space.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bounds {
    min: DVec2,
    max: DVec2,
}

impl Bounds {
    const EMPTY: Bounds = Bounds {
        min: DVec2::splat(f64::INFINITY),
        max: DVec2::splat(f64::NEG_INFINITY),
    };

    fn with(self, p: DVec2) -> Bounds {
        Bounds {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    fn join(&self, other: &Bounds) -> Bounds {
        Bounds {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y)
    }

    fn contains(&self, p: DVec2) -> bool {
        p.x >= self.min.x && p.y >= self.min.y && p.x <= self.max.x && p.y <= self.max.y
    }
}

/// Octaves of distance from the camera a receiver census spans, from [`CENSUS_NEAR_M`].
const CENSUS_OCTAVES: usize = 28;
/// Bins per octave of distance.
const CENSUS_BINS_PER_OCTAVE: f64 = 32.0;
/// The nearest distance the census resolves [m]; nearer receivers share its first bin.
const CENSUS_NEAR_M: f64 = 1.0 / 16.0;

/// The surface points a frame's shadow maps must cover, gathered tile by tile: per bin of
/// distance from the camera (1/32 octave), the light-space bounds of the receivers that
/// lie under a caster, and their nearest and farthest distance. The maps are fitted from
/// this instead of from the points themselves, so a frame need not keep its receivers (a
/// frame's worth of points), and since bounds and extremes do not depend on the order they
/// are joined in, the maps are the same for any tiles and any thread count.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowReceivers {
    frame: LightFrame,
    caster_bounds: Bounds,
    bins: Vec<ReceiverBin>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct ReceiverBin {
    near_m: f64,
    far_m: f64,
    bounds: Bounds,
}

impl ReceiverBin {
    const EMPTY: ReceiverBin = ReceiverBin {
        near_m: f64::INFINITY,
        far_m: 0.0,
        bounds: Bounds::EMPTY,
    };
}

impl ShadowReceivers {
    /// An empty census for the sun in direction `to_sun` and the opaque triangles of
    /// `casters`; `None` when nothing can be shadowed (the sun below the horizon, no caster).
    pub fn new(to_sun: DVec3, casters: &RasterScene) -> Option<ShadowReceivers> {
        if to_sun.z <= 0.0 || !casters.has_opaque() {
            return None;
        }
        let frame = LightFrame::new(to_sun);
        let caster_bounds = casters
            .triangles
            .iter()
            .filter(|t| !t.water)
            .flat_map(|t| t.vertices)
            .map(|v| frame.across(casters.positions[v as usize].as_dvec3()))
            .fold(Bounds::EMPTY, Bounds::with);
        Some(ShadowReceivers {
            frame,
            caster_bounds,
            bins: vec![ReceiverBin::EMPTY; CENSUS_OCTAVES * CENSUS_BINS_PER_OCTAVE as usize],
        })
    }

    /// Counts the receiver at `p` (render coordinates). Only receivers under the casters can
    /// be shadowed; far water beyond them would stretch the distance ranges for nothing.
    pub fn add(&mut self, p: Vec3) {
        let across = self.frame.across(p.as_dvec3());
        if !self.caster_bounds.contains(across) {
            return;
        }
        let distance = p.length() as f64;
        let bin = ((distance / CENSUS_NEAR_M).log2() * CENSUS_BINS_PER_OCTAVE).max(0.0) as usize;
        let last = self.bins.len() - 1;
        let bin = &mut self.bins[bin.min(last)];
        bin.near_m = bin.near_m.min(distance);
        bin.far_m = bin.far_m.max(distance);
        bin.bounds = bin.bounds.with(across);
    }

    /// Joins `other`'s receivers (a census of the same sun and casters) into these.
    pub fn merge(&mut self, other: &ShadowReceivers) {
        for (a, b) in self.bins.iter_mut().zip(&other.bins) {
            a.near_m = a.near_m.min(b.near_m);
            a.far_m = a.far_m.max(b.far_m);
            a.bounds = a.bounds.join(&b.bounds);
        }
    }
}

/// The nearest caster depth at every texel centre of a map of `resolution` texels over the
/// larger side of `bounds` (square texels), plus a border.
fn rasterize_cascade(triangles: &[[DVec3; 3]], bounds: &Bounds, resolution: usize) -> Cascade {
    let margin = (bounds.max - bounds.min).max_element() * MARGIN;
    let bounds = Bounds {
        min: bounds.min - DVec2::splat(margin),
        max: bounds.max + DVec2::splat(margin),
    };
    let extent = (bounds.max - bounds.min).max(DVec2::splat(1e-3));
    let interior = (resolution as f64 - 2.0 * BORDER_TEXELS).max(1.0);
    let texel_m = extent.x.max(extent.y) / interior;
    let origin = bounds.min - DVec2::splat(BORDER_TEXELS * texel_m);
    let columns = ((extent.x / texel_m).ceil() + 2.0 * BORDER_TEXELS) as usize;
    let rows = ((extent.y / texel_m).ceil() + 2.0 * BORDER_TEXELS) as usize;
    // Triangles in texel coordinates, with their row range, keeping only those over the map
    // and not seen edge-on by the sun (those cover no texel centre: their neighbours in a
    // closed mesh cast the shadow).
    let in_texels: Vec<([DVec3; 3], usize, usize)> = triangles
        .iter()
        .filter_map(|t| {
            let v = t.map(|p| {
                let xy = (DVec2::new(p.x, p.y) - origin) / texel_m;
                DVec3::new(xy.x, xy.y, p.z)
            });
            let area = (v[1] - v[0]).truncate().perp_dot((v[2] - v[0]).truncate());
            let (lo, hi) = (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2]));
            let off_map = hi.x < 0.0 || hi.y < 0.0 || lo.x > columns as f64 || lo.y > rows as f64;
            (area.abs() > 1e-12 && !off_map).then(|| {
                let first = (lo.y - 0.5).ceil().max(0.0) as usize;
                let last = ((hi.y - 0.5).floor().max(-1.0) + 1.0) as usize;
                (v, first, last.min(rows))
            })
        })
        .collect();
    // Each band's triangles, binned once (in triangle order, though the minimum would not
    // mind the order).
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); rows.div_ceil(BAND_ROWS)];
    for (index, (_, first, last)) in in_texels.iter().enumerate() {
        if first < last {
            for bin in &mut bins[first / BAND_ROWS..=(last - 1) / BAND_ROWS] {
                bin.push(index as u32);
            }
        }
    }
    let mut depth = vec![f32::INFINITY; columns * rows];
    depth
        .par_chunks_mut(columns * BAND_ROWS)
        .zip(bins.par_iter())
        .enumerate()
        .for_each(|(band, (texels, bin))| {
            let band_first = band * BAND_ROWS;
            let band_last = band_first + texels.len() / columns;
            for (v, first, last) in bin.iter().map(|&k| &in_texels[k as usize]) {
                let (row_from, row_to) = ((*first).max(band_first), (*last).min(band_last));
                if row_from >= row_to {
                    continue;
                }
                let [a, b, c] = *v;
                let area = (b - a).truncate().perp_dot((c - a).truncate());
                // Barycentrics λ_k(x, y) = (α_k x + β_k y + γ_k) / area from the signed
                // sub-areas, and the depth as a plane z = z_x x + z_y y + z_0: per row, the
                // span where every λ_k ≥ 0 (inclusive on every edge, since a texel covered
                // twice only takes the minimum twice) is found in closed form, and only its
                // texels are visited.
                let edge = |p: DVec3, q: DVec3| {
                    // (q − p) × (x − p) as α x + β y + γ.
                    let d = (q - p).truncate();
                    (-d.y / area, d.x / area, (d.y * p.x - d.x * p.y) / area)
                };
                let lambdas = [edge(b, c), edge(c, a), edge(a, b)];
                let depth_at = |x: f64, y: f64| {
                    let l: [f64; 3] = lambdas.map(|(al, be, ga)| al * x + be * y + ga);
                    l[0] * a.z + l[1] * b.z + l[2] * c.z
                };
                for row in row_from..row_to {
                    let y = row as f64 + 0.5;
                    let (mut lo, mut hi) = (0.5f64, columns as f64 - 0.5);
                    for &(al, be, ga) in &lambdas {
                        let at_zero = be * y + ga;
                        if al.abs() < 1e-300 {
                            if at_zero < -1e-9 {
                                hi = f64::NEG_INFINITY;
                            }
                        } else if al > 0.0 {
                            lo = lo.max((-1e-9 - at_zero) / al);
                        } else {
                            hi = hi.min((-1e-9 - at_zero) / al);
                        }
                    }
                    if lo > hi || lo.is_nan() || hi.is_nan() {
                        continue;
                    }
                    let first_column = (lo - 0.5).ceil().max(0.0) as usize;
                    let last_column =
                        ((hi - 0.5).floor() + 1.0).clamp(0.0, columns as f64) as usize;
                    let z0 = depth_at(0.5, y);
                    let dz = depth_at(1.5, y) - z0;
                    let texels_row = &mut texels[(row - band_first) * columns..][..columns];
                    for (column, texel) in texels_row
                        .iter_mut()
                        .enumerate()
                        .take(last_column)
                        .skip(first_column)
                    {
                        let z = (z0 + dz * column as f64) as f32;
                        if z < *texel {
                            *texel = z;
                        }
                    }
                }
            }
        });
    Cascade {
        origin,
        texel_m,
        columns,
        rows,
        depth,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Material;
    use crate::raster::RasterTriangle;
    use glam::Vec2;

    /// A horizontal square of side 2 m at height `z` over the origin.
    fn roof(z: f32) -> RasterScene {
        let positions = vec![
            Vec3::new(-1.0, -1.0, z),
            Vec3::new(1.0, -1.0, z),
            Vec3::new(1.0, 1.0, z),
            Vec3::new(-1.0, 1.0, z),
        ];
        let triangle = |vertices| RasterTriangle {
            vertices,
            material: 0,
            smooth: false,
            water: false,
        };
        RasterScene {
            positions,
            normals: vec![Vec3::Z; 4],
            uvs: vec![Vec2::ZERO; 4],
            colours: vec![Vec3::ONE; 4],
            water_depths: vec![0.0; 4],
            triangles: vec![triangle([0, 1, 2]), triangle([0, 2, 3])],
            materials: vec![Material::default_grey()],
        }
    }

    /// Receivers: a grid over the ground z = −10 around the origin.
    fn ground() -> Vec<Vec3> {
        (0..=80)
            .flat_map(|j| {
                (0..=80).map(move |i| Vec3::new(i as f32 * 0.1 - 4.0, j as f32 * 0.1 - 4.0, -10.0))
            })
            .collect()
    }

    #[test]
    fn a_roof_shades_the_ground_where_the_sun_ray_meets_it() {
        // Sun at 45° elevation from the east (+x): the roof's shadow on ground 10 m below is
        // the square displaced by 10 m toward −x.
        let to_sun = DVec3::new(1.0, 0.0, 1.0).normalize();
        let mut receivers = ground();
        receivers.iter_mut().for_each(|p| p.x -= 10.0);
        let shadows = SunShadows::build(to_sun, &roof(0.0), &receivers, 256).unwrap();
        let at = |x: f32, y: f32| shadows.sun_visibility(Vec3::new(x, y, -10.0), Vec3::Z);
        assert_eq!(at(-10.0, 0.0), 0.0, "under the roof's shadow centre");
        assert_eq!(at(-10.7, 0.6), 0.0);
        assert_eq!(at(-12.0, 0.0), 1.0, "beyond its far edge");
        assert_eq!(at(-8.0, 0.0), 1.0, "before its near edge");
        assert_eq!(at(-10.0, 2.0), 1.0, "beside it");
        assert_eq!(
            at(0.0, 0.0),
            1.0,
            "right below the roof the sun comes from the side"
        );
        // The edge is soft over about a texel either side, and half lit on it.
        let edge = at(-11.0, 0.0);
        assert!(edge > 0.0 && edge < 1.0, "{edge}");
        // The roof does not shadow itself.
        assert_eq!(
            shadows.sun_visibility(Vec3::new(0.3, 0.2, 0.0), Vec3::Z),
            1.0
        );
    }

    #[test]
    fn nothing_is_built_without_sun_or_receivers_under_a_caster() {
        let roof = roof(0.0);
        assert!(SunShadows::build(DVec3::new(1.0, 0.0, -0.1), &roof, &ground(), 64).is_none());
        let far: Vec<Vec3> = ground()
            .iter()
            .map(|p| *p + Vec3::new(500.0, 0.0, 0.0))
            .collect();
        assert!(SunShadows::build(DVec3::Z, &roof, &far, 64).is_none());
        assert!(SunShadows::build(DVec3::Z, &roof, &ground(), 64).is_some());
    }
}
