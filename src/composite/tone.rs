//! Exposure and tone mapping.
//!
//! Exposure follows the photographic saturation-based convention at ISO 100: a luminance of
//! L_sat = 1.2·2^EV₁₀₀ cd m⁻² maps to 1.0 (a sunny scene is EV 14–15). The filmic curve is
//! Narkowicz's (2015) fit of the ACES RRT+ODT, applied per channel; it rolls off highlights
//! such as the sky near the sun instead of clipping them.

use super::{DisplayImage, DisplayImage16, HdrImage};
use crate::srgb;
use rayon::prelude::*;

/// How linear radiance becomes display values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ToneMap {
    /// Exposure, then clip at 1 (what a camera sensor does).
    Clip,
    /// Exposure, then the ACES filmic curve (Narkowicz 2015 fit): highlights roll off.
    Filmic,
}

/// The multiplier that maps radiance (cd m⁻² luminance scale) to exposed, display-linear values.
pub fn exposure_scale(exposure_ev100: f64) -> f32 {
    (1.0 / (1.2 * 2f64.powf(exposure_ev100))) as f32
}

/// The ACES fit; maps [0, ∞) to [0, 1), with f(0) = 0.
#[inline]
pub fn aces_filmic(x: f32) -> f32 {
    let x = x.max(0.0);
    ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
}

/// The inverse of [`aces_filmic`] on [0, 1): the positive root of
/// (2.43y − 2.51)x² + (0.59y − 0.03)x + 0.14y = 0. `None` at or beyond the curve's top
/// (y ≥ 1, which the clamp reaches at a finite x) or for y < 0.
pub fn aces_filmic_inverse(y: f32) -> Option<f32> {
    if !(0.0..1.0).contains(&y) {
        return None;
    }
    let y = f64::from(y);
    let (a, b, c) = (2.43 * y - 2.51, 0.59 * y - 0.03, 0.14 * y);
    // a < 0 and c ≥ 0: the roots have opposite signs (or one is 0), and this is the other.
    let x = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    Some(x as f32)
}

/// Exposes, tone maps and sRGB-encodes an HDR image to 8 bits.
pub fn to_display(image: &HdrImage, exposure_ev100: f64, tone_map: ToneMap) -> DisplayImage {
    DisplayImage {
        width: image.width,
        height: image.height,
        rgb8: display_codes(&image.pixels, exposure_ev100, tone_map),
    }
}

/// As [`to_display`], to 16 bits per channel.
pub fn to_display_16bit(
    image: &HdrImage,
    exposure_ev100: f64,
    tone_map: ToneMap,
) -> DisplayImage16 {
    DisplayImage16 {
        width: image.width,
        height: image.height,
        rgb16: display_codes_16bit(&image.pixels, exposure_ev100, tone_map),
    }
}

/// The 8-bit codes of [`to_display`] for any run of pixels (a band of rows as a tiled
/// renderer hands it to the PNG writer): RGB, three codes per pixel. Each code depends on its
/// own pixel only, so a band gives exactly the codes the whole image gives there.
pub fn display_codes(pixels: &[[f32; 3]], exposure_ev100: f64, tone_map: ToneMap) -> Vec<u8> {
    let scale = exposure_scale(exposure_ev100);
    pixels
        .par_iter()
        .flat_map_iter(|p| p.map(|v| srgb::encode_u8(display_linear(v, scale, tone_map))))
        .collect()
}

/// As [`display_codes`], to 16 bits per channel.
pub fn display_codes_16bit(
    pixels: &[[f32; 3]],
    exposure_ev100: f64,
    tone_map: ToneMap,
) -> Vec<u16> {
    let scale = exposure_scale(exposure_ev100);
    pixels
        .par_iter()
        .flat_map_iter(|p| p.map(|v| encode_u16(display_linear(v, scale, tone_map))))
        .collect()
}

/// Nearest 16-bit code for a display-linear value.
#[inline]
fn encode_u16(linear: f32) -> u16 {
    (srgb::encode(linear) * 65535.0 + 0.5) as u16
}

/// One channel: exposure, then the tone curve; display-linear, in [0, 1] after `srgb::encode`
/// clamps it.
#[inline]
pub fn display_linear(radiance: f32, scale: f32, tone_map: ToneMap) -> f32 {
    let exposed = radiance * scale;
    match tone_map {
        ToneMap::Clip => exposed,
        ToneMap::Filmic => aces_filmic(exposed),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation_luminance_maps_to_one() {
        let ev = 15.0;
        let l_sat = 1.2 * 2f64.powf(ev);
        assert!(((l_sat as f32) * exposure_scale(ev) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn filmic_curve_is_monotone_and_bounded() {
        let mut previous = -1.0;
        for i in 0..10_000 {
            let y = aces_filmic(i as f32 * 0.01);
            assert!(y >= previous && (0.0..=1.0).contains(&y));
            previous = y;
        }
        assert_eq!(aces_filmic(0.0), 0.0);
    }

    #[test]
    fn the_filmic_inverse_undoes_the_curve() {
        for i in 0..=1000 {
            let x = i as f32 * 0.004;
            let y = aces_filmic(x);
            if y < 1.0 {
                let back = aces_filmic_inverse(y).unwrap();
                assert!((back - x).abs() <= 1e-4 * x.max(1.0), "x {x}: {back}");
            }
        }
        assert_eq!(aces_filmic_inverse(0.0), Some(0.0));
        assert_eq!(aces_filmic_inverse(1.0), None);
        assert_eq!(aces_filmic_inverse(-0.1), None);
    }

    /// An HDR image of `width`×`height` random radiances over the whole range a render gives
    /// (black to beyond the sun's exposure), with the special values sprinkled in.
    fn random_image(width: u32, height: u32, seed: u64) -> HdrImage {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
        let special = [
            0.0,
            -0.0,
            -1.0,
            f32::INFINITY,
            f32::NAN,
            1e30,
            f32::MIN_POSITIVE,
        ];
        let pixels = (0..width * height)
            .map(|_| {
                std::array::from_fn(|_| {
                    if rng.random::<f32>() < 0.02 {
                        special[rng.random_range(0..special.len())]
                    } else {
                        // Log-uniform over 12 decades of cd m⁻², around EV 14's saturation.
                        10f32.powf(rng.random::<f32>() * 12.0 - 4.0)
                    }
                })
            })
            .collect();
        HdrImage {
            width,
            height,
            pixels,
        }
    }

    #[test]
    fn bands_of_rows_give_the_whole_images_codes() {
        let (width, height) = (37, 29);
        for (seed, tone_map) in [(1, ToneMap::Clip), (2, ToneMap::Filmic)] {
            let image = random_image(width, height, seed);
            let ev = 14.0;
            let whole8 = to_display(&image, ev, tone_map).rgb8;
            let whole16 = to_display_16bit(&image, ev, tone_map).rgb16;
            // The codes worked out pixel by pixel, as the whole-image functions did before
            // they went through the slice functions.
            let scale = exposure_scale(ev);
            let expected8: Vec<u8> = image
                .pixels
                .iter()
                .flat_map(|p| p.map(|v| srgb::encode_u8(display_linear(v, scale, tone_map))))
                .collect();
            let expected16: Vec<u16> = image
                .pixels
                .iter()
                .flat_map(|p| {
                    p.map(|v| {
                        (srgb::encode(display_linear(v, scale, tone_map)) * 65535.0 + 0.5) as u16
                    })
                })
                .collect();
            assert_eq!(whole8, expected8);
            assert_eq!(whole16, expected16);
            // Bands of 1, 4 and 16 rows (the last one short), and one pixel at a time.
            for band in [1, 4, 16, height as usize] {
                let rows = band * width as usize;
                let banded8: Vec<u8> = image
                    .pixels
                    .chunks(rows)
                    .flat_map(|b| display_codes(b, ev, tone_map))
                    .collect();
                let banded16: Vec<u16> = image
                    .pixels
                    .chunks(rows)
                    .flat_map(|b| display_codes_16bit(b, ev, tone_map))
                    .collect();
                assert_eq!(banded8, whole8, "{tone_map:?}, bands of {band}");
                assert_eq!(banded16, whole16, "{tone_map:?}, bands of {band}");
            }
            let single: Vec<u16> = image
                .pixels
                .iter()
                .flat_map(|p| display_codes_16bit(std::slice::from_ref(p), ev, tone_map))
                .collect();
            assert_eq!(single, whole16);
            // The image exercises the whole code range, not a corner of it.
            assert!(whole8.contains(&0) && whole8.contains(&255));
            assert!(whole8.iter().filter(|&&c| c > 0 && c < 255).count() > whole8.len() / 4);
        }
        assert!(display_codes(&[], 14.0, ToneMap::Clip).is_empty());
    }

    #[test]
    fn huge_highlights_do_not_wrap_around() {
        let img = HdrImage {
            width: 1,
            height: 1,
            pixels: vec![[3e8, 0.0, f32::INFINITY]],
        };
        let d = to_display(&img, 14.0, ToneMap::Clip);
        assert_eq!(d.rgb8, vec![255, 0, 255]);
    }
}
