//! The sun's disk (or its mirror image in calm water) box-filtered over the pixels, in closed
//! form, so that its energy in the image is the same at every resolution and sample count
//! (issue #18; physics.md §6.2: "antialias by the fraction of the pixel … covered by the
//! disk").
//!
//! The disk is 0.53° across, so its image is found by the camera's projection linearised
//! about the disk's centre: with d the direction to its centre, u ⊥ v ⊥ d unit vectors and r
//! the angular radius, the directions d cos r ± u sin r and d cos r ± v sin r project to
//! p(±u), p(±v), and the disk's image is the ellipse c + M·w, |w| ≤ 1, with c = p(d) and M's
//! columns the central differences (p(+u) − p(−u))/2 and (p(+v) − p(−v))/2. For a pinhole
//! the exact image is also an ellipse (the cone cut by the image plane); the central
//! differences reproduce its axes to O(r²) = 2·10⁻⁵ relatively, and its centre to about
//! r²·f·tan θ pixels (0.01 px at f = 500 px, θ = 45°). The camera's k1, where it has one, is
//! linearised the same way (the renderer draws through the linear cover, `render::lens_warp`).
//!
//! Each pixel's share of the disk is the ellipse's area inside the pixel over the ellipse's
//! area, a_i / A (`raster::disk_coverage`, exact); the shares of a disk wholly in view sum
//! to one. The pixel's mean radiance from the sun is E⊥ · (a_i / A) / Ω_i, Ω_i the pixel's own
//! solid angle (its corners' rays, two spherical triangles), so that Σ_i L_i Ω_i = E⊥
//! exactly for a disk wholly in view, at any resolution. In units of the disk's radiance
//! L_sun = E⊥/Ω (`sky::sun`) that is L_sun · (a_i / A) · Ω / Ω_i, and Ω / A is the solid angle
//! of a unit of image area at the disk: L_sun · a_i (the point samples' expectation, the
//! disk's covered area) times the ratio of the solid angle per unit area at the disk to its
//! mean over the pixel, 1 + O(3 tan θ · δ / f) for the disk δ px from the pixel's centre
//! (≤ 1 % at f = 50 px). Point samples, which measure the pixel by its area, carry that
//! error in the image's energy; the closed form does not.
//!
//! Occlusion is per sample: each sky sample of the pixel (each calm-water sample, for the
//! mirror image) adds the pixel's mean weighted by its own share of the pixel, so a mesh or
//! the terrain crossing the disk hides the part of the pixel it covers at the samples' rate.

use crate::camera::PinholeCamera;
use crate::raster::disk_coverage::Ellipse;
use crate::sky::sun::{SUN_ANGULAR_RADIUS_RAD, sun_solid_angle_sr};
use glam::{DMat2, DVec2, DVec3};
use std::ops::Range;

/// How far along each direction the projected point is put [m]: far enough that the
/// camera's position (up to 10⁷ m in georeferenced scenes) rounds the direction by no more
/// than 10⁻¹⁵ × 10⁷ / 10⁶ = 10⁻⁸ of the disk's radius.
const PROJECTION_DISTANCE_M: f64 = 1.0e6;

/// Where the sun's disk seen along `direction` lands in the image of `camera`: its
/// linearised ellipse [px], or `None` when any of its points is behind the camera (the disk
/// is then outside any image narrower than 180°).
pub fn disk_ellipse(camera: &PinholeCamera, direction: DVec3) -> Option<Ellipse> {
    let d = direction.normalize_or_zero();
    if d == DVec3::ZERO {
        return None;
    }
    let (u, v) = d.any_orthonormal_pair();
    let (cos_r, sin_r) = (SUN_ANGULAR_RADIUS_RAD.cos(), SUN_ANGULAR_RADIUS_RAD.sin());
    let project = |dir: DVec3| -> Option<DVec2> {
        camera
            .project(camera.position_site() + dir * PROJECTION_DISTANCE_M)
            .map(|(p, _)| p)
    };
    let centre = project(d)?;
    let half_difference = |axis: DVec3| -> Option<DVec2> {
        let plus = project(d * cos_r + axis * sin_r)?;
        let minus = project(d * cos_r - axis * sin_r)?;
        Some((plus - minus) * 0.5)
    };
    let axes = DMat2::from_cols(half_difference(u)?, half_difference(v)?);
    Ellipse::new(centre, axes)
}

/// The solid angle [sr] of pixel (x, y) of `camera`: the two spherical triangles of its
/// corners' rays (Van Oosterom & Strackee 1983, tan(Ω/2) = |a·(b×c)| / (1 + a·b + b·c + c·a)).
pub fn pixel_solid_angle(camera: &PinholeCamera, x: u32, y: u32) -> f64 {
    let ray = |dx: f64, dy: f64| camera.ray_direction(DVec2::new(x as f64 + dx, y as f64 + dy));
    let triangle = |a: DVec3, b: DVec3, c: DVec3| {
        let num = a.dot(b.cross(c)).abs();
        let den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
        2.0 * num.atan2(den)
    };
    let (a, b, c, d) = (ray(0.0, 0.0), ray(1.0, 0.0), ray(1.0, 1.0), ray(0.0, 1.0));
    triangle(a, b, c) + triangle(a, c, d)
}

/// The sun's disk over each pixel of a block of the image (the pixel rows a shading pass
/// holds): the pixel's mean radiance from it in units of L_sun.
#[derive(Clone, Debug, PartialEq)]
pub struct SunPixels {
    x0: u32,
    y0: u32,
    width: u32,
    height: u32,
    share: Vec<f64>,
}

impl SunPixels {
    /// The disk along `direction` (the sun, or its mirror image) over the pixel columns
    /// 0..`width` and the frame rows `rows` of `camera`'s image. `None` when the disk has no
    /// image (see [`disk_ellipse`]); the caller then point-samples it.
    pub fn new(
        camera: &PinholeCamera,
        direction: DVec3,
        width: u32,
        rows: Range<u32>,
    ) -> Option<SunPixels> {
        let ellipse = disk_ellipse(camera, direction)?;
        let (c, e) = (ellipse.centre(), ellipse.half_extent());
        // The pixels the ellipse's bounding box meets, clamped to the block (in f64 before
        // the cast, so a disk far outside the image gives an empty block).
        let span = |lo: f64, hi: f64, range: Range<u32>| -> Range<u32> {
            let clamp = |v: f64| v.clamp(range.start as f64, range.end as f64) as u32;
            let (a, b) = (clamp(lo.floor()), clamp(hi.ceil()));
            a..b.max(a)
        };
        let xs = span(c.x - e.x, c.x + e.x, 0..width);
        let ys = span(c.y - e.y, c.y + e.y, rows);
        // (a_i / A) · Ω / Ω_i: the pixel's share of the disk over its solid angle, per L_sun.
        let per_area = sun_solid_angle_sr() / ellipse.area();
        let mut share = Vec::with_capacity(xs.len() * ys.len());
        for y in ys.clone() {
            for x in xs.clone() {
                let a = ellipse.overlap_with_pixel(x as f64, y as f64);
                let omega = pixel_solid_angle(camera, x, y);
                share.push(if a > 0.0 && omega > 0.0 {
                    a * per_area / omega
                } else {
                    0.0
                });
            }
        }
        Some(SunPixels {
            x0: xs.start,
            y0: ys.start,
            width: xs.len() as u32,
            height: ys.len() as u32,
            share,
        })
    }

    /// The mean radiance of pixel (x, y) (frame row y) from the disk, over L_sun: about the
    /// share of the pixel the disk's image covers (exactly so per unit solid angle), 0
    /// outside it.
    #[inline]
    pub fn share(&self, x: u32, y: u32) -> f64 {
        let (dx, dy) = (x.wrapping_sub(self.x0), y.wrapping_sub(self.y0));
        if dx < self.width && dy < self.height {
            self.share[(dy * self.width + dx) as usize]
        } else {
            0.0
        }
    }

    /// Whether no pixel of the block sees the disk.
    pub fn is_empty(&self) -> bool {
        self.share.iter().all(|&a| a == 0.0)
    }
}

/// The direction in which calm water (a horizontal mirror) shows the disk along `direction`:
/// a view ray v is reflected to (v_x, v_y, −v_z), which lies in the disk about s exactly when
/// v lies in the disk about (s_x, s_y, −s_z).
pub fn mirror_image_direction(direction: DVec3) -> DVec3 {
    DVec3::new(direction.x, direction.y, -direction.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(width: u32, height: u32) -> PinholeCamera {
        PinholeCamera::look_at(
            DVec3::new(5.0e5, 4.0e6, 3.0),
            DVec3::new(5.0e5 + 30.0, 4.0e6 + 100.0, 8.0),
            DVec3::Z,
            30.0,
            width,
            height,
        )
        .unwrap()
    }

    #[test]
    fn the_disk_centre_projects_where_the_camera_sees_it() {
        let cam = camera(640, 360);
        let d = DVec3::new(0.2, 1.0, 0.1).normalize();
        let e = disk_ellipse(&cam, d).unwrap();
        let (p, _) = cam.project(cam.position_site() + d * 100.0).unwrap();
        assert!((e.centre() - p).length() < 1e-6);
        // A disk behind the camera has no image.
        assert!(disk_ellipse(&cam, -d).is_none());
    }

    #[test]
    fn the_disk_carries_its_irradiance_into_the_image_at_any_resolution() {
        // Σ share_i Ω_i = Ω, i.e. Σ L_i Ω_i = E⊥, off-axis; and each share is the pixel's
        // covered area (the point samples' expectation) to within the change of a pixel's
        // solid angle across it.
        let d = DVec3::new(0.45, 1.0, 0.25).normalize();
        for width in [64, 200, 512, 1600] {
            let cam = camera(width, width * 9 / 16);
            let pixels = SunPixels::new(&cam, d, width, 0..cam.height()).unwrap();
            assert!(!pixels.is_empty());
            let ellipse = disk_ellipse(&cam, d).unwrap();
            let (mut omega, mut covered) = (0.0, 0.0);
            for y in 0..cam.height() {
                for x in 0..width {
                    let s = pixels.share(x, y);
                    if s > 0.0 {
                        omega += s * pixel_solid_angle(&cam, x, y);
                        let a = ellipse.overlap_with_pixel(x as f64, y as f64);
                        assert!((s / a - 1.0).abs() < 0.02, "{width} px: {s} vs {a}");
                        covered += a;
                    }
                }
            }
            let ratio = omega / sun_solid_angle_sr();
            assert!((ratio - 1.0).abs() < 1e-12, "{width} px: {ratio}");
            assert!((covered / ellipse.area() - 1.0).abs() < 1e-12);
            // The ellipse's area times the solid angle per pixel at its centre is Ω to O(r²).
            let c = ellipse.centre();
            let omega_px = pixel_solid_angle(&cam, c.x as u32, c.y as u32);
            let ratio = ellipse.area() * omega_px / sun_solid_angle_sr();
            assert!((ratio - 1.0).abs() < 0.02, "{width} px: {ratio}");
        }
    }

    #[test]
    fn each_pixel_gets_the_mean_of_the_point_samples_of_the_disk() {
        // The expectation of `Sun::disk_radiance` over the pixel's area (a fine grid of point
        // samples of the exact disk, through the camera's rays) against the closed form's
        // share: the linearised ellipse and the solid-angle weighting change it by less than
        // the pixel's change of solid angle, and the image's total by less than 10⁻³.
        let sun = crate::sky::sun::Sun::new(1.45, 0.35, 100_000.0, 5800.0);
        let n = 400;
        for width in [64, 512] {
            let cam = camera(width, width * 9 / 16);
            let pixels = SunPixels::new(&cam, sun.direction(), width, 0..cam.height()).unwrap();
            let (mut sampled, mut closed) = (0.0, 0.0);
            for y in 0..cam.height() {
                for x in 0..width {
                    let s = pixels.share(x, y);
                    // Pixels next to the disk's, where the grid may find a sliver.
                    let near = (x.saturating_sub(1)..=x + 1)
                        .any(|i| (y.saturating_sub(1)..=y + 1).any(|j| pixels.share(i, j) > 0.0));
                    if !near {
                        continue;
                    }
                    let mut hits = 0usize;
                    for i in 0..n {
                        for j in 0..n {
                            let p = DVec2::new(
                                x as f64 + (i as f64 + 0.5) / n as f64,
                                y as f64 + (j as f64 + 0.5) / n as f64,
                            );
                            let radiance = sun.disk_radiance(cam.ray_direction(p));
                            hits += usize::from(radiance != crate::radiometry::Radiance::ZERO);
                        }
                    }
                    let mean = hits as f64 / (n * n) as f64;
                    assert!(
                        (s - mean).abs() < 0.01 * mean.max(s) + 2e-4,
                        "{width} px, pixel ({x}, {y}): {s} closed form vs {mean} sampled"
                    );
                    let omega = pixel_solid_angle(&cam, x, y);
                    sampled += mean * omega;
                    closed += s * omega;
                }
            }
            assert!(sampled > 0.0, "{width} px: the disk is in view");
            eprintln!(
                "{width} px: closed form / point samples = {}",
                closed / sampled
            );
            assert!(
                (closed / sampled - 1.0).abs() < 1e-3,
                "{width} px: {closed} vs {sampled}"
            );
        }
    }

    #[test]
    fn a_block_of_rows_holds_the_same_values_as_the_whole_image() {
        let cam = camera(800, 450);
        let d = DVec3::new(0.3, 1.0, 0.04).normalize();
        let whole = SunPixels::new(&cam, d, 800, 0..450).unwrap();
        let (_, y_centre) = {
            let e = disk_ellipse(&cam, d).unwrap();
            (e.centre().x, e.centre().y as u32)
        };
        let part = SunPixels::new(&cam, d, 800, y_centre..y_centre + 16).unwrap();
        for y in y_centre.saturating_sub(8)..y_centre + 24 {
            for x in 0..800 {
                let expected = if (y_centre..y_centre + 16).contains(&y) {
                    whole.share(x, y)
                } else {
                    0.0
                };
                assert_eq!(part.share(x, y).to_bits(), expected.to_bits());
            }
        }
    }

    #[test]
    fn the_mirror_image_is_the_disk_reflected_about_the_horizontal() {
        let s = DVec3::new(0.3, 0.8, 0.5).normalize();
        let m = mirror_image_direction(s);
        let view = m;
        let reflected = view - DVec3::Z * (2.0 * view.dot(DVec3::Z));
        assert!((reflected - s).length() < 1e-15);
    }
}
