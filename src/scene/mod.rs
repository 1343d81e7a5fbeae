//! The scene: read a TOML file, apply presets and defaults, validate every value, resolve
//! every path against the scene file's folder. The result is plain data for the later stages;
//! nothing here decodes meshes or images.

pub mod date_time;
pub mod error;
pub mod file;
pub mod inputs;
pub mod locate;
pub mod photo;
pub mod presets;
pub mod spectral_presets;

use crate::budget::MemoryBudget;
use crate::camera::distortion::RadialK1;
use crate::camera::{CameraError, CameraParameters, PinholeCamera, YawPitchRoll};
use crate::geometry::transform::{Placement, UpAxis};
use crate::load::iop_spectrum::load_iop_spectrum;
use crate::load::paths::{Input, InputError, limits, read_input_text, resolve};
use crate::messages::{cut, quote, short};
use crate::optics::iop_water::{BandOptics, IopPhase, IopWater, IopWaterError};
use crate::optics::model::WaterModel;
use crate::optics::sky_light::SkyLightMethod;
use crate::optics::spectral::SpectralBands;
use crate::optics::spectral::pure_water::FRESH_WATER_SALINITY_PSU;
use crate::optics::water::WaterOptics;
use crate::radiometry::Rgb;
use crate::sky::cie::CieDistribution;
use crate::sky::colour::CCT_RANGE_K;
use crate::waves::spectrum::{SpectrumKind, WindSpec};
use crate::waves::stokes::{StokesWave, StokesWaveSpec};
pub use error::SceneError;
use file::{Scale, SceneFile};
use glam::{DVec2, DVec3, Vec3};
pub use photo::{MeshRole, PhotoSpec, RegionSpec, WaterMode};
pub use presets::PhaseSpec;
use std::path::{Path, PathBuf};

pub use crate::composite::tone::ToneMap;

#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    pub width: u32,
    pub height: u32,
    pub samples_per_pixel: u32,
    /// 0 for an RGB render, else the number of spectral bands over 400–700 nm.
    pub spectral_bands: usize,
    /// Photographic exposure at ISO 100; a luminance of 1.2·2^EV cd m⁻² maps to white.
    pub exposure_ev100: f64,
    pub tone_map: ToneMap,
}

/// The camera: placed by hand, or calibrated from a photo's control points.
#[derive(Clone, Debug, PartialEq)]
pub enum CameraSpec {
    LookAt(LookAtCamera),
    /// Rendered at the calibration's size unless `[output]` or the command line asks for
    /// another of the same aspect ratio, when the intrinsics scale with it
    /// ([`CameraParameters::scaled_to`]).
    Calibrated(CameraParameters),
}

#[derive(Clone, Debug, PartialEq)]
pub struct LookAtCamera {
    pub position_m: DVec3,
    pub look_at_m: DVec3,
    pub up: DVec3,
    pub fov_y_deg: f64,
}

impl CameraSpec {
    pub fn position_m(&self) -> DVec3 {
        match self {
            CameraSpec::LookAt(c) => c.position_m,
            CameraSpec::Calibrated(p) => p.position_m,
        }
    }

    /// The camera for a `width` × `height` image.
    pub fn camera(&self, width: u32, height: u32) -> Result<PinholeCamera, CameraError> {
        match self {
            CameraSpec::LookAt(c) => {
                PinholeCamera::look_at(c.position_m, c.look_at_m, c.up, c.fov_y_deg, width, height)
            }
            CameraSpec::Calibrated(p) => {
                PinholeCamera::from_parameters(&p.scaled_to(width, height)?)
            }
        }
    }
}

/// `[site]`: the place the sun is seen from (`sky::solar_position`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SiteSpec {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub elevation_m: f64,
    /// Given, or the standard atmosphere's at `elevation_m`.
    pub pressure_hpa: f64,
    pub temperature_c: f64,
}

impl SiteSpec {
    pub fn observer(&self) -> crate::sky::solar_position::Observer {
        crate::sky::solar_position::Observer {
            latitude_deg: self.latitude_deg,
            longitude_deg: self.longitude_deg,
            elevation_m: self.elevation_m,
            pressure_hpa: self.pressure_hpa,
            temperature_c: self.temperature_c,
        }
    }
}

/// The local date and time the sun's position was computed for (`[sun] date_time`).
#[derive(Clone, Debug, PartialEq)]
pub struct SunTime {
    /// As written in the scene.
    pub text: String,
    pub date_time: date_time::DateTime,
    /// TT − UT used [s].
    pub delta_t_s: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SunSpec {
    /// The topocentric zenith [°]: given, or from `time` at the `[site]` (refraction
    /// included).
    pub zenith_deg: f64,
    /// From north, clockwise [°] (about the site's +y axis, taken as north).
    pub azimuth_deg: f64,
    /// Where the direction came from: None when zenith and azimuth were given.
    pub time: Option<SunTime>,
    /// Direct-beam illuminance on a plane facing the sun [lux].
    pub normal_illuminance_lux: f64,
    pub cct_k: f64,
}

/// How bright the sky is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SkyBrightness {
    HorizontalIlluminanceLux(f64),
    ZenithLuminanceCdM2(f64),
}

#[derive(Clone, Debug, PartialEq)]
pub struct SkySpec {
    /// `None` for a black sky.
    pub distribution: Option<CieDistribution>,
    pub brightness: SkyBrightness,
    pub zenith_cct_k: f64,
    pub horizon_cct_k: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct WaterSpec {
    pub preset: Option<String>,
    pub level_m: f64,
    pub refractive_index: f64,
    pub absorption_per_m: Rgb,
    pub scattering_per_m: Rgb,
    pub phase: PhaseSpec,
    /// Salinity of a pure-water preset whose coefficients were not overridden: a spectral
    /// render then uses the spectral data instead of the channel averages.
    pub spectral_salinity_psu: Option<f64>,
    /// A water given by spectra (`[water] iop`, or a `jerlov-…` / `chl:…` preset): the
    /// source of its coefficients and per-channel phase functions; `absorption_per_m` and
    /// `scattering_per_m` then hold its channel means, and `phase` the function it was
    /// given (or the default particle lobe, unused, when its b_b decides the phase).
    pub iop: Option<IopWater>,
    pub model: WaterModel,
    pub sky_light: SkyLightMethod,
}

impl WaterSpec {
    /// The validated optics (validation already happened when the scene was read).
    pub fn optics(&self) -> WaterOptics {
        if let Some(iop) = &self.iop {
            return iop
                .rgb_optics(self.refractive_index)
                .expect("water was validated when the scene was read");
        }
        let phase = self
            .phase
            .function()
            .expect("water was validated when the scene was read");
        WaterOptics::with_phases(
            self.refractive_index,
            self.absorption_per_m,
            self.scattering_per_m,
            [phase.clone(), phase.clone(), phase],
        )
        .expect("water was validated when the scene was read")
    }

    /// Per band of a spectral render, a, b and the phase function of a water given by spectra;
    /// `None` for an RGB water (whose bands come from the channel values or the pure-water
    /// spectra). An error names the band whose b_b admits no particle lobe.
    pub fn band_optics(
        &self,
        bands: &SpectralBands,
    ) -> Option<Result<Vec<BandOptics>, IopWaterError>> {
        self.iop.as_ref().map(|iop| iop.band_optics(bands))
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct BottomSpec {
    /// Depth below the water level [m]; may be ∞.
    pub depth_m: f64,
    /// The albedo where no map gives one.
    pub albedo: Rgb,
    /// A georeferenced albedo image (PNG/JPEG with a world file), resolved against the scene
    /// file's folder: the bottom's albedo at the point each view reaches.
    pub albedo_map: Option<PathBuf>,
}

impl BottomSpec {
    /// The depth as the renderer carries it: the G-buffer stores water depth in f32, and the
    /// frame's per-depth tables must be built for exactly the value samples will carry, or
    /// they would never be found (0.3 m is not an f32).
    pub fn depth_as_rendered_m(&self) -> f64 {
        self.depth_m as f32 as f64
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct MeshSpec {
    /// Resolved against the scene file's folder.
    pub path: PathBuf,
    /// `mesh[i]`, for messages.
    pub field: String,
    pub up_axis: UpAxis,
    pub placement: Placement,
    pub albedo_override: Option<Vec3>,
    /// In a montage: new construction drawn over the photo, or the existing site (drawn
    /// only for what it hides and reflects).
    pub role: MeshRole,
}

/// How the bottom term finds the distance r from the surface point P to the bottom point Q
/// along the refracted view ray.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BottomPath {
    /// The ray is intersected with the bottom TIN: Q is where it really lands.
    #[default]
    Exact,
    /// r = z_d/μ with z_d the depth under P: the bottom taken as flat under every surface
    /// point (cheaper; wrong on slopes, see docs/bathymetry.md for how much).
    Flat,
}

/// Measured depth: survey soundings (and a shoreline) instead of a constant bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct BathymetrySpec {
    /// Resolved against the scene file's folder.
    pub soundings: PathBuf,
    pub values: crate::bathymetry::ValueKind,
    pub datum_offset_m: f64,
    pub shoreline: Option<PathBuf>,
    /// Soundings closer than this in plan are merged before triangulation [m].
    pub merge_tolerance_m: f64,
    pub bottom_path: BottomPath,
    /// Albedo of the TIN's land faces, drawn as terrain.
    pub land_albedo: Rgb,
}

impl Scene {
    /// The bottom depth every water sample shares, when the scene has one: the constant
    /// `[bottom]` depth, or none when `[bathymetry]` gives a depth per point. The frame's
    /// per-depth tables are built for it.
    pub fn constant_depth_m(&self) -> Option<f64> {
        self.bathymetry
            .is_none()
            .then(|| self.bottom.depth_as_rendered_m())
    }
}

/// A validated scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub source: PathBuf,
    pub output: Output,
    pub camera: CameraSpec,
    /// `[site]`, when given.
    pub site: Option<SiteSpec>,
    pub sun: SunSpec,
    pub sky: SkySpec,
    pub water: WaterSpec,
    pub bottom: BottomSpec,
    /// When present, the depth comes from it and `bottom.depth_m` is unused.
    pub bathymetry: Option<BathymetrySpec>,
    /// Explicit wave components (`[[waves]]`), as written.
    pub waves: Vec<StokesWaveSpec>,
    /// Wind waves from a standard spectrum (`[wind]`).
    pub wind: Option<WindSpec>,
    pub meshes: Vec<MeshSpec>,
    /// The site photo of a montage (`[photo]`).
    pub photo: Option<PhotoSpec>,
}

/// Reads and validates a scene file, under a budget of half the machine's memory.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    load_scene_with_budget(path, &MemoryBudget::for_machine())
}

/// Reads and validates a scene file under the input policy (`load::paths`: a regular file,
/// at most [`limits::SCENE`] bytes, so a symlink to `/dev/zero` is refused unread), charging
/// its text and that of a camera file it includes to `budget`.
pub fn load_scene_with_budget(path: &Path, budget: &MemoryBudget) -> Result<Scene, SceneError> {
    let text = read_input_text(path, &Input::named("the scene file", limits::SCENE), budget)
        .map_err(|e| SceneError {
            path: path.to_owned(),
            line: None,
            column: None,
            field: None,
            message: input_problem(&e),
        })?;
    parse_scene_with_budget(&text, path, budget)
}

/// Parses and validates scene text; `path` names the file in errors and anchors relative paths.
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, SceneError> {
    parse_scene_with_budget(text, path, &MemoryBudget::for_machine())
}

fn parse_scene_with_budget(
    text: &str,
    path: &Path,
    budget: &MemoryBudget,
) -> Result<Scene, SceneError> {
    let file: SceneFile = toml::from_str(text).map_err(|e| toml_error(text, path, &e))?;
    Validator { text, path, budget }.scene(file)
}

/// Longest TOML parser message kept: serde's messages quote the offending value whole
/// (`invalid type: string "…"`), which may be megabytes.
const MAX_PARSER_MESSAGE_CHARS: usize = 240;

fn toml_error(text: &str, path: &Path, e: &toml::de::Error) -> SceneError {
    let (line, column) = e
        .span()
        .map(|s| locate::line_column(text, s.start))
        .map_or((None, None), |(l, c)| (Some(l), Some(c)));
    SceneError {
        path: path.to_owned(),
        line,
        column,
        field: None,
        message: cut(e.message().trim(), MAX_PARSER_MESSAGE_CHARS),
    }
}

/// What is wrong with an input, without the path [`InputError`]'s message starts with (the
/// scene error names the file itself).
fn input_problem(e: &InputError) -> String {
    let text = e.to_string();
    let prefix = format!("{}: ", e.path().display());
    text.strip_prefix(&prefix).unwrap_or(&text).to_owned()
}

struct Validator<'a> {
    text: &'a str,
    path: &'a Path,
    budget: &'a MemoryBudget,
}

/// Where a field lives: table, index for `[[arrays]]`, key.
type FieldRef<'k> = (&'k str, Option<usize>, &'k str);

impl Validator<'_> {
    fn error(&self, (table, index, key): FieldRef, message: impl Into<String>) -> SceneError {
        let located = locate::locate(self.text, table, index, Some(key))
            .or_else(|| locate::locate(self.text, table, index, None));
        let field = match index {
            Some(i) => format!("{table}[{i}].{key}"),
            None => format!("{table}.{key}"),
        };
        SceneError {
            path: self.path.to_owned(),
            line: located.map(|l| l.0),
            column: located.map(|l| l.1),
            field: Some(field),
            message: message.into(),
        }
    }

    fn finite(&self, at: FieldRef, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(at, format!("must be a finite number, got {}", short(v))))
        }
    }

    fn in_range(&self, at: FieldRef, v: f64, lo: f64, hi: f64) -> Result<f64, SceneError> {
        if (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(self.error(
                at,
                format!(
                    "must lie in [{}, {}], got {}",
                    short(lo),
                    short(hi),
                    short(v)
                ),
            ))
        }
    }

    fn vector(&self, at: FieldRef, v: [f64; 3]) -> Result<DVec3, SceneError> {
        for c in v {
            self.finite(at, c)?;
        }
        Ok(DVec3::from_array(v))
    }

    fn rgb_in(&self, at: FieldRef, v: [f64; 3], lo: f64, hi: f64) -> Result<Rgb, SceneError> {
        for c in v {
            self.in_range(at, c, lo, hi)?;
        }
        Ok(Rgb(v))
    }

    fn scene(&self, file: SceneFile) -> Result<Scene, SceneError> {
        let water = self.water(file.water.unwrap_or_default())?;
        let camera = self.camera_or_file(&file.camera, water.level_m)?;
        let default_size = match &camera {
            CameraSpec::Calibrated(p) => (p.width, p.height),
            CameraSpec::LookAt(_) => (1280, 720),
        };
        let output = self.output(file.output.clone().unwrap_or_default(), default_size)?;
        if output.spectral_bands > 0 && water.iop.is_some() {
            // The per-band optics exist (`WaterSpec::band_optics`), but the spectral shading
            // (shade/spectral.rs) does not read them yet: refused rather than rendered with
            // the channel means spread over the bands and one phase function.
            return Err(self.error(
                ("output", None, "spectral_bands"),
                "a spectral render of a water given by spectra (iop, jerlov-…, chl:…) is not wired into the spectral shading yet; render it in RGB (spectral_bands = 0)",
            ));
        }
        if let CameraSpec::Calibrated(p) = &camera
            && let Err(e) = p.scaled_to(output.width, output.height)
        {
            return Err(self.error(("output", None, "width"), e.to_string()));
        }
        let site = file.site.as_ref().map(|t| self.site(t)).transpose()?;
        let sun = self.sun(file.sun.unwrap_or_default(), site.as_ref())?;
        let sky = self.sky(file.sky.unwrap_or_default())?;
        let bottom_given_depth = file.bottom.as_ref().is_some_and(|b| b.depth_m.is_some());
        let bottom = self.bottom(file.bottom.unwrap_or_default())?;
        let bathymetry = file
            .bathymetry
            .as_ref()
            .map(|t| self.bathymetry(t))
            .transpose()?;
        if bathymetry.is_some() && bottom_given_depth {
            return Err(self.error(
                ("bottom", None, "depth_m"),
                "the [bathymetry] soundings give the depth; remove bottom.depth_m (the bottom's albedo stays in [bottom])",
            ));
        }
        let waves = file
            .waves
            .iter()
            .enumerate()
            .map(|(i, w)| self.wave(i, w))
            .collect::<Result<Vec<_>, _>>()?;
        let wind = file.wind.as_ref().map(|w| self.wind(w)).transpose()?;
        let meshes = file
            .mesh
            .iter()
            .enumerate()
            .map(|(i, m)| self.mesh(i, m))
            .collect::<Result<_, _>>()?;
        let photo = file
            .photo
            .as_ref()
            .map(|t| self.photo(t, file.output.as_ref()))
            .transpose()?;
        Ok(Scene {
            source: self.path.to_owned(),
            output,
            camera,
            site,
            sun,
            sky,
            water,
            bottom,
            bathymetry,
            waves,
            wind,
            meshes,
            photo,
        })
    }

    fn output(&self, t: file::OutputTable, default_size: (u32, u32)) -> Result<Output, SceneError> {
        let side = |key, v: Option<u32>, default| {
            let v = v.unwrap_or(default);
            if (1..=crate::camera::MAX_IMAGE_SIDE).contains(&v) {
                Ok(v)
            } else {
                Err(self.error(
                    ("output", None, key),
                    format!(
                        "must lie in [1, {}], got {v}",
                        crate::camera::MAX_IMAGE_SIDE
                    ),
                ))
            }
        };
        let samples = t.samples_per_pixel.unwrap_or(4);
        if !(1..=1024).contains(&samples) {
            return Err(self.error(
                ("output", None, "samples_per_pixel"),
                format!("must lie in [1, 1024], got {samples}"),
            ));
        }
        let tone_map = match t.tone_map.as_deref().unwrap_or("filmic") {
            "clip" => ToneMap::Clip,
            "filmic" => ToneMap::Filmic,
            other => {
                return Err(self.error(
                    ("output", None, "tone_map"),
                    format!(
                        "unknown tone map {}; expected \"clip\" or \"filmic\"",
                        quote(other)
                    ),
                ));
            }
        };
        let spectral_bands = t.spectral_bands.unwrap_or(0);
        if spectral_bands != 0 && !(3..=300).contains(&spectral_bands) {
            return Err(self.error(
                ("output", None, "spectral_bands"),
                format!("must be 0 (RGB) or lie in [3, 300], got {spectral_bands}"),
            ));
        }
        Ok(Output {
            spectral_bands,
            width: side("width", t.width, default_size.0)?,
            height: side("height", t.height, default_size.1)?,
            samples_per_pixel: samples,
            exposure_ev100: self.in_range(
                ("output", None, "exposure_ev100"),
                t.exposure_ev100.unwrap_or(14.0),
                -10.0,
                30.0,
            )?,
            tone_map,
        })
    }

    /// `[camera]`, or the `[camera]` of the file it names (whose errors name that file).
    fn camera_or_file(
        &self,
        t: &file::CameraTable,
        water_level_m: f64,
    ) -> Result<CameraSpec, SceneError> {
        let Some(name) = &t.file else {
            return self.camera(t, water_level_m);
        };
        let at = ("camera", None, "file");
        let look_at = [
            ("position_m", t.position_m.is_some()),
            ("look_at_m", t.look_at_m.is_some()),
            ("up", t.up.is_some()),
            ("fov_y_deg", t.fov_y_deg.is_some()),
        ];
        let given = look_at.into_iter().chain(calibrated_fields_given(t));
        if let Some((key, _)) = given.into_iter().find(|(_, g)| *g) {
            return Err(self.error(
                ("camera", None, key),
                "the camera comes from `file`; give the other camera fields there, not here",
            ));
        }
        let path = self.existing_file(at, name, "camera")?;
        let text = read_input_text(
            &path,
            &Input::named("the camera file", limits::SCENE),
            self.budget,
        )
        .map_err(|e| {
            self.error(
                at,
                format!("camera file {}: {}", path.display(), input_problem(&e)),
            )
        })?;
        let camera_file: file::CameraFile =
            toml::from_str(&text).map_err(|e| toml_error(&text, &path, &e))?;
        let included = Validator {
            text: &text,
            path: &path,
            budget: self.budget,
        };
        if camera_file.camera.file.is_some() {
            return Err(included.error(
                ("camera", None, "file"),
                "a camera file cannot name another camera file",
            ));
        }
        included.camera(&camera_file.camera, water_level_m)
    }

    fn camera(&self, t: &file::CameraTable, water_level_m: f64) -> Result<CameraSpec, SceneError> {
        let at = |key| ("camera", None, key);
        let position = t
            .position_m
            .ok_or_else(|| self.error(at("position_m"), "is required"))?;
        let position_m = self.vector(at("position_m"), position)?;
        if position_m.z <= water_level_m {
            return Err(self.error(
                at("position_m"),
                format!(
                    "the camera (z = {} m) must be above the water level (water.level_m = {} m): underwater views are not supported",
                    position_m.z, water_level_m
                ),
            ));
        }
        let calibrated_keys = calibrated_fields_given(t);
        let calibrated = calibrated_keys.iter().find(|(_, g)| *g);
        if let Some((key, _)) = calibrated {
            for (other, given) in [
                ("look_at_m", t.look_at_m.is_some()),
                ("up", t.up.is_some()),
                ("fov_y_deg", t.fov_y_deg.is_some()),
            ] {
                if given {
                    return Err(self.error(
                        at(other),
                        format!("belongs to the look-at form, but {key} is of the calibrated form; use one form"),
                    ));
                }
            }
            return self
                .calibrated_camera(t, position_m)
                .map(CameraSpec::Calibrated);
        }
        let look_at = t.look_at_m.ok_or_else(|| {
            self.error(
                at("look_at_m"),
                "is required (or give the calibrated form: yaw_deg, pitch_deg, roll_deg, focal_px, principal_point_px, k1, image_size_px; or file)",
            )
        })?;
        let look_at_m = self.vector(("camera", None, "look_at_m"), look_at)?;
        let up = self.vector(("camera", None, "up"), t.up.unwrap_or([0.0, 0.0, 1.0]))?;
        let fov_y_deg = t.fov_y_deg.unwrap_or(45.0);
        if !(fov_y_deg > 0.0 && fov_y_deg <= 179.0) {
            return Err(self.error(
                ("camera", None, "fov_y_deg"),
                format!("must lie in (0, 179], got {}", short(fov_y_deg)),
            ));
        }
        let forward = look_at_m - position_m;
        if forward.length() < 1e-9 {
            return Err(self.error(("camera", None, "look_at_m"), "coincides with position_m"));
        }
        if forward.normalize().cross(up).length() < 1e-9 {
            return Err(self.error(
                ("camera", None, "up"),
                "is parallel to the viewing direction (or zero)",
            ));
        }
        Ok(CameraSpec::LookAt(LookAtCamera {
            position_m,
            look_at_m,
            up,
            fov_y_deg,
        }))
    }

    /// The calibrated form; every one of its fields is required.
    fn calibrated_camera(
        &self,
        t: &file::CameraTable,
        position_m: DVec3,
    ) -> Result<CameraParameters, SceneError> {
        let at = |key| ("camera", None, key);
        let required = |key: &'static str, v: Option<f64>| {
            v.ok_or_else(|| self.error(at(key), "is required by the calibrated form"))
                .and_then(|v| self.finite(at(key), v))
        };
        let yaw_deg = required("yaw_deg", t.yaw_deg)?;
        let pitch_deg = self.in_range(
            at("pitch_deg"),
            required("pitch_deg", t.pitch_deg)?,
            -90.0,
            90.0,
        )?;
        let roll_deg = required("roll_deg", t.roll_deg)?;
        let focal_px = required("focal_px", t.focal_px)?;
        if focal_px <= 0.0 {
            return Err(self.error(
                at("focal_px"),
                format!("must be positive, got {}", short(focal_px)),
            ));
        }
        let [cx, cy] = t.principal_point_px.ok_or_else(|| {
            self.error(
                at("principal_point_px"),
                "is required by the calibrated form",
            )
        })?;
        let cx = self.finite(at("principal_point_px"), cx)?;
        let cy = self.finite(at("principal_point_px"), cy)?;
        let k1 = required("k1", t.k1)?;
        let [width, height] = t.image_size_px.ok_or_else(|| {
            self.error(
                at("image_size_px"),
                "is required by the calibrated form: the photo size the camera was calibrated at",
            )
        })?;
        let parameters = CameraParameters {
            position_m,
            camera_from_site: YawPitchRoll {
                yaw_deg,
                pitch_deg,
                roll_deg,
            }
            .camera_from_site(),
            focal_px,
            principal_point_px: DVec2::new(cx, cy),
            lens: RadialK1 { k1 },
            width,
            height,
        };
        PinholeCamera::from_parameters(&parameters).map_err(|e| {
            let key = match e {
                CameraError::ImageSize(..) => "image_size_px",
                CameraError::FocalLength(_) => "focal_px",
                CameraError::PrincipalPoint(..) => "principal_point_px",
                _ => "k1",
            };
            self.error(at(key), e.to_string())
        })?;
        Ok(parameters)
    }

    fn site(&self, t: &file::SiteTable) -> Result<SiteSpec, SceneError> {
        let at = |key| ("site", None, key);
        let required = |key, v: Option<f64>| {
            v.ok_or_else(|| self.error(at(key), format!("[site] needs {key}")))
        };
        let latitude_deg = self.in_range(
            at("latitude_deg"),
            required("latitude_deg", t.latitude_deg)?,
            -90.0,
            90.0,
        )?;
        let longitude_deg = self.in_range(
            at("longitude_deg"),
            required("longitude_deg", t.longitude_deg)?,
            -180.0,
            180.0,
        )?;
        let elevation_m = self.in_range(
            at("elevation_m"),
            t.elevation_m.unwrap_or(0.0),
            -500.0,
            9000.0,
        )?;
        let pressure_hpa = self.in_range(
            at("pressure_hpa"),
            t.pressure_hpa
                .unwrap_or_else(|| crate::sky::solar_position::standard_pressure_hpa(elevation_m)),
            100.0,
            1100.0,
        )?;
        let temperature_c = self.in_range(
            at("temperature_c"),
            t.temperature_c.unwrap_or(10.0),
            -90.0,
            60.0,
        )?;
        Ok(SiteSpec {
            latitude_deg,
            longitude_deg,
            elevation_m,
            pressure_hpa,
            temperature_c,
        })
    }

    fn sun(&self, t: file::SunTable, site: Option<&SiteSpec>) -> Result<SunSpec, SceneError> {
        use crate::sky::solar_position::{DEFAULT_DELTA_T_S, Instant, solar_position};
        let at = |key| ("sun", None, key);
        let (zenith_deg, azimuth_deg, time) = match &t.date_time {
            None => {
                if t.delta_t_s.is_some() {
                    return Err(self.error(at("delta_t_s"), "applies only with date_time"));
                }
                let zenith_deg =
                    self.in_range(at("zenith_deg"), t.zenith_deg.unwrap_or(45.0), 0.0, 180.0)?;
                let azimuth_deg = self.finite(at("azimuth_deg"), t.azimuth_deg.unwrap_or(180.0))?;
                (zenith_deg, azimuth_deg, None)
            }
            Some(text) => {
                for (key, given) in [
                    ("zenith_deg", t.zenith_deg.is_some()),
                    ("azimuth_deg", t.azimuth_deg.is_some()),
                ] {
                    if given {
                        return Err(self.error(
                            at(key),
                            format!("give either date_time (with [site]) or {key}, not both"),
                        ));
                    }
                }
                let Some(site) = site else {
                    return Err(self.error(
                        at("date_time"),
                        "the sun's position from date_time needs [site] latitude_deg and longitude_deg",
                    ));
                };
                let date_time =
                    date_time::parse_date_time(text).map_err(|e| self.error(at("date_time"), e))?;
                if date_time.year > 6000 {
                    return Err(self.error(
                        at("date_time"),
                        format!(
                            "year {}: the solar position algorithm covers the years −2000 to 6000",
                            date_time.year
                        ),
                    ));
                }
                let delta_t_s = self.in_range(
                    at("delta_t_s"),
                    t.delta_t_s.unwrap_or(DEFAULT_DELTA_T_S),
                    -100.0,
                    200.0,
                )?;
                let instant = Instant::from_utc(
                    date_time.year,
                    date_time.month,
                    date_time.day,
                    date_time.utc_seconds_of_day(),
                    delta_t_s,
                );
                let position = solar_position(&site.observer(), instant);
                let time = SunTime {
                    text: text.clone(),
                    date_time,
                    delta_t_s,
                };
                (position.zenith_deg, position.azimuth_deg, Some(time))
            }
        };
        let normal_illuminance_lux = match (
            t.direct_normal_illuminance_lux,
            t.direct_normal_irradiance_w_m2,
        ) {
            (Some(_), Some(_)) => {
                return Err(self.error(
                    at("direct_normal_irradiance_w_m2"),
                    "give either direct_normal_illuminance_lux or direct_normal_irradiance_w_m2, not both",
                ));
            }
            (Some(lux), None) => {
                self.in_range(at("direct_normal_illuminance_lux"), lux, 0.0, 2e5)?
            }
            (None, Some(w)) => {
                let w = self.in_range(at("direct_normal_irradiance_w_m2"), w, 0.0, 1500.0)?;
                let efficacy = self.in_range(
                    at("luminous_efficacy_lm_w"),
                    t.luminous_efficacy_lm_w.unwrap_or(95.0),
                    50.0,
                    200.0,
                )?;
                w * efficacy
            }
            (None, None) => 90_000.0,
        };
        if t.luminous_efficacy_lm_w.is_some() && t.direct_normal_irradiance_w_m2.is_none() {
            return Err(self.error(
                at("luminous_efficacy_lm_w"),
                "applies only with direct_normal_irradiance_w_m2",
            ));
        }
        let cct_k = self.in_range(
            at("cct_k"),
            t.cct_k.unwrap_or(5800.0),
            *CCT_RANGE_K.start(),
            *CCT_RANGE_K.end(),
        )?;
        Ok(SunSpec {
            zenith_deg,
            azimuth_deg,
            time,
            normal_illuminance_lux,
            cct_k,
        })
    }

    fn sky(&self, t: file::SkyTable) -> Result<SkySpec, SceneError> {
        let at = |key| ("sky", None, key);
        let model = t.model.as_deref().unwrap_or("cie-clear");
        let distribution = CieDistribution::from_name(model).ok_or_else(|| {
            self.error(
                at("model"),
                format!(
                    "unknown sky \"{model}\"; expected {}",
                    crate::sky::cie::SKY_NAMES
                ),
            )
        })?;
        let overcast = distribution.is_some_and(|d| d.is_overcast());
        let brightness = match (t.horizontal_illuminance_lux, t.zenith_luminance_cd_m2) {
            (Some(_), Some(_)) => {
                return Err(self.error(
                    at("zenith_luminance_cd_m2"),
                    "give either horizontal_illuminance_lux or zenith_luminance_cd_m2, not both",
                ));
            }
            (Some(e), None) => SkyBrightness::HorizontalIlluminanceLux(self.in_range(
                at("horizontal_illuminance_lux"),
                e,
                0.0,
                2e5,
            )?),
            (None, Some(l)) => SkyBrightness::ZenithLuminanceCdM2(self.in_range(
                at("zenith_luminance_cd_m2"),
                l,
                0.0,
                1e5,
            )?),
            (None, None) => SkyBrightness::HorizontalIlluminanceLux(
                CieDistribution::default_horizontal_illuminance_lux(distribution),
            ),
        };
        let (zenith_default, horizon_default) = if overcast {
            (6500.0, 6500.0)
        } else {
            (20_000.0, 8_000.0)
        };
        let cct = |key, v: Option<f64>, default| {
            self.in_range(
                at(key),
                v.unwrap_or(default),
                *CCT_RANGE_K.start(),
                *CCT_RANGE_K.end(),
            )
        };
        Ok(SkySpec {
            distribution,
            brightness,
            zenith_cct_k: cct("zenith_cct_k", t.zenith_cct_k, zenith_default)?,
            horizon_cct_k: cct("horizon_cct_k", t.horizon_cct_k, horizon_default)?,
        })
    }

    fn water(&self, t: file::WaterTable) -> Result<WaterSpec, SceneError> {
        let at = |key| ("water", None, key);
        if let Some(spectral) = self.spectral_water(&t)? {
            return self.iop_water(&t, spectral);
        }
        let preset_name = t
            .preset
            .clone()
            .unwrap_or_else(|| "kaneda-fine-day".to_owned());
        let preset = presets::water_preset(&preset_name).ok_or_else(|| {
            let known: Vec<&str> = presets::WATER_PRESETS.iter().map(|p| p.name).collect();
            self.error(
                at("preset"),
                format!(
                    "unknown water preset \"{preset_name}\"; known: {}, jerlov-I … jerlov-III, chl:MG_PER_M3 (Case-1 water)",
                    known.join(", ")
                ),
            )
        })?;
        let level_m = self.finite(at("level_m"), t.level_m.unwrap_or(0.0))?;
        let refractive_index = self.in_range(
            at("refractive_index"),
            t.refractive_index.unwrap_or(preset.refractive_index),
            1.0,
            2.0,
        )?;
        let scattering = self.rgb_in(
            at("scattering_per_m"),
            t.scattering_per_m.unwrap_or(preset.scattering_per_m),
            0.0,
            1e3,
        )?;
        let absorption = match (t.absorption_per_m, t.attenuation_per_m) {
            (Some(_), Some(_)) => {
                return Err(self.error(
                    at("attenuation_per_m"),
                    "give either absorption_per_m or attenuation_per_m (c = a + b), not both",
                ));
            }
            (Some(a), None) => self.rgb_in(at("absorption_per_m"), a, 0.0, 1e3)?,
            (None, Some(c)) => {
                let c = self.rgb_in(at("attenuation_per_m"), c, 0.0, 1e3)?;
                c.zip(scattering, |c, b| c - b)
            }
            (None, None) => Rgb(preset.absorption_per_m),
        };
        let phase = match (&t.phase_function, t.phase_e_f, t.phase_e_b) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                return Err(self.error(
                    at("phase_function"),
                    "give either phase_function or phase_e_f/phase_e_b (a Beardsley–Zaneveld lobe), not both",
                ));
            }
            (Some(text), None, None) => self.phase_function(text)?,
            (None, None, None) => preset.phase.clone(),
            (None, e_f, e_b) => {
                // Either parameter given makes the lobe Beardsley–Zaneveld; the other comes from
                // the preset's lobe, or the default particle lobe.
                let (f0, b0) = match preset.phase {
                    PhaseSpec::BeardsleyZaneveld { e_f, e_b } => (e_f, e_b),
                    _ => (presets::PARTICLE_E_F, presets::PARTICLE_E_B),
                };
                let (e_f, e_b) = (e_f.unwrap_or(f0), e_b.unwrap_or(b0));
                for (key, v) in [("phase_e_f", e_f), ("phase_e_b", e_b)] {
                    if !(0.0..1.0).contains(&v) {
                        return Err(self.error(
                            at(key),
                            format!("must lie in [0, 1) (the Beardsley–Zaneveld integral diverges at 1), got {}", short(v)),
                        ));
                    }
                }
                PhaseSpec::BeardsleyZaneveld { e_f, e_b }
            }
        };
        let phase_function = phase
            .function()
            .map_err(|e| self.error(at("phase_e_f"), e.to_string()))?;
        if let Err(e) = WaterOptics::with_phases(
            refractive_index,
            absorption,
            scattering,
            [
                phase_function.clone(),
                phase_function.clone(),
                phase_function,
            ],
        ) {
            let key = if t.attenuation_per_m.is_some() {
                "attenuation_per_m"
            } else {
                "absorption_per_m"
            };
            let hint = if t.attenuation_per_m.is_some() {
                " (absorption = attenuation − scattering)"
            } else {
                ""
            };
            return Err(self.error(at(key), format!("{e}{hint}")));
        }
        let (model, sky_light) = self.water_model(&t)?;
        Ok(WaterSpec {
            preset: Some(preset_name),
            model,
            sky_light,
            level_m,
            refractive_index,
            absorption_per_m: absorption,
            scattering_per_m: scattering,
            phase,
            spectral_salinity_psu: preset.spectral_salinity_psu.filter(|_| {
                t.absorption_per_m.is_none()
                    && t.attenuation_per_m.is_none()
                    && t.scattering_per_m.is_none()
            }),
            iop: None,
        })
    }

    /// `[water] phase_function`, parsed.
    fn phase_function(&self, text: &str) -> Result<PhaseSpec, SceneError> {
        // A table file is resolved against the scene's folder, like every path of it.
        let folder = self.path.parent().unwrap_or(Path::new("."));
        let mut load = |file: &str| {
            crate::load::phase_table::load_phase_table(&folder.join(file), self.budget)
                .map(std::sync::Arc::new)
                .map_err(|e| e.to_string())
        };
        PhaseSpec::parse(text, &mut load)
            .map_err(|e| self.error(("water", None, "phase_function"), e.to_string()))
    }

    /// The water model and the sky-light method of `[water]`.
    fn water_model(
        &self,
        t: &file::WaterTable,
    ) -> Result<(WaterModel, SkyLightMethod), SceneError> {
        let at = |key| ("water", None, key);
        let model = match &t.model {
            None => WaterModel::QssMultipleScattering,
            Some(name) => name
                .parse()
                .map_err(|e: String| self.error(at("model"), e))?,
        };
        let sky_light = match t.sky_light.as_deref() {
            None | Some("table") => SkyLightMethod::Table,
            Some("effective-sun") => SkyLightMethod::EffectiveSun,
            Some(other) => {
                return Err(self.error(
                    at("sky_light"),
                    format!(
                        "unknown sky-light method {}; expected \"table\" or \"effective-sun\"",
                        quote(other)
                    ),
                ));
            }
        };
        Ok((model, sky_light))
    }

    /// A water given by spectra: `iop = "file.csv"`, or a `jerlov-…` / `chl:…` preset.
    /// `None` for an RGB water.
    fn spectral_water(
        &self,
        t: &file::WaterTable,
    ) -> Result<Option<spectral_presets::SpectralPreset>, SceneError> {
        let at = |key| ("water", None, key);
        let preset = match t.preset.as_deref().map(spectral_presets::spectral_preset) {
            Some(Some(resolved)) => Some(resolved.map_err(|e| self.error(at("preset"), e))?),
            _ => None,
        };
        let Some(name) = &t.iop else {
            return Ok(preset);
        };
        if t.preset.is_some() {
            return Err(self.error(
                at("iop"),
                "give either iop (a spectrum file) or preset, not both",
            ));
        }
        let path = self.existing_file(at("iop"), name, "IOP spectrum")?;
        let spectrum = load_iop_spectrum(&path, self.budget)
            .map_err(|e| self.error(at("iop"), e.to_string()))?;
        Ok(Some(spectral_presets::SpectralPreset {
            name: name.clone(),
            description: format!("IOP spectrum {}", path.display()),
            spectrum,
            // A measured spectrum's molecular part: fresh water (module docs of
            // optics::iop_water; the scene-format doc states the choice).
            salinity_psu: FRESH_WATER_SALINITY_PSU,
            refractive_index: 1.333,
        }))
    }

    /// `[water]` of a water given by spectra.
    fn iop_water(
        &self,
        t: &file::WaterTable,
        source: spectral_presets::SpectralPreset,
    ) -> Result<WaterSpec, SceneError> {
        let at = |key| ("water", None, key);
        let key = if t.iop.is_some() { "iop" } else { "preset" };
        for (given, field) in [
            (t.absorption_per_m.is_some(), "absorption_per_m"),
            (t.attenuation_per_m.is_some(), "attenuation_per_m"),
            (t.scattering_per_m.is_some(), "scattering_per_m"),
        ] {
            if given {
                return Err(self.error(
                    at(field),
                    format!(
                        "the water's spectra ({key} = {}) give its coefficients; remove {field}",
                        quote(&source.name)
                    ),
                ));
            }
        }
        let level_m = self.finite(at("level_m"), t.level_m.unwrap_or(0.0))?;
        let refractive_index = self.in_range(
            at("refractive_index"),
            t.refractive_index.unwrap_or(source.refractive_index),
            1.0,
            2.0,
        )?;
        let lobe_given = t.phase_e_f.is_some() || t.phase_e_b.is_some();
        let field = if t.phase_function.is_some() {
            "phase_function"
        } else if t.phase_e_f.is_some() {
            "phase_e_f"
        } else {
            "phase_e_b"
        };
        if (lobe_given || t.phase_function.is_some()) && source.spectrum.has_backscattering() {
            return Err(self.error(
                at(field),
                format!(
                    "the water's backscattering (the bb of {}) decides its phase function (molecular + Fournier–Forand per channel); remove {field}, or the bb column",
                    quote(&source.name)
                ),
            ));
        }
        let phase = match &t.phase_function {
            Some(_) if lobe_given => {
                return Err(self.error(
                    at("phase_function"),
                    "give either phase_function or phase_e_f/phase_e_b (a Beardsley–Zaneveld lobe), not both",
                ));
            }
            Some(text) => self.phase_function(text)?,
            None => PhaseSpec::BeardsleyZaneveld {
                e_f: t.phase_e_f.unwrap_or(presets::PARTICLE_E_F),
                e_b: t.phase_e_b.unwrap_or(presets::PARTICLE_E_B),
            },
        };
        let rule = if source.spectrum.has_backscattering() {
            IopPhase::FromBackscattering
        } else {
            IopPhase::Given(
                phase
                    .function()
                    .map_err(|e| self.error(at(field), e.to_string()))?,
            )
        };
        let iop = IopWater::new(
            std::sync::Arc::new(source.spectrum),
            source.salinity_psu,
            rule,
        )
        .map_err(|e| self.error(at(key), format!("{}: {e}", source.name)))?;
        let optics = iop
            .rgb_optics(refractive_index)
            .map_err(|e| self.error(at(key), format!("{}: {e}", source.name)))?;
        let (model, sky_light) = self.water_model(t)?;
        Ok(WaterSpec {
            preset: t.preset.clone(),
            model,
            sky_light,
            level_m,
            refractive_index,
            absorption_per_m: optics.absorption(),
            scattering_per_m: optics.scattering(),
            phase,
            spectral_salinity_psu: None,
            iop: Some(iop),
        })
    }

    fn bottom(&self, t: file::BottomTable) -> Result<BottomSpec, SceneError> {
        let at = |key| ("bottom", None, key);
        let depth_m = t.depth_m.unwrap_or(8.0);
        if depth_m.is_nan() || depth_m < 0.0 {
            return Err(self.error(
                at("depth_m"),
                format!("must be ≥ 0 (or inf), got {}", short(depth_m)),
            ));
        }
        Ok(BottomSpec {
            depth_m,
            albedo: self.rgb_in(
                at("albedo"),
                t.albedo.unwrap_or([0.10, 0.075, 0.05]),
                0.0,
                1.0,
            )?,
            albedo_map: t
                .albedo_map
                .as_deref()
                .map(|p| self.existing_file(at("albedo_map"), p, "bottom albedo map"))
                .transpose()?,
        })
    }

    /// A path of the scene file, resolved against its folder; it must name an existing
    /// regular file (a directory or a device is named as what it is).
    fn existing_file(&self, at: FieldRef, path: &str, what: &str) -> Result<PathBuf, SceneError> {
        let resolved = self.path.parent().unwrap_or(Path::new(".")).join(path);
        let described = format!("{what} file");
        match resolve(&resolved, &Input::named(&described, u64::MAX)) {
            Ok(_) => Ok(resolved),
            Err(e) => {
                // "does not exist", "is a directory, not a regular file", or an I/O error.
                let problem = input_problem(&e);
                let problem = problem
                    .strip_prefix(&format!("{described} "))
                    .map_or_else(|| format!(": {problem}"), |p| format!(" {p}"));
                Err(self.error(at, format!("{described} {}{problem}", resolved.display())))
            }
        }
    }

    fn bathymetry(&self, t: &file::BathymetryTable) -> Result<BathymetrySpec, SceneError> {
        use crate::bathymetry::ValueKind;
        let at = |key| ("bathymetry", None, key);
        let values = match t.values.as_deref() {
            None | Some("depth") => ValueKind::Depth,
            Some("elevation") => ValueKind::Elevation,
            Some(other) => {
                return Err(self.error(
                    at("values"),
                    format!(
                        "expected \"depth\" (positive down) or \"elevation\" (positive up), got {}",
                        quote(other)
                    ),
                ));
            }
        };
        let bottom_path = match t.bottom_path.as_deref() {
            None | Some("exact") => BottomPath::Exact,
            Some("flat") => BottomPath::Flat,
            Some(other) => {
                return Err(self.error(
                    at("bottom_path"),
                    format!("expected \"exact\" or \"flat\", got {}", quote(other)),
                ));
            }
        };
        let merge_tolerance_m = t.merge_tolerance_m.unwrap_or(0.01);
        if !(merge_tolerance_m.is_finite() && merge_tolerance_m >= 0.0) {
            return Err(self.error(
                at("merge_tolerance_m"),
                format!(
                    "must be a finite number ≥ 0, got {}",
                    short(merge_tolerance_m)
                ),
            ));
        }
        Ok(BathymetrySpec {
            soundings: self.existing_file(at("soundings"), &t.soundings, "soundings")?,
            values,
            datum_offset_m: self.finite(at("datum_offset_m"), t.datum_offset_m.unwrap_or(0.0))?,
            shoreline: t
                .shoreline
                .as_deref()
                .map(|s| self.existing_file(at("shoreline"), s, "shoreline"))
                .transpose()?,
            merge_tolerance_m,
            bottom_path,
            land_albedo: self.rgb_in(
                at("land_albedo"),
                t.land_albedo.unwrap_or([0.11, 0.12, 0.07]),
                0.0,
                1.0,
            )?,
        })
    }

    fn wave(&self, i: usize, t: &file::WavesTable) -> Result<StokesWaveSpec, SceneError> {
        let at = |key| ("waves", Some(i), key);
        let order = t.order.unwrap_or(3);
        if !(1..=3).contains(&order) {
            return Err(self.error(
                at("order"),
                format!("the Stokes order must be 1, 2 or 3, got {order}"),
            ));
        }
        let spec = StokesWaveSpec {
            amplitude_m: t.amplitude_m,
            wavelength_m: t.wavelength_m,
            direction_deg: t.direction_deg,
            phase_deg: t.phase_deg.unwrap_or(0.0),
            order: order as u8,
        };
        // Built once in deep water to check it; the renderer builds it again for the
        // scene's depth (the clamping warning is reported then).
        StokesWave::new(&spec, f64::INFINITY).map_err(|e| {
            use crate::waves::stokes::WaveError;
            let key = match &e {
                WaveError::NotFinite { field, .. } => field,
                WaveError::Wavelength(_) => "wavelength_m",
                WaveError::Amplitude(_) | WaveError::TooSteep { .. } => "amplitude_m",
                WaveError::Order(_) => "order",
            };
            self.error(at(key), e.to_string())
        })?;
        Ok(spec)
    }

    fn wind(&self, t: &file::WindTable) -> Result<WindSpec, SceneError> {
        use crate::waves::spectrum::{self, WindError};
        let at = |key| ("wind", None, key);
        let spectrum = match t.spectrum.as_deref() {
            None | Some("jonswap") if t.fetch_m.is_some() || t.gamma.is_some() => {
                SpectrumKind::Jonswap {
                    gamma: t.gamma.unwrap_or(spectrum::DEFAULT_JONSWAP_GAMMA),
                }
            }
            None | Some("pierson-moskowitz") => SpectrumKind::PiersonMoskowitz,
            Some("jonswap") => SpectrumKind::Jonswap {
                gamma: spectrum::DEFAULT_JONSWAP_GAMMA,
            },
            Some(other) => {
                return Err(self.error(
                    at("spectrum"),
                    format!(
                        "expected \"pierson-moskowitz\" or \"jonswap\", got {}",
                        quote(other)
                    ),
                ));
            }
        };
        if t.gamma.is_some() && spectrum == SpectrumKind::PiersonMoskowitz {
            return Err(self.error(
                at("gamma"),
                "gamma is JONSWAP's peak enhancement; the Pierson–Moskowitz spectrum has none",
            ));
        }
        let seed = t.seed.unwrap_or(1);
        if seed < 0 {
            return Err(self.error(at("seed"), format!("must be ≥ 0, got {seed}")));
        }
        let components = t.components.unwrap_or(spectrum::DEFAULT_COMPONENTS as i64);
        if !(1..=spectrum::MAX_COMPONENTS as i64).contains(&components) {
            return Err(self.error(
                at("components"),
                format!(
                    "must be 1 to {}, got {components}",
                    spectrum::MAX_COMPONENTS
                ),
            ));
        }
        let spec = WindSpec {
            speed_m_s: t.speed_m_s,
            direction_deg: t.direction_deg,
            seed: seed as u64,
            spectrum,
            fetch_m: t.fetch_m,
            components: components as usize,
        };
        spectrum::wind_components(&spec).map_err(|e| {
            let key = match &e {
                WindError::NotFinite { field, .. } => field,
                WindError::NegativeSpeed(_) | WindError::SpeedTooHigh(_) => "speed_m_s",
                WindError::Components(_) => "components",
                WindError::Gamma(_) => "gamma",
                WindError::FetchMissing
                | WindError::FetchWithoutJonswap(_)
                | WindError::Fetch(_) => "fetch_m",
                WindError::Depth(_) | WindError::Component(_) => "speed_m_s",
            };
            self.error(at(key), e.to_string())
        })?;
        Ok(spec)
    }

    fn mesh(&self, i: usize, t: &file::MeshTable) -> Result<MeshSpec, SceneError> {
        let at = |key| ("mesh", Some(i), key);
        let base = self.path.parent().unwrap_or(Path::new("."));
        let path = base.join(&t.path);
        self.existing_file(at("path"), &t.path, "mesh")?;
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let is_gltf = matches!(extension.as_deref(), Some("gltf" | "glb"));
        if !is_gltf && extension.as_deref() != Some("obj") {
            return Err(self.error(
                at("path"),
                format!(
                    "{}: unsupported mesh format; expected .obj, .gltf or .glb",
                    path.display()
                ),
            ));
        }
        let up_axis =
            match (t.up_axis.as_deref(), is_gltf) {
                (None, _) => UpAxis::Z,
                (Some(_), true) => return Err(self.error(
                    at("up_axis"),
                    "glTF is always +Y up and converted automatically; up_axis applies to OBJ only",
                )),
                (Some("z"), false) => UpAxis::Z,
                (Some("y"), false) => UpAxis::Y,
                (Some(other), false) => {
                    return Err(self.error(
                        at("up_axis"),
                        format!("expected \"z\" or \"y\", got {}", quote(other)),
                    ));
                }
            };
        let scale = match t.scale.unwrap_or(Scale::Uniform(1.0)) {
            Scale::Uniform(s) => DVec3::splat(s),
            Scale::PerAxis(s) => DVec3::from_array(s),
        };
        if !scale.is_finite() || scale.to_array().contains(&0.0) {
            return Err(self.error(
                at("scale"),
                format!(
                    "must be finite and non-zero, got [{}, {}, {}]",
                    short(scale.x),
                    short(scale.y),
                    short(scale.z)
                ),
            ));
        }
        let albedo_override = t
            .albedo
            .map(|a| {
                self.rgb_in(at("albedo"), a, 0.0, 1.0)
                    .map(|c| Vec3::from_array(c.to_f32()))
            })
            .transpose()?;
        Ok(MeshSpec {
            path,
            field: format!("mesh[{i}]"),
            up_axis,
            placement: Placement {
                translation_m: self
                    .vector(at("translation_m"), t.translation_m.unwrap_or([0.0; 3]))?,
                rotation_deg: self
                    .vector(at("rotation_deg"), t.rotation_deg.unwrap_or([0.0; 3]))?,
                scale,
            },
            albedo_override,
            role: self.mesh_role(i, t.role.as_deref())?,
        })
    }
}

/// The calibrated camera form's own fields (beyond `position_m`), and whether each is given.
fn calibrated_fields_given(t: &file::CameraTable) -> [(&'static str, bool); 7] {
    [
        ("yaw_deg", t.yaw_deg.is_some()),
        ("pitch_deg", t.pitch_deg.is_some()),
        ("roll_deg", t.roll_deg.is_some()),
        ("focal_px", t.focal_px.is_some()),
        ("principal_point_px", t.principal_point_px.is_some()),
        ("k1", t.k1.is_some()),
        ("image_size_px", t.image_size_px.is_some()),
    ]
}
