//! The pose alone, when the intrinsics are known: the orthogonal iteration of Lu, Hager and
//! Mjolsness, "Fast and globally convergent pose estimation from video images", IEEE PAMI
//! 22(6), 2000. It works for four or more points, coplanar or not, and needs no DLT.
//!
//! Each pixel gives a line of sight v_i (normalised image coordinates, z = 1), and
//! V_i = v_i v_iᵀ / v_iᵀv_i projects onto it. The object-space error
//! Σ |(I − V_i)(R p_i + t)|² is minimised alternately: for fixed R the optimal t is in
//! closed form (their eq. 20), t(R) = (1/n)(I − (1/n)ΣV_i)⁻¹ Σ(V_i − I) R p_i; for fixed
//! lines of sight q_i = V_i (R p_i + t) the optimal R is an absolute-orientation problem,
//! solved here by Horn's quaternion method (J. Opt. Soc. Am. A 4(4), 1987), which always
//! returns a proper rotation, even for coplanar points.
//!
//! The iteration converges to a local minimum; to be robust without an initial guess it is
//! started from a spread of orientations and the start with the smallest reprojection error
//! is kept (Levenberg–Marquardt then polishes it).

use super::estimate::Estimate;
use super::linalg::{Square, symmetric_eigen};
use crate::camera::YawPitchRoll;
use glam::{DMat3, DQuat, DVec2, DVec3};

const ITERATIONS: usize = 300;

/// The best pose found for the (centred) points with the given intrinsics and k1 = 0, or
/// `None` when no start puts the points in front of the camera.
pub fn pose_from_known_intrinsics(
    site: &[DVec3],
    pixels: &[DVec2],
    focal_px: f64,
    principal_point_px: DVec2,
) -> Option<Estimate> {
    let sight: Vec<DVec3> = pixels
        .iter()
        .map(|p| ((*p - principal_point_px) / focal_px).extend(1.0))
        .collect();
    let projectors: Vec<DMat3> = sight
        .iter()
        .map(|v| DMat3::from_cols(*v * v.x, *v * v.y, *v * v.z) / v.length_squared())
        .collect();
    let n = site.len() as f64;
    let mean_projector = projectors.iter().fold(DMat3::ZERO, |a, b| a + *b) * (1.0 / n);
    let t_factor = (DMat3::IDENTITY - mean_projector).inverse() * (1.0 / n);
    if !t_factor.is_finite() {
        return None;
    }
    let translation = |r: &DMat3| -> DVec3 {
        let sum = site
            .iter()
            .zip(&projectors)
            .map(|(p, v)| (*v - DMat3::IDENTITY) * (*r * *p))
            .fold(DVec3::ZERO, |a, b| a + b);
        t_factor * sum
    };
    let mut best: Option<(f64, Estimate)> = None;
    for start in starting_rotations() {
        let mut r = start;
        let mut t = translation(&r);
        let mut previous = f64::INFINITY;
        for _ in 0..ITERATIONS {
            let q: Vec<DVec3> = site
                .iter()
                .zip(&projectors)
                .map(|(p, v)| *v * (r * *p + t))
                .collect();
            r = absolute_orientation(site, &q);
            t = translation(&r);
            let error: f64 = site
                .iter()
                .zip(&projectors)
                .map(|(p, v)| ((DMat3::IDENTITY - *v) * (r * *p + t)).length_squared())
                .sum();
            if (previous - error).abs() <= 1e-15 * error.max(1e-300) {
                break;
            }
            previous = error;
        }
        let estimate = Estimate {
            camera_from_site: r,
            // t = −R C.
            position: -(r.transpose() * t),
            focal_px,
            principal_point_px,
            k1: 0.0,
        };
        if site.iter().any(|p| estimate.depth(*p) <= 0.0) {
            continue;
        }
        let reprojection: f64 = site
            .iter()
            .zip(pixels)
            .map(|(p, px)| {
                estimate
                    .project(*p)
                    .map_or(f64::INFINITY, |q| (q - *px).length_squared())
            })
            .sum();
        if best.as_ref().is_none_or(|(e, _)| reprojection < *e) {
            best = Some((reprojection, estimate));
        }
    }
    best.map(|(_, e)| e)
}

/// Starting orientations: 26 viewing directions (the faces, edges and corners of a cube)
/// with 4 rolls each; a coarse cover of the rotation group, every rotation within about 45°
/// of one of them.
fn starting_rotations() -> Vec<DMat3> {
    let mut out = Vec::new();
    for yaw in (0..8).map(|i| i as f64 * 45.0) {
        for pitch in [-45.0, 0.0, 45.0] {
            for roll in [0.0, 90.0, 180.0, 270.0] {
                out.push(
                    YawPitchRoll {
                        yaw_deg: yaw,
                        pitch_deg: pitch,
                        roll_deg: roll,
                    }
                    .camera_from_site(),
                );
            }
        }
    }
    for pitch in [-90.0, 90.0] {
        for yaw in [0.0, 90.0, 180.0, 270.0] {
            out.push(
                YawPitchRoll {
                    yaw_deg: yaw,
                    pitch_deg: pitch,
                    roll_deg: 0.0,
                }
                .camera_from_site(),
            );
        }
    }
    out
}

/// The rotation R minimising Σ |R (p_i − p̄) − (q_i − q̄)|² (Horn 1987): the unit quaternion
/// is the eigenvector of the largest eigenvalue of the 4×4 matrix N built from the
/// cross-covariance S = Σ (p_i − p̄)(q_i − q̄)ᵀ.
fn absolute_orientation(p: &[DVec3], q: &[DVec3]) -> DMat3 {
    let n = p.len() as f64;
    let pc = p.iter().copied().sum::<DVec3>() / n;
    let qc = q.iter().copied().sum::<DVec3>() / n;
    let mut s = [[0.0f64; 3]; 3];
    for (a, b) in p.iter().zip(q) {
        let (a, b) = ((*a - pc).to_array(), (*b - qc).to_array());
        for i in 0..3 {
            for j in 0..3 {
                s[i][j] += a[i] * b[j];
            }
        }
    }
    let [[sxx, sxy, sxz], [syx, syy, syz], [szx, szy, szz]] = s;
    let n4 = Square {
        n: 4,
        a: vec![
            sxx + syy + szz,
            syz - szy,
            szx - sxz,
            sxy - syx,
            syz - szy,
            sxx - syy - szz,
            sxy + syx,
            szx + sxz,
            szx - sxz,
            sxy + syx,
            -sxx + syy - szz,
            syz + szy,
            sxy - syx,
            szx + sxz,
            syz + szy,
            -sxx - syy + szz,
        ],
    };
    let (_, vectors) = symmetric_eigen(&n4);
    let v = &vectors[3];
    let quat = DQuat::from_xyzw(v[1], v[2], v[3], v[0]).normalize();
    DMat3::from_quat(quat)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absolute_orientation_recovers_a_rotation() {
        let r = YawPitchRoll {
            yaw_deg: 75.0,
            pitch_deg: 20.0,
            roll_deg: -130.0,
        }
        .camera_from_site();
        // Coplanar points: the rank-deficient case.
        let p: Vec<DVec3> = (0..6)
            .map(|i| DVec3::new((i as f64).cos() * 3.0, (i as f64 * 1.7).sin() * 2.0, 0.0))
            .collect();
        let q: Vec<DVec3> = p
            .iter()
            .map(|x| r * *x + DVec3::new(1.0, 2.0, 3.0))
            .collect();
        let got = absolute_orientation(&p, &q);
        assert!(got.abs_diff_eq(r, 1e-12), "{got} vs {r}");
    }
}
