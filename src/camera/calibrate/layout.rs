//! Whether the control points' layout can determine a camera: points all on one line fix
//! nothing about the rotation about that line; points all on one plane cannot give the
//! DLT its depth (its 12 unknowns need points off the plane: Hartley & Zisserman §7.1,
//! "degenerate configurations"), though a known focal length and the pose solver can.
//!
//! The test is the spread of the points about their centroid: the eigenvalues λ₁ ≥ λ₂ ≥ λ₃
//! of their covariance. A relative thickness √(λ₃/λ₁) below [`COPLANAR_RATIO`] is a plane,
//! √(λ₂/λ₁) below [`COLLINEAR_RATIO`] a line.

use super::linalg::{Square, symmetric_eigen};
use glam::DVec3;

/// Below this thickness-to-extent ratio the points count as one plane. A survey's point
/// height error of a few centimetres over a site of tens of metres is 10⁻³; the DLT needs
/// depth well above its noise.
pub const COPLANAR_RATIO: f64 = 1e-2;
/// Below this width-to-length ratio they count as one line.
pub const COLLINEAR_RATIO: f64 = 1e-3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Layout {
    /// A line (or all points in one place): nothing can be solved.
    Collinear { width_ratio: f64 },
    /// A plane: the pose, given the focal length, but no DLT.
    Coplanar { thickness_ratio: f64 },
    /// Points with depth: the DLT can run.
    Spread { thickness_ratio: f64 },
}

/// How the points `site` lie.
pub fn layout(site: &[DVec3]) -> Layout {
    let n = site.len().max(1) as f64;
    let centroid = site.iter().copied().sum::<DVec3>() / n;
    let mut cov = Square::zeros(3);
    for p in site {
        let d = (*p - centroid).to_array();
        for i in 0..3 {
            for j in 0..3 {
                *cov.at_mut(i, j) += d[i] * d[j] / n;
            }
        }
    }
    let (values, _) = symmetric_eigen(&cov);
    let largest = values[2].max(0.0);
    if largest <= 0.0 {
        return Layout::Collinear { width_ratio: 0.0 };
    }
    let width_ratio = (values[1].max(0.0) / largest).sqrt();
    let thickness_ratio = (values[0].max(0.0) / largest).sqrt();
    if width_ratio < COLLINEAR_RATIO {
        Layout::Collinear { width_ratio }
    } else if thickness_ratio < COPLANAR_RATIO {
        Layout::Coplanar { thickness_ratio }
    } else {
        Layout::Spread { thickness_ratio }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_planes_and_volumes_are_told_apart() {
        let line: Vec<DVec3> = (0..6)
            .map(|i| DVec3::new(1.0, 2.0, 3.0) * i as f64 + DVec3::new(500.0, 7.0, 1.0))
            .collect();
        assert!(matches!(layout(&line), Layout::Collinear { .. }));
        let tilted_plane: Vec<DVec3> = (0..9)
            .map(|i| {
                let (a, b) = ((i % 3) as f64 * 10.0, (i / 3) as f64 * 7.0);
                DVec3::new(a, b, 0.3 * a - 0.2 * b)
            })
            .collect();
        assert!(matches!(layout(&tilted_plane), Layout::Coplanar { .. }));
        let mut volume = tilted_plane.clone();
        volume[4].z += 5.0;
        assert!(matches!(layout(&volume), Layout::Spread { .. }));
    }
}
