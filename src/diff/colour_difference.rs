//! CIEDE2000 colour difference per pixel of two display images, through `palette` (its
//! ΔE2000 is verified against the Sharma–Wu–Dalal pairs; hand-written versions of this
//! formula are notoriously wrong, see ecosystem.md §8). Colours go sRGB → linear → CIELAB
//! with the D65 white of sRGB.

use crate::load::picture::Picture;
use palette::color_difference::Ciede2000;
use palette::{FromColor, Lab, Srgb};
use rayon::prelude::*;

/// Pooled ΔE2000 over the pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct De2000Summary {
    pub mean: f64,
    /// Nearest-rank 95th percentile: the smallest value that at least 95 % of the pixels do
    /// not exceed.
    pub p95: f64,
    pub max: f64,
}

/// ΔE2000 of each pixel of `b` against `a` (sRGB-encoded values in [0, 1]), and its summary.
pub fn de2000_map(a: &Picture, b: &Picture) -> (Vec<f32>, De2000Summary) {
    // Each pixel is independent, so the parallel map gives the same values on any number of
    // threads; the sums below run serially in row-major order.
    let map: Vec<f32> = a
        .rgb
        .par_iter()
        .zip(&b.rgb)
        .map(|(pa, pb)| de2000(*pa, *pb))
        .collect();
    let mean = map.iter().map(|&v| f64::from(v)).sum::<f64>() / map.len().max(1) as f64;
    let mut sorted = map.clone();
    sorted.sort_by(f32::total_cmp);
    let rank = ((0.95 * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len().max(1));
    let summary = De2000Summary {
        mean,
        p95: sorted.get(rank - 1).map_or(0.0, |&v| f64::from(v)),
        max: sorted.last().map_or(0.0, |&v| f64::from(v)),
    };
    (map, summary)
}

/// ΔE2000 between two sRGB-encoded colours.
pub fn de2000(a: [f32; 3], b: [f32; 3]) -> f32 {
    let lab =
        |c: [f32; 3]| -> Lab { Lab::from_color(Srgb::new(c[0], c[1], c[2]).into_linear::<f32>()) };
    lab(a).difference(lab(b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::picture::Encoding;

    #[test]
    fn black_against_white_is_100() {
        // L* 0 against 100, no chroma: ΔL' = 100 and S_L = 1 at L̄ = 50, so ΔE00 = 100.
        assert!((de2000([0.0; 3], [1.0; 3]) - 100.0).abs() < 0.01);
    }

    #[test]
    fn grey_steps_follow_the_lightness_weighting() {
        // Two greys differ only in L*; ΔE00 = ΔL* / S_L with
        // S_L = 1 + 0.015 (L̄ − 50)² / √(20 + (L̄ − 50)²).
        let lightness = |v: f32| Lab::from_color(Srgb::new(v, v, v).into_linear::<f32>()).l;
        let (l1, l2) = (lightness(0.2), lightness(0.3));
        let mean = 0.5 * (l1 + l2) - 50.0;
        let s_l = 1.0 + 0.015 * mean * mean / (20.0 + mean * mean).sqrt();
        let expected = (l2 - l1) / s_l;
        assert!((de2000([0.2; 3], [0.3; 3]) - expected).abs() < 1e-3);
    }

    #[test]
    fn the_95th_percentile_is_the_nearest_rank() {
        // 20 pixels, one different: rank ceil(0.95 · 20) = 19 is still an unchanged pixel.
        let a = Picture {
            width: 20,
            height: 1,
            encoding: Encoding::DisplaySrgb,
            bits_per_channel: 8,
            rgb: vec![[0.5; 3]; 20],
        };
        let mut b = a.clone();
        b.rgb[7] = [0.0; 3];
        let (map, s) = de2000_map(&a, &b);
        assert_eq!(s.p95, 0.0);
        // Grey 0.5 (L* 53.4) against black: ΔL* 53.4 / S_L 1.34 ≈ 39.8.
        assert!((s.max - 39.8).abs() < 0.1, "{}", s.max);
        assert!((s.mean - s.max / 20.0).abs() < 1e-6);
        assert_eq!(map[7] as f64, s.max);
        b.rgb[8] = [0.0; 3];
        assert!(
            de2000_map(&a, &b).1.p95 > 39.0,
            "2 of 20 reach the 95th percentile"
        );
    }
}
