//! Light reflected by a Lambertian bottom and attenuated on its way up (paper eqs. 14–15).
//!
//! Departures from the printed eqs. 14/15 (physics.md §1.5, erratum E4):
//! - the bottom's exitance R_d·E becomes a radiance only through 1/π (the printed bottom is
//!   π times too bright);
//! - attenuation on both legs uses the QSS coefficient c' = a + b_b, consistent with the column
//!   term of eq. 8, instead of the full c (1.7× too dark at 8 m for Table 1 (a) blue);
//! - sun and sky light reach the bottom along their own refracted paths (1/μ0' and 1/μ̄);
//! - the exit factor T/n² is applied where the light leaves the water (see `interface`), so
//!   this function returns the radiance just *below* the surface.

/// L_b(0⁻) = (R_d/π) E_b e^{−c′ r}, per channel: the Lambertian bottom's radiance seen just
/// below the surface. `irradiance_at_bottom` is E_b, the downwelling irradiance on the bottom
/// (see [`attenuated_to_depth`]); `path_to_bottom_m` is r, the distance from the surface point
/// to the bottom along the refracted view ray (z_d/μ for a flat bottom). An infinitely deep
/// bottom returns 0.
#[inline]
pub fn bottom_radiance(
    albedo: f64,
    qss_attenuation: f64,
    irradiance_at_bottom: f64,
    path_to_bottom_m: f64,
) -> f64 {
    if path_to_bottom_m.is_infinite() || irradiance_at_bottom == 0.0 {
        return 0.0;
    }
    albedo
        * std::f64::consts::FRAC_1_PI
        * irradiance_at_bottom
        * (-qss_attenuation * path_to_bottom_m).exp()
}

/// E(z_d) = E(0⁻) e^{−c′ z_d/μ0′}: irradiance of a collimated source refracted at cosine μ0′
/// after the path down to depth z_d (0 for an infinitely deep bottom).
#[inline]
pub fn attenuated_to_depth(
    irradiance_below: f64,
    qss_attenuation: f64,
    mu_source: f64,
    depth_m: f64,
) -> f64 {
    if depth_m.is_infinite() {
        return 0.0;
    }
    irradiance_below
        * (-qss_attenuation * depth_m / mu_source.max(super::qss::MIN_PATH_COSINE)).exp()
}

/// r = z_d/μ: the path to a flat bottom along an in-water ray of cosine μ.
#[inline]
pub fn flat_bottom_path(depth_m: f64, mu_view: f64) -> f64 {
    depth_m / mu_view.max(super::qss::MIN_PATH_COSINE)
}

/// Diffuse (cosine-weighted) transmittance of a layer of QSS optical depth τ′ = c′z_d:
/// t_d = ∫₀¹ 2μ e^{−τ′/μ} dμ = 2E₃(τ′), by 24-point Gauss–Legendre (the integrand is smooth
/// in μ; its only steep part, near μ = 0, carries no weight).
pub fn diffuse_transmittance(optical_depth: f64) -> f64 {
    if optical_depth.is_infinite() {
        return 0.0;
    }
    use std::sync::OnceLock;
    static RULE: OnceLock<crate::numeric::quadrature::GaussLegendre> = OnceLock::new();
    RULE.get_or_init(|| crate::numeric::quadrature::GaussLegendre::new(24))
        .integrate(0.0, 1.0, |mu| {
            2.0 * mu * (-optical_depth / mu.max(1e-300)).exp()
        })
}

/// The light that bounces between the bottom and the underside of the surface: a bottom of
/// albedo R_b under a layer of optical depth τ′ sees, besides the light from above, what it
/// sent up and the surface reflected back (diffuse internal reflectance r_i, 0.47 for water),
/// and so on: E_b → E_b / (1 − R_b r_i t_d(τ′)²). QSS leaves this out; the Monte Carlo
/// reference has it (part of the multiple-scattering correction).
pub fn surface_bottom_interreflection(
    albedo: f64,
    internal_reflectance: f64,
    optical_depth: f64,
) -> f64 {
    let t = diffuse_transmittance(optical_depth);
    1.0 / (1.0 - albedo * internal_reflectance * t * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn diffuse_transmittance_limits() {
        assert!((diffuse_transmittance(0.0) - 1.0).abs() < 1e-14);
        assert_eq!(diffuse_transmittance(f64::INFINITY), 0.0);
        // 2E₃(1) = 0.219383934… (Abramowitz & Stegun table 5.4: E₃(1) = 0.1096919670).
        assert!((diffuse_transmittance(1.0) - 2.0 * 0.109_691_967).abs() < 1e-6);
    }

    #[test]
    fn interreflection_is_the_geometric_series_at_zero_depth() {
        let f = surface_bottom_interreflection(0.3, 0.4746, 0.0);
        assert!((f - 1.0 / (1.0 - 0.3 * 0.4746)).abs() < 1e-14);
        assert_eq!(surface_bottom_interreflection(0.0, 0.4746, 0.0), 1.0);
    }

    #[test]
    fn zero_depth_returns_the_lit_bottom() {
        // Hard case #11: bottom = R_b/π·E_d with no attenuation.
        let e = attenuated_to_depth(1000.0, 0.5, 0.8, 0.0);
        let l = bottom_radiance(0.3, 0.5, e, flat_bottom_path(0.0, 0.0));
        assert!((l - 0.3 / PI * 1000.0).abs() < 1e-12);
    }

    #[test]
    fn vacuum_returns_the_lit_bottom_at_any_depth() {
        // Hard case #14.
        let e = attenuated_to_depth(1000.0, 0.0, 0.8, 12.0);
        let l = bottom_radiance(0.2, 0.0, e, 15.0);
        assert!((l - 0.2 / PI * 1000.0).abs() < 1e-12);
    }

    #[test]
    fn attenuation_is_beer_lambert_along_both_legs() {
        let (cp, z, mu0, mu) = (0.2, 3.0, 0.9, 0.7);
        let l = bottom_radiance(
            1.0,
            cp,
            attenuated_to_depth(1000.0, cp, mu0, z),
            flat_bottom_path(z, mu),
        );
        let expected = 1000.0 / PI * (-cp * z * (1.0 / mu0 + 1.0 / mu)).exp();
        assert!(((l - expected) / expected).abs() < 1e-14);
    }

    #[test]
    fn infinitely_deep_water_hides_the_bottom() {
        assert_eq!(attenuated_to_depth(1000.0, 0.1, 0.9, f64::INFINITY), 0.0);
        assert_eq!(
            bottom_radiance(1.0, 0.1, 1000.0, flat_bottom_path(f64::INFINITY, 0.9)),
            0.0
        );
    }
}
