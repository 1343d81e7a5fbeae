//! The exact metrics: root-mean-square difference, PSNR, the largest difference and where it
//! is, and the share of pixels that differ by more than a tolerance. All in the pictures' own
//! units (encoded [0, 1] for PNG, linear light for EXR) and summed in f64 in row-major order,
//! so the numbers do not depend on threads.

use crate::load::picture::{Encoding, Picture};

/// The pixel with the largest difference in any channel (the first such pixel in row-major
/// order when several tie).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorstPixel {
    pub x: u32,
    pub y: u32,
    /// Its largest channel difference |B − A|.
    pub max_abs: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ExactMetrics {
    /// √(mean over pixels and the three channels of (B − A)²).
    pub rmse: f64,
    /// The peak PSNR is measured against: 1 for display images, the largest channel value
    /// of A for linear light.
    pub peak: f64,
    /// 20 log10(peak / rmse) in dB; `None` when the images are identical (infinite PSNR) or
    /// when a linear-light reference has no positive value (no peak: PSNR is undefined).
    pub psnr_db: Option<f64>,
    /// Largest |B − A| over pixels and channels.
    pub max_abs: f64,
    pub worst_pixel: WorstPixel,
    /// The tolerance `percent_over_tolerance` was counted with.
    pub pixel_tolerance: f64,
    /// Percentage of pixels in which some channel differs by more than `pixel_tolerance`
    /// (for display images with a margin of 10⁻⁶, far below one 16-bit step, so that a
    /// tolerance of exactly n codes is not decided by the f32 rounding of code/255).
    pub percent_over_tolerance: f64,
    /// Largest channel difference of each pixel, for heat maps.
    pub per_pixel_max_abs: Vec<f32>,
}

/// The exact metrics of `b` against `a` (same size, same encoding: checked by the caller).
pub fn exact_metrics(a: &Picture, b: &Picture, pixel_tolerance: f64) -> ExactMetrics {
    let mut squares = 0.0f64;
    let mut worst = WorstPixel {
        x: 0,
        y: 0,
        max_abs: 0.0,
    };
    let mut over = 0usize;
    let margin = match a.encoding {
        Encoding::DisplaySrgb => 1e-6,
        Encoding::LinearLight => 0.0,
    };
    let mut per_pixel_max_abs = Vec::with_capacity(a.rgb.len());
    for (i, (pa, pb)) in a.rgb.iter().zip(&b.rgb).enumerate() {
        let mut pixel_max = 0.0f64;
        for c in 0..3 {
            let d = f64::from(pb[c]) - f64::from(pa[c]);
            squares += d * d;
            pixel_max = pixel_max.max(d.abs());
        }
        if pixel_max > worst.max_abs {
            worst = WorstPixel {
                x: (i % a.width as usize) as u32,
                y: (i / a.width as usize) as u32,
                max_abs: pixel_max,
            };
        }
        if pixel_max > pixel_tolerance + margin {
            over += 1;
        }
        per_pixel_max_abs.push(pixel_max as f32);
    }
    let count = a.rgb.len().max(1) as f64;
    let rmse = (squares / (3.0 * count)).sqrt();
    let peak = match a.encoding {
        Encoding::DisplaySrgb => 1.0,
        Encoding::LinearLight => a
            .rgb
            .iter()
            .flatten()
            .fold(0.0f64, |m, &v| m.max(f64::from(v))),
    };
    let psnr_db = (rmse > 0.0 && peak > 0.0).then(|| 20.0 * (peak / rmse).log10());
    ExactMetrics {
        rmse,
        peak,
        psnr_db,
        max_abs: worst.max_abs,
        worst_pixel: worst,
        pixel_tolerance,
        percent_over_tolerance: 100.0 * over as f64 / count,
        per_pixel_max_abs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn picture(rgb: Vec<[f32; 3]>, width: u32, encoding: Encoding) -> Picture {
        Picture {
            width,
            height: rgb.len() as u32 / width,
            encoding,
            bits_per_channel: 8,
            rgb,
        }
    }

    /// A 2 × 2 pair worked by hand: differences (0.1, 0, 0), (0, 0, 0), (0, 0.2, 0.2) and
    /// (0.05, 0, 0) → sum of squares 0.01 + 0.08 + 0.0025 = 0.0925 over 12 samples.
    #[test]
    fn a_crafted_pair_gives_the_hand_computed_numbers() {
        let a = picture(
            vec![[0.5; 3], [0.5; 3], [0.5; 3], [0.5; 3]],
            2,
            Encoding::DisplaySrgb,
        );
        let b = picture(
            vec![
                [0.6, 0.5, 0.5],
                [0.5, 0.5, 0.5],
                [0.5, 0.7, 0.3],
                [0.45, 0.5, 0.5],
            ],
            2,
            Encoding::DisplaySrgb,
        );
        let m = exact_metrics(&a, &b, 0.075);
        let rmse = (0.0925f64 / 12.0).sqrt();
        assert!((m.rmse - rmse).abs() < 1e-7, "{} vs {rmse}", m.rmse);
        assert!((m.psnr_db.unwrap() - 20.0 * (1.0 / rmse).log10()).abs() < 1e-5);
        assert!((m.max_abs - 0.2).abs() < 1e-7);
        assert_eq!((m.worst_pixel.x, m.worst_pixel.y), (0, 1));
        // Over 0.075: the pixels with 0.1 and 0.2, not the 0.05 one: 2 of 4.
        assert_eq!(m.percent_over_tolerance, 50.0);
    }

    #[test]
    fn one_changed_pixel_is_found_at_its_place() {
        let width = 7;
        let a = picture(vec![[0.25; 3]; 7 * 5], width, Encoding::DisplaySrgb);
        let mut b = a.clone();
        b.rgb[3 * 7 + 5][1] = 0.25 + 1.0 / 255.0;
        let m = exact_metrics(&a, &b, 0.0);
        assert_eq!((m.worst_pixel.x, m.worst_pixel.y), (5, 3));
        assert!((m.max_abs - 1.0 / 255.0).abs() < 1e-7);
        assert!((m.percent_over_tolerance - 100.0 / 35.0).abs() < 1e-12);
    }

    #[test]
    fn a_tolerance_of_exactly_one_code_does_not_count_one_code() {
        // code/255 in f32 differs from 1/255 by rounding; one code must not be "more than one".
        for code in [0u8, 17, 100, 128, 254] {
            let a = picture(vec![[f32::from(code) / 255.0; 3]], 1, Encoding::DisplaySrgb);
            let b = picture(
                vec![[f32::from(code + 1) / 255.0; 3]],
                1,
                Encoding::DisplaySrgb,
            );
            assert_eq!(
                exact_metrics(&a, &b, 1.0 / 255.0).percent_over_tolerance,
                0.0
            );
            assert_eq!(
                exact_metrics(&a, &b, 0.5 / 255.0).percent_over_tolerance,
                100.0
            );
        }
    }

    #[test]
    fn psnr_of_a_black_linear_reference_is_undefined_not_minus_infinity() {
        let a = picture(vec![[0.0; 3]], 1, Encoding::LinearLight);
        let b = picture(vec![[0.5; 3]], 1, Encoding::LinearLight);
        assert_eq!(exact_metrics(&a, &b, 0.0).psnr_db, None);
    }

    #[test]
    fn linear_light_psnr_is_against_the_reference_peak() {
        let a = picture(vec![[4.0, 1.0, 0.0], [0.0; 3]], 2, Encoding::LinearLight);
        let b = picture(
            vec![[4.0, 1.0, 0.0], [0.0, 0.0, 0.6]],
            2,
            Encoding::LinearLight,
        );
        let m = exact_metrics(&a, &b, 0.0);
        assert_eq!(m.peak, 4.0);
        let rmse = (0.36f64 / 6.0).sqrt();
        assert!((m.psnr_db.unwrap() - 20.0 * (4.0 / rmse).log10()).abs() < 1e-5);
    }
}
