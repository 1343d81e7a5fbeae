//! The radiance terms of one view of the water (the `aquatint radiance` command): given the
//! water, depth, bottom, sun, sky and a viewing direction, the remote-sensing reflectances
//! below and above the surface and the reflected sky and sun, per RGB channel.
//!
//! Normalisation:
//! - below the surface, r_rs(0⁻) = L_u(0⁻)/E_d(0⁻) [sr⁻¹], split into column and bottom;
//! - above the surface, every term is divided by E_d(0⁺): R_rs(0⁺) = L_w(0⁺)/E_d(0⁺) for the
//!   water-leaving part, and likewise the Fresnel-reflected sky and sun [sr⁻¹].
//!
//! Sun and sky default to a neutral colour (6504 K, RGB ≈ 1, 1, 1 at unit luminance), so
//! each channel shows the water alone.

use crate::optics::model::WaterModel;
use crate::optics::sky_light::SkyLightMethod;
use crate::optics::water::WaterOptics;
use crate::radiometry::{Irradiance, Radiance, Rgb};
use crate::scene::presets::PhaseSpec;
use crate::shade::FrameLighting;
use crate::shade::water::water_terms;
use crate::sky::Sky;
use crate::sky::cie::CieDistribution;
use crate::sky::colour::SkyColour;
use crate::sky::sun::{Sun, direction_from_angles};
use glam::DVec3;

/// Every input of one evaluation, echoed in reports.
#[derive(Clone, Debug, PartialEq)]
pub struct RadianceInputs {
    pub water: WaterOptics,
    /// A preset name, when the water came from one.
    pub water_preset: Option<String>,
    /// The phase function as stated (the optics hold it evaluated).
    pub phase: PhaseSpec,
    pub depth_m: f64,
    pub bottom_albedo: Rgb,
    pub sun_zenith_deg: f64,
    /// From north, clockwise.
    pub sun_azimuth_deg: f64,
    pub sun_normal_illuminance_lux: f64,
    /// Zenith angle in air of the direction from the water toward the viewer, < 90°.
    pub view_zenith_deg: f64,
    /// Compass direction the viewer looks toward (from north, clockwise).
    pub view_azimuth_deg: f64,
    /// `None` is a black sky.
    pub sky: Option<CieDistribution>,
    pub sky_horizontal_illuminance_lux: f64,
    pub sky_light: SkyLightMethod,
    pub colour_temperature_k: f64,
}

/// Per-channel results, all in sr⁻¹ (see the module docs for the normalisation).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RadianceReport {
    pub below_column: Rgb,
    pub below_bottom: Rgb,
    pub above_water_leaving: Rgb,
    pub above_reflected_sky: Rgb,
    pub above_reflected_sun: Rgb,
    /// E_d(0⁻) and E_d(0⁺) [lux per channel].
    pub irradiance_below: Rgb,
    pub irradiance_above: Rgb,
}

impl RadianceReport {
    pub fn below_total(&self) -> Rgb {
        self.below_column + self.below_bottom
    }
}

impl RadianceInputs {
    /// The direction from the eye to the water point (down).
    pub fn view_direction(&self) -> DVec3 {
        let toward_viewer = direction_from_angles(
            self.view_zenith_deg.to_radians(),
            self.view_azimuth_deg.to_radians(),
        );
        DVec3::new(toward_viewer.x, toward_viewer.y, -toward_viewer.z)
    }

    /// The frame lighting these inputs describe.
    pub fn frame(&self, model: WaterModel) -> FrameLighting {
        let sun = Sun::new(
            self.sun_zenith_deg.to_radians(),
            self.sun_azimuth_deg.to_radians(),
            self.sun_normal_illuminance_lux,
            self.colour_temperature_k,
        );
        let colour = SkyColour::new(self.colour_temperature_k, self.colour_temperature_k);
        let sky = match self.sky {
            None => {
                Sky::from_zenith_luminance(CieDistribution::Overcast, 0.0, colour, sun.direction())
            }
            Some(d) => Sky::from_horizontal_illuminance(
                d,
                self.sky_horizontal_illuminance_lux,
                colour,
                sun.direction(),
            ),
        };
        FrameLighting::from_parts(
            sun,
            sky,
            self.water.clone(),
            self.bottom_albedo,
            Some(self.depth_m),
            model,
            self.sky_light,
        )
    }
}

/// Evaluates the analytic models (QSS, or the printed equations).
pub fn evaluate(inputs: &RadianceInputs, model: WaterModel) -> RadianceReport {
    let frame = inputs.frame(model);
    let terms = water_terms(&frame, inputs.view_direction(), DVec3::Z, inputs.depth_m);
    report_from(
        &terms.column_below,
        &terms.bottom_below,
        &terms.water_leaving(),
        &terms.reflected_sky,
        &terms.reflected_sun,
        frame.irradiance_below(),
        frame.irradiance_above(),
    )
}

fn report_from(
    column: &Radiance,
    bottom: &Radiance,
    leaving: &Radiance,
    sky: &Radiance,
    sun: &Radiance,
    below: Irradiance,
    above: Irradiance,
) -> RadianceReport {
    let per = |l: &Radiance, e: Irradiance| l.0.zip(e.0, |l, e| if e > 0.0 { l / e } else { 0.0 });
    RadianceReport {
        below_column: per(column, below),
        below_bottom: per(bottom, below),
        above_water_leaving: per(leaving, above),
        above_reflected_sky: per(sky, above),
        above_reflected_sun: per(sun, above),
        irradiance_below: below.0,
        irradiance_above: above.0,
    }
}

/// Standard errors of a Monte Carlo report, per channel, in the same units.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RadianceErrors {
    pub below_column: Rgb,
    pub below_bottom: Rgb,
    pub below_total: Rgb,
    pub above_water_leaving: Rgb,
}

/// Sky quadrature for the Monte Carlo model: each patch is one collimated beam.
const MC_SKY_RINGS: usize = 6;
const MC_SKY_AZIMUTHS: usize = 12;

/// The same quantities by the Monte Carlo reference (all orders of scattering, internal
/// reflection at the surface). Below-surface values are normalised by the same E_d(0⁻) as
/// the analytic models — the transmitted sun and sky, without the light the surface reflects
/// back down — so the three models are compared on the radiance they predict for the same
/// illumination. Sky light is a Gauss–Legendre sum of beams (MC_SKY_RINGS × MC_SKY_AZIMUTHS),
/// each run with photons in proportion to its irradiance.
pub fn evaluate_monte_carlo(
    inputs: &RadianceInputs,
    photons: u64,
    seed: u64,
) -> Result<(RadianceReport, RadianceErrors), crate::reference::ReferenceError> {
    evaluate_monte_carlo_channels(inputs, photons, seed, [true; 3])
}

/// As [`evaluate_monte_carlo`], tracing only the channels marked in `channels` (the others
/// report 0): for tables whose cases are one channel each.
pub fn evaluate_monte_carlo_channels(
    inputs: &RadianceInputs,
    photons: u64,
    seed: u64,
    channels: [bool; 3],
) -> Result<(RadianceReport, RadianceErrors), crate::reference::ReferenceError> {
    use crate::numeric::quadrature::GaussLegendre;
    use crate::optics::{fresnel, interface};
    use crate::reference::{
        BeamDirection, SlabProblem, SolverSettings, Surface, ViewDirection, solve,
    };

    let frame = inputs.frame(WaterModel::Qss);
    let analytic = evaluate(inputs, WaterModel::Qss);
    let n = frame.water.refractive_index();
    let view = inputs.view_direction();
    let cos_air = -view.z;
    // Air to water never reflects totally: the refracted view ray always exists.
    let view_up = -fresnel::refract(view, DVec3::Z, n).unwrap_or(DVec3::NEG_Z);
    let view_direction = ViewDirection {
        mu: view_up.z,
        azimuth_rad: view_up.y.atan2(view_up.x),
    };

    // The beams: the sun, then the sky patches, each with its irradiance below the surface.
    let mut beams: Vec<(BeamDirection, Rgb)> = Vec::new();
    if frame.sun.is_above_horizon() {
        let d = frame.sun_refracted;
        beams.push((
            BeamDirection {
                mu: -d.z,
                azimuth_rad: d.y.atan2(d.x),
            },
            frame.sun_irradiance_below.rgb(),
        ));
    }
    if frame.sky.zenith_luminance_cd_m2() > 0.0 {
        let d_phi = std::f64::consts::TAU / MC_SKY_AZIMUTHS as f64;
        for (cos_theta, weight) in GaussLegendre::new(MC_SKY_RINGS).mapped(0.0, 1.0) {
            let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
            let mu_refracted = fresnel::refracted_cosine(cos_theta, n).unwrap_or(1e-6);
            for k in 0..MC_SKY_AZIMUTHS {
                let phi = (k as f64 + 0.5) * d_phi;
                let toward_sky =
                    DVec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta);
                let e = frame
                    .sky
                    .radiance(toward_sky)
                    .over_solid_angle(cos_theta, weight * d_phi)
                    .0
                    * fresnel::transmittance(cos_theta, n);
                // Light from the patch travels away from it.
                beams.push((
                    BeamDirection {
                        mu: mu_refracted,
                        azimuth_rad: (-toward_sky.y).atan2(-toward_sky.x),
                    },
                    e,
                ));
            }
        }
    }
    let total_irradiance: f64 = beams.iter().map(|(_, e)| e.luminance()).sum();

    let mut column = [SummedEstimate::default(); 3];
    let mut bottom = [SummedEstimate::default(); 3];
    // Column and bottom of one run are correlated: the total's error comes from the run.
    let mut total = [SummedEstimate::default(); 3];
    for (index, (beam, irradiance)) in beams.iter().enumerate() {
        let share = if total_irradiance > 0.0 {
            irradiance.luminance() / total_irradiance
        } else {
            0.0
        };
        let beam_photons = ((photons as f64 * share) as u64).max(4_000);
        for c in (0..3).filter(|&c| channels[c]) {
            let problem = SlabProblem {
                absorption: frame.water.absorption().0[c],
                scattering: frame.water.scattering().0[c],
                phase: frame.water.phase(c).clone(),
                depth_m: inputs.depth_m,
                bottom_albedo: inputs.bottom_albedo.0[c],
                surface: Surface::Fresnel {
                    refractive_index: n,
                },
                source: *beam,
                views: vec![view_direction],
                first_order_only: false,
            };
            let settings = SolverSettings {
                photons: beam_photons,
                batches: 32,
                seed: seed.wrapping_add(1_000_003 * index as u64 + 7 * c as u64),
            };
            let solution = solve(&problem, &settings)?;
            // r_rs is per E_d(0⁻) including internal reflection: convert to per beam.
            let per_beam = solution.downwelling_over_beam.value;
            let v = &solution.views[0];
            let e = irradiance.0[c];
            column[c].add(
                e * per_beam * v.column.value,
                e * per_beam * v.column.std_error,
            );
            bottom[c].add(
                e * per_beam * v.bottom.value,
                e * per_beam * v.bottom.std_error,
            );
            total[c].add(
                e * per_beam * v.total.value,
                e * per_beam * v.total.std_error,
            );
        }
    }
    let below = frame.irradiance_below().rgb();
    let above = frame.irradiance_above().rgb();
    let exit = interface::radiance_leaving_water(Radiance(Rgb::ONE), cos_air, n)
        .0
        .0[0];
    let per = |x: f64, e: f64| if e > 0.0 { x / e } else { 0.0 };
    let channel = |f: &dyn Fn(usize) -> f64| Rgb(std::array::from_fn(f));
    let report = RadianceReport {
        below_column: channel(&|c| per(column[c].value, below.0[c])),
        below_bottom: channel(&|c| per(bottom[c].value, below.0[c])),
        above_water_leaving: channel(&|c| {
            per(exit * (column[c].value + bottom[c].value), above.0[c])
        }),
        ..analytic
    };
    let errors = RadianceErrors {
        below_column: channel(&|c| per(column[c].variance.sqrt(), below.0[c])),
        below_bottom: channel(&|c| per(bottom[c].variance.sqrt(), below.0[c])),
        below_total: channel(&|c| per(total[c].variance.sqrt(), below.0[c])),
        above_water_leaving: channel(&|c| per(exit * total[c].variance.sqrt(), above.0[c])),
    };
    Ok((report, errors))
}

/// A sum of independent estimates: values add, variances add.
#[derive(Clone, Copy, Debug, Default)]
struct SummedEstimate {
    value: f64,
    variance: f64,
}

impl SummedEstimate {
    fn add(&mut self, value: f64, std_error: f64) {
        self.value += value;
        self.variance += std_error * std_error;
    }
}
