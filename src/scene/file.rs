//! The scene file as written: TOML, every table `deny_unknown_fields`, units in the field
//! names, optional fields as `Option` so that defaults and presets are applied in one place
//! (the `Validator` of `super`). docs/scene-format.md documents every field.

use serde::Deserialize;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub output: Option<OutputTable>,
    pub camera: CameraTable,
    pub site: Option<SiteTable>,
    pub sun: Option<SunTable>,
    pub sky: Option<SkyTable>,
    pub water: Option<WaterTable>,
    pub bottom: Option<BottomTable>,
    pub bathymetry: Option<BathymetryTable>,
    #[serde(default)]
    pub waves: Vec<WavesTable>,
    pub wind: Option<WindTable>,
    #[serde(default)]
    pub mesh: Vec<MeshTable>,
    pub photo: Option<PhotoTable>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputTable {
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub samples_per_pixel: Option<u32>,
    pub spectral_bands: Option<usize>,
    pub exposure_ev100: Option<f64>,
    pub tone_map: Option<String>,
}

/// `[camera]`: the look-at form (position_m, look_at_m, up, fov_y_deg), the calibrated
/// form (position_m, yaw/pitch/roll_deg, focal_px, principal_point_px, k1, image_size_px),
/// or `file` naming a TOML file whose own `[camera]` holds one of them.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraTable {
    pub file: Option<String>,
    pub position_m: Option<[f64; 3]>,
    pub look_at_m: Option<[f64; 3]>,
    pub up: Option<[f64; 3]>,
    pub fov_y_deg: Option<f64>,
    pub yaw_deg: Option<f64>,
    pub pitch_deg: Option<f64>,
    pub roll_deg: Option<f64>,
    pub focal_px: Option<f64>,
    pub principal_point_px: Option<[f64; 2]>,
    pub k1: Option<f64>,
    pub image_size_px: Option<[u32; 2]>,
}

/// A camera file (`[camera] file = "camera.toml"`), as `aquatint calibrate` writes it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraFile {
    pub camera: CameraTable,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SunTable {
    pub date_time: Option<String>,
    pub delta_t_s: Option<f64>,
    pub zenith_deg: Option<f64>,
    pub azimuth_deg: Option<f64>,
    pub direct_normal_illuminance_lux: Option<f64>,
    pub direct_normal_irradiance_w_m2: Option<f64>,
    pub luminous_efficacy_lm_w: Option<f64>,
    pub cct_k: Option<f64>,
}

/// `[site]`: where on the Earth the scene is, for the sun's position from `[sun] date_time`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiteTable {
    pub latitude_deg: Option<f64>,
    pub longitude_deg: Option<f64>,
    pub elevation_m: Option<f64>,
    pub pressure_hpa: Option<f64>,
    pub temperature_c: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkyTable {
    pub model: Option<String>,
    pub horizontal_illuminance_lux: Option<f64>,
    pub zenith_luminance_cd_m2: Option<f64>,
    pub zenith_cct_k: Option<f64>,
    pub horizon_cct_k: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaterTable {
    pub preset: Option<String>,
    /// A `wavelength_nm,a,b[,bb]` CSV file, relative to the scene file.
    pub iop: Option<String>,
    pub level_m: Option<f64>,
    pub refractive_index: Option<f64>,
    pub absorption_per_m: Option<[f64; 3]>,
    pub attenuation_per_m: Option<[f64; 3]>,
    pub scattering_per_m: Option<[f64; 3]>,
    pub phase_e_f: Option<f64>,
    pub phase_e_b: Option<f64>,
    /// The text form of `optics::phase::spec` ("hg:0.92", "petzold", "table:vsf.csv", …).
    pub phase_function: Option<String>,
    pub model: Option<String>,
    pub sky_light: Option<String>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BottomTable {
    pub depth_m: Option<f64>,
    pub albedo: Option<[f64; 3]>,
    pub albedo_map: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BathymetryTable {
    pub soundings: String,
    pub values: Option<String>,
    pub datum_offset_m: Option<f64>,
    pub shoreline: Option<String>,
    pub merge_tolerance_m: Option<f64>,
    pub bottom_path: Option<String>,
    pub land_albedo: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WavesTable {
    pub amplitude_m: f64,
    pub wavelength_m: f64,
    pub direction_deg: f64,
    pub phase_deg: Option<f64>,
    pub order: Option<i64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindTable {
    pub speed_m_s: f64,
    pub direction_deg: f64,
    pub seed: Option<i64>,
    pub spectrum: Option<String>,
    pub fetch_m: Option<f64>,
    pub gamma: Option<f64>,
    pub components: Option<i64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshTable {
    pub path: String,
    pub up_axis: Option<String>,
    pub translation_m: Option<[f64; 3]>,
    pub rotation_deg: Option<[f64; 3]>,
    pub scale: Option<Scale>,
    pub albedo: Option<[f64; 3]>,
    pub role: Option<String>,
}

/// A uniform scale factor or one per axis.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
pub enum Scale {
    Uniform(f64),
    PerAxis([f64; 3]),
}

/// `[photo]`: the site photograph a montage is composited over (docs/montage.md).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhotoTable {
    pub path: String,
    pub water_mode: Option<String>,
    pub water: Option<RegionTable>,
    pub foreground: Option<RegionTable>,
    pub exposure_match: Option<RegionTable>,
}

/// A region of the photo: polygons in photo pixels, a mask image, or both (their union).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionTable {
    #[serde(default)]
    pub polygons: Vec<Vec<[f64; 2]>>,
    pub mask: Option<String>,
}
