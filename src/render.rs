//! The render pipeline, stage by stage: scene → meshes (load, place) → camera → raster →
//! shade → a linear HDR image. Composite and output are the caller's (the CLI's) next steps.

use crate::camera::{CameraError, PinholeCamera};
use crate::composite::HdrImage;
use crate::geometry::{Model, ModelStats};
use crate::load::{LoadError, LoadOptions, load_model};
use crate::raster::{self, RasterScene, WaterPlane};
use crate::scene::Scene;
use crate::shade::{self, FrameLighting, Lighting, SpectralLighting};
use std::time::{Duration, Instant};

/// Image size and sampling for one render (the scene's `[output]`, possibly overridden).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub samples_per_pixel: u32,
}

impl RenderSettings {
    pub fn from_scene(scene: &Scene) -> RenderSettings {
        RenderSettings {
            width: scene.output.width,
            height: scene.output.height,
            samples_per_pixel: scene.output.samples_per_pixel,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Load(#[from] LoadError),
    #[error("{path}: [output] spectral_bands: {message}")]
    Spectral {
        path: std::path::PathBuf,
        message: String,
    },
    #[error("{path}: [camera]: {source}")]
    Camera {
        path: std::path::PathBuf,
        #[source]
        source: CameraError,
    },
}

/// A scene made ready to render: meshes loaded and placed, per-frame lighting computed.
pub struct PreparedScene {
    pub camera: PinholeCamera,
    pub geometry: RasterScene,
    pub lighting: Lighting,
    pub water: WaterPlane,
    /// Loader warnings, each naming its file.
    pub warnings: Vec<String>,
    /// Per mesh entry of the scene: what its file contained.
    pub mesh_stats: Vec<ModelStats>,
    pub load_time: Duration,
}

/// Loads and places every mesh and sets up camera and lighting.
pub fn prepare(scene: &Scene, settings: &RenderSettings) -> Result<PreparedScene, RenderError> {
    let start = Instant::now();
    let c = &scene.camera;
    let camera = PinholeCamera::look_at(
        c.position_m,
        c.look_at_m,
        c.up,
        c.fov_y_deg,
        settings.width,
        settings.height,
    )
    .map_err(|source| RenderError::Camera {
        path: scene.source.clone(),
        source,
    })?;
    let mut models: Vec<Model> = Vec::with_capacity(scene.meshes.len());
    let mut warnings = Vec::new();
    for spec in &scene.meshes {
        let options = LoadOptions {
            obj_up_axis: spec.up_axis,
            ..Default::default()
        };
        let mut model = load_model(&spec.path, &options)?;
        let site_from_model = spec.placement.site_from_model();
        for mesh in &mut model.meshes {
            mesh.transform(&site_from_model);
        }
        if let Some(albedo) = spec.albedo_override {
            for material in &mut model.materials {
                material.base_colour = albedo;
                material.base_colour_texture = None;
            }
            for mesh in &mut model.meshes {
                mesh.colours = None;
            }
        }
        warnings.append(&mut model.warnings);
        models.push(model);
    }
    let geometry = RasterScene::from_models(&models, &camera);
    Ok(PreparedScene {
        camera,
        geometry,
        lighting: if scene.output.spectral_bands == 0 {
            Lighting::Rgb(Box::new(FrameLighting::new(scene)))
        } else {
            Lighting::Spectral(
                SpectralLighting::new(scene, scene.output.spectral_bands).map_err(|e| {
                    RenderError::Spectral {
                        path: scene.source.clone(),
                        message: e.to_string(),
                    }
                })?,
            )
        },
        water: WaterPlane {
            level_m: scene.water.level_m,
            depth_m: scene.bottom.depth_as_rendered_m() as f32,
        },
        warnings,
        mesh_stats: models.iter().map(|m| m.stats).collect(),
        load_time: start.elapsed(),
    })
}

/// Units of work `render` reports through its progress callback.
pub fn progress_total(settings: &RenderSettings) -> u64 {
    settings.samples_per_pixel as u64 * raster::band_count(settings.height)
}

/// Renders the prepared scene: one raster + shade pass per sample offset, averaged.
/// `progress` is called once per finished band of each pass (see `progress_total`).
pub fn render(
    prepared: &PreparedScene,
    settings: &RenderSettings,
    progress: &(dyn Fn() + Sync),
) -> HdrImage {
    let mut image = HdrImage::new(settings.width, settings.height);
    let offsets = raster::sample_offsets(settings.samples_per_pixel);
    let weight = 1.0 / offsets.len() as f32;
    // One set of raster buffers for every pass: no allocation per pass.
    let mut target = raster::RasterTarget::new(settings.width, settings.height);
    for offset in offsets {
        raster::render_gbuffer_into(
            &prepared.geometry,
            &prepared.camera,
            offset,
            Some(&prepared.water),
            &mut target,
            progress,
        );
        shade::shade_into(
            &target.gbuffer,
            &prepared.camera,
            offset,
            &prepared.lighting,
            weight,
            &mut image.pixels,
        );
    }
    image
}
