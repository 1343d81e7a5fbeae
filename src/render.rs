//! The render pipeline, stage by stage: scene → meshes (load, place) and bathymetry (TIN) →
//! camera → raster → waves (bumped normals) → bottom (refracted rays) → shade → a linear HDR
//! image. Composite and output are the caller's (the CLI's) next steps.

use crate::bathymetry::{BathymetryError, BathymetryOptions, BottomIntersector, Tin, build_tin};
use crate::budget::{BudgetError, MemoryBudget};
use crate::camera::{CameraError, PinholeCamera};
use crate::composite::HdrImage;
use crate::geometry::{Material, Mesh, Model, ModelStats};
use crate::load::albedo_map::{AlbedoMap, load_albedo_map};
use crate::load::{
    LoadError, LoadOptions, SurveyLoadError, load_model, load_shoreline, load_soundings,
};
use crate::raster::gbuffer::GBuffer;
use crate::raster::{self, RasterScene, RasterTarget, WaterPlane};
use crate::scene::{BathymetrySpec, BottomPath, Scene};
use crate::shade::{FrameLighting, Lighting, SpectralLighting, SunOnWater};
use crate::sky::glint::cox_munk_slope_variance;
use crate::sky::rough_reflection::TESTED_SLOPE_VARIANCE;
use crate::water_surface;
use crate::water_surface::wave_jets::PixelWaveJets;
use crate::waves::filter_bank::FilterBank;
use crate::waves::frame_waves::FrameWaves;
use crate::waves::near_field::FootprintCensus;
use crate::waves::slope_density::UnresolvedSlopeDensity;
use crate::waves::spectrum::{WindError, wind_speed_at_height, wind_waves};
use crate::waves::stokes::{StokesWave, WaveError};
use glam::{DVec3, Vec2, Vec3};
use std::time::{Duration, Instant};

pub mod film;
pub mod frame;
pub mod lens_warp;
pub mod view_check;

pub use film::{Film, FilmTile, Pass};

/// Image size, sampling and time for one render (the scene's `[output]`, possibly
/// overridden).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub samples_per_pixel: u32,
    /// The waves' clock [s].
    pub time_s: f64,
}

impl RenderSettings {
    pub fn from_scene(scene: &Scene) -> RenderSettings {
        RenderSettings {
            width: scene.output.width,
            height: scene.output.height,
            samples_per_pixel: scene.output.samples_per_pixel,
            time_s: 0.0,
        }
    }
}

/// How a render is made, beside what it shows (the CLI's flags): fixed when the scene is
/// prepared, never changed after.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Whether a frame may bake its near field's long waves into a height grid
    /// (`waves::near_field`; `render --wave-grid`).
    pub near_field_grid: bool,
    /// Whether wavy water reflects the sky through the glint lobe (`render
    /// --sky-reflection`).
    pub sky_through_lobe: bool,
    /// How frames are cut into tiles (`render --tile-rows`); the image does not depend on it.
    pub tiling: frame::Tiling,
}

impl Default for RenderOptions {
    fn default() -> RenderOptions {
        RenderOptions {
            near_field_grid: true,
            sky_through_lobe: true,
            tiling: frame::Tiling::default(),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(transparent)]
    Budget(BudgetError),
    #[error(transparent)]
    Load(#[from] LoadError),
    #[error(transparent)]
    Survey(#[from] SurveyLoadError),
    #[error(transparent)]
    Bathymetry(#[from] BathymetryError),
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
    #[error("{path}: [[waves]] entry {index}: {source}")]
    Wave {
        path: std::path::PathBuf,
        index: usize,
        #[source]
        source: WaveError,
    },
    #[error("{path}: [wind]: {source}")]
    Wind {
        path: std::path::PathBuf,
        #[source]
        source: WindError,
    },
}

/// The scene's measured depth, ready for the raster and the bottom term.
pub struct PreparedBathymetry {
    pub tin: Tin,
    /// The bottom TIN's ray accelerator, for `bottom_path = "exact"`.
    pub bottom: Option<BottomIntersector>,
}

/// A scene made ready to render: meshes loaded and placed, the TIN built, waves set up,
/// per-frame lighting computed.
pub struct PreparedScene {
    /// The camera the rasterizer and the shading use: linear (k1 = 0). It is the photo's
    /// camera itself when that has no distortion, else the undistorted cover of its frame,
    /// whose image `render` resamples to `photo_camera`'s pixels.
    pub camera: PinholeCamera,
    /// The camera of the output image (the scene's, at the settings' size, with k1).
    pub photo_camera: PinholeCamera,
    pub geometry: RasterScene,
    pub lighting: Lighting,
    /// The flat, unbounded water plane of a scene without bathymetry (whose water is the
    /// TIN's water faces, inside `geometry`).
    pub water: Option<WaterPlane>,
    pub bathymetry: Option<PreparedBathymetry>,
    /// Wave components, explicit and from the wind, built for the scene's depth: the
    /// first `explicit_wave_count` are the scene's `[[waves]]`.
    pub waves: Vec<StokesWave>,
    pub explicit_wave_count: usize,
    /// Whether a frame may bake its near field's long waves into a height grid
    /// (`waves::near_field`; true unless `render --wave-grid off`).
    pub near_field_grid: bool,
    /// Whether wavy water reflects the sky through the glint lobe of its unresolved slopes
    /// (the default), or along each sample's bumped normal's mirror direction
    /// (`render --sky-reflection mirror`, as before the lobe; docs/waves.md §6).
    pub sky_through_lobe: bool,
    /// The water pixels by footprint that every frame plans its grid from; None: each
    /// frame's first pass. A differential montage sets the site's census (`water_census`
    /// of the scene without the proposed meshes) on both of its renders, so that both bake
    /// the same grid and the water the construction leaves alone renders the same.
    pub wave_census: Option<FootprintCensus>,
    /// The explicit `[[waves]]` and the wind's components, laid out for the per-sample
    /// filtered slope (apart, since only the wind's are part of its Cox–Munk roughness).
    pub explicit_bank: FilterBank,
    pub wind_bank: FilterBank,
    /// The bottom's albedo image, when the scene gives one.
    pub bottom_albedo_map: Option<AlbedoMap>,
    /// The depth the waves' dispersion uses [m] (∞ for deep water).
    pub wave_depth_m: f64,
    /// The whole surface's mean-square slope from the wind (Cox–Munk), when there is wind.
    pub wind_slope_variance: Option<f64>,
    pub refractive_index: f64,
    /// The water surface's level in the site frame [m].
    pub water_level_m: f64,
    /// The water level in render coordinates [m].
    pub level_render: f32,
    /// The opaque meshes' parts above the water, mirrored about its level (render
    /// coordinates), when the scene has water and any mesh rises above it: the reflection
    /// pass's geometry (docs/reflections.md).
    pub mirrored: Option<RasterScene>,
    /// The unit direction to the sun when the sun is up and a mesh can cast a shadow.
    pub shadow_sun: Option<DVec3>,
    /// Loader and builder warnings, each naming its file.
    pub warnings: Vec<String>,
    /// Per mesh entry of the scene: what its file contained.
    pub mesh_stats: Vec<ModelStats>,
    /// Per mesh entry of the scene: the files its model file refers to (MTL, textures,
    /// buffers), for the sidecar.
    pub mesh_referenced_files: Vec<Vec<std::path::PathBuf>>,
    /// The triangles (indices into `geometry.triangles`) of the meshes with role
    /// "proposed": the new construction a montage draws over the photo.
    pub proposed_triangles: Vec<std::ops::Range<u32>>,
    /// How its frames are cut into tiles.
    pub tiling: frame::Tiling,
    /// The bytes charged to the run's budget for a frame's working memory
    /// ([`frame::working_bytes`]).
    pub frame_bytes: u64,
    pub load_time: Duration,
}

impl PreparedScene {
    /// Units of work `render` reports through its progress callback: `progress_total` for
    /// the image actually rasterized (the undistorted cover when the lens distorts).
    pub fn progress_total(&self, settings: &RenderSettings) -> u64 {
        settings.samples_per_pixel as u64 * raster::band_count(self.camera.height())
    }

    /// How this frame's water reflects the sun.
    pub fn sun_on_water(&self) -> SunOnWater {
        if self.waves.is_empty() && self.wind_slope_variance.is_none() {
            SunOnWater::Mirror
        } else if self.sky_through_lobe {
            SunOnWater::Lobe
        } else {
            SunOnWater::Glint
        }
    }
}

/// Loads and places every mesh, builds the bathymetry and the waves, and sets up camera and
/// lighting, under the machine's default memory budget.
pub fn prepare(scene: &Scene, settings: &RenderSettings) -> Result<PreparedScene, RenderError> {
    prepare_with_budget(
        scene,
        settings,
        &RenderOptions::default(),
        &MemoryBudget::for_machine(),
    )
}

/// [`prepare`] with `options`, charging every input and a frame's working memory to
/// `budget` before they are allocated: a frame or an input too large for it is refused, not
/// attempted.
pub fn prepare_with_budget(
    scene: &Scene,
    settings: &RenderSettings,
    options: &RenderOptions,
    budget: &MemoryBudget,
) -> Result<PreparedScene, RenderError> {
    let start = Instant::now();
    let camera_error = |source| RenderError::Camera {
        path: scene.source.clone(),
        source,
    };
    let photo_camera = scene
        .camera
        .camera(settings.width, settings.height)
        .map_err(camera_error)?;
    // The rasterizer projects linearly: a lens with k1 ≠ 0 is drawn through a linear camera
    // covering its frame and resampled at the end (`lens_warp`); k1 = 0 draws directly.
    let camera = photo_camera
        .undistorted_cover(lens_warp::MARGIN_PX)
        .map_err(camera_error)?;
    let mut models: Vec<Model> = Vec::with_capacity(scene.meshes.len());
    let mut warnings = Vec::new();
    if let crate::scene::CameraSpec::Calibrated(p) = &scene.camera
        && (p.width, p.height) != (settings.width, settings.height)
    {
        warnings.push(format!(
            "{}: [camera]: calibrated at {}×{}, rendered at {}×{}: focal length and principal point scaled by {:.4}",
            scene.source.display(),
            p.width,
            p.height,
            settings.width,
            settings.height,
            settings.width as f64 / p.width as f64
        ));
    }
    // The run's budget for all the models, so that their totals add up.
    for spec in &scene.meshes {
        let options = LoadOptions {
            obj_up_axis: spec.up_axis,
            ..Default::default()
        };
        let mut model = load_model(&spec.path, &options, budget)?;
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
    let bathymetry = match &scene.bathymetry {
        None => None,
        Some(spec) => {
            let tin = load_bathymetry(spec, budget)?;
            if !tin.land_triangles.is_empty() {
                models.push(land_terrain(&tin, scene.water.level_m, spec.land_albedo));
            }
            let bottom = (spec.bottom_path == BottomPath::Exact)
                .then(|| BottomIntersector::new(&tin, scene.water.level_m));
            Some(PreparedBathymetry { tin, bottom })
        }
    };
    let bottom_albedo_map = scene
        .bottom
        .albedo_map
        .as_deref()
        .map(|path| load_albedo_map(path, budget))
        .transpose()?;
    let proposed_triangles = proposed_triangle_ranges(scene, &models);
    let mut geometry = RasterScene::from_models(&models, &camera);
    if let Some(b) = &bathymetry {
        let (positions, triangles) = b.tin.water_surface_mesh(scene.water.level_m);
        let depths = water_surface_depths(&b.tin);
        geometry.add_water_surface(&positions, &depths, &triangles, &camera);
    }
    let wave_depth_m = match &bathymetry {
        Some(b) => mean_water_depth(&b.tin),
        None => scene.bottom.depth_m,
    };
    let mut waves = Vec::new();
    let mut wind_slope_variance = None;
    for (index, spec) in scene.waves.iter().enumerate() {
        let (wave, warning) =
            StokesWave::new(spec, wave_depth_m).map_err(|source| RenderError::Wave {
                path: scene.source.clone(),
                index,
                source,
            })?;
        waves.push(wave);
        warnings.extend(
            warning.map(|w| format!("{}: [[waves]] entry {index}: {w}", scene.source.display())),
        );
    }
    if let Some(wind) = &scene.wind {
        let sea = wind_waves(wind, wave_depth_m).map_err(|source| RenderError::Wind {
            path: scene.source.clone(),
            source,
        })?;
        waves.extend(sea.components);
        // Cox–Munk's fit is for the wind at 12.5 m; calm air keeps the mirror.
        if sea.spectrum.is_some() {
            wind_slope_variance =
                cox_munk_slope_variance(wind_speed_at_height(wind.speed_m_s, 12.5)).ok();
        }
        if let Some(variance) = wind_slope_variance
            && variance > TESTED_SLOPE_VARIANCE
        {
            warnings.push(format!(
                "{}: [wind]: speed_m_s = {} gives Cox–Munk's mean-square slope {variance:.3}, \
                 rougher than the {TESTED_SLOPE_VARIANCE} the glint lobe's sky reflection is \
                 tested to (5 %; 17 % off at 0.2)",
                scene.source.display(),
                wind.speed_m_s
            ));
        }
        warnings.extend(
            sea.warnings
                .into_iter()
                .map(|w| format!("{}: [wind]: {w}", scene.source.display())),
        );
    }
    let mut lighting = frame_lighting(scene)?;
    if let Some(density) = UnresolvedSlopeDensity::new(&waves[..scene.waves.len()]) {
        lighting.add_note(format!(
            "the explicit waves' unresolved slopes: their exact density (not a Gaussian), \
             tabulated for footprints of {:.3}–{:.3} m ({:.1} MB)",
            density.first_footprint_m(),
            density.last_footprint_m(),
            density.bytes() as f64 / 1e6
        ));
        lighting.set_explicit_slopes(std::sync::Arc::new(density));
    }
    let level_render = (scene.water.level_m - camera.position_site().z) as f32;
    let has_water = bathymetry
        .as_ref()
        .is_none_or(|b| !b.tin.water_triangles.is_empty());
    let mirrored = (has_water && geometry.has_opaque_above(level_render))
        .then(|| geometry.mirrored_about(level_render));
    let shadow_sun = lighting.sun_direction().filter(|_| geometry.has_opaque());
    if mirrored.is_none() {
        lighting.add_note(
            "no mesh rises above the water: no reflection pass, the water reflects the sky"
                .to_owned(),
        );
    }
    if !geometry.has_opaque() {
        lighting.add_note("no mesh: no shadow maps".to_owned());
    }
    let mut prepared = PreparedScene {
        camera,
        photo_camera,
        geometry,
        lighting,
        level_render,
        mirrored,
        shadow_sun,
        water: bathymetry.is_none().then(|| WaterPlane {
            level_m: scene.water.level_m,
            depth_m: scene.bottom.depth_as_rendered_m() as f32,
        }),
        bathymetry,
        explicit_bank: FilterBank::new(&waves[..scene.waves.len()]),
        wind_bank: FilterBank::new(&waves[scene.waves.len()..]),
        bottom_albedo_map,
        explicit_wave_count: scene.waves.len(),
        near_field_grid: options.near_field_grid,
        sky_through_lobe: options.sky_through_lobe,
        wave_census: None,
        waves,
        wave_depth_m,
        wind_slope_variance,
        refractive_index: scene.water.refractive_index,
        water_level_m: scene.water.level_m,
        warnings,
        mesh_stats: models.iter().map(|m| m.stats).collect(),
        mesh_referenced_files: models[..scene.meshes.len()]
            .iter()
            .map(|m| m.referenced_files.clone())
            .collect(),
        proposed_triangles,
        tiling: options.tiling,
        frame_bytes: 0,
        load_time: Duration::ZERO,
    };
    // A frame's buffers are those of the tiles in flight, not of the image.
    prepared.frame_bytes = frame::working_bytes(&prepared, rayon::current_num_threads());
    budget
        .charge(
            || {
                format!(
                    "{}: rendering a {} × {} frame",
                    scene.source.display(),
                    settings.width,
                    settings.height
                )
            },
            prepared.frame_bytes,
        )
        .map_err(RenderError::Budget)?;
    prepared.load_time = start.elapsed();
    Ok(prepared)
}

/// The triangle index ranges that `RasterScene::from_models` gives the scene's proposed
/// meshes (it appends every model's triangles in order; the scene's meshes come first).
fn proposed_triangle_ranges(scene: &Scene, models: &[Model]) -> Vec<std::ops::Range<u32>> {
    let mut start = 0u32;
    let mut ranges = Vec::new();
    for (spec, model) in scene.meshes.iter().zip(models) {
        let count: usize = model.meshes.iter().map(|m| m.triangles.len()).sum();
        let end = start + count as u32;
        if spec.role == crate::scene::MeshRole::Proposed && end > start {
            ranges.push(start..end);
        }
        start = end;
    }
    ranges
}

/// The frame's lighting: RGB, or the scene's spectral bands.
pub fn frame_lighting(scene: &Scene) -> Result<Lighting, RenderError> {
    Ok(if scene.output.spectral_bands == 0 {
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
    })
}

/// Reads the soundings and the shoreline of a `[bathymetry]` block and triangulates them.
pub fn load_bathymetry(spec: &BathymetrySpec, budget: &MemoryBudget) -> Result<Tin, RenderError> {
    let soundings = load_soundings(&spec.soundings, budget)?;
    let shoreline = spec
        .shoreline
        .as_deref()
        .map(|path| load_shoreline(path, budget))
        .transpose()?;
    Ok(build_tin(
        &soundings,
        shoreline.as_ref(),
        &BathymetryOptions {
            value_kind: spec.values,
            datum_offset_m: spec.datum_offset_m,
            merge_tolerance_m: spec.merge_tolerance_m,
        },
        budget,
    )?)
}

/// The depth at each vertex of `Tin::water_surface_mesh`, in its vertex order (the water
/// faces' vertices, renumbered in their original order).
fn water_surface_depths(tin: &Tin) -> Vec<f64> {
    let mut used: Vec<u32> = tin.water_triangles.iter().flatten().copied().collect();
    used.sort_unstable();
    used.dedup();
    used.iter().map(|&v| tin.depth_m[v as usize]).collect()
}

/// The area-weighted mean depth of the water faces: the one depth the waves' dispersion
/// uses (a wave's frequency cannot change from pixel to pixel in a sum of plane waves).
fn mean_water_depth(tin: &Tin) -> f64 {
    let (mut area_sum, mut weighted) = (0.0, 0.0);
    for t in &tin.water_triangles {
        let [a, b, c] = t.map(|v| tin.positions[v as usize]);
        let area = 0.5 * (b - a).perp_dot(c - a).abs();
        let depth: f64 = t.iter().map(|&v| tin.depth_m[v as usize]).sum::<f64>() / 3.0;
        area_sum += area;
        weighted += area * depth.max(0.0);
    }
    if area_sum > 0.0 && weighted > 0.0 {
        weighted / area_sum
    } else {
        f64::INFINITY
    }
}

/// The TIN's land faces as a terrain model, at z = level − depth (above the water where the
/// depth is negative), with smooth area-weighted vertex normals.
fn land_terrain(tin: &Tin, level_m: f64, albedo: crate::radiometry::Rgb) -> Model {
    let positions: Vec<DVec3> = tin
        .positions
        .iter()
        .zip(&tin.depth_m)
        .map(|(p, d)| p.extend(level_m - d.min(0.0)))
        .collect();
    let mut normals = vec![DVec3::ZERO; positions.len()];
    for t in &tin.land_triangles {
        let [a, b, c] = t.map(|v| positions[v as usize]);
        let n = (b - a).cross(c - a);
        for &v in t {
            normals[v as usize] += n;
        }
    }
    let mesh = Mesh {
        name: "bathymetry land".to_owned(),
        normals: Some(
            normals
                .iter()
                .map(|n| n.normalize_or(DVec3::Z).as_vec3())
                .collect(),
        ),
        positions,
        uvs: None,
        colours: None,
        triangles: tin.land_triangles.clone(),
        material: 0,
    };
    let triangles = mesh.triangles.len();
    Model {
        source: Default::default(),
        meshes: vec![mesh],
        materials: vec![Material {
            name: "land".to_owned(),
            base_colour: Vec3::from_array(albedo.to_f32()),
            ..Material::default_grey()
        }],
        stats: ModelStats {
            meshes: 1,
            primitives: 1,
            vertices: tin.positions.len(),
            instances: 1,
            triangles,
            ..Default::default()
        },
        warnings: Vec::new(),
        referenced_files: Vec::new(),
    }
}

/// Units of work `render` reports through its progress callback.
pub fn progress_total(settings: &RenderSettings) -> u64 {
    settings.samples_per_pixel as u64 * raster::band_count(settings.height)
}

/// One sample offset's G-buffer: scan conversion, the waves' normals at the settings' time,
/// and the bottom depths along the refracted rays.
pub fn gbuffer_pass(
    prepared: &PreparedScene,
    settings: &RenderSettings,
    offset: Vec2,
    target: &mut RasterTarget,
    progress: &(dyn Fn() + Sync),
) {
    scan_convert(prepared, offset, target, progress);
    let waves = frame_waves(prepared, settings, &target.gbuffer);
    resolve_water(prepared, &waves, None, target);
}

/// Scan conversion of the geometry and the water for one sample offset.
fn scan_convert(
    prepared: &PreparedScene,
    offset: Vec2,
    target: &mut RasterTarget,
    progress: &(dyn Fn() + Sync),
) {
    raster::render_gbuffer_into(
        &prepared.geometry,
        &prepared.camera,
        offset,
        prepared.water.as_ref(),
        target,
        progress,
    );
}

/// The water samples' bumped normals (from the frame's per-pixel `wave_jets` when given,
/// else summed per sample) and their bottom points along the refracted rays.
pub(crate) fn resolve_water(
    prepared: &PreparedScene,
    waves: &FrameWaves,
    wave_jets: Option<&PixelWaveJets>,
    target: &mut RasterTarget,
) {
    water_surface::wave_normals::bump_water_normals(
        &mut target.gbuffer,
        &prepared.camera,
        waves,
        prepared.wind_slope_variance,
        wave_jets,
    );
    let bottom = prepared.bathymetry.as_ref().and_then(|b| b.bottom.as_ref());
    let first_hit = |origin: DVec3, direction: DVec3| {
        bottom.and_then(|b| {
            b.first_hit(
                origin,
                direction,
                water_surface::bottom_hit::MAX_BOTTOM_PATH_M,
            )
        })
    };
    let albedo_at = |plan: glam::DVec2| {
        prepared
            .bottom_albedo_map
            .as_ref()
            .and_then(|map| map.sample(plan))
    };
    water_surface::bottom_hit::trace_bottom_points(
        &mut target.gbuffer,
        &prepared.camera,
        prepared.refractive_index,
        &water_surface::bottom_hit::BottomLookup {
            first_hit: bottom.is_some().then_some(&first_hit as _),
            albedo_at: prepared
                .bottom_albedo_map
                .is_some()
                .then_some(&albedo_at as _),
        },
    );
}

/// Renders the prepared scene: one G-buffer + shade pass per sample offset, averaged, tile
/// by tile (`frame`). `progress` is called once per finished band of each pass (see
/// `progress_total`). With lens distortion the passes draw the undistorted cover
/// (`prepared.camera`) and the average is resampled to the photo camera's pixels.
pub fn render(
    prepared: &PreparedScene,
    settings: &RenderSettings,
    progress: &(dyn Fn() + Sync),
) -> HdrImage {
    render_tiled(prepared, settings, prepared.tiling, progress)
}

/// As [`render`], with the frame cut into tiles as `tiling` says (the image does not depend
/// on it).
pub fn render_tiled(
    prepared: &PreparedScene,
    settings: &RenderSettings,
    tiling: frame::Tiling,
    progress: &(dyn Fn() + Sync),
) -> HdrImage {
    let setup = frame::setup_frame(prepared, settings, tiling);
    let mut film = film::HdrFilm::new(prepared.camera.width(), prepared.camera.height());
    let Ok(()) = frame::render_frame(prepared, &setup, &mut film, progress);
    if prepared.photo_camera.is_linear() {
        film.image
    } else {
        lens_warp::distort(&film.image, &prepared.camera, &prepared.photo_camera)
    }
}

/// The frame's waves at the settings' time, with the near field's long waves baked into a
/// grid when that saves work over the water of `gbuffer` (a whole frame's first pass), or of
/// the census the scene was given.
pub fn frame_waves<'a>(
    prepared: &'a PreparedScene,
    settings: &RenderSettings,
    gbuffer: &GBuffer,
) -> FrameWaves<'a> {
    let census = match &prepared.wave_census {
        Some(census) => census.clone(),
        None => water_surface::wave_normals::footprint_census(gbuffer, &prepared.camera),
    };
    frame::frame_waves_from_census(prepared, settings, &census)
}

pub use frame::water_census;

/// The frame's per-pixel wave jets, for the pixels whose sample in `gbuffer` is water.
pub fn wave_jets(prepared: &PreparedScene, waves: &FrameWaves, gbuffer: &GBuffer) -> PixelWaveJets {
    PixelWaveJets::compute(
        gbuffer,
        &prepared.camera,
        prepared.water_level_m,
        waves,
        prepared.wind_slope_variance,
    )
}
