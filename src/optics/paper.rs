//! The paper's equations **exactly as printed**, for comparison only (the model `paper`).
//! Each is wrong in a way physics.md §0 documents; the corrected forms live in `fresnel`,
//! `qss`, `bottom` and `interface`. Nothing in the default model calls this module.
//!
//! As the paper does, the sun is taken at the zenith whatever its real position, and the
//! incident light I_i = I_0 + I_s is the sum of sun and sky irradiance on the horizontal.
//! Where a printed form is 0/0 at normal incidence, its limit is returned (the printed
//! formulas evaluate to NaN there, physics.md §1.3).

use super::phase::PhaseFunction;

/// Eq. 9 as printed: T(θj, θi) = ½ (n cosθi/cosθj) {(2cosθi sinθj/sin(θi+θj))² +
/// (2cosθi sinθj/(sin(θi+θj) cos(θi−θj)))²}, with the upside-down prefactor (erratum E1).
/// `theta_i` is the angle in air [rad].
pub fn eq9_transmittance(theta_i: f64, n: f64) -> f64 {
    if theta_i.abs() < 1e-8 {
        return 4.0 * n / ((n + 1.0) * (n + 1.0));
    }
    let theta_j = (theta_i.sin() / n).asin();
    let s = (theta_i + theta_j).sin();
    let ts = 2.0 * theta_i.cos() * theta_j.sin() / s;
    let tp = ts / (theta_i - theta_j).cos();
    0.5 * n * theta_i.cos() / theta_j.cos() * (ts * ts + tp * tp)
}

/// Eq. 11 in its printed angle form Γ = ½(tan²(θi−θj)/tan²(θi+θj) + sin²(θi−θj)/sin²(θi+θj)).
/// (This one is right; only its form is fragile.)
pub fn eq11_reflectance(theta_i: f64, n: f64) -> f64 {
    if theta_i.abs() < 1e-8 {
        return ((n - 1.0) / (n + 1.0)).powi(2);
    }
    if theta_i >= std::f64::consts::FRAC_PI_2 {
        return 1.0;
    }
    let theta_j = (theta_i.sin() / n).asin();
    let (d, s) = (theta_i - theta_j, theta_i + theta_j);
    0.5 * ((d.tan() / s.tan()).powi(2) + (d.sin() / s.sin()).powi(2))
}

/// Eq. 8 as printed, divided by the entry factor: the column radiance per unit of the
/// irradiance T(0,0)·I_i just below the surface, *before* the printed exit factor
/// T(θj,θi)/n² (see [`eq8_exit_factor`]). With β the VSF (b·p, erratum E2) and the zenith
/// sun: β(π−θj) ω0/(1−ω0F) /(1 + cosθj) · {1 − exp[−z c(1−ω0F)(1 + 1/cosθj)]}.
pub fn eq8_column_per_irradiance(
    absorption: f64,
    scattering: f64,
    phase: &PhaseFunction,
    cos_j: f64,
    depth_m: f64,
) -> f64 {
    let c = absorption + scattering;
    if c == 0.0 || scattering == 0.0 {
        return 0.0;
    }
    let omega0 = scattering / c;
    let f = phase.forward_fraction();
    let vsf = scattering * phase.value(-cos_j);
    let tail = if depth_m.is_infinite() {
        1.0
    } else {
        -(-depth_m * c * (1.0 - omega0 * f) * (1.0 + 1.0 / cos_j)).exp_m1()
    };
    vsf * omega0 / (1.0 - omega0 * f) / (1.0 + cos_j) * tail
}

/// The printed exit factor of eq. 8: T(θj, θi) of eq. 9 over n² (the n² of the prefactor
/// 4/(n(n+1)²) = T(0)/n²).
pub fn eq8_exit_factor(theta_i: f64, n: f64) -> f64 {
    eq9_transmittance(theta_i, n) / (n * n)
}

/// Eqs. 14–15 as printed, per unit of T(0,0)·I_i: I′_Q = R_d e^{−c z_d} e^{−c r}, r = z_d/cosθj,
/// added to the radiance in air with no 1/π and no exit factor (erratum E4).
pub fn eq15_bottom_per_irradiance(
    albedo: f64,
    absorption: f64,
    scattering: f64,
    cos_j: f64,
    depth_m: f64,
) -> f64 {
    if depth_m.is_infinite() {
        return 0.0;
    }
    let c = absorption + scattering;
    albedo * (-c * depth_m).exp() * (-c * depth_m / cos_j).exp()
}

/// T(0,0) of eq. 14 (eq. 9 at normal incidence, where it happens to be right).
pub fn eq14_entry_transmittance(n: f64) -> f64 {
    eq9_transmittance(0.0, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::fresnel;

    #[test]
    fn printed_eq9_is_too_small_by_cos_squared_ratio() {
        // physics.md §1.2: T_printed/T_textbook = cos²θi/cos²θj, and T_printed(45°) = 0.676377.
        let n = 1.333;
        for deg in [10.0_f64, 30.0, 45.0, 60.0, 80.0] {
            let ti = deg.to_radians();
            let cj = (1.0 - (ti.sin() / n).powi(2)).sqrt();
            let ratio = eq9_transmittance(ti, n) / fresnel::transmittance(ti.cos(), n);
            assert!(
                (ratio - ti.cos().powi(2) / (cj * cj)).abs() < 1e-9,
                "{deg}°"
            );
        }
        assert!((eq9_transmittance(45f64.to_radians(), n) - 0.676377).abs() < 5e-7);
    }

    #[test]
    fn printed_eq11_agrees_with_the_cosine_form() {
        for deg in [0.0_f64, 5.0, 30.0, 60.0, 85.0] {
            let ti = deg.to_radians();
            assert!(
                (eq11_reflectance(ti, 1.333) - fresnel::reflectance(ti.cos(), 1.333)).abs() < 1e-12
            );
        }
    }
}
