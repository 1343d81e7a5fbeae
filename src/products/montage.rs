//! A photo montage from a scene with `[photo]`: the photo and its region masks read and
//! checked against each other, the output size taken from the photo, then the render's
//! layers composited over it (`composite::montage`), with the exposure matched on a region
//! when the scene asks. docs/montage.md is the user's guide.

use crate::budget::{BudgetError, MemoryBudget};
use crate::composite::mask::{Coverage, polygon_coverage};
use crate::composite::montage::{
    DisplayMapping, ExposureFit, MontageImage, PhotoPixels, composite_montage, fit_exposure,
};
use crate::composite::tone::exposure_scale;
use crate::load::photo::{Photo, PhotoError, read_photo, read_photo_header};
use crate::products::layers::LayeredRender;
use crate::scene::{MeshRole, Output, PhotoSpec, RegionSpec, Scene};
use std::path::PathBuf;

/// Why a montage cannot be made; each message names the file and the field.
#[derive(Debug, thiserror::Error)]
pub enum MontageError {
    #[error(transparent)]
    Photo(#[from] PhotoError),
    #[error(
        "{mask}: {field}.mask is {mask_width} × {mask_height} pixels, but the photo {photo} is \
         {width} × {height}; a mask must have the photo's size (after its EXIF orientation)"
    )]
    MaskSize {
        mask: PathBuf,
        field: String,
        mask_width: u32,
        mask_height: u32,
        photo: PathBuf,
        width: u32,
        height: u32,
    },
    #[error(
        "{scene}: output.{key} = {given} conflicts with the photo {photo}, which is {width} × \
         {height}: a montage takes the photo's size, so leave output.{key} out"
    )]
    SizeConflict {
        scene: PathBuf,
        key: &'static str,
        given: u32,
        photo: PathBuf,
        width: u32,
        height: u32,
    },
    #[error(
        "{photo}: a montage is rendered at its photo's size, and this one's cannot be: {problem}"
    )]
    PhotoSize {
        photo: PathBuf,
        problem: crate::camera::CameraError,
    },
    #[error(transparent)]
    Budget(BudgetError),
    /// The photo's size does not fit the calibrated camera: the photo is named, not
    /// `[camera]`, since a montage is rendered at the photo's size.
    #[error(
        "{photo}: the photo is {width} × {height} pixels, but the camera of {scene} was \
         calibrated on a {calibrated_width} × {calibrated_height} photo and the aspect ratios \
         differ; use the photo the camera was calibrated on (or a copy resized without \
         cropping)"
    )]
    CameraSize {
        photo: PathBuf,
        width: u32,
        height: u32,
        scene: PathBuf,
        calibrated_width: u32,
        calibrated_height: u32,
    },
    #[error("{scene}: {field}: the exposure cannot be matched: {message}")]
    Exposure {
        scene: PathBuf,
        field: String,
        message: String,
    },
}

/// The photo and its regions, ready to composite over a render of the photo's size.
pub struct MontageInputs {
    pub photo: Photo,
    /// The photo in display-linear light.
    pub linear: Vec<[f32; 3]>,
    pub water: Option<Coverage>,
    pub foreground: Option<Coverage>,
    pub exposure_region: Option<Coverage>,
    /// The photo's and the masks' warnings, each naming its file.
    pub warnings: Vec<String>,
}

/// Bytes per pixel of the photo's linear-light copy the montage keeps.
const LINEAR_BYTES_PER_PIXEL: u64 = 12;

/// Bytes per pixel of the photo a montage keeps besides the photo: the whole frame's
/// layers (the film's sums and channels, 68 B, then the layers made of them, 76 B), a
/// differential montage's second render, and the composite with its display codes. Not
/// measured apart; the whole-frame figure the renderer had before it rendered tiles (212 B
/// measured, 256 charged) covers it.
pub const BYTES_PER_PIXEL: u64 = 256;

/// Reads the photo and its masks, and checks the scene's `[output]` size against the photo.
/// The photo's size is checked against what the renderer can draw from its header, before
/// a pixel is decoded: a montage is rendered at the photo's size.
pub fn load_montage_inputs(
    scene: &Scene,
    spec: &PhotoSpec,
    budget: &MemoryBudget,
) -> Result<MontageInputs, MontageError> {
    let header = read_photo_header(&spec.path, budget)?;
    let (width, height) = (header.width, header.height);
    crate::camera::check_size(width, height).map_err(|problem| MontageError::PhotoSize {
        photo: spec.path.clone(),
        problem,
    })?;
    budget
        .check(
            || {
                format!(
                    "{}: a montage at the photo's size ({width} × {height})",
                    spec.path.display()
                )
            },
            u64::from(width) * u64::from(height) * BYTES_PER_PIXEL,
        )
        .map_err(MontageError::Budget)?;
    for (key, given, actual) in [
        ("width", spec.output_width, width),
        ("height", spec.output_height, height),
    ] {
        if let Some(given) = given.filter(|&g| g != actual) {
            return Err(MontageError::SizeConflict {
                scene: scene.source.clone(),
                key,
                given,
                photo: spec.path.clone(),
                width,
                height,
            });
        }
    }
    if let crate::scene::CameraSpec::Calibrated(p) = &scene.camera
        && p.scaled_to(width, height).is_err()
    {
        return Err(MontageError::CameraSize {
            photo: spec.path.clone(),
            width,
            height,
            scene: scene.source.clone(),
            calibrated_width: p.width,
            calibrated_height: p.height,
        });
    }
    let photo = read_photo(&spec.path, budget)?;
    let mut warnings = photo.warnings.clone();
    let mut region = |r: &Option<RegionSpec>| {
        r.as_ref()
            .map(|r| region_coverage(&photo, r, &mut warnings, budget))
            .transpose()
    };
    let water = region(&spec.water)?;
    let foreground = region(&spec.foreground)?;
    let exposure_region = region(&spec.exposure_match)?;
    budget
        .charge(
            || format!("{}: the photo in linear light", spec.path.display()),
            u64::from(photo.width) * u64::from(photo.height) * LINEAR_BYTES_PER_PIXEL,
        )
        .map_err(MontageError::Budget)?;
    Ok(MontageInputs {
        linear: photo.linear_rgb(),
        photo,
        water,
        foreground,
        exposure_region,
        warnings,
    })
}

/// A region's coverage of the photo: its polygons and its mask image, united.
fn region_coverage(
    photo: &Photo,
    region: &RegionSpec,
    warnings: &mut Vec<String>,
    budget: &MemoryBudget,
) -> Result<Coverage, MontageError> {
    let mut coverage = polygon_coverage(photo.width, photo.height, &region.polygons);
    if let Some(path) = &region.mask {
        // The mask's size from its header first: a wrong-sized mask is refused undecoded.
        let header = read_photo_header(path, budget)?;
        let (mask_width, mask_height) = (header.width, header.height);
        if (mask_width, mask_height) != (photo.width, photo.height) {
            return Err(MontageError::MaskSize {
                mask: path.clone(),
                field: region.field.clone(),
                mask_width,
                mask_height,
                photo: photo.path.clone(),
                width: photo.width,
                height: photo.height,
            });
        }
        let mask = read_photo(path, budget)?;
        if (mask.width, mask.height) != (photo.width, photo.height) {
            return Err(MontageError::MaskSize {
                mask: path.clone(),
                field: region.field.clone(),
                mask_width: mask.width,
                mask_height: mask.height,
                photo: photo.path.clone(),
                width: photo.width,
                height: photo.height,
            });
        }
        // A mask's colour profile does not matter: its codes are coverage, not colour.
        warnings.extend(mask.warnings.iter().filter(|w| !w.contains("ICC")).cloned());
        coverage.union_with(&Coverage::from_codes(
            mask.width,
            mask.height,
            &mask.codes,
            mask.max_code(),
        ));
    }
    Ok(coverage)
}

/// A finished montage.
pub struct Montage {
    pub image: MontageImage,
    /// The exposure fitted on `[photo.exposure_match]`, when the scene has one.
    pub exposure: Option<ExposureFit>,
    /// The exposure and tone map the rendered pixels were displayed with.
    pub mapping: DisplayMapping,
}

/// Composites `render` over the photo at `out_bits` (8 or 16) bits per channel.
///
/// `baseline` is the render without the proposed construction, for `water_mode =
/// "differential"` (`composite_montage`).
pub fn make_montage(
    scene: &Scene,
    inputs: &MontageInputs,
    render: &LayeredRender,
    baseline: Option<&LayeredRender>,
    output: &Output,
    out_bits: u32,
) -> Result<Montage, MontageError> {
    let photo = PhotoPixels {
        width: inputs.photo.width,
        height: inputs.photo.height,
        bits_per_channel: inputs.photo.bits_per_channel,
        codes: &inputs.photo.codes,
        linear: &inputs.linear,
    };
    let exposure = inputs
        .exposure_region
        .as_ref()
        .map(|region| {
            fit_exposure(&photo, &render.beauty.pixels, region, output.tone_map).map_err(
                |message| MontageError::Exposure {
                    scene: scene.source.clone(),
                    field: "photo.exposure_match".to_owned(),
                    message,
                },
            )
        })
        .transpose()?;
    let mapping = DisplayMapping {
        scale: exposure
            .as_ref()
            .map_or(exposure_scale(output.exposure_ev100), |f| f.scale),
        tone_map: output.tone_map,
    };
    let image = composite_montage(
        &photo,
        &render.montage,
        baseline.map(|b| &b.montage),
        inputs.water.as_ref(),
        inputs.foreground.as_ref(),
        mapping,
        out_bits,
    );
    Ok(Montage {
        image,
        exposure,
        mapping,
    })
}

/// The scene as the site is today: `scene` without its proposed meshes (the baseline of
/// differential water).
pub fn without_proposed(scene: &Scene) -> Scene {
    let mut existing = scene.clone();
    existing.meshes.retain(|m| m.role == MeshRole::Existing);
    existing
}
