//! The sun as a uniform disk of angular radius 0.2667° (physics.md §6.1), replacing the
//! δ(θi) of the paper's eq. 12 (erratum E5): its radiance is L = E⊥/Ω.

use super::colour::daylight_rgb;
use crate::radiometry::{Irradiance, Radiance};
use glam::DVec3;

/// Angular radius of the solar disk [rad] (0.2667°).
pub const SUN_ANGULAR_RADIUS_RAD: f64 = 4.6548e-3;

/// Ω = 2π(1 − cos r) = 6.807e-5 sr.
pub fn sun_solid_angle_sr() -> f64 {
    2.0 * std::f64::consts::PI * (1.0 - SUN_ANGULAR_RADIUS_RAD.cos())
}

/// Unit vector in the site frame (x east, y north, z up) for a zenith angle and an azimuth
/// measured from north, clockwise (toward east).
pub fn direction_from_angles(zenith_rad: f64, azimuth_from_north_rad: f64) -> DVec3 {
    let s = zenith_rad.sin();
    DVec3::new(
        s * azimuth_from_north_rad.sin(),
        s * azimuth_from_north_rad.cos(),
        zenith_rad.cos(),
    )
}

#[derive(Clone, Copy, Debug)]
pub struct Sun {
    direction: DVec3,
    normal_irradiance: Irradiance,
    radiance: Radiance,
    cos_radius: f64,
}

impl Sun {
    /// `normal_illuminance_lux` is the direct-beam illuminance on a plane facing the sun.
    pub fn new(zenith_rad: f64, azimuth_rad: f64, normal_illuminance_lux: f64, cct_k: f64) -> Sun {
        Sun::with_irradiance(
            zenith_rad,
            azimuth_rad,
            Irradiance(daylight_rgb(cct_k) * normal_illuminance_lux),
        )
    }

    /// A sun of a given beam irradiance per channel (or per spectral band of a spectral
    /// render).
    pub fn with_irradiance(
        zenith_rad: f64,
        azimuth_rad: f64,
        normal_irradiance: Irradiance,
    ) -> Sun {
        Sun {
            direction: direction_from_angles(zenith_rad, azimuth_rad),
            normal_irradiance,
            radiance: normal_irradiance.spread_over(sun_solid_angle_sr()),
            cos_radius: SUN_ANGULAR_RADIUS_RAD.cos(),
        }
    }

    /// Unit vector toward the sun.
    pub fn direction(&self) -> DVec3 {
        self.direction
    }

    pub fn is_above_horizon(&self) -> bool {
        self.direction.z > 0.0
    }

    /// E⊥, the beam's irradiance on a plane normal to it.
    pub fn normal_irradiance(&self) -> Irradiance {
        self.normal_irradiance
    }

    /// Direct irradiance on a plane with unit normal `normal`: E⊥ max(0, n·s); zero when the
    /// sun is below the horizon (hard case #18).
    pub fn irradiance_on(&self, normal: DVec3) -> Irradiance {
        if !self.is_above_horizon() {
            return Irradiance::ZERO;
        }
        self.normal_irradiance * normal.dot(self.direction).max(0.0)
    }

    /// Radiance seen looking along `direction` (unit): the disk's L = E⊥/Ω inside it, else 0.
    #[inline]
    pub fn disk_radiance(&self, direction: DVec3) -> Radiance {
        if self.is_above_horizon() && direction.dot(self.direction) >= self.cos_radius {
            self.radiance
        } else {
            Radiance::ZERO
        }
    }

    /// The mean radiance of a pixel whose share of the disk (or of its mirror image) is
    /// `covered` (`shade::sun_pixels`: the area of the pixel the disk's image covers, per unit
    /// of the pixel's solid angle): L = E⊥/Ω times it, the expectation of
    /// [`Self::disk_radiance`] over the pixel's point samples; zero below the horizon.
    #[inline]
    pub fn covered_radiance(&self, covered: f64) -> Radiance {
        if self.is_above_horizon() {
            self.radiance * covered
        } else {
            Radiance::ZERO
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solid_angle_matches_physics_md() {
        assert!((sun_solid_angle_sr() - 6.807e-5).abs() < 1e-8);
    }

    #[test]
    fn azimuth_is_from_north_clockwise() {
        let east = direction_from_angles(std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2);
        assert!((east - DVec3::X).length() < 1e-12);
        let north = direction_from_angles(std::f64::consts::FRAC_PI_2, 0.0);
        assert!((north - DVec3::Y).length() < 1e-12);
    }

    #[test]
    fn disk_integrates_back_to_the_normal_irradiance() {
        let sun = Sun::new(0.4, 1.0, 100_000.0, 5800.0);
        let e = sun.disk_radiance(sun.direction()).0 * sun_solid_angle_sr();
        assert!((e.luminance() - 100_000.0).abs() < 100.0);
        let off = direction_from_angles(0.4 + 2.0 * SUN_ANGULAR_RADIUS_RAD, 1.0);
        assert_eq!(sun.disk_radiance(off), Radiance::ZERO);
    }

    #[test]
    fn a_sun_below_the_horizon_lights_nothing() {
        let sun = Sun::new(1.7, 0.0, 100_000.0, 5800.0);
        assert_eq!(sun.irradiance_on(DVec3::Z), Irradiance::ZERO);
        assert_eq!(sun.disk_radiance(sun.direction()), Radiance::ZERO);
    }
}
