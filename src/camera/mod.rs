//! The pinhole camera: intrinsics and pose, projection into pixels, and rays back out.
//!
//! Frames (named `target_from_source`): the *site* frame is x east, y north, z up in f64
//! metres; the *render* frame is the site frame translated so the camera sits at its origin,
//! in f32 (pbrt-v4's camera-world space), so georeferenced coordinates of 10⁶ m keep
//! millimetre precision near the viewer. The *camera* frame is x right, y down, z forward
//! (the convention of photogrammetry, so a calibrated photo camera drops in unchanged), and
//! pixel coordinates have their origin at the top-left corner of the image, with pixel (i, j)
//! covering [i, i+1) × [j, j+1) and its centre at (i + ½, j + ½).

mod report;
pub use report::CameraReport;

use glam::{DMat3, DVec2, DVec3, Mat3, Vec3};

/// Why a camera could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CameraError {
    #[error("look_at_m coincides with position_m: the viewing direction is undefined")]
    NoViewDirection,
    #[error("up is parallel to the viewing direction (or zero): the camera's roll is undefined")]
    DegenerateUp,
    #[error("fov_y_deg = {0} must lie in (0, 179]")]
    FieldOfView(f64),
    #[error("image size {0}×{1} must be at least 1×1 and at most 16384×16384")]
    ImageSize(u32, u32),
    #[error(
        "image size {0}×{1} exceeds {MAX_IMAGE_PIXELS} pixels (the renderer keeps about 100 bytes per pixel)"
    )]
    TooManyPixels(u32, u32),
}

/// Largest image side the rasterizer's fixed-point range is sized for.
pub const MAX_IMAGE_SIDE: u32 = 16_384;
/// Largest image area: 8192² pixels, about 7 GB of raster buffers.
pub const MAX_IMAGE_PIXELS: u64 = 8192 * 8192;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PinholeCamera {
    position_site: DVec3,
    /// Rows: the camera's right, down and forward axes in site coordinates.
    camera_from_site: DMat3,
    focal_px: f64,
    principal_point_px: DVec2,
    width: u32,
    height: u32,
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
        if width == 0 || height == 0 || width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
            return Err(CameraError::ImageSize(width, height));
        }
        if width as u64 * height as u64 > MAX_IMAGE_PIXELS {
            return Err(CameraError::TooManyPixels(width, height));
        }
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
            width,
            height,
        })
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
    /// It is K·R, with K the intrinsic matrix.
    pub fn clip_from_render(&self) -> Mat3 {
        let k = DMat3::from_cols(
            DVec3::new(self.focal_px, 0.0, 0.0),
            DVec3::new(0.0, self.focal_px, 0.0),
            DVec3::new(self.principal_point_px.x, self.principal_point_px.y, 1.0),
        );
        (k * self.camera_from_site).as_mat3()
    }

    /// Projects a site point to pixel coordinates and its depth w, or `None` behind the camera.
    pub fn project(&self, p_site: DVec3) -> Option<(DVec2, f64)> {
        let c = self.camera_from_site * (p_site - self.position_site);
        (c.z > 0.0).then(|| {
            (
                DVec2::new(
                    self.focal_px * c.x / c.z + self.principal_point_px.x,
                    self.focal_px * c.y / c.z + self.principal_point_px.y,
                ),
                c.z,
            )
        })
    }

    /// The unit ray direction in render (= site) axes through pixel coordinates `pixel`.
    pub fn ray_direction(&self, pixel: DVec2) -> DVec3 {
        let c = DVec3::new(
            (pixel.x - self.principal_point_px.x) / self.focal_px,
            (pixel.y - self.principal_point_px.y) / self.focal_px,
            1.0,
        );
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
        assert_eq!(
            PinholeCamera::look_at(p, DVec3::X, DVec3::Z, 50.0, 16384, 16384),
            Err(CameraError::TooManyPixels(16384, 16384))
        );
    }
}
