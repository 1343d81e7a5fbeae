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
            if a.rgb.iter().flatten().all(|&v| v <= 0.0) {
                // An all-black reference gives NVIDIA's exposure rule nothing to start from
                // (the reference tool exits); compare at exposure 0 alone instead.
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
