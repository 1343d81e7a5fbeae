//! Everything about the light that is the same for every pixel of a frame, computed once:
//! the sun, the sky, the refracted sun and sky light below the surface, the water's optics.

use crate::numeric::quadrature::GaussLegendre;
use crate::optics::model::WaterModel;
use crate::optics::sky_light::{RefractedSkyLight, SkyLightAtDepth, SkyLightMethod};
use crate::optics::{fresnel, water::WaterOptics};
use crate::radiometry::{Irradiance, Radiance, Rgb};
use crate::scene::{Scene, SkyBrightness};
use crate::sky::{Sky, cie::CieDistribution, colour::SkyColour, sun::Sun};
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
    /// Refracted sun direction of propagation (downward, unit), and μ0′ = its cosine with
    /// the downward vertical.
    pub sun_refracted: DVec3,
    pub mu_sun_refracted: f64,
    /// E_d,sun(0⁻) = T(θ0) E⊥ μ0 on the horizontal plane below the surface.
    pub sun_irradiance_below: Irradiance,
    pub sky_below: RefractedSkyLight,
    /// The exact sky terms collapsed for the scene's one bottom depth, when it has one.
    pub sky_at_depth: Option<SkyLightAtDepth>,
    /// Sun irradiance reaching the bottom at the scene's one depth, when it has one.
    pub sun_at_constant_depth: Option<(f64, Rgb)>,
    pub model: WaterModel,
    pub sky_method: SkyLightMethod,
    /// Terms the frame skips, and why (reported with `--explain`).
    pub notes: Vec<String>,
}

impl FrameLighting {
    /// The frame of a scene file.
    pub fn new(scene: &Scene) -> FrameLighting {
        let sun = Sun::new(
            scene.sun.zenith_deg.to_radians(),
            scene.sun.azimuth_deg.to_radians(),
            scene.sun.normal_illuminance_lux,
            scene.sun.cct_k,
        );
        let colour = SkyColour::new(scene.sky.zenith_cct_k, scene.sky.horizon_cct_k);
        let sky = match scene.sky.distribution {
            None => {
                Sky::from_zenith_luminance(CieDistribution::Overcast, 0.0, colour, sun.direction())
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
        FrameLighting::from_parts(
            sun,
            sky,
            scene.water.optics(),
            scene.bottom.albedo,
            Some(scene.bottom.depth_m),
            scene.water.model,
            scene.water.sky_light,
        )
    }

    /// A frame from its physical parts. `constant_depth_m` is the bottom depth when every
    /// water sample has the same one (the sky tables are then collapsed for it).
    pub fn from_parts(
        sun: Sun,
        sky: Sky,
        water: WaterOptics,
        bottom_albedo: Rgb,
        constant_depth_m: Option<f64>,
        model: WaterModel,
        sky_method: SkyLightMethod,
    ) -> FrameLighting {
        let mut notes = Vec::new();
        if !sun.is_above_horizon() {
            notes.push(
                "the sun is below the horizon: no direct sun, no sun in reflections".to_owned(),
            );
        }
        if sky.zenith_luminance_cd_m2() == 0.0 {
            notes.push("black sky: no sky light, no sky in reflections".to_owned());
        }
        if constant_depth_m.is_some_and(f64::is_infinite) {
            notes.push("the bottom is infinitely deep: the bottom term is skipped".to_owned());
        }
        if model == WaterModel::Paper {
            notes.push(
                "model \"paper\": the printed equations, known to be wrong (docs/physics.md)"
                    .to_owned(),
            );
        }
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
        let sky_at_depth = match (constant_depth_m, sky_method) {
            (Some(depth), SkyLightMethod::Table) => Some(sky_below.at_depth(&water, depth)),
            _ => None,
        };
        let sun_at_constant_depth = constant_depth_m.map(|depth| {
            let c_prime = water.qss_attenuation();
            let below = sun_irradiance_below.rgb();
            let at_bottom = Rgb(std::array::from_fn(|c| {
                crate::optics::bottom::attenuated_to_depth(
                    below.0[c],
                    c_prime.0[c],
                    mu_sun_refracted,
                    depth,
                )
            }));
            (depth, at_bottom)
        });
        FrameLighting {
            sun_at_constant_depth,
            sun,
            sky_horizontal_irradiance: horizontal_irradiance(&sky),
            sky,
            water,
            bottom_albedo,
            sun_refracted,
            mu_sun_refracted,
            sun_irradiance_below,
            sky_below,
            sky_at_depth,
            model,
            sky_method,
            notes,
        }
    }

    /// Radiance arriving from `direction` (unit) with nothing in the way: sky plus sun disk.
    #[inline]
    pub fn environment(&self, direction: DVec3) -> Radiance {
        self.sky.radiance(direction) + self.sun.disk_radiance(direction)
    }

    /// E_d(0⁺): sun and sky irradiance on the horizontal plane above the water.
    pub fn irradiance_above(&self) -> Irradiance {
        self.sun.irradiance_on(DVec3::Z) + self.sky_horizontal_irradiance
    }

    /// E_d(0⁻): sun and sky irradiance on the horizontal plane below the surface.
    pub fn irradiance_below(&self) -> Irradiance {
        self.sun_irradiance_below + self.sky_below.irradiance_below()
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
