//! The parameters of a calibrated camera, as `aquatint calibrate` writes them and a scene's
//! `[camera]` reads them: position, orientation, focal length and principal point in pixels,
//! radial distortion k1, and the image size they were measured at.

use super::CameraError;
use super::distortion::RadialK1;
use super::orientation::YawPitchRoll;
use glam::{DMat3, DVec2, DVec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraParameters {
    /// The projection centre in site coordinates [m].
    pub position_m: DVec3,
    /// Rows: the camera's right, down and forward axes in site axes.
    pub camera_from_site: DMat3,
    pub focal_px: f64,
    /// Where the optical axis meets the image, from the top-left corner [px].
    pub principal_point_px: DVec2,
    pub lens: RadialK1,
    pub width: u32,
    pub height: u32,
}

impl CameraParameters {
    pub fn orientation(&self) -> YawPitchRoll {
        YawPitchRoll::from_camera_from_site(&self.camera_from_site)
    }

    /// The same camera for an image of `width` × `height`: a photo resized without
    /// cropping keeps its normalised coordinates, so focal length and principal point scale
    /// with the image (pixel coordinates are measured from the top-left *corner*, so a point
    /// at u moves to u·s) and k1, defined on normalised coordinates, is unchanged. The
    /// aspect ratio must be kept, within one pixel of rounding, or the image would be
    /// stretched: that is refused.
    pub fn scaled_to(&self, width: u32, height: u32) -> Result<CameraParameters, CameraError> {
        if (width, height) == (self.width, self.height) {
            return Ok(*self);
        }
        if width == 0 || height == 0 {
            return Err(CameraError::ImageSize(width, height));
        }
        let sx = width as f64 / self.width as f64;
        let sy = height as f64 / self.height as f64;
        // Each side as the other side's scale predicts it, within one pixel of the rounding a
        // resize makes: either off, and the image would be stretched.
        if (self.height as f64 * sx - height as f64).abs() > 1.0
            || (self.width as f64 * sy - width as f64).abs() > 1.0
        {
            return Err(CameraError::AspectRatio {
                calibrated: (self.width, self.height),
                requested: (width, height),
            });
        }
        Ok(CameraParameters {
            focal_px: self.focal_px * sx,
            principal_point_px: DVec2::new(
                self.principal_point_px.x * sx,
                self.principal_point_px.y * sy,
            ),
            width,
            height,
            ..*self
        })
    }
}
