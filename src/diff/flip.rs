//! FLIP (Andersson et al. 2020, NVIDIA's v1.7) through the pure-Rust port `flip-rs`:
//! LDR-FLIP for display images, HDR-FLIP (ACES tone curve, exposures chosen from the
//! reference as NVIDIA's tool does) for linear light. Values lie in [0, 1]; 0 is no visible
//! difference.

use super::DiffError;
use crate::load::picture::{Encoding, Picture};
use flip_rs::{HdrOptions, RgbImage};

/// Whether `flip-rs` will compare images of `width × height` pixels at `pixels_per_degree`:
/// it refuses more than 2^34 weighted channel additions per evaluation, counted as
/// pixels × (16 · spatial taps + 14 · feature taps) (flip-rs 0.1.2, `filters.rs`). Checked
/// from the images' headers, before either is decoded. At the default 67.02 ppd that is
/// about 28.5 million pixels.
pub fn flip_fits(width: u32, height: u32, pixels_per_degree: f32) -> bool {
    let ppd = f64::from(pixels_per_degree);
    if !ppd.is_finite() || ppd <= 0.0 {
        return false;
    }
    let radius = (3.0 * (0.04 / (2.0 * std::f64::consts::PI.powi(2))).sqrt() * ppd).ceil();
    let feature_radius = (3.0 * 0.5 * 0.082 * ppd).ceil();
    if radius.max(feature_radius) > 4096.0 {
        return false;
    }
    let taps = 16.0 * (2.0 * radius + 1.0) + 14.0 * (2.0 * feature_radius + 1.0);
    f64::from(width) * f64::from(height) * taps <= (1u64 << 34) as f64
}

/// FLIP per pixel of `b` against the reference `a`, and its mean.
pub fn flip_map(
    a: &Picture,
    b: &Picture,
    pixels_per_degree: f32,
) -> Result<(Vec<f32>, f64), DiffError> {
    let image = |p: &Picture| {
        RgbImage::new(
            p.width as usize,
            p.height as usize,
            p.rgb.iter().flatten().copied().collect(),
        )
        .map_err(|e| DiffError::Flip(e.to_string()))
    };
    let (reference, test) = (image(a)?, image(b)?);
    let map = match a.encoding {
        Encoding::DisplaySrgb => flip_rs::ldr_flip(&reference, &test, pixels_per_degree),
        Encoding::LinearLight => {
            let mut options = HdrOptions::default();
            options.ppd = pixels_per_degree;
            options.return_exposure_map = false;
            // NVIDIA's exposure rule starts from the reference's largest luminance and stops at
            // its median (floored at f32::EPSILON): a black, or almost black, reference gives a
            // start beyond the stop, and the reference tool exits. Compare at exposure 0 alone.
            let luminance = |p: &[f32; 3]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
            let brightest = a.rgb.iter().map(luminance).fold(0.0f32, f32::max);
            if brightest <= 16.0 * f32::EPSILON {
                options.start_exposure = Some(0.0);
                options.stop_exposure = Some(0.0);
                options.num_exposures = Some(2);
            }
            flip_rs::hdr_flip(&reference, &test, options).map(|r| r.error_map)
        }
    }
    .map_err(|e| DiffError::Flip(e.to_string()))?;
    let mean = f64::from(map.statistics().mean);
    Ok((map.into_pixels(), mean))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_work_limit_matches_flip_rs() {
        // About 28.5 Mpixel at the default viewing condition.
        assert!(flip_fits(5000, 5000, 67.02));
        assert!(!flip_fits(6000, 6000, 67.02));
        assert!(!flip_fits(8192, 8192, 67.02));
        // Where we say no, flip-rs says no too, before allocating its maps (a huge PPD makes
        // the limit bite on a small image).
        let (w, h, ppd) = (800, 800, 4000.0);
        assert!(!flip_fits(w, h, ppd));
        let img = RgbImage::new(w as usize, h as usize, vec![0.5; (w * h * 3) as usize]).unwrap();
        let err = flip_rs::ldr_flip(&img, &img, ppd).unwrap_err();
        assert!(err.to_string().contains("filter-work"), "{err}");
        // And where we say yes on a small image, it runs.
        assert!(flip_fits(16, 16, 67.02));
        let small = RgbImage::new(16, 16, vec![0.5; 16 * 16 * 3]).unwrap();
        assert!(flip_rs::ldr_flip(&small, &small, 67.02).is_ok());
    }

    fn linear(value: f32) -> Picture {
        Picture {
            width: 4,
            height: 4,
            encoding: Encoding::LinearLight,
            bits_per_channel: 32,
            rgb: vec![[value; 3]; 16],
        }
    }

    #[test]
    fn black_and_nearly_black_references_still_compare() {
        for dark in [0.0, 1e-9] {
            let (_, same) = flip_map(&linear(dark), &linear(dark), 67.0).unwrap();
            assert_eq!(same, 0.0);
            let (_, differ) = flip_map(&linear(dark), &linear(0.5), 67.0).unwrap();
            assert!(differ > 0.1, "{dark}: {differ}");
        }
    }
}
