//! What `aquatint render` writes for one frame: the image (PNG, the montage over the photo,
//! or EXR with G-buffer channels), its JSON sidecar, and the before/after page.

use aquatint::budget::MemoryBudget;
use aquatint::composite::tone::{to_display, to_display_16bit};
use aquatint::output::before_after::{BeforeAfter, write_before_after};
use aquatint::output::exr::write_exr_with_channels;
use aquatint::output::png::{write_png, write_png16};
use aquatint::output::png_film::PngFilm;
use aquatint::output::sidecar::{
    Program, Sidecar, hash_file, sidecar_path, utc_timestamp, write_sidecar,
};
use aquatint::products::layers::render_layers;
use aquatint::products::montage::{MontageInputs, load_montage_inputs, make_montage};
use aquatint::render::frame::{render_frame, setup_frame};
use aquatint::render::{PreparedScene, RenderSettings, render};
use aquatint::scene::Scene;
use serde_json::json;
use std::path::{Path, PathBuf};

/// How a frame is written.
#[derive(Clone, Copy, Debug)]
pub struct FrameFormat {
    pub exr: bool,
    /// `--bits`, when given (PNG only).
    pub png_bits: Option<u32>,
}

/// Reads the scene's photo, when it has one, and checks `--width`/`--height` against it:
/// a montage is rendered at the photo's size.
pub fn read_scene_photo(
    scene: &Scene,
    width_flag: Option<u32>,
    height_flag: Option<u32>,
    budget: &MemoryBudget,
) -> anyhow::Result<Option<MontageInputs>> {
    let Some(spec) = &scene.photo else {
        return Ok(None);
    };
    let inputs = load_montage_inputs(scene, spec, budget)?;
    for (flag, given, actual) in [
        ("--width", width_flag, inputs.photo.width),
        ("--height", height_flag, inputs.photo.height),
    ] {
        if let Some(given) = given.filter(|&g| g != actual) {
            anyhow::bail!(
                "{flag} {given} conflicts with the photo {}, which is {} × {}: a montage is \
                 rendered at the photo's size",
                spec.path.display(),
                inputs.photo.width,
                inputs.photo.height
            );
        }
    }
    Ok(Some(inputs))
}

/// What a montage frame is made over: the photo and its regions, and for differential water
/// the site without the proposed meshes.
#[derive(Clone, Copy)]
pub struct PhotoFrame<'a> {
    pub inputs: &'a MontageInputs,
    pub baseline: Option<&'a PreparedScene>,
}

/// Renders one frame and writes it and its sidecar; returns the montage's notes (exposure
/// match) for the caller to print and for the before/after page.
pub fn render_and_write_frame(
    prepared: &PreparedScene,
    settings: &RenderSettings,
    scene: &Scene,
    photo: Option<PhotoFrame>,
    format: FrameFormat,
    output: &Path,
    progress: &(dyn Fn() + Sync),
) -> anyhow::Result<Vec<String>> {
    // The inputs are hashed first: one that cannot be read now fails the frame before its
    // image is written, so no image is left without its sidecar.
    let mut inputs = Vec::new();
    for file in scene.input_files() {
        inputs.push(hash_file(&file.field, &file.path)?);
    }
    for (mesh, files) in scene.meshes.iter().zip(&prepared.mesh_referenced_files) {
        for file in files {
            inputs.push(hash_file(&format!("{} (referenced)", mesh.field), file)?);
        }
    }
    let scene_hash = hash_file("scene", &scene.source)?;
    let mut notes = Vec::new();
    let mut montage_record = None;
    let png_bits = format
        .png_bits
        .unwrap_or(photo.map_or(8, |p| p.inputs.photo.bits_per_channel));
    let baseline = photo.and_then(|p| p.baseline);
    let photo = photo.map(|p| p.inputs);
    if format.exr {
        // The EXR is the render itself, scene-referred, with its G-buffer channels; a photo
        // (display-referred) has no place in it.
        let layers = render_layers(prepared, settings, progress);
        write_exr_with_channels(output, &layers.beauty, &layers.channels)?;
    } else if let Some(inputs) = photo {
        let layers = render_layers(prepared, settings, progress);
        let baseline_layers = baseline.map(|b| render_layers(b, settings, &|| {}));
        let montage = make_montage(
            scene,
            inputs,
            &layers,
            baseline_layers.as_ref(),
            &scene.output,
            png_bits,
        )?;
        match png_bits {
            16 => write_png16(output, &montage.image.to_display16())?,
            _ => write_png(output, &montage.image.to_display8())?,
        }
        if let Some(fit) = &montage.exposure {
            notes.push(format!(
                "exposure matched on photo.exposure_match over {} pixels: scale {:.6e} \
                 (exposure_ev100 {:.3}; the scene says {:.3}); median luminance photo {:.4} \
                 (display-linear), render {:.4} cd m⁻²",
                fit.pixels,
                fit.scale,
                fit.exposure_ev100,
                scene.output.exposure_ev100,
                fit.photo_median_y,
                fit.render_median_y
            ));
        }
        montage_record = Some(json!({
            "photo": inputs.photo.path.display().to_string(),
            "photo_bits_per_channel": inputs.photo.bits_per_channel,
            "photo_exif_orientation": inputs.photo.exif.orientation,
            "exposure_scale": montage.mapping.scale,
            "exposure_match": montage.exposure.as_ref().map(|f| json!({
                "scale": f.scale,
                "exposure_ev100": f.exposure_ev100,
                "pixels": f.pixels,
                "photo_median_luminance": f.photo_median_y,
                "render_median_luminance_cd_m2": f.render_median_y,
            })),
        }));
    } else if prepared.photo_camera.is_linear() {
        // Streamed: each tile becomes PNG rows as soon as it is done, so the frame is
        // never whole in memory (a poster needs the memory of its tiles).
        let o = &scene.output;
        let setup = setup_frame(prepared, settings, prepared.tiling);
        let mut film = PngFilm::create(
            output,
            (prepared.camera.width(), prepared.camera.height()),
            png_bits as u8,
            o.exposure_ev100,
            o.tone_map,
        )?;
        render_frame(prepared, &setup, &mut film, progress)?;
        film.finish()?;
    } else {
        let image = render(prepared, settings, progress);
        let o = &scene.output;
        match png_bits {
            16 => write_png16(
                output,
                &to_display_16bit(&image, o.exposure_ev100, o.tone_map),
            )?,
            _ => write_png(output, &to_display(&image, o.exposure_ev100, o.tone_map))?,
        }
    }
    let settings_record = json!({
        "width": settings.width,
        "height": settings.height,
        "samples_per_pixel": settings.samples_per_pixel,
        "time_s": settings.time_s,
        "exposure_ev100": scene.output.exposure_ev100,
        "tone_map": format!("{:?}", scene.output.tone_map).to_lowercase(),
        "spectral_bands": scene.output.spectral_bands,
        "water_model": format!("{:?}", scene.water.model),
        "sky_light": format!("{:?}", scene.water.sky_light),
        "wave_grid": if prepared.near_field_grid { "auto" } else { "off" },
        // What the water did: still water is a mirror whatever the setting.
        "sky_reflection": match prepared.sun_on_water() {
            aquatint::shade::SunOnWater::Lobe => "lobe",
            _ => "mirror",
        },
        "format": if format.exr { "exr".to_owned() } else { format!("png{png_bits}") },
        "sun": sun_record(scene),
    });
    let sidecar = Sidecar {
        program: Program::this(),
        created_utc: utc_timestamp(std::time::SystemTime::now()),
        output: output
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        scene: scene_hash,
        inputs,
        // The photo camera, lens included (`camera` is the undistorted cover under k1).
        camera: prepared.photo_camera.report(),
        settings: settings_record,
        montage: montage_record,
    };
    if let Err(error) = write_sidecar(&sidecar_path(output), &sidecar) {
        // An image without its sidecar is an output half made: remove it.
        let _ = std::fs::remove_file(output);
        return Err(error.into());
    }
    Ok(notes)
}

/// The sun's direction and where it came from: the scene's angles, or its date, time and
/// site through the solar position algorithm.
fn sun_record(scene: &Scene) -> serde_json::Value {
    let sun = &scene.sun;
    match (&sun.time, &scene.site) {
        (Some(time), Some(site)) => json!({
            "zenith_deg": sun.zenith_deg,
            "azimuth_deg": sun.azimuth_deg,
            "from": "date_time and [site], NREL SPA (Reda & Andreas 2004)",
            "date_time": time.text,
            "delta_t_s": time.delta_t_s,
            "site": {
                "latitude_deg": site.latitude_deg,
                "longitude_deg": site.longitude_deg,
                "elevation_m": site.elevation_m,
                "pressure_hpa": site.pressure_hpa,
                "temperature_c": site.temperature_c,
            },
        }),
        _ => json!({
            "zenith_deg": sun.zenith_deg,
            "azimuth_deg": sun.azimuth_deg,
            "from": "the scene's zenith_deg and azimuth_deg",
        }),
    }
}

/// Writes the before/after page `page`: the photo (re-written beside the page as
/// `<page stem>.photo.png`, oriented and at its own depth, so that any browser shows it
/// exactly as the montage saw it) and the montage `montage`, referenced relative to the page.
pub fn write_page(
    page: &Path,
    montage: &Path,
    photo: &MontageInputs,
    notes: &[String],
) -> anyhow::Result<()> {
    let stem = page
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "page".to_owned());
    let before = page.with_file_name(format!("{stem}.photo.png"));
    let p = &photo.photo;
    match p.bits_per_channel {
        16 => write_png16(
            &before,
            &aquatint::composite::DisplayImage16 {
                width: p.width,
                height: p.height,
                rgb16: p.codes.clone(),
            },
        )?,
        _ => write_png(
            &before,
            &aquatint::composite::DisplayImage {
                width: p.width,
                height: p.height,
                rgb8: p.codes.iter().map(|&c| c as u8).collect(),
            },
        )?,
    }
    let page_dir = absolute_parent(page)?;
    let after_src = relative_url(
        &page_dir,
        &absolute_parent(montage)?.join(file_name(montage)),
    );
    let before_src = url_escape(&file_name(&before));
    let title = format!(
        "{} — before / after",
        montage
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    );
    write_before_after(
        page,
        &BeforeAfter {
            title: &title,
            before_src: &before_src,
            after_src: &after_src,
            width: p.width,
            height: p.height,
            notes,
        },
    )?;
    Ok(())
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The absolute, canonical folder a (possibly not yet existing) file will sit in.
fn absolute_parent(path: &Path) -> anyhow::Result<PathBuf> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    };
    parent
        .canonicalize()
        .map_err(|e| anyhow::anyhow!("{}: cannot resolve the folder: {e}", parent.display()))
}

/// `target` (absolute) as a URL relative to the folder `from` (absolute), '/'-separated.
fn relative_url(from: &Path, target: &Path) -> String {
    let from: Vec<_> = from.components().collect();
    let to: Vec<_> = target.components().collect();
    let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
    let mut parts: Vec<String> = vec!["..".to_owned(); from.len() - common];
    parts.extend(
        to[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    parts
        .iter()
        .map(|p| url_escape(p))
        .collect::<Vec<_>>()
        .join("/")
}

/// Percent-encodes the characters that would end or change a relative URL's path.
fn url_escape(part: &str) -> String {
    part.chars()
        .map(|c| match c {
            '%' => "%25".to_owned(),
            ' ' => "%20".to_owned(),
            '#' => "%23".to_owned(),
            '?' => "%3F".to_owned(),
            c => c.to_string(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_urls_climb_and_descend() {
        assert_eq!(
            relative_url(Path::new("/a/b"), Path::new("/a/b/m.png")),
            "m.png"
        );
        assert_eq!(
            relative_url(Path::new("/a/b"), Path::new("/a/c/m.png")),
            "../c/m.png"
        );
        assert_eq!(
            relative_url(Path::new("/a"), Path::new("/a/my #1.png")),
            "my%20%231.png"
        );
    }
}
