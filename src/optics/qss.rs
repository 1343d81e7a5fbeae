//! The quasi-single-scattering (QSS) column term: light from one collimated source scattered
//! once, in a medium whose forward scattering counts as no scattering (c → c' = a + b_b),
//! toward the viewer inside a water layer of depth z_d (Gordon 1973; paper eq. 8).
//!
//! Departures from the printed eq. 8 (physics.md §1.4, §3.1):
//! - β there must be the normalised phase function p = β/b (erratum E2), so the scattering
//!   factor is b·p/c' = ω0 p/(1 − ω0F) written without ω0;
//! - eq. 8 holds for a zenith sun only (E3). This is the general form for any source and view
//!   direction: L_u(0⁻) = b p(γ) E_d(0⁻) / (c'(μ0' + μ)) · [1 − exp(−c' z_d (1/μ0' + 1/μ))];
//! - the prefactor 4/(n(n+1)²) and T(θj, θi) of eq. 8 are the entry transmittance T(0), the
//!   exit transmittance and the n² radiance law. They are applied where the light crosses the
//!   surface (see `interface`), not here: this function returns the radiance *below* the
//!   surface for a given downwelling irradiance *below* the surface.
//!
//! Evaluation is the φ1 form of physics.md §1.6, which is exact in the thin limit (linear in
//! z_d, hard case #12), never divides by ω0 or 1 − ω0F (hard case #14), and meets the deep
//! limit without an inf·0 (hard case #13).

/// Smallest cosine used for a path through the layer: 1/μ is capped here (physics.md §1.6).
pub const MIN_PATH_COSINE: f64 = 1e-6;

/// φ1(x) = (1 − e^{−x})/x, accurate for every x ≥ 0.
#[inline]
pub fn phi1(x: f64) -> f64 {
    if x < 1e-8 {
        1.0 - 0.5 * x + x * x / 6.0
    } else if x > 745.0 {
        1.0 / x
    } else {
        -(-x).exp_m1() / x
    }
}

/// L_u(0⁻) from one collimated source, per channel.
///
/// * `scattering` b [m⁻¹], `qss_attenuation` c' = a + b_b [m⁻¹];
/// * `phase` p(γ) [sr⁻¹] at the angle between the refracted source direction and the upward
///   in-water view direction;
/// * `irradiance_below` E_d(0⁻) of the source on the horizontal plane just below the surface;
/// * `mu_source` μ0' (cosine of the refracted source ray with the downward vertical) and
///   `mu_view` μ (cosine of the in-water view ray with the upward vertical);
/// * `depth_m` z_d, which may be `f64::INFINITY`.
#[inline]
pub fn column_radiance(
    scattering: f64,
    qss_attenuation: f64,
    phase: f64,
    irradiance_below: f64,
    mu_source: f64,
    mu_view: f64,
    depth_m: f64,
) -> f64 {
    let mu0 = mu_source.max(MIN_PATH_COSINE);
    let mu = mu_view.max(MIN_PATH_COSINE);
    let source = scattering * phase * irradiance_below;
    if depth_m.is_infinite() {
        return source / (qss_attenuation * (mu0 + mu));
    }
    let x = qss_attenuation * depth_m * (1.0 / mu0 + 1.0 / mu);
    if x > 745.0 {
        // Optically infinite: the deep limit, exactly, and no ∞·0 for absurdly large finite
        // depths (z_d/(μ0′μ) can overflow where φ1 underflows).
        return source / (qss_attenuation * (mu0 + mu));
    }
    source * (depth_m / (mu0 * mu)) * phi1(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::{fresnel, phase::PhaseFunction};

    #[test]
    fn zero_depth_gives_no_column() {
        // Hard case #11.
        assert_eq!(column_radiance(0.1, 0.2, 0.05, 1000.0, 0.8, 0.9, 0.0), 0.0);
        // …also with a grazing view, which must not make 0·∞ (hard case #17).
        assert_eq!(column_radiance(0.1, 0.2, 0.05, 1000.0, 0.8, 0.0, 0.0), 0.0);
    }

    #[test]
    fn thin_layer_is_plain_single_scattering() {
        // Hard case #12: as z_d → 0 the column is b p E z_d/(μ0' μ), single scattering,
        // with the first correction −x/2 (x = c' z_d (1/μ0' + 1/μ)). At z_d = 1e-9 m the
        // exact value is matched to 1e-12 relative; a naive 1 − exp(−x) would lose ~7 digits.
        let (b, cp, p, e, mu0, mu, z) = (0.1, 0.3, 0.07, 500.0, 0.7, 0.6, 1e-9);
        let x = cp * z * (1.0 / mu0 + 1.0 / mu);
        let single = b * p * e * z / (mu0 * mu);
        let exact = single * (1.0 - x / 2.0 + x * x / 6.0);
        let got = column_radiance(b, cp, p, e, mu0, mu, z);
        assert!(((got - exact) / exact).abs() < 1e-12, "{got} vs {exact}");
        assert!(
            ((got - single) / single).abs() < x,
            "single-scattering limit"
        );
        // Linear in z_d: doubling a thin layer doubles the column.
        let doubled = column_radiance(b, cp, p, e, mu0, mu, 2.0 * z);
        assert!((doubled / got - 2.0).abs() < 4.0 * x);
    }

    #[test]
    fn deep_limit_is_met_exactly() {
        // Hard cases #13 and #22.
        let (b, cp, p, e, mu0, mu) = (0.05, 0.08, 0.003, 800.0, 0.9, 0.75);
        let deep = column_radiance(b, cp, p, e, mu0, mu, f64::INFINITY);
        assert_eq!(deep, b * p * e / (cp * (mu0 + mu)));
        let far = column_radiance(b, cp, p, e, mu0, mu, 1e4);
        assert!(((far - deep) / deep).abs() < 1e-12);
        // An absurd finite depth is the deep limit too, not ∞·0 = NaN.
        assert_eq!(column_radiance(b, cp, p, e, mu0, mu, 1e305), deep);
        // At x = 40 the finite result equals the deep limit to 1e-12 relative… only once
        // e^{-40} ≈ 4e-18 is below it, which it is.
        let z40 = 40.0 / (cp * (1.0 / mu0 + 1.0 / mu));
        let at40 = column_radiance(b, cp, p, e, mu0, mu, z40);
        assert!(((at40 - deep) / deep).abs() < 1e-12);
        // …and converges as e^{-x} before that.
        let z5 = 5.0 / (cp * (1.0 / mu0 + 1.0 / mu));
        let at5 = column_radiance(b, cp, p, e, mu0, mu, z5);
        assert!((((deep - at5) / deep) - (-5.0f64).exp()).abs() < 1e-12);
    }

    #[test]
    fn zenith_sun_reduces_to_corrected_eq_8() {
        // Hard case #19. With a zenith sun, γ = π − θj, μ0' = 1, entry at normal incidence,
        // exit T(θj → θi)/n²: the corrected eq. 8 is
        // N = 4 E/(n(n+1)²) · T/(1 + cosθj) · p(π − θj) · ω0/(1 − ω0F)
        //     · {1 − exp[−z c(1 − ω0F)(1 + 1/cosθj)]}.
        let n = 1.34;
        let (a, b, z, e) = (0.07353, 0.035, 8.0, 1000.0);
        let phase = PhaseFunction::beardsley_zaneveld(0.87, 0.45).unwrap();
        let c = a + b;
        let omega0 = b / c;
        let f = phase.forward_fraction();
        for view_deg in [0.0_f64, 20.0, 40.0, 60.0, 80.0] {
            let cos_i = view_deg.to_radians().cos();
            let cos_j = fresnel::refracted_cosine(cos_i, n).unwrap();
            let t_exit = fresnel::transmittance(cos_j, 1.0 / n);
            let printed_form = 4.0 * e / (n * (n + 1.0).powi(2)) * t_exit / (1.0 + cos_j)
                * phase.value(-cos_j)
                * omega0
                / (1.0 - omega0 * f)
                * (1.0 - (-z * c * (1.0 - omega0 * f) * (1.0 + 1.0 / cos_j)).exp());

            let e_below = fresnel::transmittance(1.0, n) * e;
            let c_prime = a + b * phase.backscatter_fraction();
            let below = column_radiance(b, c_prime, phase.value(-cos_j), e_below, 1.0, cos_j, z);
            let above = below * t_exit / (n * n);
            assert!(
                ((above - printed_form) / printed_form).abs() < 1e-12,
                "{view_deg}°: {above} vs {printed_form}"
            );
        }
    }

    #[test]
    fn no_scattering_means_no_column() {
        // Hard cases #14 and #15: no 0/0 from ω0 when a = b = 0 or b = 0.
        assert_eq!(column_radiance(0.0, 0.0, 0.08, 1000.0, 0.9, 0.9, 5.0), 0.0);
        assert_eq!(column_radiance(0.0, 0.3, 0.08, 1000.0, 0.9, 0.9, 5.0), 0.0);
    }

    #[test]
    fn grazing_paths_stay_finite_and_monotone() {
        // Hard case #17: as μ → 0 the path to the surface lengthens; the result stays finite
        // and moves monotonically toward its limit.
        let mut previous = None;
        for k in 0..40 {
            let mu = 10f64.powf(-(k as f64) / 4.0);
            let l = column_radiance(0.1, 0.2, 0.05, 1000.0, 0.8, mu, 3.0);
            assert!(l.is_finite() && l >= 0.0);
            if let Some(p) = previous {
                assert!(l >= p - 1e-12 * p, "not monotone at μ = {mu}");
            }
            previous = Some(l);
        }
        let l = column_radiance(0.1, 0.2, 0.05, 1000.0, 0.0, 0.0, 3.0);
        assert!(l.is_finite());
    }
}
