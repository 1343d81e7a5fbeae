//! CIE sky luminance distributions, relative to the zenith (physics.md §5).
//!
//! These are the distributions the paper takes sky light from (its ref. [15], Nishita &
//! Nakamae 1986): the CIE standard clear sky, the Moon–Spencer overcast sky, and the 15 types
//! of the CIE general sky (ISO 15469:2004 / CIE S 011/E:2003, parameters of Darula & Kittler
//! 2002). They give L(θ, γ)/L_z only; the zenith luminance comes from the horizontal
//! illuminance (`Sky::from_horizontal_illuminance`) and the colour from `colour`.

use std::f64::consts::{FRAC_PI_2, PI};

/// A CIE relative sky luminance distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CieDistribution {
    /// CIE 1973 standard clear sky (Kittler), the form of Radiance's `skybright.cal`.
    Clear,
    /// CIE standard overcast sky (Moon & Spencer 1942): L/L_z = (1 + 2cosθ)/3.
    Overcast,
    /// CIE general sky: gradation φ(θ) = 1 + a·exp(b/cosθ), indicatrix
    /// f(γ) = 1 + c[exp(dγ) − exp(dπ/2)] + e·cos²γ.
    General {
        sky_type: u8,
        a: f64,
        b: f64,
        c: f64,
        d: f64,
        e: f64,
    },
}

/// Gradation groups I–VI: (a, b).
const GRADATION: [(f64, f64); 6] = [
    (4.0, -0.70),
    (1.1, -0.8),
    (0.0, -1.0),
    (-1.0, -0.55),
    (-1.0, -0.32),
    (-1.0, -0.15),
];

/// Indicatrix groups 1–6: (c, d, e).
const INDICATRIX: [(f64, f64, f64); 6] = [
    (0.0, -1.0, 0.0),
    (2.0, -1.5, 0.15),
    (5.0, -2.5, 0.30),
    (10.0, -3.0, 0.45),
    (16.0, -3.0, 0.30),
    (24.0, -2.8, 0.15),
];

/// Sky types 1–15 as (gradation group, indicatrix group), both counted from 1.
const GENERAL_TYPES: [(usize, usize); 15] = [
    (1, 1),
    (1, 2),
    (2, 1),
    (2, 2),
    (3, 1),
    (3, 2),
    (3, 3),
    (3, 4),
    (4, 2),
    (4, 3),
    (4, 4),
    (5, 4),
    (5, 5),
    (6, 5),
    (6, 6),
];

/// The sky names of scene files and of `--sky`.
pub const SKY_NAMES: &str = "\"black\", \"cie-clear\", \"cie-overcast\" or \"cie-1\" … \"cie-15\"";

impl CieDistribution {
    /// The sky named `name` ([`SKY_NAMES`]): `Some(None)` is the black sky, `None` an
    /// unknown name.
    pub fn from_name(name: &str) -> Option<Option<CieDistribution>> {
        match name {
            "black" => Some(None),
            "cie-clear" => Some(Some(CieDistribution::Clear)),
            "cie-overcast" => Some(Some(CieDistribution::Overcast)),
            other => other
                .strip_prefix("cie-")
                .and_then(|n| n.parse::<u8>().ok())
                .and_then(CieDistribution::general)
                .map(Some),
        }
    }

    /// Whether this is an overcast sky: Moon–Spencer, or a general type 1–5.
    pub fn is_overcast(&self) -> bool {
        matches!(self, CieDistribution::Overcast)
            || matches!(self, CieDistribution::General { sky_type, .. } if *sky_type <= 5)
    }

    /// The default diffuse horizontal illuminance [lux] of a sky: 20 000 overcast, 15 000
    /// otherwise, 0 for the black sky.
    pub fn default_horizontal_illuminance_lux(sky: Option<CieDistribution>) -> f64 {
        match sky {
            None => 0.0,
            Some(d) if d.is_overcast() => 20_000.0,
            Some(_) => 15_000.0,
        }
    }

    /// The CIE general sky of type 1–15, or `None` for any other number.
    pub fn general(sky_type: u8) -> Option<CieDistribution> {
        let (g, i) = *GENERAL_TYPES.get((sky_type as usize).checked_sub(1)?)?;
        let (a, b) = GRADATION[g - 1];
        let (c, d, e) = INDICATRIX[i - 1];
        Some(CieDistribution::General {
            sky_type,
            a,
            b,
            c,
            d,
            e,
        })
    }

    /// L(θ, γ)/L_z for a sky element at zenith cosine `cos_theta`, at angle `gamma` [rad] from
    /// the sun, with the sun at zenith angle `sun_zenith` [rad]. Directions below the horizon
    /// (cosθ ≤ 0, where the formulas are undefined) take the horizon value.
    pub fn relative_luminance(&self, cos_theta: f64, gamma: f64, sun_zenith: f64) -> f64 {
        self.unnormalised(cos_theta, gamma, gamma.cos()) / self.zenith_value(sun_zenith)
    }

    /// The distribution before division by its zenith value: indicatrix(γ) × gradation(θ).
    /// `cos_gamma` must be cos(`gamma`); both are passed because each form needs one.
    #[inline]
    pub fn unnormalised(&self, cos_theta: f64, gamma: f64, cos_gamma: f64) -> f64 {
        self.indicatrix(gamma, cos_gamma) * self.gradation(cos_theta)
    }

    /// The gradation φ(θ): how the luminance varies with the zenith angle alone. Directions
    /// below the horizon take the horizon's value.
    #[inline]
    pub fn gradation(&self, cos_theta: f64) -> f64 {
        let cos_theta = cos_theta.clamp(0.0, 1.0);
        match *self {
            CieDistribution::Clear if cos_theta > 0.0 => 1.0 - (-0.32 / cos_theta).exp(),
            CieDistribution::Overcast => (1.0 + 2.0 * cos_theta) / 3.0,
            CieDistribution::General { a, b, .. } if cos_theta > 0.0 => {
                1.0 + a * (b / cos_theta).exp()
            }
            CieDistribution::Clear | CieDistribution::General { .. } => 1.0,
        }
    }

    /// The indicatrix f(γ): how the luminance varies with the angle γ from the sun alone.
    /// `cos_gamma` must be cos(`gamma`).
    #[inline]
    pub fn indicatrix(&self, gamma: f64, cos_gamma: f64) -> f64 {
        match *self {
            CieDistribution::Clear => {
                0.91 + 10.0 * (-3.0 * gamma).exp() + 0.45 * cos_gamma * cos_gamma
            }
            CieDistribution::Overcast => 1.0,
            CieDistribution::General { c, d, e, .. } => {
                1.0 + c * ((d * gamma).exp() - (d * FRAC_PI_2).exp()) + e * cos_gamma * cos_gamma
            }
        }
    }

    /// The unnormalised value at the zenith, for the sun at zenith angle `sun_zenith` [rad].
    pub fn zenith_value(&self, sun_zenith: f64) -> f64 {
        self.unnormalised(1.0, sun_zenith, sun_zenith.cos())
    }

    /// ∫ (L/L_z) cosθ dω over the upper hemisphere, so that E_h = L_z × this. Gauss–Legendre
    /// in cosθ, and the periodic trapezoid rule (spectrally accurate) in azimuth.
    pub fn horizontal_illuminance_factor(&self, sun_zenith: f64) -> f64 {
        let rule = crate::numeric::quadrature::GaussLegendre::new(48);
        let azimuths = 128;
        let d_phi = 2.0 * PI / azimuths as f64;
        let sun = glam::DVec3::new(sun_zenith.sin(), 0.0, sun_zenith.cos());
        rule.integrate(0.0, 1.0, |ct| {
            let st = (1.0 - ct * ct).max(0.0).sqrt();
            let ring: f64 = (0..azimuths)
                .map(|k| {
                    let phi = k as f64 * d_phi;
                    let dir = glam::DVec3::new(st * phi.cos(), st * phi.sin(), ct);
                    let gamma = dir.dot(sun).clamp(-1.0, 1.0).acos();
                    self.relative_luminance(ct, gamma, sun_zenith)
                })
                .sum();
            ring * d_phi * ct
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_distribution_is_one_at_the_zenith() {
        // Hard cases #25 and #27. The zenith is approached as the renderer meets it: a
        // direction a microradian from the zenith at several azimuths, its angle to the sun
        // from the dot product of the two vectors (not the sun's zenith angle handed in), so
        // a normalisation by the wrong angle, or a direction-dependent one, shows.
        for zs_deg in [0.0_f64, 30.0, 60.0, 85.0] {
            let zs = zs_deg.to_radians();
            let sun = glam::DVec3::new(zs.sin(), 0.0, zs.cos());
            let mut skies = vec![CieDistribution::Clear, CieDistribution::Overcast];
            skies.extend((1..=15).map(|t| CieDistribution::general(t).unwrap()));
            for sky in skies {
                for k in 0..8 {
                    let (theta, phi) = (1e-6_f64, k as f64 * PI / 4.0);
                    let dir = glam::DVec3::new(
                        theta.sin() * phi.cos(),
                        theta.sin() * phi.sin(),
                        theta.cos(),
                    );
                    let gamma = dir.dot(sun).clamp(-1.0, 1.0).acos();
                    let l = sky.relative_luminance(dir.z, gamma, zs);
                    assert!(
                        (l - 1.0).abs() < 1e-5,
                        "{sky:?} at Zs = {zs_deg}°, azimuth {phi}: {l}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_zenith_normalisation_is_the_standards() {
        // ISO 15469:2004 / CIE S 011, eq. (1): L_z ∝ φ(0)·f(Z_s), written out here with the
        // standard's parameters for three types rather than through the tables above:
        // type 1 (a, b, c, d, e) = (4, −0.7, 0, −1, 0), type 7 (0, −1, 5, −2.5, 0.3),
        // type 12 (−1, −0.32, 10, −3, 0.45); and Kittler's clear sky,
        // φ(0) = 1 − e^(−0.32), f(Z_s) = 0.91 + 10 e^(−3 Z_s) + 0.45 cos² Z_s.
        let general = |(a, b, c, d, e): (f64, f64, f64, f64, f64), zs: f64| {
            (1.0 + a * f64::exp(b))
                * (1.0 + c * ((d * zs).exp() - (d * FRAC_PI_2).exp()) + e * zs.cos().powi(2))
        };
        for zs_deg in [0.0_f64, 30.0, 60.0, 85.0] {
            let zs = zs_deg.to_radians();
            for (t, parameters) in [
                (1, (4.0, -0.7, 0.0, -1.0, 0.0)),
                (7, (0.0, -1.0, 5.0, -2.5, 0.3)),
                (12, (-1.0, -0.32, 10.0, -3.0, 0.45)),
            ] {
                let got = CieDistribution::general(t).unwrap().zenith_value(zs);
                let want = general(parameters, zs);
                assert!(
                    (got - want).abs() < 1e-12 * want,
                    "type {t}, Zs = {zs_deg}°: {got} vs {want}"
                );
            }
            let kittler = (1.0 - f64::exp(-0.32))
                * (0.91 + 10.0 * (-3.0 * zs).exp() + 0.45 * zs.cos().powi(2));
            let got = CieDistribution::Clear.zenith_value(zs);
            assert!(
                (got - kittler).abs() < 1e-12 * kittler,
                "{got} vs {kittler}"
            );
        }
    }

    #[test]
    fn clear_sky_is_finite_at_the_horizon_and_clamped_below() {
        let zs = 40f64.to_radians();
        let at_horizon = CieDistribution::Clear.relative_luminance(0.0, 1.0, zs);
        assert!(at_horizon.is_finite() && at_horizon > 0.0);
        let just_above = CieDistribution::Clear.relative_luminance(1e-12, 1.0, zs);
        assert!((at_horizon - just_above).abs() < 1e-9);
        assert_eq!(
            CieDistribution::Clear.relative_luminance(-0.5, 1.0, zs),
            at_horizon
        );
    }

    #[test]
    fn overcast_horizontal_illuminance_is_seven_pi_over_nine() {
        // Hard case #26: ∫ L cosθ dω = 2.4435 L_z (7π/9).
        let factor = CieDistribution::Overcast.horizontal_illuminance_factor(0.5);
        assert!((factor - 7.0 * PI / 9.0).abs() < 1e-6, "{factor}");
    }

    #[test]
    fn general_type_5_is_uniform_and_gradation_is_one_at_the_horizon() {
        // Hard case #27: type 5 constant; φ(90°) = 1.
        let uniform = CieDistribution::general(5).unwrap();
        for (ct, g) in [(1.0, 0.2), (0.5, 1.5), (0.01, 3.0)] {
            assert!((uniform.relative_luminance(ct, g, 0.7) - 1.0).abs() < 1e-14);
        }
        let factor = uniform.horizontal_illuminance_factor(0.7);
        assert!((factor - PI).abs() < 1e-10);
        for (a, b) in GRADATION {
            let phi_horizon = 1.0 + a * (b / 1e-300_f64).exp();
            assert_eq!(phi_horizon, 1.0);
        }
    }

    #[test]
    fn unknown_general_types_are_refused() {
        assert!(CieDistribution::general(0).is_none());
        assert!(CieDistribution::general(16).is_none());
    }

    #[test]
    fn clear_sky_brightens_toward_the_sun() {
        let zs = 45f64.to_radians();
        let near_sun = CieDistribution::Clear.relative_luminance(zs.cos(), 0.05, zs);
        let away = CieDistribution::Clear.relative_luminance(zs.cos(), 2.5, zs);
        assert!(near_sun > 5.0 * away);
    }
}
