//! Pure-water scattering (Morel 1974; Buiteveld et al. 1994), and the RGB coefficients of the
//! two pure-water presets.
//!
//! * Morel (1974), as the power law of the Smith & Baker (1981) tables:
//!   b_sw(λ) = 0.00288 (λ/500 nm)^−4.32 m⁻¹ for pure sea water, pure fresh water b_sw/1.30
//!   (physics.md §4.2; the constant is recalled there and agrees with the 0.0029 band value at
//!   500 nm of Gregg & Casey 2008).
//! * Buiteveld et al. (1994), "The optical properties of pure water", SPIE Ocean Optics XII
//!   2258, 174–183: the Einstein–Smoluchowski density-fluctuation scattering of pure water at
//!   temperature T, times Morel's salinity factor 1 + 0.3 S/37. Implemented from the WET Labs
//!   routine `betasw_Buiteveld1994.m` (M. Twardowski, 2005), with its constants and its
//!   correction of the compressibility factor (1e-10, misprinted 1e-11 in the paper).
//!
//! The presets use Buiteveld at 20 °C, the Ocean Optics Protocols' choice (physics.md §4.2);
//! Morel is kept for comparison. Both presets have the molecular phase function
//! ([`PURE_WATER_LOBE`]), b_b = b/2.

use super::pope_fry::pure_water_absorption_per_m;
use super::rgb_average::band_average_to_rgb;
use crate::optics::phase::Lobe;
use crate::radiometry::Rgb;

/// Salinity of the "pure fresh water" preset [PSU].
pub const FRESH_WATER_SALINITY_PSU: f64 = 0.0;
/// Salinity of the "pure sea water" preset [PSU].
pub const SEA_WATER_SALINITY_PSU: f64 = 35.0;
/// Temperature of the presets [°C] (Buiteveld's reference temperature in physics.md §4.2).
pub const PURE_WATER_TEMPERATURE_C: f64 = 20.0;
/// The phase function of both pure-water presets: molecular scattering (Morel 1974).
pub const PURE_WATER_LOBE: Lobe = Lobe::Molecular;

/// The scattering models on offer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PureWaterScattering {
    /// Morel (1974) power law, with the salinity factor below.
    Morel1974,
    /// Buiteveld et al. (1994) at [`PURE_WATER_TEMPERATURE_C`] (the presets' choice).
    Buiteveld1994,
}

/// Morel's salinity enhancement of molecular scattering, 1 + 0.3 S/37 (30 % at 37 PSU, "about
/// ±5 %" per the WET Labs notes). NaN for a negative or non-finite salinity.
pub fn salinity_factor(salinity_psu: f64) -> f64 {
    if !salinity_psu.is_finite() || salinity_psu < 0.0 {
        return f64::NAN;
    }
    1.0 + 0.3 * salinity_psu / 37.0
}

/// Morel (1974) scattering coefficient [m⁻¹]: 0.00288 (λ/500)^−4.32 for sea water, which we
/// place at the 37 PSU where the salinity factor is 1.30, so fresh water is b_sw/1.30 and
/// other salinities scale by the same factor.
pub fn morel_1974_scattering_per_m(wavelength_nm: f64, salinity_psu: f64) -> f64 {
    0.00288 * (wavelength_nm / 500.0).powf(-4.32) * salinity_factor(salinity_psu) / 1.30
}

/// Buiteveld et al. (1994) total scattering coefficient [m⁻¹] of pure water at `temperature_c`
/// times the salinity factor (the WET Labs routine, term by term).
pub fn buiteveld_1994_scattering_per_m(
    wavelength_nm: f64,
    salinity_psu: f64,
    temperature_c: f64,
) -> f64 {
    use std::f64::consts::PI;
    let (l, t) = (wavelength_nm, temperature_c);
    // Boltzmann constant as in the routine [J K⁻¹].
    let k_b = 1.38054e-23;
    // Depolarisation ratio (Farinato & Roswell 1975).
    let delta = 0.051;
    // Refractive index of pure water (McNeil 1977); the salinity factor carries salt's effect.
    let n = 1.3247 + 3.3e3 / (l * l) - 3.2e7 / l.powi(4) - 2.5e-6 * t * t;
    // Isothermal compressibility [Pa⁻¹] (Lepple & Millero 1971).
    let compressibility = (5.062271 - 0.03179 * t + 0.000407 * t * t) * 1e-10;
    // Pressure derivative of the refractive index [Pa⁻¹].
    let dn_dp =
        ((-0.000156 * l + 1.5989) * 1e-10) * ((1.61857 - 0.005785 * t) * 1e-10) / 1.5014e-10;
    // Einstein–Smoluchowski β(90°) [m⁻¹ sr⁻¹]; the routine uses 273 + T.
    let lambda_m = l * 1e-9;
    let beta90 = 2.0 * PI * PI * k_b * (273.0 + t) / lambda_m.powi(4) / compressibility
        * n
        * n
        * dn_dp
        * dn_dp
        * (6.0 + 6.0 * delta)
        / (6.0 - 7.0 * delta);
    let b = 8.0 * PI / 3.0 * beta90 * (2.0 + delta) / (1.0 + delta);
    b * salinity_factor(salinity_psu)
}

/// Pure-water scattering b_w(λ, S) [m⁻¹] of the presets: Buiteveld et al. (1994) at 20 °C.
pub fn pure_water_scattering_per_m(wavelength_nm: f64, salinity_psu: f64) -> f64 {
    buiteveld_1994_scattering_per_m(wavelength_nm, salinity_psu, PURE_WATER_TEMPERATURE_C)
}

/// Scattering by `model` at 20 °C [m⁻¹].
pub fn scattering_per_m(model: PureWaterScattering, wavelength_nm: f64, salinity_psu: f64) -> f64 {
    match model {
        PureWaterScattering::Morel1974 => morel_1974_scattering_per_m(wavelength_nm, salinity_psu),
        PureWaterScattering::Buiteveld1994 => {
            pure_water_scattering_per_m(wavelength_nm, salinity_psu)
        }
    }
}

/// (absorption, scattering) per RGB channel [m⁻¹] of pure water of `salinity_psu`: Pope & Fry
/// (1997) a_w and Buiteveld (1994) b_w at 20 °C, each band-averaged with
/// [`band_average_to_rgb`] (a weighted mean; see there why that is an approximation for a).
/// The presets: S = [`FRESH_WATER_SALINITY_PSU`] and [`SEA_WATER_SALINITY_PSU`], both with
/// [`PURE_WATER_LOBE`].
///
/// Values (computed): a = (0.2132, 0.05349, 0.009050) m⁻¹ for both; b = (0.001086,
/// 0.001584, 0.003218) m⁻¹ at S = 0 and (0.001394, 0.002034, 0.004131) m⁻¹ at S = 35.
pub fn pure_water_rgb(salinity_psu: f64) -> (Rgb, Rgb) {
    let a = band_average_to_rgb(pure_water_absorption_per_m);
    let b = band_average_to_rgb(|l| pure_water_scattering_per_m(l, salinity_psu));
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::super::bands::SpectralBands;
    use super::*;

    fn close(got: f64, want: f64, rel: f64) -> bool {
        (got / want - 1.0).abs() <= rel
    }

    #[test]
    fn buiteveld_matches_physics_md_4_2_within_2_percent() {
        // physics.md §4.2: b_w (S = 0) and b_sw (S = 35) at 20 °C.
        for (l, fresh, sea) in [
            (650.0, 0.00071, 0.00091),
            (550.0, 0.00142, 0.00182),
            (450.0, 0.00326, 0.00418),
        ] {
            let b0 = pure_water_scattering_per_m(l, 0.0);
            let b35 = pure_water_scattering_per_m(l, 35.0);
            assert!(close(b0, fresh, 0.02), "{l} nm, S = 0: {b0}");
            assert!(close(b35, sea, 0.02), "{l} nm, S = 35: {b35}");
            assert!(close(b35 / b0, 1.0 + 0.3 * 35.0 / 37.0, 1e-12));
        }
    }

    #[test]
    fn morel_is_the_power_law_and_fresh_water_is_1_30_times_less() {
        assert!(close(
            morel_1974_scattering_per_m(500.0, 37.0),
            0.00288,
            1e-12
        ));
        assert!(close(
            morel_1974_scattering_per_m(500.0, 0.0),
            0.00288 / 1.30,
            1e-12
        ));
        let ratio =
            morel_1974_scattering_per_m(400.0, 37.0) / morel_1974_scattering_per_m(600.0, 37.0);
        assert!(close(ratio, 1.5f64.powf(4.32), 1e-12));
        // physics.md §4.2 "b_sw Morel power law" column.
        for (l, want) in [(650.0, 0.00093), (550.0, 0.00191), (450.0, 0.00454)] {
            let got = scattering_per_m(PureWaterScattering::Morel1974, l, 37.0);
            assert!(close(got, want, 0.01), "{l}: {got}");
        }
        // Buiteveld is 2–8 % below Morel's sea water in the visible (physics.md §4.2).
        for l in [450.0, 550.0, 650.0] {
            let r = pure_water_scattering_per_m(l, 35.0) / morel_1974_scattering_per_m(l, 37.0);
            assert!((0.90..1.0).contains(&r), "{l}: {r}");
        }
        assert!(salinity_factor(-1.0).is_nan() && salinity_factor(f64::NAN).is_nan());
    }

    #[test]
    fn preset_rgb_coefficients_are_ordered_and_near_physics_md() {
        let (a, b_fresh) = pure_water_rgb(FRESH_WATER_SALINITY_PSU);
        let (a_sea, b_sea) = pure_water_rgb(SEA_WATER_SALINITY_PSU);
        assert_eq!(a, a_sea);
        let [ar, ag, ab] = a.0;
        assert!(ar > ag && ag > ab, "{a:?}");
        // Weighted means over each channel (centroids ≈ 600, 539, 454 nm): between a_w at the
        // point wavelengths, e.g. red between a_w(600) = 0.222 and a_w(650) = 0.340 less the
        // pull of its weight below 600 nm.
        assert!(close(ar, 0.2132, 0.01), "{a:?}");
        assert!(close(ag, 0.05349, 0.01), "{a:?}");
        assert!(close(ab, 0.009050, 0.01), "{a:?}");
        for b in [b_fresh, b_sea] {
            assert!(b.0[2] > b.0[1] && b.0[1] > b.0[0], "{b:?}");
        }
        assert!(close(b_fresh.0[1], 0.001584, 0.01), "{b_fresh:?}");
        assert!(close(b_sea.0[1], 0.002034, 0.01), "{b_sea:?}");
        for c in 0..3 {
            assert!(close(
                b_sea.0[c] / b_fresh.0[c],
                salinity_factor(35.0),
                1e-12
            ));
        }
    }

    /// Gordon, Brown & Jacobs (1975) R(0⁻) polynomial in X = b_b/(a + b_b), zenith sun, with
    /// the coefficients physics.md §4.4 gives (recalled there).
    fn gordon_1975(a: f64, bb: f64) -> f64 {
        let x = bb / (a + bb);
        0.0001 + 0.3244 * x + 0.1425 * x * x + 0.1308 * x * x * x
    }

    /// The simple estimate R ≈ 0.33 b_b/a (Morel & Prieur 1977), b_b = b/2.
    fn simple(a: f64, b: f64) -> f64 {
        0.33 * 0.5 * b / a
    }

    #[test]
    fn hard_case_23_rgb_presets_keep_the_order_but_not_the_130_10_1_ratios() {
        // With band-averaged RGB coefficients (the RGB presets): B > G > R, but the ratios are
        // ≈ 70 : 5.8 : 1, not 130 : 10 : 1. The red mean a_R = 0.213 is a_w at ≈ 602 nm, not at
        // 650 nm; a broad channel cannot reproduce a monochromatic ratio.
        let (a, b) = pure_water_rgb(SEA_WATER_SALINITY_PSU);
        let r: Vec<f64> = (0..3).map(|c| simple(a.0[c], b.0[c])).collect();
        assert!(r[2] > r[1] && r[1] > r[0], "{r:?}");
        let (blue, green) = (r[2] / r[0], r[1] / r[0]);
        assert!(
            close(blue, 69.8, 0.02) && close(green, 5.82, 0.02),
            "{blue} : {green} : 1"
        );
    }

    #[test]
    fn hard_case_23_spectral_bands_reproduce_the_deep_water_ratios() {
        // Spectral mode: per-band coefficients (band means), reflectance per band. Read at the
        // 1 nm bands starting at 450, 550 and 650 nm.
        let bands = SpectralBands::new(300).unwrap();
        let a = bands.band_means(pure_water_absorption_per_m);
        let b = bands.band_means(|l| pure_water_scattering_per_m(l, SEA_WATER_SALINITY_PSU));
        let at = |l: f64| ((l - 400.0) / bands.width_nm()).round() as usize;
        let [kb, kg, kr] = [at(450.0), at(550.0), at(650.0)];
        // The Gordon (1975) fit, the column physics.md's 130 : 10 : 1 comes from: within ±30 %.
        let g: Vec<f64> = [kr, kg, kb]
            .iter()
            .map(|&k| gordon_1975(a[k], b[k] / 2.0))
            .collect();
        assert!(g[2] > g[1] && g[1] > g[0]);
        let (blue, green) = (g[2] / g[0], g[1] / g[0]);
        assert!(
            close(blue, 130.0, 0.30) && close(green, 10.0, 0.30),
            "{blue} : {green} : 1"
        );
        // The simple estimate 0.33 b_b/a: 169 : 12.0 : 1 (physics.md's own column, with Morel's
        // b, gives 180 : 12.4 : 1); each value within 10 % of that column (0.081, 0.0056,
        // 0.00045), the difference being Buiteveld's smaller b.
        let s: Vec<f64> = [kr, kg, kb].iter().map(|&k| simple(a[k], b[k])).collect();
        assert!(s[2] > s[1] && s[1] > s[0]);
        for (got, want) in s.iter().zip([0.00045, 0.0056, 0.081]) {
            assert!(close(*got, want, 0.10), "{got} vs {want}");
        }
        assert!(
            close(s[2] / s[0], 169.1, 0.02) && close(s[1] / s[0], 12.04, 0.02),
            "{s:?}"
        );
    }

    #[test]
    fn deep_water_reflectance_spectrum_seen_in_rgb() {
        // What a spectral render shows for that reflectance under D65: a saturated blue with
        // almost no green and some red, because the sRGB red sensitivity has a positive lobe in
        // the violet where R(λ) is largest (computed: ≈ 0.0034 : 0.00022 : 0.102).
        let bands = SpectralBands::new(100).unwrap();
        let a = bands.band_means(pure_water_absorption_per_m);
        let b = bands.band_means(|l| pure_water_scattering_per_m(l, SEA_WATER_SALINITY_PSU));
        let r: Vec<f64> = a.iter().zip(&b).map(|(&a, &b)| simple(a, b)).collect();
        let rgb = bands.reflectance_to_rgb(&r);
        let [red, green, blue] = rgb.0;
        assert!(blue > red && red > green && green > 0.0, "{rgb:?}");
        assert!(
            close(blue, 0.102, 0.05) && close(red, 0.0034, 0.10),
            "{rgb:?}"
        );
    }
}
