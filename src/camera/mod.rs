//! The pinhole camera: intrinsics and pose, projection into pixels, and rays back out.
//!
//! Frames (named `target_from_source`): the *site* frame is x east, y north, z up in f64
//! metres; the *render* frame is the site frame translated so the camera sits at its origin,
//! in f32 (pbrt-v4's camera-world space), so georeferenced coordinates of 10⁶ m keep
//! millimetre precision near the viewer. The *camera* frame is x right, y down, z forward
//! (the convention of photogrammetry, so a calibrated photo camera drops in unchanged), and
//! pixel coordinates have their origin at the top-left corner of the image, with pixel (i, j)
//! covering [i, i+1) × [j, j+1) and its centre at (i + ½, j + ½).
//!
//! A camera may carry radial distortion k1 ([`distortion`]): [`PinholeCamera::project`] and
//! [`PinholeCamera::ray_direction`] apply and undo it, while the rasterizer's
//! [`PinholeCamera::clip_from_render`] is the linear part only. The renderer therefore draws
//! through [`PinholeCamera::undistorted_cover`] and resamples (render::lens_warp).

pub mod calibrate;
pub mod distortion;
pub mod orientation;
pub mod parameters;
mod report;

use distortion::RadialK1;
use glam::{DMat3, DVec2, DVec3, Mat3, Vec3};
pub use orientation::YawPitchRoll;
pub use parameters::CameraParameters;
pub use report::CameraReport;

/// Why a camera could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CameraError {
    #[error("look_at_m coincides with position_m: the viewing direction is undefined")]
    NoViewDirection,
    #[error("up is parallel to the viewing direction (or zero): the camera's roll is undefined")]
    DegenerateUp,
    #[error("fov_y_deg = {0} must lie in (0, 179]")]
    FieldOfView(f64),
    #[error(
        "image size {0}×{1} must be at least 1×1 and at most {MAX_IMAGE_SIDE}×{MAX_IMAGE_SIDE}"
    )]
    ImageSize(u32, u32),
    #[error("focal_px = {0} must be a positive finite number of pixels")]
    FocalLength(f64),
    #[error("principal_point_px = ({0}, {1}) must be finite")]
    PrincipalPoint(f64, f64),
    #[error("the rotation is not a rotation matrix (rows must be orthonormal, determinant +1)")]
    NotARotation,
    #[error(
        "k1 = {k1} folds the image over: the frame's corner lies at normalised radius {corner_radius:.4}, beyond the largest radius {max_radius:.4} the k1 model can undo"
    )]
    DistortionFolds {
        k1: f64,
        corner_radius: f64,
        max_radius: f64,
    },
    #[error(
        "the camera was calibrated at {}×{} and cannot be used at {}×{}: the aspect ratio differs (resize the photo without cropping, or render at a size of the same shape)",
        .calibrated.0, .calibrated.1, .requested.0, .requested.1
    )]
    AspectRatio {
        calibrated: (u32, u32),
        requested: (u32, u32),
    },
    #[error(
        "the undistorted image covering this lens's frame would be {0}×{1}, beyond the renderer's limits"
    )]
    CoverTooLarge(u32, u32),
}

/// Largest image side: 32768 pixels, for a 30000-pixel print. The rasterizer's fixed point
/// holds it with room to spare: a vertex in the guard band (one image either side) is
/// 3 · 2¹⁵ · 2⁸ < 2²⁵ fixed-point units, so the edge functions' products stay below 2⁵¹
/// in i64. How many pixels a frame may have is the memory budget's to say (the frame is
/// rendered in tiles; `render::frame::working_bytes`).
pub const MAX_IMAGE_SIDE: u32 = 32_768;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PinholeCamera {
    position_site: DVec3,
    /// Rows: the camera's right, down and forward axes in site coordinates.
    camera_from_site: DMat3,
    focal_px: f64,
    principal_point_px: DVec2,
    lens: RadialK1,
    width: u32,
    height: u32,
}

/// Whether the renderer can draw an image of this size: each side in [1, MAX_IMAGE_SIDE].
pub fn check_size(width: u32, height: u32) -> Result<(), CameraError> {
    if width == 0 || height == 0 || width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
        return Err(CameraError::ImageSize(width, height));
    }
    Ok(())
}

impl PinholeCamera {
    /// A camera at `position` looking at `target`, with `up` fixing the roll, a vertical field
    /// of view in degrees, and the principal point at the image centre.
    pub fn look_at(
        position: DVec3,
        target: DVec3,
        up: DVec3,
        fov_y_deg: f64,
        width: u32,
        height: u32,
    ) -> Result<PinholeCamera, CameraError> {
        check_size(width, height)?;
        if !(fov_y_deg > 0.0 && fov_y_deg <= 179.0) {
            return Err(CameraError::FieldOfView(fov_y_deg));
        }
        let forward = (target - position)
            .try_normalize()
            .ok_or(CameraError::NoViewDirection)?;
        let right = forward
            .cross(up)
            .try_normalize()
            .filter(|r| r.is_finite())
            .ok_or(CameraError::DegenerateUp)?;
        if forward.cross(up).length() < 1e-9 * up.length().max(1e-300) {
            return Err(CameraError::DegenerateUp);
        }
        let down = forward.cross(right);
        let focal_px = 0.5 * height as f64 / (0.5 * fov_y_deg.to_radians()).tan();
        Ok(PinholeCamera {
            position_site: position,
            camera_from_site: DMat3::from_cols(right, down, forward).transpose(),
            focal_px,
            principal_point_px: DVec2::new(0.5 * width as f64, 0.5 * height as f64),
            lens: RadialK1::NONE,
            width,
            height,
        })
    }

    /// A camera from calibrated parameters (principal point anywhere, radial distortion k1).
    pub fn from_parameters(p: &CameraParameters) -> Result<PinholeCamera, CameraError> {
        check_size(p.width, p.height)?;
        if !(p.focal_px.is_finite() && p.focal_px > 0.0) {
            return Err(CameraError::FocalLength(p.focal_px));
        }
        if !p.principal_point_px.is_finite() {
            return Err(CameraError::PrincipalPoint(
                p.principal_point_px.x,
                p.principal_point_px.y,
            ));
        }
        let r = p.camera_from_site;
        if !r.is_finite()
            || !(r * r.transpose()).abs_diff_eq(DMat3::IDENTITY, 1e-9)
            || (r.determinant() - 1.0).abs() > 1e-9
        {
            return Err(CameraError::NotARotation);
        }
        let camera = PinholeCamera {
            position_site: p.position_m,
            camera_from_site: r,
            focal_px: p.focal_px,
            principal_point_px: p.principal_point_px,
            lens: p.lens,
            width: p.width,
            height: p.height,
        };
        if !p.lens.k1.is_finite() {
            return Err(CameraError::DistortionFolds {
                k1: p.lens.k1,
                corner_radius: f64::NAN,
                max_radius: f64::NAN,
            });
        }
        let corner_radius = camera.frame_corner_radius();
        if corner_radius >= p.lens.max_radius() {
            return Err(CameraError::DistortionFolds {
                k1: p.lens.k1,
                corner_radius,
                max_radius: p.lens.max_radius(),
            });
        }
        Ok(camera)
    }

    /// The parameters this camera was built from.
    pub fn parameters(&self) -> CameraParameters {
        CameraParameters {
            position_m: self.position_site,
            camera_from_site: self.camera_from_site,
            focal_px: self.focal_px,
            principal_point_px: self.principal_point_px,
            lens: self.lens,
            width: self.width,
            height: self.height,
        }
    }

    /// The largest normalised (distorted) radius of the image frame: its farthest corner.
    fn frame_corner_radius(&self) -> f64 {
        let (w, h) = (self.width as f64, self.height as f64);
        [(0.0, 0.0), (w, 0.0), (0.0, h), (w, h)]
            .into_iter()
            .map(|(x, y)| ((DVec2::new(x, y) - self.principal_point_px) / self.focal_px).length())
            .fold(0.0, f64::max)
    }

    pub fn principal_point_px(&self) -> DVec2 {
        self.principal_point_px
    }

    pub fn k1(&self) -> f64 {
        self.lens.k1
    }

    /// Whether the camera is linear (k1 = 0), so that `clip_from_render` is its projection.
    pub fn is_linear(&self) -> bool {
        self.lens.k1 == 0.0
    }

    /// A linear camera (k1 = 0) with the same pose and focal length whose image covers every
    /// ray of this camera's frame, with `margin_px` pixels to spare on each side for
    /// resampling. The two pixel grids do not line up (the distortion moves every pixel by
    /// a different amount): `render::lens_warp` resamples from one to the other. A linear
    /// camera is its own cover.
    pub fn undistorted_cover(&self, margin_px: u32) -> Result<PinholeCamera, CameraError> {
        if self.is_linear() {
            return Ok(*self);
        }
        // The frame's border, undistorted: for radial distortion the extreme undistorted
        // coordinates lie on the border (the map is monotone in the radius), so sampling it
        // densely bounds the cover.
        let (w, h) = (self.width as f64, self.height as f64);
        let steps = 256;
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            for border in [
                DVec2::new(t * w, 0.0),
                DVec2::new(t * w, h),
                DVec2::new(0.0, t * h),
                DVec2::new(w, t * h),
            ] {
                let u = self
                    .undistorted_pixel(border)
                    .ok_or(CameraError::DistortionFolds {
                        k1: self.lens.k1,
                        corner_radius: self.frame_corner_radius(),
                        max_radius: self.lens.max_radius(),
                    })?;
                lo = lo.min(u);
                hi = hi.max(u);
            }
        }
        let margin = margin_px as f64;
        let origin = (lo - DVec2::splat(margin)).floor();
        let size = (hi + DVec2::splat(margin)).ceil() - origin;
        let (width, height) = (size.x as u32, size.y as u32);
        if size.x > MAX_IMAGE_SIDE as f64
            || size.y > MAX_IMAGE_SIDE as f64
            || check_size(width, height).is_err()
        {
            return Err(CameraError::CoverTooLarge(width, height));
        }
        Ok(PinholeCamera {
            principal_point_px: self.principal_point_px - origin,
            lens: RadialK1::NONE,
            width,
            height,
            ..*self
        })
    }

    /// Where a (distorted) pixel of this camera would lie in a linear camera of the same
    /// focal length and principal point; `None` beyond the lens model's fold.
    pub fn undistorted_pixel(&self, pixel: DVec2) -> Option<DVec2> {
        let distorted = (pixel - self.principal_point_px) / self.focal_px;
        self.lens
            .undistort(distorted)
            .map(|u| u * self.focal_px + self.principal_point_px)
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn position_site(&self) -> DVec3 {
        self.position_site
    }

    pub fn focal_px(&self) -> f64 {
        self.focal_px
    }

    /// The viewing direction (camera +z) in site axes.
    pub fn forward(&self) -> DVec3 {
        self.camera_from_site.row(2)
    }

    /// A site point in render coordinates (site axes, origin at the camera), in f32.
    pub fn render_from_site(&self, p: DVec3) -> Vec3 {
        (p - self.position_site).as_vec3()
    }

    /// The linear map from render coordinates to homogeneous pixel coordinates (x_c, y_c, w):
    /// pixel = (x_c/w, y_c/w), and w is the depth along the viewing direction [m].
    /// It is K·R, with K the intrinsic matrix: the camera's linear part, without k1.
    pub fn clip_from_render(&self) -> Mat3 {
        let k = DMat3::from_cols(
            DVec3::new(self.focal_px, 0.0, 0.0),
            DVec3::new(0.0, self.focal_px, 0.0),
            DVec3::new(self.principal_point_px.x, self.principal_point_px.y, 1.0),
        );
        (k * self.camera_from_site).as_mat3()
    }

    /// Projects a site point to pixel coordinates and its depth w, or `None` behind the camera.
    /// Applies k1: pixel = f · x_u (1 + k1 |x_u|²) + c, x_u = (x/z, y/z) in the camera frame.
    pub fn project(&self, p_site: DVec3) -> Option<(DVec2, f64)> {
        let c = self.camera_from_site * (p_site - self.position_site);
        (c.z > 0.0).then(|| {
            if self.is_linear() {
                // The linear camera's exact arithmetic of old, so k1 = 0 renders stay
                // byte-identical.
                return (
                    DVec2::new(
                        self.focal_px * c.x / c.z + self.principal_point_px.x,
                        self.focal_px * c.y / c.z + self.principal_point_px.y,
                    ),
                    c.z,
                );
            }
            let undistorted = DVec2::new(c.x / c.z, c.y / c.z);
            (
                self.focal_px * self.lens.distort(undistorted) + self.principal_point_px,
                c.z,
            )
        })
    }

    /// The unit ray direction in render (= site) axes through pixel coordinates `pixel`,
    /// with k1 undone. A pixel beyond the lens model's fold (only possible outside the
    /// frame, which `from_parameters` checks) gets the ray of the fold's radius.
    pub fn ray_direction(&self, pixel: DVec2) -> DVec3 {
        let distorted = (pixel - self.principal_point_px) / self.focal_px;
        let undistorted = self.lens.undistort(distorted).unwrap_or_else(|| {
            let edge = distorted.normalize_or_zero() * self.lens.max_radius();
            self.lens.undistort(edge * (1.0 - 1e-12)).unwrap_or(edge)
        });
        let c = undistorted.extend(1.0);
        (self.camera_from_site.transpose() * c).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> PinholeCamera {
        PinholeCamera::look_at(
            DVec3::new(100.0, 200.0, 5.0),
            DVec3::new(100.0, 300.0, 0.0),
            DVec3::Z,
            50.0,
            640,
            360,
        )
        .unwrap()
    }

    #[test]
    fn the_look_at_point_projects_to_the_image_centre() {
        let cam = camera();
        let (px, w) = cam.project(DVec3::new(100.0, 300.0, 0.0)).unwrap();
        assert!((px - DVec2::new(320.0, 180.0)).length() < 1e-9);
        assert!((w - (100.0f64.powi(2) + 25.0).sqrt()).abs() < 1e-9);
    }

    #[test]
    fn rays_and_projection_are_inverse() {
        let cam = camera();
        for pixel in [
            DVec2::new(0.5, 0.5),
            DVec2::new(639.5, 12.25),
            DVec2::new(300.0, 359.9),
        ] {
            let d = cam.ray_direction(pixel);
            let p = cam.position_site() + d * 37.0;
            let (back, _) = cam.project(p).unwrap();
            assert!((back - pixel).length() < 1e-9);
        }
    }

    #[test]
    fn up_is_up_and_east_is_right_when_looking_north() {
        let cam = camera();
        let (above, _) = cam.project(DVec3::new(100.0, 300.0, 10.0)).unwrap();
        assert!(above.y < 180.0, "higher points are nearer the top row");
        let (east, _) = cam.project(DVec3::new(110.0, 300.0, 0.0)).unwrap();
        assert!(east.x > 320.0);
    }

    #[test]
    fn clip_matrix_agrees_with_projection() {
        let cam = camera();
        let p = DVec3::new(93.0, 280.0, 1.5);
        let clip = cam.clip_from_render() * cam.render_from_site(p);
        let (px, w) = cam.project(p).unwrap();
        assert!(((clip.x / clip.z) as f64 - px.x).abs() < 1e-3);
        assert!(((clip.z as f64) - w).abs() < 1e-4);
    }

    fn distorted(k1: f64) -> PinholeCamera {
        PinholeCamera::from_parameters(&CameraParameters {
            position_m: DVec3::new(10.0, -20.0, 4.0),
            camera_from_site: YawPitchRoll {
                yaw_deg: 20.0,
                pitch_deg: -6.0,
                roll_deg: 1.5,
            }
            .camera_from_site(),
            focal_px: 700.0,
            principal_point_px: DVec2::new(331.0, 176.5),
            lens: RadialK1 { k1 },
            width: 640,
            height: 360,
        })
        .unwrap()
    }

    #[test]
    fn rays_and_projection_are_inverse_with_k1() {
        for k1 in [-0.2, -0.05, 0.1] {
            let cam = distorted(k1);
            for pixel in [
                DVec2::new(0.5, 0.5),
                DVec2::new(639.5, 12.25),
                DVec2::new(300.0, 359.9),
                DVec2::new(331.0, 176.5),
            ] {
                let d = cam.ray_direction(pixel);
                let p = cam.position_site() + d * 37.0;
                let (back, w) = cam.project(p).unwrap();
                assert!((back - pixel).length() < 1e-9, "k1 {k1}: {pixel} → {back}");
                assert!(w > 0.0);
            }
        }
    }

    #[test]
    fn k1_moves_a_point_by_the_stated_factor() {
        let (plain, barrel) = (distorted(0.0), distorted(-0.1));
        let p = DVec3::new(30.0, 40.0, 6.0);
        let (u, _) = plain.project(p).unwrap();
        let (d, _) = barrel.project(p).unwrap();
        let x_u = (u - plain.principal_point_px()) / plain.focal_px();
        let expected = plain.principal_point_px()
            + plain.focal_px() * x_u * (1.0 - 0.1 * x_u.length_squared());
        assert!((d - expected).length() < 1e-9);
        assert!(
            (d - barrel.principal_point_px()).length() < (u - plain.principal_point_px()).length()
        );
    }

    #[test]
    fn the_cover_camera_sees_every_ray_of_the_frame() {
        for k1 in [-0.2, 0.15] {
            let cam = distorted(k1);
            let cover = cam.undistorted_cover(2).unwrap();
            assert!(cover.is_linear());
            for pixel in [
                DVec2::new(0.0, 0.0),
                DVec2::new(640.0, 360.0),
                DVec2::new(0.0, 180.0),
            ] {
                let p = cam.position_site() + cam.ray_direction(pixel) * 10.0;
                let (q, _) = cover.project(p).unwrap();
                assert!(q.x >= 2.0 && q.y >= 2.0, "{k1}: {q}");
                assert!(q.x <= cover.width() as f64 - 2.0 && q.y <= cover.height() as f64 - 2.0);
            }
        }
        // Barrel distortion needs a larger undistorted image.
        let cover = distorted(-0.2).undistorted_cover(0).unwrap();
        assert!(cover.width() > 640 && cover.height() > 360);
    }

    #[test]
    fn a_lens_that_folds_inside_the_frame_is_refused() {
        let mut p = distorted(0.0).parameters();
        p.lens = RadialK1 { k1: -1.5 };
        assert!(matches!(
            PinholeCamera::from_parameters(&p),
            Err(CameraError::DistortionFolds { .. })
        ));
    }

    #[test]
    fn degenerate_setups_are_refused() {
        let p = DVec3::ZERO;
        assert_eq!(
            PinholeCamera::look_at(p, p, DVec3::Z, 50.0, 10, 10),
            Err(CameraError::NoViewDirection)
        );
        assert_eq!(
            PinholeCamera::look_at(p, DVec3::Z, DVec3::Z, 50.0, 10, 10),
            Err(CameraError::DegenerateUp)
        );
        assert!(PinholeCamera::look_at(p, DVec3::X, DVec3::Z, 0.0, 10, 10).is_err());
        assert!(PinholeCamera::look_at(p, DVec3::X, DVec3::Z, 50.0, 0, 10).is_err());
        // A 30000-pixel print is a camera; a side past the fixed point's range is not.
        assert!(PinholeCamera::look_at(p, DVec3::X, DVec3::Z, 50.0, 30000, 20000).is_ok());
        assert_eq!(
            PinholeCamera::look_at(p, DVec3::X, DVec3::Z, 50.0, 40000, 10),
            Err(CameraError::ImageSize(40000, 10))
        );
    }
}
