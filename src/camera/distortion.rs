//! One-coefficient radial lens distortion, in normalised image coordinates.
//!
//! Convention: a camera-frame point (x, y, z) has undistorted normalised coordinates
//! x_u = (x/z, y/z); the lens moves it to x_d = x_u (1 + k1 r²) with r² = |x_u|², and the
//! pixel is f·x_d + c (f the focal length in pixels, c the principal point). k1 < 0 is barrel
//! distortion (points pulled toward the centre), k1 > 0 pincushion. This is the first term
//! of the Brown–Conrady model, as OpenCV's `k1` and Bundler's `k1` (on x_u, not on pixels).
//!
//! Undoing it means solving r_u (1 + k1 r_u²) = r_d for the radius, which has one root on
//! the monotone part of the curve: Newton's method from r_u = r_d converges in a few steps.
//! For k1 < 0 the curve turns over at r_u = 1/√(−3 k1), where r_d reaches
//! (2/3)/√(−3 k1); no image point may lie beyond that radius ([`RadialK1::max_radius`]).

use glam::DVec2;

/// The k1 term of radial distortion (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadialK1 {
    pub k1: f64,
}

impl RadialK1 {
    pub const NONE: RadialK1 = RadialK1 { k1: 0.0 };

    /// Distorted normalised coordinates of undistorted ones: x_d = x_u (1 + k1 |x_u|²).
    pub fn distort(&self, undistorted: DVec2) -> DVec2 {
        undistorted * (1.0 + self.k1 * undistorted.length_squared())
    }

    /// The largest distorted radius the model can undo (∞ for k1 ≥ 0).
    pub fn max_radius(&self) -> f64 {
        if self.k1 < 0.0 {
            (2.0 / 3.0) / (-3.0 * self.k1).sqrt()
        } else {
            f64::INFINITY
        }
    }

    /// Undistorted normalised coordinates of distorted ones, or `None` beyond
    /// [`RadialK1::max_radius`] (where no undistorted point maps).
    pub fn undistort(&self, distorted: DVec2) -> Option<DVec2> {
        if self.k1 == 0.0 {
            return Some(distorted);
        }
        let r_d = distorted.length();
        if r_d == 0.0 {
            return Some(distorted);
        }
        if r_d > self.max_radius() {
            return None;
        }
        // Newton on g(r) = r (1 + k1 r²) − r_d, g′ = 1 + 3 k1 r². From r = r_d the iterates
        // approach the root monotonically on the increasing branch; 30 steps are a bound,
        // not the usual count (3–6 to machine precision for |k1 r²| < 0.3).
        let mut r = r_d;
        for _ in 0..30 {
            let slope = 1.0 + 3.0 * self.k1 * r * r;
            if slope <= 0.0 {
                break;
            }
            let step = (r * (1.0 + self.k1 * r * r) - r_d) / slope;
            r -= step;
            if step.abs() <= 1e-16 * r_d.max(1.0) {
                break;
            }
        }
        Some(distorted * (r / r_d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undistort_inverts_distort() {
        for k1 in [-0.25, -0.08, 0.0, 0.05, 0.3] {
            let lens = RadialK1 { k1 };
            for p in [
                DVec2::new(0.0, 0.0),
                DVec2::new(0.3, -0.2),
                DVec2::new(-0.6, 0.45),
                DVec2::new(0.01, 0.7),
            ] {
                let d = lens.distort(p);
                let back = lens.undistort(d).unwrap();
                assert!((back - p).length() < 1e-14, "k1 {k1} {p}: {back}");
            }
        }
    }

    #[test]
    fn barrel_distortion_pulls_points_inward() {
        let lens = RadialK1 { k1: -0.1 };
        let p = DVec2::new(0.5, 0.5);
        assert!(lens.distort(p).length() < p.length());
        // r² = 0.5: the factor is exactly 1 − 0.05.
        assert!((lens.distort(p) - p * 0.95).length() < 1e-15);
    }

    #[test]
    fn beyond_the_fold_there_is_no_inverse() {
        let lens = RadialK1 { k1: -0.5 };
        let fold = lens.max_radius();
        assert!(lens.undistort(DVec2::new(fold * 1.01, 0.0)).is_none());
        assert!(lens.undistort(DVec2::new(fold * 0.99, 0.0)).is_some());
    }
}
