//! The optional spectral render: N bands over 400–700 nm instead of three RGB channels,
//! converted to linear sRGB through the CIE 1931 colour-matching functions.
//!
//! The RGB machinery is reused unchanged: the bands are taken three at a time, and each
//! group gets its own [`FrameLighting`] whose three "channels" are those bands — the sun and
//! sky carry the CIE daylight spectrum's band values (scaled to the scene's illuminances),
//! the water its absorption and scattering per band, the bottom its reflectance per band.
//! A sample's radiance is evaluated in every group and each band's value added to the image
//! with the RGB of a unit value in that band (band-integrated CMFs → XYZ → sRGB).
//!
//! Where the water's data are spectral (the pure-water presets: Pope & Fry, Buiteveld), the
//! bands use them; RGB coefficients (the paper's Table 1) and RGB albedos are spread over the
//! bands by the smooth three-function basis of `optics::spectral::albedo`.

use super::frame::FrameLighting;
use crate::optics::phase::PhaseFunction;
use crate::optics::spectral::albedo::albedo_basis;
use crate::optics::spectral::{
    BandsError, SpectralBands, pure_water_absorption_per_m, pure_water_scattering_per_m,
};
use crate::optics::water::{MIN_ABSORPTION_PER_M, WaterOptics};
use crate::radiometry::{Irradiance, Radiance, Rgb};
use crate::scene::{Scene, SkyBrightness};
use crate::sky::Sky;
use crate::sky::cie::CieDistribution;
use crate::sky::colour::SkyColour;
use crate::sky::sun::Sun;
use glam::DVec3;

/// Three bands rendered together.
#[derive(Clone, Debug)]
struct BandGroup {
    frame: FrameLighting,
    /// The band in each of the frame's three slots (the last group may repeat a band).
    bands: [usize; 3],
    /// RGB of a unit value in each slot (zero for a repeated band).
    to_rgb: [Rgb; 3],
}

/// The per-frame lighting of a spectral render.
#[derive(Clone, Debug)]
pub struct SpectralLighting {
    groups: Vec<BandGroup>,
    /// Per band, the linear map from an RGB albedo to the band's reflectance.
    reflectance: Vec<[f64; 3]>,
}

impl SpectralLighting {
    pub fn new(scene: &Scene, band_count: usize) -> Result<SpectralLighting, BandsError> {
        let bands = SpectralBands::new(band_count)?;
        let n = bands.len();
        let reflectance = bands.reflectance_weights();
        let water = &scene.water;
        let phase = water.phase.function().expect("validated with the scene");
        let spread = |rgb: Rgb| {
            bands.band_means(|l| {
                let w = albedo_basis(l);
                w[0] * rgb.0[0] + w[1] * rgb.0[1] + w[2] * rgb.0[2]
            })
        };
        let (absorption, scattering) = match water.spectral_salinity_psu {
            Some(salinity) => (
                bands.band_means(pure_water_absorption_per_m),
                bands.band_means(|l| pure_water_scattering_per_m(l, salinity)),
            ),
            None => (
                spread(water.absorption_per_m),
                spread(water.scattering_per_m),
            ),
        };
        let sun_spectrum = bands.daylight(scene.sun.cct_k, scene.sun.normal_illuminance_lux);
        let sky_spectra: Vec<Vec<f64>> = (0..257)
            .map(|k| {
                let cos_theta = k as f64 / 256.0;
                bands.daylight(
                    SkyColour::cct_at(scene.sky.zenith_cct_k, scene.sky.horizon_cct_k, cos_theta),
                    1.0,
                )
            })
            .collect();
        let bottom: Vec<f64> = reflectance
            .iter()
            .map(|w| {
                (0..3)
                    .map(|j| w[j] * scene.bottom.albedo.0[j])
                    .sum::<f64>()
                    .clamp(0.0, 1.0)
            })
            .collect();

        let groups = (0..n.div_ceil(3))
            .map(|g| -> Result<BandGroup, BandsError> {
                let slots: [usize; 3] = std::array::from_fn(|s| (3 * g + s).min(n - 1));
                let real: [bool; 3] = std::array::from_fn(|s| 3 * g + s < n);
                let pick = |values: &[f64]| Rgb(slots.map(|k| values[k]));
                let to_rgb = std::array::from_fn(|s| {
                    if !real[s] {
                        return Rgb::ZERO;
                    }
                    let mut unit = vec![0.0; n];
                    unit[slots[s]] = 1.0;
                    bands.to_rgb(&unit)
                });
                let sun = Sun::with_irradiance(
                    scene.sun.zenith_deg.to_radians(),
                    scene.sun.azimuth_deg.to_radians(),
                    Irradiance(pick(&sun_spectrum)),
                );
                // Sky colour: the daylight spectrum along the gradient, per unit luminance.
                let colour_nodes: Vec<Rgb> = sky_spectra.iter().map(|v| pick(v)).collect();
                let colour = SkyColour::from_fn(|ct| {
                    let x = ct.clamp(0.0, 1.0) * 256.0;
                    let k = (x as usize).min(255);
                    let f = x - k as f64;
                    colour_nodes[k] * (1.0 - f) + colour_nodes[k + 1] * f
                });
                let sky = match scene.sky.distribution {
                    None => Sky::from_zenith_luminance(
                        CieDistribution::Overcast,
                        0.0,
                        colour,
                        sun.direction(),
                    ),
                    Some(d) => match scene.sky.brightness {
                        SkyBrightness::ZenithLuminanceCdM2(l) => {
                            Sky::from_zenith_luminance(d, l, colour, sun.direction())
                        }
                        SkyBrightness::HorizontalIlluminanceLux(e) => {
                            Sky::from_horizontal_illuminance(d, e, colour, sun.direction())
                        }
                    },
                };
                let phases: [PhaseFunction; 3] = std::array::from_fn(|_| phase.clone());
                // Band means of a valid coefficient can round just below the floor: keep them on it.
                let optics = WaterOptics::with_phases(
                    water.refractive_index,
                    pick(&absorption).map(|a| a.max(MIN_ABSORPTION_PER_M)),
                    pick(&scattering).map(|b| b.max(0.0)),
                    phases,
                )
                .map_err(|e| BandsError::Water(e.to_string()))?;
                Ok(BandGroup {
                    frame: FrameLighting::from_parts(
                        sun,
                        sky,
                        optics,
                        pick(&bottom),
                        scene.constant_depth_m(),
                        water.model,
                        water.sky_light,
                    ),
                    bands: slots,
                    to_rgb,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SpectralLighting {
            groups,
            reflectance,
        })
    }

    /// Notes of the first group (every group skips the same terms).
    pub fn notes(&self) -> &[String] {
        &self.groups[0].frame.notes
    }

    /// Adds a note on a term every group skips.
    pub fn add_note(&mut self, note: String) {
        self.groups[0].frame.notes.push(note);
    }

    /// Every band group's frame.
    pub fn frames_mut(&mut self) -> impl Iterator<Item = &mut FrameLighting> {
        self.groups.iter_mut().map(|g| &mut g.frame)
    }

    /// The first band group's frame: the sun's and the sky's geometry are every group's.
    pub fn first_frame(&self) -> &FrameLighting {
        &self.groups[0].frame
    }

    /// Combines one value per band slot of every group into RGB.
    #[inline]
    fn combine(&self, per_group: impl Fn(&FrameLighting, [usize; 3]) -> Radiance) -> Radiance {
        let mut rgb = Rgb::ZERO;
        for g in &self.groups {
            let v = per_group(&g.frame, g.bands).0;
            for s in 0..3 {
                rgb = rgb + g.to_rgb[s] * v.0[s];
            }
        }
        Radiance(rgb)
    }

    pub fn water(&self, view: DVec3, normal: DVec3, depth_m: f64) -> Radiance {
        self.combine(|f, _| super::water::water_radiance(f, view, normal, depth_m))
    }

    pub fn water_with(
        &self,
        view: DVec3,
        normal: DVec3,
        depth_m: f64,
        sun: super::water::SunReflection,
        bottom_albedo: Option<Rgb>,
    ) -> Radiance {
        self.combine(|f, bands| {
            let per_band = bottom_albedo.map(|albedo| self.band_albedo(bands, albedo));
            super::water::water_radiance_with(f, view, normal, depth_m, sun, per_band)
        })
    }

    /// As [`Self::water_with`], with the meshes' shadow and reflection. The reflected mesh's
    /// radiance is RGB (the surfaces' spectral shading converted already), so each band
    /// group reflects no sky where a mesh is seen, and the mesh is added once in RGB,
    /// weighted by the same reflectance (the refractive index is the same in every band).
    pub fn water_occluded(
        &self,
        view: DVec3,
        normal: DVec3,
        depth_m: f64,
        sun: super::water::SunReflection,
        bottom_albedo: Option<Rgb>,
        occlusion: super::water::Occlusion,
    ) -> Radiance {
        let per_group = super::water::Occlusion {
            reflected_mesh: occlusion
                .reflected_mesh
                .map(|mesh| super::reflection::ReflectedMesh {
                    radiance: Radiance::ZERO,
                    ..mesh
                }),
            ..occlusion
        };
        let water = self.combine(|f, bands| {
            let per_band = bottom_albedo.map(|albedo| self.band_albedo(bands, albedo));
            super::water::water_terms_occluded(f, view, normal, depth_m, sun, per_band, per_group)
                .total()
        });
        match occlusion.reflected_mesh {
            None => water,
            Some(mesh) => {
                let weight =
                    super::water::reflected_weight(&self.groups[0].frame, view, normal, sun);
                water + mesh.radiance * (weight * mesh.share)
            }
        }
    }

    /// As [`Self::surface`], with `sun_visibility` of the sun reaching the point and
    /// `water_sun_visibility` of it reaching the water that mirrors it there.
    pub fn surface_lit(
        &self,
        normal: DVec3,
        albedo: Rgb,
        sun_visibility: f64,
        water_sun_visibility: f64,
    ) -> Radiance {
        self.combine(|f, bands| {
            super::surface::lambertian_radiance_lit(
                f,
                normal,
                self.band_albedo(bands, albedo),
                sun_visibility,
                water_sun_visibility,
            )
        })
    }

    /// An RGB albedo as the reflectance of a group's bands (the same conversion as the
    /// Lambertian surfaces').
    fn band_albedo(&self, bands: [usize; 3], albedo: Rgb) -> Rgb {
        Rgb(bands.map(|k| {
            let w = self.reflectance[k];
            (w[0] * albedo.0[0] + w[1] * albedo.0[1] + w[2] * albedo.0[2]).clamp(0.0, 1.0)
        }))
    }

    pub fn surface(&self, normal: DVec3, albedo: Rgb) -> Radiance {
        self.combine(|f, bands| {
            super::surface::lambertian_radiance(f, normal, self.band_albedo(bands, albedo))
        })
    }

    pub fn environment(&self, direction: DVec3) -> Radiance {
        self.combine(|f, _| f.environment(direction))
    }

    pub fn sky_radiance(&self, direction: DVec3) -> Radiance {
        self.combine(|f, _| f.sky_radiance(direction))
    }

    pub fn sun_covered_radiance(&self, covered: f64) -> Radiance {
        self.combine(|f, _| f.sun.covered_radiance(covered))
    }
}
