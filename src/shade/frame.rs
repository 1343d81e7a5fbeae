//! Everything about the light that is the same for every pixel of a frame, computed once:
//! the sun, the sky, the refracted sun and sky light below the surface, the water's optics.

use super::water_upward::WaterUpwardLight;
use crate::numeric::quadrature::GaussLegendre;
use crate::optics::model::WaterModel;
use crate::optics::sky_light::{RefractedSkyLight, SkyLightAtDepth, SkyLightMethod};
use crate::optics::{fresnel, water::WaterOptics};
use crate::radiometry::{Irradiance, Radiance, Rgb};
use crate::scene::{Scene, SkyBrightness};
use crate::sky::{Sky, cie::CieDistribution, colour::SkyColour, sun::Sun};
use crate::transfer::correction::{DepthCorrection, SourceCorrection};
use crate::transfer::table::WaterCorrection;
use glam::DVec3;
use std::sync::{Arc, OnceLock};

/// The radiative-transfer correction of one frame: the water's tables (solved once per
/// water, `transfer::table`), reduced per channel for the sun's refracted cosine, for each
/// sky ring, and for the effective sun.
#[derive(Clone, Debug)]
pub struct FrameMultipleScattering {
    pub table: Arc<WaterCorrection>,
    pub sun: [SourceCorrection; 3],
    /// μ0′ of each sky ring, for `sky_rings`.
    ring_cosines: Vec<f64>,
    /// Per ring (azimuth-averaged), per channel: only the sky sums of a sample whose depth
    /// is not the frame's use them (a bathymetry), so they are reduced on first use.
    sky_rings: OnceLock<Vec<[SourceCorrection; 3]>>,
    /// At the effective sun's μ̄ (azimuth-averaged), per channel.
    pub sky_effective: [SourceCorrection; 3],
    /// Everything above reduced for the scene's one depth, when it has one.
    pub at_constant_depth: Option<CorrectionAtDepth>,
}

/// The frame's correction at its one bottom depth: sun and sky-bottom factors over (μ, cos Δφ),
/// and the bottom's interreflection with the column and the surface per channel.
#[derive(Clone, Debug)]
pub struct CorrectionAtDepth {
    pub depth_m: f64,
    pub sun: [DepthCorrection; 3],
    pub sky: [DepthCorrection; 3],
    pub interreflection: Rgb,
}

impl FrameMultipleScattering {
    fn new(
        table: Arc<WaterCorrection>,
        water: &WaterOptics,
        mu_sun: f64,
        sky: &RefractedSkyLight,
        bottom_albedo: Rgb,
        constant_depth_m: Option<f64>,
    ) -> Self {
        let c_prime = water.qss_attenuation();
        let mean = sky.mean_cosine();
        let sun: [SourceCorrection; 3] = std::array::from_fn(|c| table.for_source(c, mu_sun));
        let sky_effective: [SourceCorrection; 3] =
            std::array::from_fn(|c| table.for_diffuse(c, mean.0[c]));
        let at_constant_depth = constant_depth_m.map(|depth_m| CorrectionAtDepth {
            depth_m,
            sun: std::array::from_fn(|c| table.at_depth(c, mu_sun, c_prime.0[c] * depth_m)),
            sky: std::array::from_fn(|c| {
                table
                    .at_depth(c, mean.0[c], c_prime.0[c] * depth_m)
                    .azimuth_mean()
            }),
            interreflection: Rgb(std::array::from_fn(|c| {
                table.interreflection(c, bottom_albedo.0[c], c_prime.0[c] * depth_m)
            })),
        });
        FrameMultipleScattering {
            sun,
            ring_cosines: sky.ring_cosines(),
            sky_rings: OnceLock::new(),
            sky_effective,
            at_constant_depth,
            table,
        }
    }

    /// The table reduced for each sky ring (azimuth-averaged), per channel.
    pub fn sky_rings(&self) -> &[[SourceCorrection; 3]] {
        self.sky_rings.get_or_init(|| {
            self.ring_cosines
                .iter()
                .map(|&mu0| std::array::from_fn(|c| self.table.for_diffuse(c, mu0)))
                .collect()
        })
    }

    /// The sky ring factor for `SkyLightMethod` sums; `ring` = usize::MAX is the effective sun.
    pub fn sky_column_factor(
        &self,
        water: &WaterOptics,
        channel: usize,
        ring: usize,
        mu: f64,
        depth_m: f64,
    ) -> f64 {
        let tau = water.qss_attenuation().0[channel] * depth_m;
        let correction = if ring == usize::MAX {
            &self.sky_effective[channel]
        } else {
            &self.sky_rings()[ring][channel]
        };
        correction.factors(tau, mu, 0.0).column
    }

    /// The bottom's interreflection 1/(1 − R_b ρ) for channel `c` at optical depth τ′.
    pub fn interreflection(&self, c: usize, albedo: f64, tau: f64) -> f64 {
        self.table.interreflection(c, albedo, tau)
    }
}

/// Nodes of the per-frame tables over the in-water view cosine μ ∈ [0, 1].
pub const PATH_NODES: usize = 1025;

/// The depth-dependent factors of the column and bottom terms for one depth, tabulated over
/// the view cosine μ, so a sample pays two interpolations instead of an expm1 and an exp per
/// channel. Linear interpolation on 1025 nodes keeps the column's path factor within 3e-5 of
/// the closed form for μ ≥ 0.1 (1e-6 for μ ≥ 0.66, the views of flat water), and the bottom's
/// attenuation within 1e-4 wherever it exceeds 0.01 (where it is smaller, the bottom cannot
/// be seen; both checked in the tests).
#[derive(Clone, Debug)]
pub struct ConstantDepth {
    pub depth_m: f64,
    /// Sun irradiance reaching the bottom.
    pub sun_at_bottom: Rgb,
    /// g(μ) = column_radiance(1, c′, 1, 1, μ0′, μ, z_d): the sun column's path factor.
    sun_path: [Vec<f64>; 3],
    /// e^{−c′ z_d/μ}: the bottom's attenuation on the way up.
    view_attenuation: [Vec<f64>; 3],
}

impl ConstantDepth {
    fn new(water: &WaterOptics, depth_m: f64, mu_sun: f64, sun_below: Rgb) -> ConstantDepth {
        let c_prime = water.qss_attenuation();
        let mu_at = |k: usize| k as f64 / (PATH_NODES - 1) as f64;
        ConstantDepth {
            depth_m,
            sun_at_bottom: Rgb(std::array::from_fn(|c| {
                crate::optics::bottom::attenuated_to_depth(
                    sun_below.0[c],
                    c_prime.0[c],
                    mu_sun,
                    depth_m,
                )
            })),
            sun_path: std::array::from_fn(|c| {
                (0..PATH_NODES)
                    .map(|k| {
                        crate::optics::qss::column_radiance(
                            1.0,
                            c_prime.0[c],
                            1.0,
                            1.0,
                            mu_sun,
                            mu_at(k),
                            depth_m,
                        )
                    })
                    .collect()
            }),
            view_attenuation: std::array::from_fn(|c| {
                (0..PATH_NODES)
                    .map(|k| {
                        let path = crate::optics::bottom::flat_bottom_path(depth_m, mu_at(k));
                        if path.is_infinite() {
                            0.0
                        } else {
                            (-c_prime.0[c] * path).exp()
                        }
                    })
                    .collect()
            }),
        }
    }

    /// (g(μ), e^{−c′ z_d/μ}) for channel `c`.
    #[inline]
    pub fn at(&self, c: usize, mu: f64) -> (f64, f64) {
        let x = mu.clamp(0.0, 1.0) * (PATH_NODES - 1) as f64;
        let k = (x as usize).min(PATH_NODES - 2);
        let f = x - k as f64;
        let lerp = |t: &[f64]| t[k] + (t[k + 1] - t[k]) * f;
        (lerp(&self.sun_path[c]), lerp(&self.view_attenuation[c]))
    }
}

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
    /// Everything that depends on the bottom depth but not on the view, for the scene's one
    /// depth, when it has one.
    pub constant_depth: Option<ConstantDepth>,
    pub model: WaterModel,
    pub sky_method: SkyLightMethod,
    /// The multiple-scattering correction reduced for this water and sun, when the model
    /// asks for it and its calibration covers the water.
    pub multiple_scattering: Option<FrameMultipleScattering>,
    /// The density of the explicit waves' unresolved slopes, for the glint lobe, when the
    /// scene has `[[waves]]` (`waves::slope_density`; set by the render's preparation).
    pub explicit_slopes:
        Option<std::sync::Arc<crate::waves::slope_density::UnresolvedSlopeDensity>>,
    /// Terms the frame skips, and why (reported with `--explain`).
    pub notes: Vec<String>,
    /// The light the water sends up, onto surfaces that face it (`shade::water_upward`):
    /// taken on first use, so a frame without such surfaces (or one whose water never asks
    /// for the sky rings) does not pay for it.
    water_upward: OnceLock<WaterUpwardLight>,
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
            scene.constant_depth_m(),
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
        let correct = model == WaterModel::QssMultipleScattering;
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
        let multiple_scattering = correct.then(|| {
            let table = WaterCorrection::for_water(&water, constant_depth_m);
            let r = &table.report;
            for c in (0..3).filter(|&c| r.unresolved[c]) {
                notes.push(format!(
                    "model \"{}\", channel {c}: the phase function differs by {:.0} % from what {} streams can follow at backward angles (a peak too narrow); plain QSS is used for this channel, whose error against exact transfer can reach tens of per cent (docs/accuracy.md)",
                    model.name(),
                    r.backward_fit_error[c] * 100.0,
                    r.streams
                ));
            }
            notes.push(format!(
                "model \"{}\": radiative transfer solved for this water ({} streams per hemisphere, {:?} Fourier modes, forward peak {:.3?} truncated, backward lobe fitted within {:.1?} %, {:.0} ms); the shading reads its ratios to QSS, {}{}",
                model.name(),
                r.streams,
                r.modes,
                r.truncation,
                r.backward_fit_error.map(|e| e * 100.0),
                r.seconds * 1e3,
                if singular_lobe(&water) {
                    "not yet validated for Fournier–Forand or tabulated (Petzold) lobes, which the quick validation found up to 36 % off (docs/physics.md)"
                } else {
                    "within 1 % + 3σ of the Monte Carlo reference on the validation table"
                },
                match constant_depth_m {
                    Some(z) if z.is_finite() => format!(", solved at the scene's depth {z} m"),
                    _ => String::new(),
                }
            ));
            FrameMultipleScattering::new(
                table,
                &water,
                mu_sun_refracted,
                &sky_below,
                bottom_albedo,
                constant_depth_m,
            )
        });
        let sky_at_depth = match (constant_depth_m, sky_method) {
            (Some(depth), SkyLightMethod::Table) => {
                Some(match &multiple_scattering {
                    None => sky_below.at_depth(&water, depth, None),
                    Some(m) => {
                        // Each sky patch corrected at its own azimuth from the view: the
                        // rings' azimuth-resolved corrections, reduced to this depth.
                        let c_prime = water.qss_attenuation();
                        let per_ring: Vec<[DepthCorrection; 3]> = sky_below
                            .ring_cosines()
                            .into_iter()
                            .map(|mu0| {
                                std::array::from_fn(|c| {
                                    m.table.at_depth(c, mu0, c_prime.0[c] * depth)
                                })
                            })
                            .collect();
                        sky_below.at_depth_corrected(&water, depth, &per_ring)
                    }
                })
            }
            _ => None,
        };
        let constant_depth = constant_depth_m.map(|depth| {
            ConstantDepth::new(&water, depth, mu_sun_refracted, sun_irradiance_below.rgb())
        });
        FrameLighting {
            water_upward: OnceLock::new(),
            constant_depth,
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
            multiple_scattering,
            explicit_slopes: None,
            notes,
        }
    }

    /// The light the water sends up (`shade::water_upward`), shaded as the frame's own open
    /// water, so taken from the whole frame on first use.
    pub fn water_upward(&self) -> &WaterUpwardLight {
        self.water_upward.get_or_init(|| WaterUpwardLight::of(self))
    }

    /// Radiance arriving from `direction` (unit) with nothing in the way: sky plus sun disk.
    #[inline]
    pub fn environment(&self, direction: DVec3) -> Radiance {
        self.sky.radiance(direction) + self.sun.disk_radiance(direction)
    }

    /// Radiance arriving from `direction` (unit) from the sky alone, without the sun's disk
    /// (which a shading pass adds as the pixel's mean, `shade::sun_pixels`).
    #[inline]
    pub fn sky_radiance(&self, direction: DVec3) -> Radiance {
        self.sky.radiance(direction)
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

/// Whether any channel's phase function has a Fournier–Forand or tabulated lobe: forward
/// singularities the validation does not yet cover.
fn singular_lobe(water: &WaterOptics) -> bool {
    use crate::optics::phase::Lobe;
    (0..3).any(|c| {
        water
            .phase(c)
            .lobes()
            .iter()
            .any(|(_, lobe)| matches!(lobe, Lobe::FournierForand(_) | Lobe::Table(_)))
    })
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rings_reduced_on_first_use_are_the_eager_reductions() {
        let sun = Sun::new(40f64.to_radians(), 200f64.to_radians(), 90_000.0, 5800.0);
        let sky = Sky::from_horizontal_illuminance(
            CieDistribution::Clear,
            15_000.0,
            SkyColour::new(20_000.0, 8_000.0),
            sun.direction(),
        );
        let water = WaterOptics::new(
            1.333,
            Rgb::new(0.38, 0.074, 0.037),
            Rgb::new(0.034, 0.035, 0.037),
            0.87,
            0.45,
        )
        .unwrap();
        let frame = FrameLighting::from_parts(
            sun,
            sky,
            water,
            Rgb::splat(0.1),
            None,
            WaterModel::QssMultipleScattering,
            SkyLightMethod::Table,
        );
        let m = frame
            .multiple_scattering
            .as_ref()
            .expect("the transfer model corrects every water");
        assert!(
            m.sky_rings.get().is_none(),
            "not reduced before a sample asks"
        );
        let lazy = m.sky_rings();
        let cosines = frame.sky_below.ring_cosines();
        assert_eq!(lazy.len(), cosines.len());
        for (ring, &mu0) in lazy.iter().zip(&cosines) {
            for (c, lazy) in ring.iter().enumerate() {
                let eager = m.table.for_diffuse(c, mu0);
                for tau in [0.0, 0.3, 2.0, f64::INFINITY] {
                    for mu in [0.5, 0.7, 0.9, 1.0] {
                        let (a, b) = (lazy.factors(tau, mu, 0.2), eager.factors(tau, mu, 0.2));
                        assert_eq!(a.column.to_bits(), b.column.to_bits());
                        assert_eq!(a.bottom.to_bits(), b.bottom.to_bits());
                    }
                }
            }
        }
        // The sample's factor goes through them.
        let tau = frame.water.qss_attenuation().0[1] * 2.5;
        let direct = lazy[3][1].factors(tau, 0.8, 0.0).column;
        assert_eq!(
            m.sky_column_factor(&frame.water, 1, 3, 0.8, 2.5).to_bits(),
            direct.to_bits()
        );
    }

    #[test]
    fn depth_tables_match_the_closed_forms() {
        // The claims of ConstantDepth's docs.
        let water = WaterOptics::new(
            1.333,
            Rgb::new(0.38, 0.074, 0.037),
            Rgb::new(0.034, 0.035, 0.037),
            0.87,
            0.45,
        )
        .unwrap();
        for depth in [0.3, 2.0, 8.0, 40.0] {
            let table = ConstantDepth::new(&water, depth, 0.8, Rgb::ONE);
            for k in 0..=900 {
                let mu = 0.1 + 0.9 * k as f64 / 900.0;
                for c in 0..3 {
                    let cp = water.qss_attenuation().0[c];
                    let (path, attenuation) = table.at(c, mu);
                    let exact_path =
                        crate::optics::qss::column_radiance(1.0, cp, 1.0, 1.0, 0.8, mu, depth);
                    let exact_attenuation = (-cp * depth / mu).exp();
                    let bound = if mu >= 0.66 { 1e-6 } else { 3e-5 };
                    assert!(
                        (path / exact_path - 1.0).abs() < bound,
                        "{depth} m μ {mu}: path {path} vs {exact_path}"
                    );
                    if exact_attenuation > 0.01 {
                        assert!(
                            (attenuation / exact_attenuation - 1.0).abs() < 1e-4,
                            "{depth} m μ {mu}: attenuation"
                        );
                    } else {
                        assert!(attenuation < 0.0101, "{depth} m μ {mu}: small stays small");
                    }
                }
            }
        }
    }
}
