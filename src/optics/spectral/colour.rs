//! From a spectrum to the renderer's linear RGB: XYZ = K_m ∫ S(λ) [x̄ ȳ z̄] dλ with
//! K_m = 683 lm W⁻¹, then the linear sRGB matrix. With that scale a radiance spectrum in
//! W m⁻² sr⁻¹ nm⁻¹ gives Y in cd m⁻² and an irradiance spectrum in W m⁻² nm⁻¹ gives Y in lux,
//! the convention of `crate::radiometry`.

use super::cie1931::cie1931_xyz;
use super::quadrature;
use crate::radiometry::Rgb;

/// Maximum luminous efficacy for photopic vision, K_m [lm W⁻¹] (CIE; SI definition of the
/// candela: 683 lm W⁻¹ at 540 THz).
pub const LUMINOUS_EFFICACY_LM_PER_W: f64 = 683.0;

/// XYZ → linear sRGB (Rec. 709 primaries, D65 white), IEC 61966-2-1. The one copy of this
/// matrix in the crate (`sky::colour` uses it through `xyz_to_rgb`).
const XYZ_TO_LINEAR_SRGB: [[f64; 3]; 3] = [
    [3.2406, -1.5372, -0.4986],
    [-0.9689, 1.8758, 0.0415],
    [0.0557, -0.2040, 1.0570],
];

/// Linear Rec. 709 RGB of a CIE XYZ triple (same units in, same units out).
pub fn xyz_to_rgb(xyz: [f64; 3]) -> Rgb {
    let m = &XYZ_TO_LINEAR_SRGB;
    let row = |r: usize| m[r][0] * xyz[0] + m[r][1] * xyz[1] + m[r][2] * xyz[2];
    Rgb::new(row(0), row(1), row(2))
}

/// The channel sensitivities of linear sRGB: r̄, ḡ, b̄ = M [x̄ ȳ z̄] at `wavelength_nm`
/// (dimensionless; each has negative lobes).
pub fn srgb_sensitivity(wavelength_nm: f64) -> [f64; 3] {
    xyz_to_rgb(cie1931_xyz(wavelength_nm)).0
}

/// CIE XYZ of a spectral density `f` [W … nm⁻¹] integrated over [lo, hi] nm, with K_m:
/// Y is then in cd m⁻² (radiance) or lux (irradiance).
pub fn spectrum_to_xyz(lo_nm: f64, hi_nm: f64, f: impl Fn(f64) -> f64) -> [f64; 3] {
    let xyz = quadrature::integrate3(lo_nm, hi_nm, |l| {
        let s = f(l);
        cie1931_xyz(l).map(|c| s * c)
    });
    xyz.map(|c| LUMINOUS_EFFICACY_LM_PER_W * c)
}

/// Linear RGB of a spectral density integrated over [lo, hi] nm (see [`spectrum_to_xyz`]).
pub fn spectrum_to_rgb(lo_nm: f64, hi_nm: f64, f: impl Fn(f64) -> f64) -> Rgb {
    xyz_to_rgb(spectrum_to_xyz(lo_nm, hi_nm, f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_luminance_row_of_the_inverse_is_rec709() {
        // Rgb::luminance uses (0.2126, 0.7152, 0.0722): for the 4-digit IEC matrix the Y of
        // M⁻¹ agrees to 1e-4, so Y from XYZ and luminance() from RGB agree to that.
        for xyz in [
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.95, 1.0, 1.09],
        ] {
            let lum = xyz_to_rgb(xyz).luminance();
            assert!((lum - xyz[1]).abs() < 2e-4, "{xyz:?}: {lum}");
        }
    }
}
