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
