//! Pure-water absorption: Pope & Fry (1997), 380–700 nm.
//!
//! R. M. Pope and E. S. Fry, "Absorption spectrum (380–700 nm) of pure water. II. Integrating
//! cavity measurements", Appl. Opt. 36(33), 8710–8723 (1997). The authors' table is
//! distributed by OMLC (S. Prahl, `pope97.txt`, in cm⁻¹); the values here, in m⁻¹, are those
//! of the mirror named in physics.md §4.1, `cilori/primary_production_satellite:
//! data/pope97.dat` (that repository has no licence file; the numbers are the published
//! measurement data of the paper). That file also carries rows at 350–370 and 710–800 nm
//! from other sources (Smith & Baker 1981 at least from 730 nm), not labelled; they are
//! left out: the renderer's spectral range is 400–700 nm.

/// First wavelength of [`POPE_FRY_1997_PER_M`] [nm].
pub const POPE_FRY_START_NM: f64 = 380.0;
/// Last wavelength of [`POPE_FRY_1997_PER_M`] [nm].
pub const POPE_FRY_END_NM: f64 = 700.0;
/// Spacing of [`POPE_FRY_1997_PER_M`] [nm].
pub const POPE_FRY_STEP_NM: f64 = 2.5;

/// Absorption coefficient of pure water a_w(λ) [m⁻¹], linear between the 2.5 nm entries of
/// Pope & Fry (1997). NaN outside 380–700 nm, where the table has no data: a NaN is caught by
/// `WaterOptics` validation, while a clamped value would be silently wrong (a_w rises
/// from 0.62 m⁻¹ at 700 nm to 2.4 m⁻¹ at 740 nm).
pub fn pure_water_absorption_per_m(wavelength_nm: f64) -> f64 {
    if !(POPE_FRY_START_NM..=POPE_FRY_END_NM).contains(&wavelength_nm) {
        return f64::NAN;
    }
    let t = (wavelength_nm - POPE_FRY_START_NM) / POPE_FRY_STEP_NM;
    let i = (t.floor() as usize).min(POPE_FRY_1997_PER_M.len() - 2);
    let f = t - i as f64;
    let (a, b) = (POPE_FRY_1997_PER_M[i], POPE_FRY_1997_PER_M[i + 1]);
    a + f * (b - a)
}

/// Pope & Fry (1997) a_w [m⁻¹] every 2.5 nm from 380 to 700 nm (entry i is 380 + 2.5i nm).
#[rustfmt::skip]
pub const POPE_FRY_1997_PER_M: [f64; 129] = [
    0.01137, 0.01044, 0.00941, 0.00917, 0.00851, 0.00829, 0.00813, 0.00775,
    0.00663, 0.00579, 0.0053, 0.00503, 0.00473, 0.00452, 0.00444, 0.00442,
    0.00454, 0.00474, 0.00478, 0.00482, 0.00495, 0.00504, 0.0053, 0.0058,
    0.00635, 0.00696, 0.00751, 0.0083, 0.00922, 0.00969, 0.00962, 0.00957,
    0.00979, 0.01005, 0.01011, 0.0102, 0.0106, 0.0109, 0.0114, 0.0121,
    0.0127, 0.0131, 0.0136, 0.0144, 0.015, 0.0162, 0.0173, 0.0191,
    0.0204, 0.0228, 0.0256, 0.028, 0.0325, 0.0372, 0.0396, 0.0399,
    0.0409, 0.0416, 0.0417, 0.0428, 0.0434, 0.0447, 0.0452, 0.0466,
    0.0474, 0.0489, 0.0511, 0.0537, 0.0565, 0.0593, 0.0596, 0.0606,
    0.0619, 0.064, 0.0642, 0.0672, 0.0695, 0.0733, 0.0772, 0.0836,
    0.0896, 0.0989, 0.11, 0.122, 0.1351, 0.1516, 0.1672, 0.1925,
    0.2224, 0.247, 0.2577, 0.2629, 0.2644, 0.2665, 0.2678, 0.2707,
    0.2755, 0.281, 0.2834, 0.2904, 0.2916, 0.2995, 0.3012, 0.3077,
    0.3108, 0.322, 0.325, 0.335, 0.34, 0.358, 0.371, 0.393,
    0.41, 0.424, 0.429, 0.436, 0.439, 0.448, 0.448, 0.461,
    0.465, 0.478, 0.486, 0.502, 0.516, 0.538, 0.559, 0.592,
    0.624,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spot_values_of_physics_md_4_1() {
        // physics.md §4.1 table, read from the same source.
        for (l, want) in [
            (410.0, 0.00473),
            (440.0, 0.00635),
            (450.0, 0.00922),
            (480.0, 0.0127),
            (500.0, 0.0204),
            (550.0, 0.0565),
            (600.0, 0.2224),
            (650.0, 0.340),
            (660.0, 0.41),
            (680.0, 0.465),
            (700.0, 0.624),
        ] {
            let got = pure_water_absorption_per_m(l);
            assert!((got - want).abs() < 1e-12, "{l} nm: {got} vs {want}");
        }
        // The minimum, "≈ 0.0044 at 418 nm".
        let (mut l_min, mut a_min) = (0.0, f64::INFINITY);
        for i in 0..=1280 {
            let l = 380.0 + 0.25 * i as f64;
            let a = pure_water_absorption_per_m(l);
            if a < a_min {
                (l_min, a_min) = (l, a);
            }
        }
        assert!((l_min - 417.5).abs() < 1e-9 && (a_min - 0.00442).abs() < 1e-12);
    }

    #[test]
    fn interpolates_linearly_and_refuses_outside_the_table() {
        let mid = pure_water_absorption_per_m(651.25);
        assert!((mid - 0.5 * (0.34 + 0.358)).abs() < 1e-12);
        assert!(pure_water_absorption_per_m(379.9).is_nan());
        assert!(pure_water_absorption_per_m(700.1).is_nan());
        assert!(pure_water_absorption_per_m(f64::NAN).is_nan());
        // Every entry positive and the table's steps 2.5 nm apart by construction.
        assert!(POPE_FRY_1997_PER_M.iter().all(|&a| a > 0.004 && a < 0.7));
        let n = (POPE_FRY_END_NM - POPE_FRY_START_NM) / POPE_FRY_STEP_NM + 1.0;
        assert_eq!(n as usize, POPE_FRY_1997_PER_M.len());
    }
}
