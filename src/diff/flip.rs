//! FLIP (Andersson et al. 2020, NVIDIA's v1.7) through the pure-Rust port `flip-rs`:
//! LDR-FLIP for display images, HDR-FLIP (ACES tone curve, exposures chosen from the
//! reference as NVIDIA's tool does) for linear light. Values lie in [0, 1]; 0 is no visible
//! difference.

use super::DiffError;
use crate::load::picture::{Encoding, Picture};
use flip_rs::{HdrOptions, RgbImage};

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
