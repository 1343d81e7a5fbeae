//! A camera as plain numbers, for the JSON sidecar of a render: where it stands, how it is
//! turned, and its intrinsics, so that a montage can be audited or redone without the scene.

use super::PinholeCamera;
use serde::Serialize;

/// The camera of a render, in site axes (x east, y north, z up) and pixels (origin at the
/// top-left corner, x right, y down).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CameraReport {
    pub position_m: [f64; 3],
    /// The rows of `camera_from_site`: the camera's right, down and forward axes in site
    /// coordinates (a pixel x grows along `right`, y along `down`).
    pub right: [f64; 3],
    pub down: [f64; 3],
    pub forward: [f64; 3],
    pub focal_px: f64,
    pub principal_point_px: [f64; 2],
    /// Radial distortion: a normalised image point x maps to x·(1 + k1·|x|²).
    pub k1: f64,
    pub width: u32,
    pub height: u32,
}

impl PinholeCamera {
    pub fn report(&self) -> CameraReport {
        CameraReport {
            position_m: self.position_site.to_array(),
            right: self.camera_from_site.row(0).to_array(),
            down: self.camera_from_site.row(1).to_array(),
            forward: self.camera_from_site.row(2).to_array(),
            focal_px: self.focal_px,
            principal_point_px: self.principal_point_px.to_array(),
            k1: self.k1(),
            width: self.width,
            height: self.height,
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    #[test]
    fn the_report_projects_like_the_camera() {
        let camera = super::PinholeCamera::look_at(
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(1.0, 12.0, 2.0),
            DVec3::Z,
            40.0,
            320,
            200,
        )
        .unwrap();
        let r = camera.report();
        // A site point projected by hand from the reported numbers lands where the camera
        // projects it.
        let p = DVec3::new(3.0, 20.0, 1.0);
        let d = p - DVec3::from_array(r.position_m);
        let (x, y, z) = (
            d.dot(DVec3::from_array(r.right)),
            d.dot(DVec3::from_array(r.down)),
            d.dot(DVec3::from_array(r.forward)),
        );
        let by_hand = [
            r.focal_px * x / z + r.principal_point_px[0],
            r.focal_px * y / z + r.principal_point_px[1],
        ];
        let (pixel, _) = camera.project(p).unwrap();
        assert!((pixel.x - by_hand[0]).abs() < 1e-9 && (pixel.y - by_hand[1]).abs() < 1e-9);
        assert_eq!((r.width, r.height), (320, 200));
    }
}
