//! CIE daylight: the D-series relative spectral power distribution at any correlated colour
//! temperature, S(λ) = S0(λ) + M1 S1(λ) + M2 S2(λ) (CIE 15:2004 §3.1 and Table T.2; Judd,
//! MacAdam & Wyszecki 1964).
//!
//! Basis data: CIE 15:2004 Table T.2, 380–780 nm at 5 nm. (The CIE defines the basis every
//! 10 nm; the 5 nm rows are linear interpolations, which is also what the CIE prescribes
//! for intermediate wavelengths, so linear interpolation of this table is the standard.)
//! Taken from the colour-science package 0.4.7 (PyPI `colour-science`, BSD-3-Clause),
//! `colour/colorimetry/datasets/illuminants/sds_d_illuminant_series.py`
//! (`DATA_BASIS_FUNCTIONS_CIE_ILLUMINANT_D_SERIES`), and checked at every 10 nm node against
//! `coloria-dev/color-data: illuminants/d.json` (CIE 15:2004).
//!
//! M1 and M2 from the chromaticity (CIE 15:2004 eq. 3.4; the same coefficients as
//! colour-science's `sd_CIE_illuminant_D_series`):
//! M = 0.0241 + 0.2562x − 0.7341y, M1 = (−1.3515 − 1.7703x + 5.9114y)/M,
//! M2 = (0.0300 − 31.4424x + 30.0717y)/M.

/// First wavelength of [`DAYLIGHT_BASIS`] [nm].
pub const DAYLIGHT_BASIS_START_NM: f64 = 380.0;
/// Last wavelength of [`DAYLIGHT_BASIS`] [nm].
pub const DAYLIGHT_BASIS_END_NM: f64 = 780.0;
/// Spacing of [`DAYLIGHT_BASIS`] [nm].
pub const DAYLIGHT_BASIS_STEP_NM: f64 = 5.0;

/// CCT of CIE standard illuminant D65 [K]: 6500 K × 1.4388/1.4380 (the revised c₂ of the
/// ITS-68 scale; CIE 15:2004 Table T.1 note 5).
pub const D65_CCT_K: f64 = 6500.0 * 1.4388 / 1.4380;

/// Valid range of the CIE daylight-locus polynomials [K].
pub const CCT_RANGE_K: std::ops::RangeInclusive<f64> = 4000.0..=25000.0;

/// CIE daylight-locus chromaticity (x, y) at `cct_k`, clamped to [`CCT_RANGE_K`]
/// (CIE 15:2004 eq. 3.3 and 3.2).
/// `crate::sky::colour::daylight_rgb` is this chromaticity through the sRGB matrix.
pub fn daylight_chromaticity(cct_k: f64) -> (f64, f64) {
    let t = cct_k.clamp(*CCT_RANGE_K.start(), *CCT_RANGE_K.end());
    let x = if t <= 7000.0 {
        -4.6070e9 / t.powi(3) + 2.9678e6 / t.powi(2) + 0.09911e3 / t + 0.244063
    } else {
        -2.0064e9 / t.powi(3) + 1.9018e6 / t.powi(2) + 0.24748e3 / t + 0.237040
    };
    let y = -3.000 * x * x + 2.870 * x - 0.275;
    (x, y)
}

/// The D-series weights (M1, M2) of the chromaticity (x, y).
pub fn daylight_weights(x: f64, y: f64) -> (f64, f64) {
    let m = 0.0241 + 0.2562 * x - 0.7341 * y;
    let m1 = (-1.3515 - 1.7703 * x + 5.9114 * y) / m;
    let m2 = (0.0300 - 31.4424 * x + 30.0717 * y) / m;
    (m1, m2)
}

/// [S0, S1, S2] at `wavelength_nm`, linear between the 5 nm rows; zero outside 380–780 nm.
pub fn daylight_basis(wavelength_nm: f64) -> [f64; 3] {
    if !(DAYLIGHT_BASIS_START_NM..=DAYLIGHT_BASIS_END_NM).contains(&wavelength_nm) {
        return [0.0; 3];
    }
    let t = (wavelength_nm - DAYLIGHT_BASIS_START_NM) / DAYLIGHT_BASIS_STEP_NM;
    let i = (t.floor() as usize).min(DAYLIGHT_BASIS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (DAYLIGHT_BASIS[i], DAYLIGHT_BASIS[i + 1]);
    [
        a[0] + f * (b[0] - a[0]),
        a[1] + f * (b[1] - a[1]),
        a[2] + f * (b[2] - a[2]),
    ]
}

/// Relative spectral power of CIE daylight at `cct_k` (clamped to 4000–25000 K, the range of
/// the daylight locus, as in `sky::colour`) and `wavelength_nm` (380–780 nm; zero outside).
/// Normalised as the CIE does: S(560 nm) = 100 at every CCT (S1 = S2 = 0 there).
pub fn daylight_spd(cct_k: f64, wavelength_nm: f64) -> f64 {
    let (x, y) = daylight_chromaticity(cct_k);
    let (m1, m2) = daylight_weights(x, y);
    let s = daylight_basis(wavelength_nm);
    s[0] + m1 * s[1] + m2 * s[2]
}

/// CIE standard illuminant D65 by the CIE's own recipe (CIE 15:2004 Table T.1 note 5): the
/// D series at [`D65_CCT_K`] with M1, M2 rounded to three decimals, which reproduces the
/// published D65 table. Relative, 100 at 560 nm.
pub fn d65_spd(wavelength_nm: f64) -> f64 {
    let (x, y) = daylight_chromaticity(D65_CCT_K);
    let (m1, m2) = daylight_weights(x, y);
    let round3 = |v: f64| (v * 1000.0).round() / 1000.0;
    let s = daylight_basis(wavelength_nm);
    s[0] + round3(m1) * s[1] + round3(m2) * s[2]
}

/// CIE daylight basis rows [S0, S1, S2] every 5 nm from 380 nm (row i is 380 + 5i nm).
#[rustfmt::skip]
pub const DAYLIGHT_BASIS: [[f64; 3]; 81] = [
    [63.4, 38.5, 3.0],
    [64.6, 36.75, 2.1],
    [65.8, 35.0, 1.2],
    [80.3, 39.2, 0.05],
    [94.8, 43.4, -1.1],
    [99.8, 44.85, -0.8],
    [104.8, 46.3, -0.5],
    [105.35, 45.1, -0.6],
    [105.9, 43.9, -0.7],
    [101.35, 40.5, -0.95],
    [96.8, 37.1, -1.2],
    [105.35, 36.9, -1.9],
    [113.9, 36.7, -2.6],
    [119.75, 36.3, -2.75],
    [125.6, 35.9, -2.9],
    [125.55, 34.25, -2.85],
    [125.5, 32.6, -2.8],
    [123.4, 30.25, -2.7],
    [121.3, 27.9, -2.6],
    [121.3, 26.1, -2.6],
    [121.3, 24.3, -2.6],
    [117.4, 22.2, -2.2],
    [113.5, 20.1, -1.8],
    [113.3, 18.15, -1.65],
    [113.1, 16.2, -1.5],
    [111.95, 14.7, -1.4],
    [110.8, 13.2, -1.3],
    [108.65, 10.9, -1.25],
    [106.5, 8.6, -1.2],
    [107.65, 7.35, -1.1],
    [108.8, 6.1, -1.0],
    [107.05, 5.15, -0.75],
    [105.3, 4.2, -0.5],
    [104.85, 3.05, -0.4],
    [104.4, 1.9, -0.3],
    [102.2, 0.95, -0.15],
    [100.0, 0.0, 0.0],
    [98.0, -0.8, 0.1],
    [96.0, -1.6, 0.2],
    [95.55, -2.55, 0.35],
    [95.1, -3.5, 0.5],
    [92.1, -3.5, 1.3],
    [89.1, -3.5, 2.1],
    [89.8, -4.65, 2.65],
    [90.5, -5.8, 3.2],
    [90.4, -6.5, 3.65],
    [90.3, -7.2, 4.1],
    [89.35, -7.9, 4.4],
    [88.4, -8.6, 4.7],
    [86.2, -9.05, 4.9],
    [84.0, -9.5, 5.1],
    [84.55, -10.2, 5.9],
    [85.1, -10.9, 6.7],
    [83.5, -10.8, 7.0],
    [81.9, -10.7, 7.3],
    [82.25, -11.35, 7.95],
    [82.6, -12.0, 8.6],
    [83.75, -13.0, 9.2],
    [84.9, -14.0, 9.8],
    [83.1, -13.8, 10.0],
    [81.3, -13.6, 10.2],
    [76.6, -12.8, 9.25],
    [71.9, -12.0, 8.3],
    [73.1, -12.65, 8.95],
    [74.3, -13.3, 9.6],
    [75.35, -13.1, 9.05],
    [76.4, -12.9, 8.5],
    [69.85, -11.75, 7.75],
    [63.3, -10.6, 7.0],
    [67.5, -11.1, 7.3],
    [71.7, -11.6, 7.6],
    [74.35, -11.9, 7.8],
    [77.0, -12.2, 8.0],
    [71.1, -11.2, 7.35],
    [65.2, -10.2, 6.7],
    [56.45, -9.0, 5.95],
    [47.7, -7.8, 5.2],
    [58.15, -9.5, 6.3],
    [68.6, -11.2, 7.4],
    [66.8, -10.8, 7.1],
    [65.0, -10.4, 6.8],
];

#[cfg(test)]
mod tests {
    use super::*;

    /// CIE 15:2004 Table T.1, illuminant D65 (relative SPD) every 20 nm from 380 nm, as
    /// tabulated in colour-science 0.4.7 `colour/colorimetry/datasets/illuminants/sds.py`.
    const D65_TABLE_20NM: [f64; 21] = [
        49.9755, 82.7549, 93.4318, 104.865, 117.812, 115.923, 109.354, 104.79, 104.405, 100.0,
        95.788, 90.0062, 87.6987, 83.6992, 80.2146, 78.2842, 71.6091, 61.604, 75.087, 46.4182,
        63.3828,
    ];

    #[test]
    fn d65_by_the_cie_recipe_reproduces_the_published_table() {
        let (x, y) = daylight_chromaticity(D65_CCT_K);
        // The locus formula at 6504 K vs the chromaticity of the D65 table (0.31272, 0.32903).
        assert!(
            (x - 0.31272).abs() < 2e-4 && (y - 0.32903).abs() < 2e-4,
            "{x} {y}"
        );
        for (i, &want) in D65_TABLE_20NM.iter().enumerate() {
            let l = 380.0 + 20.0 * i as f64;
            let got = d65_spd(l);
            assert!((got - want).abs() < 2e-3, "{l} nm: {got} vs {want}");
            // Without the CIE's rounding of M1, M2: within 0.1 %.
            let unrounded = daylight_spd(D65_CCT_K, l);
            assert!((unrounded / want - 1.0).abs() < 1e-3, "{l} nm: {unrounded}");
        }
    }

    #[test]
    fn normalised_at_560_nm_and_bluer_when_hotter() {
        for t in [4000.0, 5000.0, 6504.0, 10000.0, 25000.0] {
            assert!((daylight_spd(t, 560.0) - 100.0).abs() < 1e-12);
        }
        let ratio = |t: f64| daylight_spd(t, 450.0) / daylight_spd(t, 650.0);
        assert!(ratio(4000.0) < ratio(6504.0) && ratio(6504.0) < ratio(20000.0));
        // Clamped like sky::colour.
        assert_eq!(daylight_spd(1000.0, 450.0), daylight_spd(4000.0, 450.0));
        assert_eq!(daylight_spd(1e6, 450.0), daylight_spd(25000.0, 450.0));
        assert_eq!(daylight_spd(6504.0, 379.0), 0.0);
    }

    #[test]
    fn basis_spot_values() {
        assert_eq!(daylight_basis(560.0), [100.0, 0.0, 0.0]);
        assert_eq!(daylight_basis(380.0), [63.4, 38.5, 3.0]);
        assert_eq!(daylight_basis(780.0), [65.0, -10.4, 6.8]);
        // A 5 nm row is the mean of its 10 nm neighbours, as the CIE says.
        let mid = daylight_basis(385.0);
        let (a, b) = (daylight_basis(380.0), daylight_basis(390.0));
        for c in 0..3 {
            assert!((mid[c] - 0.5 * (a[c] + b[c])).abs() < 1e-12);
        }
    }
}
