//! RQ decomposition of a projection matrix into intrinsics, rotation and centre (Hartley &
//! Zisserman §6.2.4): P = K R [I | −C], K upper triangular with a positive diagonal, R a
//! rotation. The centre is C = −M⁻¹ p₄. The overall sign of P is free; the sign that makes
//! det M > 0 is the one whose R is a proper rotation and K positive.
//!
//! The decomposition is Gram–Schmidt on M's rows from the bottom up: the third row of R is
//! m₃/|m₃|, the second the part of m₂ orthogonal to it, the first the part of m₁ orthogonal
//! to both; K's entries are the projections.

use super::dlt::{Projection, left_block};
use glam::{DMat3, DVec2, DVec3};

/// What a projection matrix says about the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decomposed {
    /// Rows: right, down, forward.
    pub camera_from_site: DMat3,
    pub centre: DVec3,
    pub focal_x_px: f64,
    pub focal_y_px: f64,
    pub skew_px: f64,
    pub principal_point_px: DVec2,
}

/// K, R and C of P; `None` when M is singular (a camera at infinity, or no camera).
pub fn decompose(p: &Projection) -> Option<Decomposed> {
    let mut m = left_block(p);
    let mut p4 = DVec3::new(p[0].w, p[1].w, p[2].w);
    let det = m.determinant();
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    if det < 0.0 {
        m = -m;
        p4 = -p4;
    }
    let centre = -(m.inverse() * p4);
    let (m1, m2, m3) = (m.row(0), m.row(1), m.row(2));
    let k33 = m3.length();
    let r3 = m3 / k33;
    let k23 = m2.dot(r3);
    let q2 = m2 - k23 * r3;
    let k22 = q2.length();
    let r2 = q2 / k22;
    let k13 = m1.dot(r3);
    let k12 = m1.dot(r2);
    let q1 = m1 - k12 * r2 - k13 * r3;
    let k11 = q1.length();
    let r1 = q1 / k11;
    if !(k11 > 0.0 && k22 > 0.0 && k33 > 0.0) {
        return None;
    }
    Some(Decomposed {
        camera_from_site: DMat3::from_cols(r1, r2, r3).transpose(),
        centre,
        focal_x_px: k11 / k33,
        focal_y_px: k22 / k33,
        skew_px: k12 / k33,
        principal_point_px: DVec2::new(k13 / k33, k23 / k33),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::YawPitchRoll;
    use glam::DVec4;

    #[test]
    fn a_built_projection_decomposes_into_its_parts() {
        let r = YawPitchRoll {
            yaw_deg: 140.0,
            pitch_deg: -8.0,
            roll_deg: 2.0,
        }
        .camera_from_site();
        let k = DMat3::from_cols(
            DVec3::new(1200.0, 0.0, 0.0),
            DVec3::new(0.0, 1200.0, 0.0),
            DVec3::new(610.0, 350.0, 1.0),
        );
        let c = DVec3::new(12.0, -30.0, 8.0);
        let m = k * r;
        let p4 = -(m * c);
        let scale = -0.37; // the DLT's arbitrary scale and sign
        let p: Projection =
            [0, 1, 2].map(|i| DVec4::new(m.row(i).x, m.row(i).y, m.row(i).z, p4[i]) * scale);
        let d = decompose(&p).unwrap();
        assert!(d.camera_from_site.abs_diff_eq(r, 1e-12));
        assert!((d.centre - c).length() < 1e-9);
        assert!((d.focal_x_px - 1200.0).abs() < 1e-9 && (d.focal_y_px - 1200.0).abs() < 1e-9);
        assert!(d.skew_px.abs() < 1e-9);
        assert!((d.principal_point_px - DVec2::new(610.0, 350.0)).length() < 1e-9);
    }
}
