//! Everything about the light that is the same for every pixel of a frame, computed once:
//! the sun, the sky, the refracted sun and sky light below the surface, the water's optics.

use crate::numeric::quadrature::GaussLegendre;
use crate::optics::{fresnel, sky_light::RefractedSkyLight, water::WaterOptics};
use crate::radiometry::{Irradiance, Radiance, Rgb};
use crate::scene::{Scene, SkyBrightness};
use crate::sky::{Sky, colour::SkyColour, sun::Sun};
use glam::DVec3;

/// Per-frame lighting and water constants.
#[derive(Clone, Debug)]
pub struct FrameLighting {
    pub sun: Sun,
    pub sky: Sky,
    /// Diffuse sky irradiance on a horizontal plane above the water.
    pub sky_horizontal_irradiance: Irradiance,
    pub water: WaterOptics,
    pub bottom_albedo: Rgb,
    /// Refracted sun direction of propagation (downward, unit), and μ0' = its cosine with
    /// the downward vertical.
    pub sun_refracted: DVec3,
    pub mu_sun_refracted: f64,
    /// E_d,sun(0⁻) = T(θ0) E⊥ μ0 on the horizontal plane below the surface.
    pub sun_irradiance_below: Irradiance,
    pub sky_below: RefractedSkyLight,
    /// Terms the frame skips, and why (reported with `--explain`).
    pub notes: Vec<String>,
}

impl FrameLighting {
    pub fn new(scene: &Scene) -> FrameLighting {
        let mut notes = Vec::new();
        let sun = Sun::new(
            scene.sun.zenith_deg.to_radians(),
            scene.sun.azimuth_deg.to_radians(),
            scene.sun.normal_illuminance_lux,
            scene.sun.cct_k,
        );
        if !sun.is_above_horizon() {
            notes.push("the sun is below the horizon: no direct sun, no glitter".to_owned());
        }
        let colour = SkyColour::new(scene.sky.zenith_cct_k, scene.sky.horizon_cct_k);
        let sky = match scene.sky.distribution {
            None => {
                notes.push("black sky: no sky light".to_owned());
                Sky::from_zenith_luminance(
                    crate::sky::cie::CieDistribution::Overcast,
                    0.0,
                    colour,
                    sun.direction(),
                )
            }
            Some(d) => match scene.sky.brightness {
                SkyBrightness::ZenithLuminanceCdM2(l) => {
                    Sky::from_zenith_luminance(d, l, colour, sun.direction())
                }
                SkyBrightness::HorizontalIlluminanceLux(e) => {
                    Sky::from_horizontal_illuminance(d, e, colour, sun.direction())
                }
            },
        };
        let water = scene.water.optics();
        let n = water.refractive_index();
        let mu0 = sun.direction().z;
        let (sun_refracted, mu_sun_refracted, sun_irradiance_below) = if mu0 > 0.0 {
            let cos_refracted =
                fresnel::refracted_cosine(mu0, n).expect("air to water never reflects totally");
            let horizontal = DVec3::new(-sun.direction().x, -sun.direction().y, 0.0) / n;
            (
                DVec3::new(horizontal.x, horizontal.y, -cos_refracted),
                cos_refracted,
                sun.normal_irradiance() * (mu0 * fresnel::transmittance(mu0, n)),
            )
        } else {
            (DVec3::NEG_Z, 1.0, Irradiance::ZERO)
        };
        let sky_below = RefractedSkyLight::build(&|d| sky.radiance(d), &water, sun.direction());
        if scene.bottom.depth_m.is_infinite() {
            notes.push("bottom depth is infinite: the bottom term is skipped".to_owned());
        }
        FrameLighting {
            sun,
            sky_horizontal_irradiance: horizontal_irradiance(&sky),
            sky,
            water,
            bottom_albedo: scene.bottom.albedo,
            sun_refracted,
            mu_sun_refracted,
            sun_irradiance_below,
            sky_below,
            notes,
        }
    }

    /// Radiance arriving from `direction` (unit) with nothing in the way: sky plus sun disk.
    #[inline]
    pub fn environment(&self, direction: DVec3) -> Radiance {
        self.sky.radiance(direction) + self.sun.disk_radiance(direction)
    }
}

/// ∫ L_sky cosθ dω over the upper hemisphere, in colour.
fn horizontal_irradiance(sky: &Sky) -> Irradiance {
    let rule = GaussLegendre::new(24);
    let azimuths = 64;
    let d_phi = std::f64::consts::TAU / azimuths as f64;
    let mut total = Irradiance::ZERO;
    for (ct, w) in rule.mapped(0.0, 1.0) {
        let st = (1.0 - ct * ct).max(0.0).sqrt();
        for k in 0..azimuths {
            let phi = (k as f64 + 0.5) * d_phi;
            let d = DVec3::new(st * phi.cos(), st * phi.sin(), ct);
            total += sky.radiance(d).over_solid_angle(ct, w * d_phi);
        }
    }
    total
}
