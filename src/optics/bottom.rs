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

/// The fraction of a Lambertian bottom's upwelling light that the surface alone sends back to
/// it through a layer of QSS optical depth τ′ = c′z_d: ρ(τ′) = ∫₀¹ 2μ R_wa(μ) e^{−2τ′/μ} dμ
/// — the clear-water limit of `bottom_return` (which adds the column's own backscatter) and
/// the closed form its Monte Carlo is tested against.
/// Light leaving the bottom at cosine μ is reflected at the surface with the water → air
/// Fresnel reflectance R_wa(μ) (1 beyond the critical angle) and comes back at the same μ,
/// so each path is attenuated over 2τ′/μ. ρ(0) = r_i, the diffuse internal reflectance
/// (0.4746 for n = 1.333). Gauss–Legendre on each side of the critical cosine, where R_wa
/// has its kink (agrees with adaptive quadrature to 1e-9, tested).
pub fn surface_return_fraction(refractive_index: f64, optical_depth: f64) -> f64 {
    if optical_depth.is_infinite() {
        return 0.0;
    }
    use std::sync::OnceLock;
    static RULE: OnceLock<crate::numeric::quadrature::GaussLegendre> = OnceLock::new();
    let rule = RULE.get_or_init(|| crate::numeric::quadrature::GaussLegendre::new(32));
    let critical = (1.0 - 1.0 / (refractive_index * refractive_index))
        .max(0.0)
        .sqrt();
    let path = |mu: f64| 2.0 * mu * (-2.0 * optical_depth / mu.max(1e-300)).exp();
    // Past the critical cosine R_wa(μ) falls from 1 like a square root of μ − μ_c: with
    // μ = μ_c + (1 − μ_c) t² the integrand is smooth in t.
    let above = |t: f64| {
        let mu = critical + (1.0 - critical) * t * t;
        path(mu)
            * super::fresnel::reflectance(mu, 1.0 / refractive_index)
            * 2.0
            * (1.0 - critical)
            * t
    };
    rule.integrate(0.0, critical, path) + rule.integrate(0.0, 1.0, above)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_surface_returns_the_diffuse_internal_reflectance_at_zero_depth() {
        // ρ(0) = r_i = 0.4746 for n = 1.333 (physics.md §1.3).
        assert!((surface_return_fraction(1.333, 0.0) - 0.4746).abs() < 5e-5);
        let r_i = crate::optics::fresnel::diffuse_reflectance(1.0 / 1.333);
        assert!((surface_return_fraction(1.333, 0.0) - r_i).abs() < 1e-9);
        assert_eq!(surface_return_fraction(1.333, f64::INFINITY), 0.0);
    }

    #[test]
    fn the_return_fraction_matches_adaptive_quadrature_and_falls_with_depth() {
        let mut previous = f64::INFINITY;
        for tau in [0.0, 0.05, 0.2, 1.0, 3.0] {
            let rho = surface_return_fraction(1.333, tau);
            let reference =
                crate::numeric::quadrature::integrate_adaptive(0.0, 1.0, 1e-13, &|mu: f64| {
                    2.0 * mu
                        * crate::optics::fresnel::reflectance(mu, 1.0 / 1.333)
                        * (-2.0 * tau / mu.max(1e-300)).exp()
                });
            assert!(
                (rho - reference).abs() < 1e-9,
                "τ′ = {tau}: {rho} vs {reference}"
            );
            assert!(rho < previous);
            previous = rho;
        }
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
