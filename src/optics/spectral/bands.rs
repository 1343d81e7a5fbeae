//! Spectral bands for a spectral render: n ≥ 3 equal-width bands over 400–700 nm, spectra
//! piecewise constant over them, and the conversions a spectral render needs at its two
//! ends: illuminant and albedo spectra in, linear RGB out.

use super::albedo::{albedo_basis, solve3};
use super::cie1931::cie1931_integral;
use super::colour::{LUMINOUS_EFFICACY_LM_PER_W, xyz_to_rgb};
use super::daylight::{d65_spd, daylight_spd};
use super::quadrature;
use super::{SPECTRAL_END_NM, SPECTRAL_START_NM};
use crate::radiometry::Rgb;

/// Fewest bands: one per RGB channel.
pub const MIN_BANDS: usize = 3;
/// Most bands: 0.1 nm wide, finer than any of the tables.
pub const MAX_BANDS: usize = 3000;

/// Why a band set was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BandsError {
    #[error("{0} spectral bands: need between {MIN_BANDS} and {MAX_BANDS}")]
    Count(usize),
    #[error("{0} spectral bands cannot represent the three albedo basis spectra")]
    AlbedoBasis(usize),
    #[error("the water's band coefficients are not valid: {0}")]
    Water(String),
}

/// n equal-width bands over 400–700 nm, with the per-band weights of the conversions
/// precomputed (built once per render, not per pixel).
#[derive(Clone, Debug)]
pub struct SpectralBands {
    n: usize,
    width_nm: f64,
    centres_nm: Vec<f64>,
    /// XYZ of a unit spectral density (1 W … nm⁻¹) over band k: K_m ∫_band [x̄ ȳ z̄] dλ.
    xyz_per_unit: Vec<[f64; 3]>,
    /// D65 band means (relative), the illuminant of the albedo round trip.
    d65: Vec<f64>,
    /// RGB of D65 through these bands: the white the albedo is relative to.
    d65_rgb: Rgb,
    /// Band means of the albedo basis.
    albedo_basis: Vec<[f64; 3]>,
    /// The albedo system: column j is the RGB (relative to D65) of basis function j.
    albedo_system: [[f64; 3]; 3],
}

impl SpectralBands {
    /// `n` equal bands over 400–700 nm (3 ≤ n ≤ 3000).
    pub fn new(n: usize) -> Result<SpectralBands, BandsError> {
        if !(MIN_BANDS..=MAX_BANDS).contains(&n) {
            return Err(BandsError::Count(n));
        }
        let width_nm = (SPECTRAL_END_NM - SPECTRAL_START_NM) / n as f64;
        let mut bands = SpectralBands {
            n,
            width_nm,
            centres_nm: Vec::with_capacity(n),
            xyz_per_unit: Vec::with_capacity(n),
            d65: Vec::new(),
            d65_rgb: Rgb::ZERO,
            albedo_basis: Vec::with_capacity(n),
            albedo_system: [[0.0; 3]; 3],
        };
        for k in 0..n {
            let (lo, hi) = bands.edges_nm(k);
            bands.centres_nm.push(0.5 * (lo + hi));
            // The CMF integrated over the band, not sampled at its centre.
            let cmf = cie1931_integral(lo, hi);
            bands
                .xyz_per_unit
                .push(cmf.map(|c| LUMINOUS_EFFICACY_LM_PER_W * c));
            let basis = quadrature::integrate3(lo, hi, albedo_basis);
            bands.albedo_basis.push(basis.map(|b| b / (hi - lo)));
        }
        bands.d65 = bands.band_means(d65_spd);
        bands.d65_rgb = bands.to_rgb(&bands.d65);
        for j in 0..3 {
            let rho: Vec<f64> = bands.albedo_basis.iter().map(|b| b[j]).collect();
            let col = bands.reflectance_to_rgb(&rho);
            for k in 0..3 {
                bands.albedo_system[k][j] = col.0[k];
            }
        }
        // Checked once here, so reflectance_from_rgb cannot fail (never seen: condition
        // number 1.05–1.6 for the counts tested).
        if solve3(bands.albedo_system, [1.0; 3]).is_none() {
            return Err(BandsError::AlbedoBasis(n));
        }
        Ok(bands)
    }

    /// Number of bands.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: there are at least three bands.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Width of every band [nm].
    pub fn width_nm(&self) -> f64 {
        self.width_nm
    }

    /// Band centres [nm].
    pub fn centres_nm(&self) -> &[f64] {
        &self.centres_nm
    }

    /// Lower and upper edge of band `k` [nm].
    pub fn edges_nm(&self, k: usize) -> (f64, f64) {
        let edge = |i: usize| {
            // The last edge exactly 700 nm, whatever the rounding of the width.
            if i == self.n {
                SPECTRAL_END_NM
            } else {
                SPECTRAL_START_NM + self.width_nm * i as f64
            }
        };
        (edge(k), edge(k + 1))
    }

    /// The mean of `f` over each band: how a spectral coefficient (a_w, b_w) or spectrum enters
    /// the piecewise-constant representation.
    pub fn band_means(&self, f: impl Fn(f64) -> f64) -> Vec<f64> {
        (0..self.len())
            .map(|k| {
                let (lo, hi) = self.edges_nm(k);
                quadrature::integrate(lo, hi, &f) / (hi - lo)
            })
            .collect()
    }

    /// CIE XYZ of a piecewise-constant spectrum, `spectrum[k]` in W m⁻² sr⁻¹ nm⁻¹ (radiance:
    /// Y in cd m⁻²) or W m⁻² nm⁻¹ (irradiance: Y in lux). Light outside 400–700 nm is not
    /// represented (it carries < 0.07 % of the luminance of daylight, 4000–25000 K, but
    /// up to 0.5 % of a channel: the blue and red tails of the CMFs).
    ///
    /// Panics if `spectrum.len() != self.len()` (a programming error, not an input).
    pub fn to_xyz(&self, spectrum: &[f64]) -> [f64; 3] {
        assert_eq!(spectrum.len(), self.len(), "one value per band");
        let mut xyz = [0.0; 3];
        for (s, w) in spectrum.iter().zip(&self.xyz_per_unit) {
            for c in 0..3 {
                xyz[c] += s * w[c];
            }
        }
        xyz
    }

    /// The renderer's linear RGB of a piecewise-constant spectrum (units as [`Self::to_xyz`]:
    /// wrap the result in `Radiance` or `Irradiance` accordingly).
    pub fn to_rgb(&self, spectrum: &[f64]) -> Rgb {
        xyz_to_rgb(self.to_xyz(spectrum))
    }

    /// CIE daylight at `cct_k` (4000–25000 K, clamped) as a band spectrum whose luminance
    /// (Y = K_m ∫ S ȳ dλ over the bands) is `luminance`: in W m⁻² sr⁻¹ nm⁻¹ for a sky radiance
    /// in cd m⁻², in W m⁻² nm⁻¹ for a sun irradiance in lux. Its RGB is then
    /// `sky::colour::daylight_rgb(cct_k) * luminance` to within 0.6 % per channel with ≥ 30
    /// bands (the light outside 400–700 nm), 1.5 % with 10; with 3 bands D65 is off by up to
    /// 4.4 % (the band discretisation).
    pub fn daylight(&self, cct_k: f64, luminance: f64) -> Vec<f64> {
        let mut s = self.band_means(|l| daylight_spd(cct_k, l));
        let y = self.to_xyz(&s)[1];
        let scale = luminance / y;
        s.iter_mut().for_each(|v| *v *= scale);
        s
    }

    /// RGB (relative to D65's) of a band reflectance lit by D65: the colour the renderer
    /// shows for a surface of that reflectance under a white (D65) sun and sky.
    pub fn reflectance_to_rgb(&self, reflectance: &[f64]) -> Rgb {
        let lit: Vec<f64> = reflectance
            .iter()
            .zip(&self.d65)
            .map(|(r, e)| r * e)
            .collect();
        self.to_rgb(&lit).zip(self.d65_rgb, |a, w| a / w)
    }

    /// Band reflectances of an RGB albedo (see `albedo.rs` for the method): the smooth
    /// three-function spectrum whose [`Self::reflectance_to_rgb`] is `albedo` exactly, unless a
    /// band value falls outside [0, 1] and is clamped. With ≥ 30 bands that happens for no
    /// albedo in [0, 1]³; with fewer, the 5 nm edges of the basis are not resolved and
    /// saturated albedos (pure sRGB primaries) get clamped (3 bands: 77 % of the cube is exact,
    /// 10 bands: 99 %); natural bottom albedos round-trip exactly with any band count.
    pub fn reflectance_from_rgb(&self, albedo: Rgb) -> Vec<f64> {
        let weights = self.reflectance_weights();
        weights
            .iter()
            .map(|w| (w[0] * albedo.0[0] + w[1] * albedo.0[1] + w[2] * albedo.0[2]).clamp(0.0, 1.0))
            .collect()
    }

    /// The linear map behind [`Self::reflectance_from_rgb`], before clamping: band k's
    /// reflectance is w_k · albedo. For callers that convert many albedos (one per pixel)
    /// without allocating.
    pub fn reflectance_weights(&self) -> Vec<[f64; 3]> {
        let columns: [[f64; 3]; 3] = std::array::from_fn(|j| {
            let mut unit = [0.0; 3];
            unit[j] = 1.0;
            solve3(self.albedo_system, unit).expect("checked in SpectralBands::new")
        });
        self.albedo_basis
            .iter()
            .map(|b| std::array::from_fn(|j| (0..3).map(|i| b[i] * columns[j][i]).sum()))
            .collect()
    }

    /// The former direct solve, kept for the tests of the linear map.
    #[cfg(test)]
    fn reflectance_from_rgb_direct(&self, albedo: Rgb) -> Vec<f64> {
        let beta = solve3(self.albedo_system, albedo.0).expect("checked in SpectralBands::new");
        self.albedo_basis
            .iter()
            .map(|b| (beta[0] * b[0] + beta[1] * b[1] + beta[2] * b[2]).clamp(0.0, 1.0))
            .collect()
    }
}

#[cfg(test)]
mod linear_map_tests {
    use super::*;

    #[test]
    fn the_linear_map_equals_the_direct_solve() {
        let bands = SpectralBands::new(31).unwrap();
        for albedo in [
            Rgb::new(0.1, 0.075, 0.05),
            Rgb::new(0.5, 0.2, 0.8),
            Rgb::new(0.9, 0.9, 0.1),
        ] {
            let a = bands.reflectance_from_rgb(albedo);
            let b = bands.reflectance_from_rgb_direct(albedo);
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() < 1e-12);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::cie1931::cie1931_xyz;
    use super::super::colour::spectrum_to_rgb;
    use super::*;
    use crate::sky::colour::daylight_rgb;

    const COUNTS: [usize; 6] = [3, 7, 10, 30, 100, 300];

    #[test]
    fn band_counts_outside_the_range_are_refused() {
        assert_eq!(SpectralBands::new(2).unwrap_err(), BandsError::Count(2));
        assert_eq!(SpectralBands::new(0).unwrap_err(), BandsError::Count(0));
        assert!(SpectralBands::new(MAX_BANDS + 1).is_err());
        assert!(SpectralBands::new(MAX_BANDS).is_ok());
    }

    #[test]
    fn bands_tile_400_to_700_nm() {
        for n in COUNTS {
            let b = SpectralBands::new(n).unwrap();
            assert_eq!(b.len(), n);
            assert_eq!(b.edges_nm(0).0, 400.0);
            assert_eq!(b.edges_nm(n - 1).1, 700.0);
            for k in 1..n {
                assert_eq!(b.edges_nm(k).0, b.edges_nm(k - 1).1);
            }
            assert!((b.centres_nm()[0] - (400.0 + 150.0 / n as f64)).abs() < 1e-12);
            assert!((b.width_nm() * n as f64 - 300.0).abs() < 1e-9);
        }
        let three = SpectralBands::new(3).unwrap();
        assert_eq!(three.centres_nm(), &[450.0, 550.0, 650.0]);
    }

    #[test]
    fn a_flat_spectrum_has_the_luminance_of_683_times_the_y_bar_integral() {
        let y_integral = quadrature::integrate(400.0, 700.0, |l| cie1931_xyz(l)[1]);
        // 1 nm trapezoid sum of ȳ over 400–700 nm, from the table (computed 106.7939; the
        // 360–830 nm total is 106.857).
        assert!((y_integral - 106.7939).abs() < 1e-3, "{y_integral}");
        for n in COUNTS {
            let b = SpectralBands::new(n).unwrap();
            let flat = vec![1.0; n];
            let y = b.to_xyz(&flat)[1];
            assert!((y - 683.0 * y_integral).abs() < 1e-9 * y, "{n}: {y}");
            // And the project's Rec. 709 luminance of the RGB agrees to the matrix's rounding.
            let lum = b.to_rgb(&flat).luminance();
            assert!((lum / y - 1.0).abs() < 2e-4, "{n}: {lum} vs {y}");
        }
    }

    #[test]
    fn d65_at_unit_luminance_is_white_and_daylight_matches_sky_colour() {
        // Few bands misrepresent the product of illuminant and CMF within a band: D65 comes
        // out (1.044, 0.989, 0.974) with 3 bands, blue −5 % with 5, within 1 % from 8 bands.
        let three = SpectralBands::new(3).unwrap();
        let rgb = three.to_rgb(&three.daylight(6504.0, 1.0));
        assert!((rgb.0[0] - 1.044).abs() < 0.002 && (rgb.0[2] - 0.974).abs() < 0.002);
        for n in [10, 30, 100, 300] {
            let b = SpectralBands::new(n).unwrap();
            let d65 = b.daylight(6504.0, 1.0);
            assert!((b.to_xyz(&d65)[1] - 1.0).abs() < 1e-12);
            let rgb = b.to_rgb(&d65);
            for c in rgb.0 {
                assert!((c - 1.0).abs() < 0.01, "{n} bands: {rgb:?}");
            }
            for t in [5000.0, 10000.0, 20000.0] {
                let rgb = b.to_rgb(&b.daylight(t, 1.0));
                let sky = daylight_rgb(t);
                for c in 0..3 {
                    // Computed: ≤ 1.4 % with 10 bands, ≤ 0.52 % from 30 bands (the light
                    // outside 400–700 nm; see below).
                    let rel = rgb.0[c] / sky.0[c] - 1.0;
                    let tol = if n < 30 { 0.015 } else { 0.006 };
                    assert!(rel.abs() < tol, "{n} bands, {t} K: {rgb:?} vs {sky:?}");
                }
            }
        }
        // The full 380–780 nm spectrum agrees with sky::colour to 0.1 %: the 0.3–0.5 % above
        // is the light the 400–700 nm range leaves out.
        for t in [5000.0, 6504.0, 10000.0, 20000.0] {
            let rgb = spectrum_to_rgb(380.0, 780.0, |l| daylight_spd(t, l));
            let rgb = rgb * (1.0 / rgb.luminance());
            let sky = daylight_rgb(t);
            for c in 0..3 {
                assert!((rgb.0[c] / sky.0[c] - 1.0).abs() < 1e-3, "{t} K: {rgb:?}");
            }
        }
    }

    #[test]
    fn more_bands_converge() {
        // RGB of the D65 band spectrum of fixed radiance scale (band means of the SPD, not
        // renormalised) against the continuous 400–700 nm integral.
        let exact = spectrum_to_rgb(400.0, 700.0, d65_spd);
        let mut errors = Vec::new();
        for n in [3, 10, 30, 100, 300] {
            let b = SpectralBands::new(n).unwrap();
            let rgb = b.to_rgb(&b.band_means(d65_spd));
            let err = (0..3)
                .map(|c| (rgb.0[c] / exact.0[c] - 1.0).abs())
                .fold(0.0, f64::max);
            errors.push(err);
        }
        // Computed: 3.6 %, 0.52 %, 0.057 %, 0.0053 %, 0.0006 %: second order in the width.
        for w in errors.windows(2) {
            assert!(w[1] < 0.2 * w[0], "{errors:?}");
        }
        assert!(errors[0] < 0.04 && errors[4] < 1e-5, "{errors:?}");
    }

    /// Bottom and shore albedos (sand, vegetation, grey, light sand, rock, dark silt).
    const NATURAL: [[f64; 3]; 6] = [
        [0.35, 0.30, 0.20],
        [0.05, 0.10, 0.03],
        [0.20, 0.20, 0.20],
        [0.60, 0.50, 0.30],
        [0.10, 0.12, 0.15],
        [0.04, 0.035, 0.03],
    ];

    #[test]
    fn natural_albedos_round_trip_exactly_with_any_band_count() {
        for n in COUNTS {
            let b = SpectralBands::new(n).unwrap();
            for albedo in NATURAL {
                let rho = b.reflectance_from_rgb(Rgb(albedo));
                let back = b.reflectance_to_rgb(&rho);
                for c in 0..3 {
                    assert!(
                        (back.0[c] - albedo[c]).abs() < 1e-12,
                        "{n}: {albedo:?} {back:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn with_few_bands_saturated_albedos_are_clamped() {
        // With 3 bands pure sRGB red needs a band reflectance outside [0, 1]: the clamp
        // leaves a round-trip error (computed ≈ 0.25 at worst over the cube).
        let b = SpectralBands::new(3).unwrap();
        let red = Rgb::new(1.0, 0.0, 0.0);
        let back = b.reflectance_to_rgb(&b.reflectance_from_rgb(red));
        let err = (0..3)
            .map(|c| (back.0[c] - red.0[c]).abs())
            .fold(0.0, f64::max);
        assert!(err > 0.01 && err < 0.3, "{back:?}");
    }

    #[test]
    fn the_albedo_round_trip_is_exact_inside_the_unit_cube_from_30_bands() {
        let mut rng_state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            // xorshift64*: a fixed pseudo-random sequence, no dependency.
            rng_state ^= rng_state >> 12;
            rng_state ^= rng_state << 25;
            rng_state ^= rng_state >> 27;
            (rng_state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in [30, 100, 300] {
            let b = SpectralBands::new(n).unwrap();
            let mut worst: f64 = 0.0;
            for i in 0..200 {
                let albedo = if i < 8 {
                    // The cube's corners.
                    Rgb::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)
                } else {
                    Rgb::new(next(), next(), next())
                };
                let rho = b.reflectance_from_rgb(albedo);
                assert!(rho.iter().all(|&r| (0.0..=1.0).contains(&r)));
                let back = b.reflectance_to_rgb(&rho);
                for c in 0..3 {
                    worst = worst.max((back.0[c] - albedo.0[c]).abs());
                }
            }
            assert!(worst < 1e-12, "{n} bands: {worst}");
            // Grey is flat.
            let grey = b.reflectance_from_rgb(Rgb::splat(0.3));
            assert!(grey.iter().all(|&r| (r - 0.3).abs() < 1e-12), "{grey:?}");
        }
    }
}
