//! Sun glint on water rougher than the pixel: the Cox–Munk (1954) slope statistics as a
//! Beckmann microfacet BRDF with Smith masking (physics.md §6.2–6.3).
//!
//! Facet slopes (z_x, z_y) are Gaussian with total mean-square slope σ²,
//! P = exp(−(z_x² + z_y²)/σ²)/(πσ²); the facet normal h tilted by β has tan²β = z_x² + z_y²,
//! so the normal distribution is D(h) = P/cos⁴β (a Beckmann D with α² = σ²), and
//!
//!   f(ω_i, ω_o) = F(ω_i·h) D(h) G(ω_i, ω_o) / (4 μ_i μ_o),   h = normalise(ω_i + ω_o).
//!
//! The bare Cox–Munk glint formula (G = 1) diverges toward the horizon (Zeisse 1995): its
//! directional albedo exceeds 1 for grazing views. The separable Smith G of the Beckmann
//! distribution, G1(μ) = 2/(1 + erf(a) + e^{−a²}/(a√π)), a = μ/(σ√(1 − μ²)), keeps it ≤ 1
//! (hard case #29). It is here for the planned waves stage, which will hand it the unresolved
//! part of the slope variance; nothing renders with it yet.

use crate::optics::fresnel;
use glam::DVec3;
use std::f64::consts::PI;

/// Why a wind speed has no slope variance.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GlintError {
    #[error("wind speed {0} m/s: must be a finite number ≥ 0")]
    WindSpeed(f64),
    #[error("slope variance {0}: must be a finite number > 0")]
    SlopeVariance(f64),
}

/// Cox & Munk's clean-surface fit of the total mean-square slope against the wind speed U at
/// 12.5 m, σ² = 0.003 + 5.12·10⁻³ U (valid for about 1–14 m/s).
///
/// Calm water (U = 0) gets the fit's intercept, σ² = 0.003 (3.1° rms slope), not a mirror:
/// Cox and Munk never saw a glassy sea, and a mirror is the flat-surface sun disk of
/// `sky::sun`, which the renderer uses where the surface is resolved. Negative or non-finite
/// speeds are refused.
pub fn cox_munk_slope_variance(wind_speed_m_s: f64) -> Result<f64, GlintError> {
    if !wind_speed_m_s.is_finite() || wind_speed_m_s < 0.0 {
        return Err(GlintError::WindSpeed(wind_speed_m_s));
    }
    Ok(0.003 + 5.12e-3 * wind_speed_m_s)
}

/// The glint BRDF of a water surface with total mean-square slope σ².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlintBrdf {
    slope_variance: f64,
    /// Relative refractive index water/air (for the facets' Fresnel reflectance).
    refractive_index: f64,
}

impl GlintBrdf {
    pub fn new(slope_variance: f64, refractive_index: f64) -> Result<GlintBrdf, GlintError> {
        if !(slope_variance.is_finite() && slope_variance > 0.0) {
            return Err(GlintError::SlopeVariance(slope_variance));
        }
        Ok(GlintBrdf {
            slope_variance,
            refractive_index,
        })
    }

    /// D(h): the density of facet normals per solid angle, ∫ D cos β dω = 1.
    pub fn normal_distribution(&self, cos_tilt: f64) -> f64 {
        if cos_tilt <= 0.0 {
            return 0.0;
        }
        let cos2 = cos_tilt * cos_tilt;
        let tan2 = (1.0 - cos2) / cos2;
        (-tan2 / self.slope_variance).exp() / (PI * self.slope_variance * cos2 * cos2)
    }

    /// Smith's masking of one direction of zenith cosine μ, for the Beckmann distribution.
    pub fn smith_masking(&self, mu: f64) -> f64 {
        smith_masking(mu, self.slope_variance)
    }

    /// f(ω_i, ω_o) in sr⁻¹, for unit directions pointing away from the surface (z up); zero
    /// when either is below the horizon.
    pub fn value(&self, incoming: DVec3, outgoing: DVec3) -> f64 {
        self.value_with_slope_density(incoming, outgoing, |slope| {
            (-slope.length_squared() / self.slope_variance).exp() / (PI * self.slope_variance)
        })
    }

    /// As [`Self::value`] with the facets' slopes distributed as `slope_density` (a density
    /// over slopes (z_x, z_y), given the slope of the facet h = (−z_x, −z_y, 1)/‖·‖ that
    /// mirrors ω_i into ω_o): D(h) = P(z)/cos⁴β. The masking keeps Smith's Gaussian form of
    /// this BRDF's slope variance.
    pub fn value_with_slope_density(
        &self,
        incoming: DVec3,
        outgoing: DVec3,
        slope_density: impl FnOnce(glam::DVec2) -> f64,
    ) -> f64 {
        let (mu_i, mu_o) = (incoming.z, outgoing.z);
        if mu_i <= 0.0 || mu_o <= 0.0 {
            return 0.0;
        }
        let half = (incoming + outgoing).normalize();
        let cos_facet = incoming.dot(half);
        let cos2 = half.z * half.z;
        let slope = glam::DVec2::new(-half.x, -half.y) / half.z;
        fresnel::reflectance(cos_facet, self.refractive_index) * slope_density(slope)
            / (cos2 * cos2)
            * self.smith_masking(mu_i)
            * self.smith_masking(mu_o)
            / (4.0 * mu_i * mu_o)
    }
}

/// Smith's masking G1 of one direction of zenith cosine μ over Beckmann facets of total
/// mean-square slope `slope_variance` (> 0).
#[inline]
pub fn smith_masking(mu: f64, slope_variance: f64) -> f64 {
    if mu <= 0.0 {
        return 0.0;
    }
    if mu >= 1.0 {
        return 1.0;
    }
    let a = mu / (slope_variance.sqrt() * (1.0 - mu * mu).sqrt());
    2.0 / (1.0 + erf(a) + (-a * a).exp() / (a * PI.sqrt()))
}

/// The error function, Abramowitz & Stegun 7.1.26 (|error| ≤ 1.5·10⁻⁷), for Smith's G.
fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let y = 1.0 - poly * (-x * x).exp();
    if x >= 0.0 { y } else { -y }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ f(ω_i, ω_o) μ_i dω_i over the upper hemisphere, by integrating over facet slopes
    /// (z = σ·t, t on a fine grid over ±7σ): dω_i μ_i f = P(z) F G (ω_o·h)/(μ_o cos β) dz.
    fn directional_albedo(
        brdf: &GlintBrdf,
        mu_o: f64,
        with_masking: bool,
        fresnel_one: bool,
    ) -> f64 {
        let sigma = brdf.slope_variance.sqrt();
        let outgoing = DVec3::new((1.0 - mu_o * mu_o).sqrt(), 0.0, mu_o);
        let steps = 700;
        let extent = 7.0;
        let dt = 2.0 * extent / steps as f64;
        let mut sum = 0.0;
        for i in 0..steps {
            for j in 0..steps {
                let (tx, ty) = (
                    -extent + (i as f64 + 0.5) * dt,
                    -extent + (j as f64 + 0.5) * dt,
                );
                let (zx, zy) = (sigma * tx, sigma * ty);
                let h = DVec3::new(-zx, -zy, 1.0).normalize();
                let cos_oh = outgoing.dot(h);
                if cos_oh <= 0.0 {
                    continue;
                }
                let incoming = 2.0 * cos_oh * h - outgoing;
                if incoming.z <= 0.0 {
                    continue;
                }
                let p = (-(tx * tx + ty * ty)).exp() / PI; // density in t
                let g = if with_masking {
                    brdf.smith_masking(incoming.z) * brdf.smith_masking(mu_o)
                } else {
                    1.0
                };
                let f = if fresnel_one {
                    1.0
                } else {
                    fresnel::reflectance(cos_oh, brdf.refractive_index)
                };
                sum += p * f * g * cos_oh / (mu_o * h.z) * dt * dt;
            }
        }
        sum
    }

    /// Hard case #29: U = 0 gives σ² = 0.003; U < 0 is refused.
    #[test]
    fn cox_munk_at_calm_and_negative_wind() {
        assert_eq!(cox_munk_slope_variance(0.0), Ok(0.003));
        assert!((cox_munk_slope_variance(10.0).unwrap() - 0.0542).abs() < 1e-12);
        assert_eq!(
            cox_munk_slope_variance(-1.0),
            Err(GlintError::WindSpeed(-1.0))
        );
        assert!(cox_munk_slope_variance(f64::NAN).is_err());
        assert!(GlintBrdf::new(0.0, 1.333).is_err());
    }

    /// Hard case #29: with Smith G the glint's directional albedo stays ≤ 1 down to grazing
    /// views, for calm to stormy wind, even with a perfect mirror per facet (F = 1); without G
    /// it exceeds 1 at grazing, the divergence Zeisse (1995) describes.
    #[test]
    fn the_glint_albedo_stays_below_one_toward_the_horizon() {
        for wind in [0.0, 5.0, 15.0] {
            let brdf = GlintBrdf::new(cox_munk_slope_variance(wind).unwrap(), 1.333).unwrap();
            for mu_o in [1.0, 0.5, 0.2, 0.05, 0.01, 0.002] {
                let a = directional_albedo(&brdf, mu_o, true, true);
                assert!(a <= 1.0 + 1e-3, "U {wind}, μ_o {mu_o}: albedo {a}");
                let with_fresnel = directional_albedo(&brdf, mu_o, true, false);
                assert!(with_fresnel <= a);
            }
        }
        let rough = GlintBrdf::new(cox_munk_slope_variance(15.0).unwrap(), 1.333).unwrap();
        assert!(directional_albedo(&rough, 0.01, false, true) > 1.2);
    }

    /// Near nadir, where masking is negligible, a mirror-facet surface reflects everything:
    /// the slope density integrates to one.
    #[test]
    fn a_mirror_facet_surface_reflects_all_light_seen_from_above() {
        let brdf = GlintBrdf::new(0.003, 1.333).unwrap();
        let a = directional_albedo(&brdf, 1.0, true, true);
        assert!((a - 1.0).abs() < 2e-3, "{a}");
    }

    /// Smith's exact identity for a masking function derived from its distribution:
    /// ∫ G1(ω_o) ⟨ω_o·h⟩ D(h) dω_h = μ_o for every μ_o — the projected facet area seen from
    /// ω_o equals the projected macro-surface. Integrated over the hemisphere of normals with
    /// `normal_distribution` itself (not the slope density), so it checks D's cos⁴ and G1
    /// against each other.
    #[test]
    fn smith_masking_and_the_distribution_satisfy_the_projected_area_identity() {
        for variance in [0.003, 0.03, 0.1] {
            let brdf = GlintBrdf::new(variance, 1.333).unwrap();
            for mu_o in [1.0, 0.7, 0.3, 0.1, 0.02] {
                let outgoing = DVec3::new((1.0f64 - mu_o * mu_o).sqrt(), 0.0, mu_o);
                // Normals by tilt β (fine near 0, where D peaks) and azimuth.
                let (n_beta, n_phi) = (1200, 360);
                let beta_max = (8.0 * variance.sqrt()).atan().min(PI / 2.0);
                let (d_beta, d_phi) = (beta_max / n_beta as f64, 2.0 * PI / n_phi as f64);
                let mut sum = 0.0;
                for i in 0..n_beta {
                    let beta = (i as f64 + 0.5) * d_beta;
                    let (sb, cb) = beta.sin_cos();
                    for j in 0..n_phi {
                        let phi = (j as f64 + 0.5) * d_phi;
                        let h = DVec3::new(sb * phi.cos(), sb * phi.sin(), cb);
                        let projected = outgoing.dot(h).max(0.0);
                        sum += projected * brdf.normal_distribution(cb) * sb * d_beta * d_phi;
                    }
                }
                let lhs = brdf.smith_masking(mu_o) * sum;
                assert!(
                    (lhs - mu_o).abs() < 2e-3 * mu_o.max(0.05),
                    "σ² {variance}, μ_o {mu_o}: {lhs}"
                );
            }
        }
    }

    /// `value()` integrated over incoming directions (a plain hemisphere grid, not slope
    /// space) gives the same directional albedo as the slope-space integral.
    #[test]
    fn the_brdf_integrates_to_the_slope_space_albedo() {
        let brdf = GlintBrdf::new(0.05, 1.333).unwrap();
        for mu_o in [0.9, 0.5] {
            let outgoing = DVec3::new((1.0f64 - mu_o * mu_o).sqrt(), 0.0, mu_o);
            let (n_theta, n_phi) = (1500, 720);
            let (d_theta, d_phi) = (PI / 2.0 / n_theta as f64, 2.0 * PI / n_phi as f64);
            let mut direct = 0.0;
            for i in 0..n_theta {
                let theta = (i as f64 + 0.5) * d_theta;
                let (st, ct) = theta.sin_cos();
                for j in 0..n_phi {
                    let phi = (j as f64 + 0.5) * d_phi;
                    let incoming = DVec3::new(st * phi.cos(), st * phi.sin(), ct);
                    direct += brdf.value(incoming, outgoing) * ct * st * d_theta * d_phi;
                }
            }
            let slope_space = directional_albedo(&brdf, mu_o, true, false);
            assert!(
                (direct / slope_space - 1.0).abs() < 5e-3,
                "μ_o {mu_o}: {direct} against {slope_space}"
            );
        }
    }

    #[test]
    fn smith_masking_has_its_known_values() {
        // a = μ/(σ√(1 − μ²)) = 1: G1 = 2/(1 + erf 1 + e^{−1}/√π) = 0.97548.
        let brdf = GlintBrdf::new(0.04, 1.333).unwrap();
        let mu = 0.2 / (1.0f64 + 0.04).sqrt();
        assert!((brdf.smith_masking(mu) - 0.975_48).abs() < 2e-5);
        assert_eq!(brdf.smith_masking(1.0), 1.0);
        assert_eq!(brdf.smith_masking(0.0), 0.0);
    }

    #[test]
    fn erf_matches_known_values() {
        for (x, e) in [
            (0.0, 0.0),
            (0.5, 0.520_499_877_8),
            (1.0, 0.842_700_792_9),
            (2.0, 0.995_322_265_0),
        ] {
            assert!((erf(x) - e).abs() < 2e-7 && (erf(-x) + e).abs() < 2e-7);
        }
    }
}
