//! A camera being estimated, in the solver's own frame: site coordinates minus the control
//! points' centroid (so that georeferenced coordinates of 10⁶ m do not swamp the
//! centimetres the fit resolves), the same projection as [`crate::camera::PinholeCamera`].

use crate::camera::distortion::RadialK1;
use glam::{DMat3, DVec2, DVec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Rows: the camera's right, down and forward axes.
    pub camera_from_site: DMat3,
    /// The projection centre, relative to the points' centroid [m].
    pub position: DVec3,
    pub focal_px: f64,
    pub principal_point_px: DVec2,
    pub k1: f64,
}

impl Estimate {
    /// The pixel of a (centred) site point, or `None` on or behind the camera's plane.
    pub fn project(&self, p: DVec3) -> Option<DVec2> {
        let c = self.camera_from_site * (p - self.position);
        (c.z > 0.0).then(|| {
            let undistorted = DVec2::new(c.x / c.z, c.y / c.z);
            self.focal_px * RadialK1 { k1: self.k1 }.distort(undistorted) + self.principal_point_px
        })
    }

    /// Depth of a point along the viewing direction.
    pub fn depth(&self, p: DVec3) -> f64 {
        self.camera_from_site.row(2).dot(p - self.position)
    }
}

/// The rotation exp([ω]×) of an axis-angle vector ω (Rodrigues' formula), as a matrix that
/// multiplies site vectors.
pub fn rotation_from_axis_angle(omega: DVec3) -> DMat3 {
    let theta = omega.length();
    if theta < 1e-12 {
        // First order: I + [ω]×.
        return DMat3::from_cols(
            DVec3::new(1.0, omega.z, -omega.y),
            DVec3::new(-omega.z, 1.0, omega.x),
            DVec3::new(omega.y, -omega.x, 1.0),
        );
    }
    DMat3::from_axis_angle(omega / theta, theta)
}

/// The nearest rotation to a nearly orthonormal matrix (Gram–Schmidt on the rows, forward
/// first), to keep a product of many small rotations a rotation.
pub fn orthonormalised(m: DMat3) -> DMat3 {
    let forward = m.row(2).normalize();
    let down = (m.row(1) - forward * m.row(1).dot(forward)).normalize();
    let right = down.cross(forward);
    DMat3::from_cols(right, down, forward).transpose()
}
