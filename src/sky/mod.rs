//! Sky and sun radiance: pure functions of direction, per frame.

pub mod cie;
pub mod colour;
pub mod glint;
pub mod sun;

use crate::radiometry::{Irradiance, Radiance};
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
}

impl Sky {
    pub fn from_zenith_luminance(
        distribution: CieDistribution,
        zenith_luminance_cd_m2: f64,
        colour: SkyColour,
        sun_direction: DVec3,
    ) -> Sky {
        Sky {
            distribution,
            zenith_luminance_cd_m2,
            colour,
            sun_direction,
            scale: zenith_luminance_cd_m2
                / distribution.zenith_value(sun_direction.z.clamp(-1.0, 1.0).acos()),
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
    #[inline]
    pub fn radiance(&self, direction: DVec3) -> Radiance {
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
