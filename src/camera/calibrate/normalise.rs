//! Hartley normalisation (Hartley & Zisserman, *Multiple View Geometry*, 2nd ed., §4.4.4
//! and §7.1): translate the points to their centroid and scale them so the mean distance is
//! √2 in the image and √3 in space. The DLT's equations then have entries of similar size,
//! which keeps the least-squares solution stable.

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};

/// x̃ = T x for image points (homogeneous 3×3 similarity).
pub fn image_normaliser(points: &[DVec2]) -> DMat3 {
    let n = points.len() as f64;
    let centroid = points.iter().copied().sum::<DVec2>() / n;
    let mean_distance = points.iter().map(|p| (*p - centroid).length()).sum::<f64>() / n;
    let s = if mean_distance > 0.0 {
        std::f64::consts::SQRT_2 / mean_distance
    } else {
        1.0
    };
    DMat3::from_cols(
        DVec3::new(s, 0.0, 0.0),
        DVec3::new(0.0, s, 0.0),
        DVec3::new(-s * centroid.x, -s * centroid.y, 1.0),
    )
}

/// X̃ = U X for space points (homogeneous 4×4 similarity).
pub fn space_normaliser(points: &[DVec3]) -> DMat4 {
    let n = points.len() as f64;
    let centroid = points.iter().copied().sum::<DVec3>() / n;
    let mean_distance = points.iter().map(|p| (*p - centroid).length()).sum::<f64>() / n;
    let s = if mean_distance > 0.0 {
        3f64.sqrt() / mean_distance
    } else {
        1.0
    };
    DMat4::from_cols(
        DVec4::new(s, 0.0, 0.0, 0.0),
        DVec4::new(0.0, s, 0.0, 0.0),
        DVec4::new(0.0, 0.0, s, 0.0),
        (-s * centroid).extend(1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalised_points_are_centred_at_the_stated_spread() {
        let pts = [
            DVec2::new(100.0, 20.0),
            DVec2::new(900.0, 50.0),
            DVec2::new(400.0, 700.0),
        ];
        let t = image_normaliser(&pts);
        let mapped: Vec<DVec2> = pts.iter().map(|p| (t * p.extend(1.0)).truncate()).collect();
        let c = mapped.iter().copied().sum::<DVec2>() / 3.0;
        assert!(c.length() < 1e-12);
        let d = mapped.iter().map(|p| p.length()).sum::<f64>() / 3.0;
        assert!((d - std::f64::consts::SQRT_2).abs() < 1e-12);
    }
}
