//! Band integration of a spectral coefficient to one value per RGB channel, for the RGB
//! presets: c̄_k = ∫ f(λ) w_k(λ) dλ / ∫ w_k(λ) dλ over 400–700 nm, with
//! w_k(λ) = max(0, r̄_k(λ)) · S_D65(λ), r̄_k the linear-sRGB channel sensitivity (the sRGB
//! matrix times the CIE 1931 CMFs) and S_D65 the CIE D65 spectrum.
//!
//! This is a weighted *mean* of the coefficient. An RGB renderer then forms e^{−c̄z}, whereas
//! the channel really sees ∫ e^{−c(λ)z} w dλ / ∫ w dλ, which is larger (Jensen) and not of the
//! form e^{−c̄z} once c varies across the channel (a_w goes from 0.09 to 0.34 m⁻¹ between 580
//! and 650 nm, inside the red channel). So the RGB coefficients are an approximation good for
//! thin layers; the spectral mode (`SpectralBands`) removes it.
//!
//! Why the positive part: the red sensitivity has a negative lobe near 440–540 nm, and a
//! signed weight could make the "mean" leave the range of f. Why D65: the mean is of what a
//! daylight-lit scene feeds each channel, and D65 is the sRGB white.

use super::colour::srgb_sensitivity;
use super::daylight::d65_spd;
use super::quadrature::for_each_node;
use super::{SPECTRAL_END_NM, SPECTRAL_START_NM};
use crate::radiometry::Rgb;

/// The channel weights w_k(λ) = max(0, r̄_k(λ)) · S_D65(λ) (relative).
pub fn channel_weights(wavelength_nm: f64) -> [f64; 3] {
    let e = d65_spd(wavelength_nm);
    srgb_sensitivity(wavelength_nm).map(|s| s.max(0.0) * e)
}

/// The weighted mean of `f` per channel over 400–700 nm (see the module notes: a mean, so an
/// approximation for anything that enters exponentially).
pub fn band_average_to_rgb(f: impl Fn(f64) -> f64) -> Rgb {
    let mut num = [0.0; 3];
    let mut den = [0.0; 3];
    for_each_node(SPECTRAL_START_NM, SPECTRAL_END_NM, |l, dl| {
        let v = f(l);
        let w = channel_weights(l);
        for c in 0..3 {
            num[c] += dl * w[c] * v;
            den[c] += dl * w[c];
        }
    });
    Rgb::new(num[0] / den[0], num[1] / den[1], num[2] / den[2])
}

/// The weighted mean wavelength of each channel [nm]: where a point sample would stand in for
/// the band average of a linear function.
pub fn channel_centroids_nm() -> Rgb {
    band_average_to_rgb(|l| l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_averages_to_itself_and_the_map_is_linear() {
        let c = band_average_to_rgb(|_| 2.5);
        for v in c.0 {
            assert!((v - 2.5).abs() < 1e-12);
        }
        let f = |l: f64| (l / 500.0).powi(3);
        let g = |l: f64| (-(l - 550.0).powi(2) / 800.0).exp();
        let sum = band_average_to_rgb(|l| 2.0 * f(l) + g(l));
        let (af, ag) = (band_average_to_rgb(f), band_average_to_rgb(g));
        for k in 0..3 {
            assert!((sum.0[k] - (2.0 * af.0[k] + ag.0[k])).abs() < 1e-12);
        }
    }

    #[test]
    fn the_mean_stays_within_the_range_of_f_and_the_centroids_are_ordered() {
        let f = |l: f64| l.sin() + 2.0;
        for v in band_average_to_rgb(f).0 {
            assert!((1.0..=3.0).contains(&v));
        }
        let c = channel_centroids_nm();
        // Red ≈ 600 nm, green ≈ 539 nm, blue ≈ 454 nm (computed; red includes its small
        // positive lobe in the violet, 5 % of its weight).
        assert!((c.0[0] - 600.0).abs() < 2.0, "{c:?}");
        assert!((c.0[1] - 539.0).abs() < 2.0, "{c:?}");
        assert!((c.0[2] - 454.0).abs() < 2.0, "{c:?}");
    }

    #[test]
    fn weights_are_non_negative_everywhere() {
        for i in 0..=600 {
            let l = 400.0 + 0.5 * i as f64;
            assert!(channel_weights(l).iter().all(|&w| w >= 0.0));
        }
    }
}
