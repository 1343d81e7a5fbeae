//! Sky and sun radiance: pure functions of direction, per frame.

pub mod cie;
pub mod colour;
pub mod glint;
pub mod rough_reflection;
pub mod solar_position;
pub mod sun;

use crate::radiometry::{Irradiance, Radiance, Rgb};
use cie::CieDistribution;
use colour::SkyColour;
use glam::DVec3;

/// A CIE sky with an absolute zenith luminance and a colour model.
#[derive(Clone, Debug)]
pub struct Sky {
    distribution: CieDistribution,
    zenith_luminance_cd_m2: f64,
    colour: SkyColour,
    sun_direction: DVec3,
    /// L_z divided by the distribution's zenith value: radiance = this × unnormalised(θ, γ).
    scale: f64,
    /// The radiance is the product of a function of the zenith angle and one of the angle
    /// from the sun (the CIE forms are gradation × indicatrix), so both are tabulated: the
    /// lookup is two linear interpolations instead of an acos and two exps, which matters
    /// where the water reflects the sky through its glint lobe (eight lookups a pixel).
    /// `by_zenith[k]`: scale × gradation × colour at cosθ = k/(N − 1).
    by_zenith: Vec<Rgb>,
    /// `toward_sun[k]`: the indicatrix at u = √(1 − cosγ) = k/(N − 1), for cosγ ≥ 0: γ is
    /// smooth in u (γ ≈ √2·u near the sun, where the circumsolar peak e^(−3γ) is steep),
    /// not in cosγ.
    toward_sun: Vec<f64>,
    /// `away_from_sun[k]`: the same at v = √(1 + cosγ) = k/(N − 1), for cosγ < 0, the
    /// coordinate in which γ is smooth near the anti-sun.
    away_from_sun: Vec<f64>,
}

/// Nodes of the sky's tables: their linear interpolation is within 10⁻⁶ of the formulas over
/// the whole sphere of directions (tested).
const SKY_NODES: usize = 4097;

impl Sky {
    pub fn from_zenith_luminance(
        distribution: CieDistribution,
        zenith_luminance_cd_m2: f64,
        colour: SkyColour,
        sun_direction: DVec3,
    ) -> Sky {
        let scale = zenith_luminance_cd_m2
            / distribution.zenith_value(sun_direction.z.clamp(-1.0, 1.0).acos());
        let last = (SKY_NODES - 1) as f64;
        let by_zenith = (0..SKY_NODES)
            .map(|k| {
                let cos_theta = k as f64 / last;
                colour.at(cos_theta) * (scale * distribution.gradation(cos_theta))
            })
            .collect();
        let indicatrix = |cos_gamma: f64| {
            let cos_gamma = cos_gamma.clamp(-1.0, 1.0);
            distribution.indicatrix(cos_gamma.acos(), cos_gamma)
        };
        let toward_sun = (0..SKY_NODES)
            .map(|k| {
                let u = k as f64 / last;
                indicatrix(1.0 - u * u)
            })
            .collect();
        let away_from_sun = (0..SKY_NODES)
            .map(|k| {
                let v = k as f64 / last;
                indicatrix(v * v - 1.0)
            })
            .collect();
        Sky {
            distribution,
            zenith_luminance_cd_m2,
            colour,
            sun_direction,
            scale,
            by_zenith,
            toward_sun,
            away_from_sun,
        }
    }

    /// L_z from the diffuse horizontal illuminance E_h = L_z ∫(L/L_z) cosθ dω (physics.md §5.4).
    pub fn from_horizontal_illuminance(
        distribution: CieDistribution,
        horizontal_illuminance_lux: f64,
        colour: SkyColour,
        sun_direction: DVec3,
    ) -> Sky {
        let sun_zenith = sun_direction.z.clamp(-1.0, 1.0).acos();
        let factor = distribution.horizontal_illuminance_factor(sun_zenith);
        Sky::from_zenith_luminance(
            distribution,
            horizontal_illuminance_lux / factor,
            colour,
            sun_direction,
        )
    }

    pub fn zenith_luminance_cd_m2(&self) -> f64 {
        self.zenith_luminance_cd_m2
    }

    /// Radiance arriving from `direction` (unit, pointing toward the sky element). Directions
    /// below the horizon see the horizon's radiance.
    ///
    /// Always inlined: the glint lobe looks up the sky eight times per water pixel, and the
    /// lookups, short chains of a square root and two table reads, overlap only when inlined
    /// (the 1080p lake-wind frame's lobes took 106 ms instead of 147).
    #[inline(always)]
    pub fn radiance(&self, direction: DVec3) -> Radiance {
        let last = (SKY_NODES - 1) as f64;
        let lerp = |x: f64| {
            let k = (x as usize).min(SKY_NODES - 2);
            (k, x - k as f64)
        };
        let (k, f) = lerp(direction.z.clamp(0.0, 1.0) * last);
        let by_zenith = self.by_zenith[k] * (1.0 - f) + self.by_zenith[k + 1] * f;
        let cos_gamma = direction.dot(self.sun_direction).clamp(-1.0, 1.0);
        let (table, x) = if cos_gamma >= 0.0 {
            (&self.toward_sun, (1.0 - cos_gamma).sqrt())
        } else {
            (&self.away_from_sun, (1.0 + cos_gamma).sqrt())
        };
        let (j, g) = lerp(x.min(1.0) * last);
        let indicatrix = table[j] * (1.0 - g) + table[j + 1] * g;
        Radiance(by_zenith * indicatrix)
    }

    /// As [`Self::radiance`], by the formulas instead of the tables.
    pub fn radiance_by_formula(&self, direction: DVec3) -> Radiance {
        let cos_gamma = direction.dot(self.sun_direction).clamp(-1.0, 1.0);
        let luminance = self.scale
            * self
                .distribution
                .unnormalised(direction.z, cos_gamma.acos(), cos_gamma);
        Radiance(self.colour.at(direction.z) * luminance)
    }

    /// Sky irradiance on a plane of unit normal `normal`, by the isotropic view-factor
    /// approximation E_h (1 + n_z)/2. Used for the Lambertian shore and buildings only; the
    /// water integrates the sky exactly (optics::sky_light).
    pub fn irradiance_on(&self, normal: DVec3, horizontal: Irradiance) -> Irradiance {
        horizontal * (0.5 * (1.0 + normal.z.clamp(-1.0, 1.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::quadrature::GaussLegendre;

    /// The tables against the formulas, for every distribution and three suns, over a dense
    /// set of directions on the whole sphere (those below the horizon see the horizon's
    /// gradation, at their own angle from the sun), and at the sun, the anti-sun and
    /// cosγ = 0, where the two indicatrix tables meet.
    #[test]
    fn the_tables_give_the_formulas() {
        let mut skies = vec![CieDistribution::Clear, CieDistribution::Overcast];
        skies.extend((1..=15).map(|t| CieDistribution::general(t).unwrap()));
        for zenith in [0.2, 0.9, 1.5] {
            let sun = sun::direction_from_angles(zenith, 2.0);
            let across = sun.any_orthonormal_vector();
            for &distribution in &skies {
                let sky = Sky::from_zenith_luminance(
                    distribution,
                    5_000.0,
                    SkyColour::new(20_000.0, 8_000.0),
                    sun,
                );
                let mut directions: Vec<DVec3> = vec![sun, -sun, across];
                for i in 0..=300 {
                    let z = -1.0 + 2.0 * i as f64 / 300.0;
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    directions.extend((0..360).map(|j| {
                        let phi = j as f64 * std::f64::consts::TAU / 360.0;
                        DVec3::new(r * phi.cos(), r * phi.sin(), z)
                    }));
                }
                // A fine ring about the anti-sun, where γ changes fastest with cosγ.
                for k in 1..=200 {
                    let angle = k as f64 * 1e-4;
                    directions.push((-sun * angle.cos() + across * angle.sin()).normalize());
                }
                let mut worst: f64 = 0.0;
                for d in directions {
                    let (a, b) = (sky.radiance(d), sky.radiance_by_formula(d));
                    for c in 0..3 {
                        worst = worst.max((a.0.0[c] / b.0.0[c] - 1.0).abs());
                    }
                }
                assert!(
                    worst < 1e-6,
                    "{distribution:?}, sun zenith {zenith}: {worst}"
                );
            }
        }
    }

    #[test]
    fn horizontal_illuminance_round_trips() {
        let sun = sun::direction_from_angles(0.6, 2.0);
        let sky = Sky::from_horizontal_illuminance(
            CieDistribution::Clear,
            20_000.0,
            SkyColour::new(6504.0, 6504.0),
            sun,
        );
        // Integrate the luminance back by an independent quadrature.
        let rule = GaussLegendre::new(40);
        let n_phi = 200;
        let e: f64 = rule.integrate(0.0, 1.0, |ct| {
            let st = (1.0 - ct * ct).sqrt();
            (0..n_phi)
                .map(|k| {
                    let phi = (k as f64 + 0.5) * std::f64::consts::TAU / n_phi as f64;
                    let d = DVec3::new(st * phi.cos(), st * phi.sin(), ct);
                    sky.radiance(d).0.luminance()
                })
                .sum::<f64>()
                * ct
                * std::f64::consts::TAU
                / n_phi as f64
        });
        assert!((e / 20_000.0 - 1.0).abs() < 2e-3, "{e}");
    }
}
