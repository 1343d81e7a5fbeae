//! A camera's orientation as three angles a person can read and edit: yaw, pitch and roll in
//! degrees, with an exact definition and a round trip to and from the rotation matrix.
//!
//! Definition (site frame x east, y north, z up; camera frame x right, y down, z forward):
//!
//! - **yaw** is the compass bearing of the viewing direction, clockwise from north:
//!   0° looks north, 90° east;
//! - **pitch** is the elevation of the viewing direction above the horizontal plane:
//!   positive looks up, −90° straight down;
//! - **roll** turns the camera about its viewing direction, positive clockwise as seen from
//!   behind the camera (its right side tips down, so the horizon in the picture turns
//!   counter-clockwise).
//!
//! In formulas, with forward f = (sin yaw cos pitch, cos yaw cos pitch, sin pitch), the level
//! right and up axes r₀ = (cos yaw, −sin yaw, 0) and u₀ = r₀ × f, the camera's axes are
//! right = cos roll · r₀ − sin roll · u₀, up = sin roll · r₀ + cos roll · u₀, down = −up;
//! `camera_from_site` has the rows right, down, forward.

use glam::{DMat3, DVec3};

/// Yaw, pitch and roll in degrees (see the module documentation for the definition).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YawPitchRoll {
    pub yaw_deg: f64,
    pub pitch_deg: f64,
    pub roll_deg: f64,
}

impl YawPitchRoll {
    /// The rotation whose rows are the camera's right, down and forward axes in site axes.
    pub fn camera_from_site(&self) -> DMat3 {
        let (sy, cy) = self.yaw_deg.to_radians().sin_cos();
        let (sp, cp) = self.pitch_deg.to_radians().sin_cos();
        let (sr, cr) = self.roll_deg.to_radians().sin_cos();
        let forward = DVec3::new(sy * cp, cy * cp, sp);
        let right0 = DVec3::new(cy, -sy, 0.0);
        let up0 = right0.cross(forward);
        let right = cr * right0 - sr * up0;
        let up = sr * right0 + cr * up0;
        DMat3::from_cols(right, -up, forward).transpose()
    }

    /// The angles of a rotation (rows right, down, forward). Yaw lies in (−180°, 180°], pitch
    /// in [−90°, 90°], roll in (−180°, 180°]. Looking straight up or down, yaw and roll turn
    /// about the same axis; roll is then set to 0 and yaw carries the whole turn.
    pub fn from_camera_from_site(camera_from_site: &DMat3) -> YawPitchRoll {
        let right = camera_from_site.row(0);
        let down = camera_from_site.row(1);
        let forward = camera_from_site.row(2);
        let pitch = forward.z.clamp(-1.0, 1.0).asin();
        let level = forward.x.hypot(forward.y);
        if level < 1e-12 {
            // Straight up or down: right = (cos yaw, −sin yaw, 0) with roll 0.
            return YawPitchRoll {
                yaw_deg: (-right.y).atan2(right.x).to_degrees(),
                pitch_deg: pitch.to_degrees(),
                roll_deg: 0.0,
            };
        }
        let yaw = forward.x.atan2(forward.y);
        let right0 = DVec3::new(yaw.cos(), -yaw.sin(), 0.0);
        let up0 = right0.cross(forward);
        // right = cos roll · r₀ − sin roll · u₀; the down row keeps the sign when right is
        // not quite orthogonal to forward (a matrix read from a file).
        let up = -down;
        let roll = (up.dot(right0) - right.dot(up0)).atan2(right.dot(right0) + up.dot(up0));
        YawPitchRoll {
            yaw_deg: yaw.to_degrees(),
            pitch_deg: pitch.to_degrees(),
            roll_deg: roll.to_degrees(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ypr(yaw_deg: f64, pitch_deg: f64, roll_deg: f64) -> YawPitchRoll {
        YawPitchRoll {
            yaw_deg,
            pitch_deg,
            roll_deg,
        }
    }

    #[test]
    fn zero_angles_look_north_with_down_down() {
        let m = ypr(0.0, 0.0, 0.0).camera_from_site();
        assert!((m.row(0) - DVec3::X).length() < 1e-15);
        assert!((m.row(1) + DVec3::Z).length() < 1e-15);
        assert!((m.row(2) - DVec3::Y).length() < 1e-15);
    }

    #[test]
    fn each_angle_means_what_the_definition_says() {
        // Yaw 90°: looking east, right is south.
        let m = ypr(90.0, 0.0, 0.0).camera_from_site();
        assert!((m.row(2) - DVec3::X).length() < 1e-15);
        assert!((m.row(0) + DVec3::Y).length() < 1e-15);
        // Pitch 30°: the viewing direction rises 30°.
        let m = ypr(0.0, 30.0, 0.0).camera_from_site();
        assert!((m.row(2).z - 0.5).abs() < 1e-15);
        // Roll 10°: the right side tips down (its z goes negative).
        let m = ypr(0.0, 0.0, 10.0).camera_from_site();
        assert!((m.row(0).z + 10f64.to_radians().sin()).abs() < 1e-15);
    }

    #[test]
    fn angles_and_matrix_round_trip() {
        for &(y, p, r) in &[
            (0.0, 0.0, 0.0),
            (37.5, -12.25, 3.125),
            (-170.0, 80.0, -179.0),
            (179.9, -89.0, 45.0),
            (12.0, 5.0, 180.0),
        ] {
            let m = ypr(y, p, r).camera_from_site();
            assert!((m * m.transpose() - DMat3::IDENTITY).abs_diff_eq(DMat3::ZERO, 1e-14));
            assert!((m.determinant() - 1.0).abs() < 1e-14);
            let back = YawPitchRoll::from_camera_from_site(&m);
            let m2 = back.camera_from_site();
            assert!(m.abs_diff_eq(m2, 1e-14), "{y} {p} {r}: {back:?}");
            assert!((back.pitch_deg - p).abs() < 1e-10);
        }
        // Straight down: the matrix still round-trips.
        let m = ypr(33.0, -90.0, 0.0).camera_from_site();
        let m2 = YawPitchRoll::from_camera_from_site(&m).camera_from_site();
        assert!(m.abs_diff_eq(m2, 1e-12));
    }
}
