//! Helpers shared by the end-to-end tests.

use aquatint::composite::HdrImage;
use aquatint::raster::gbuffer::SurfaceKind;
use aquatint::raster::{render_gbuffer, sample_offsets};
use aquatint::render::{RenderOptions, RenderSettings, prepare, prepare_with_budget, render};
use aquatint::scene::Scene;

/// The linear image and, per pixel, whether the pixel centre sees water.
#[allow(dead_code)] // not every test file that includes this module uses each helper
pub fn render_with_water_mask(scene: &Scene, settings: &RenderSettings) -> (HdrImage, Vec<bool>) {
    render_with_water_mask_and_options(scene, settings, &RenderOptions::default())
}

/// As [`render_with_water_mask`], prepared with `options`.
#[allow(dead_code)]
pub fn render_with_water_mask_and_options(
    scene: &Scene,
    settings: &RenderSettings,
    options: &RenderOptions,
) -> (HdrImage, Vec<bool>) {
    let prepared = prepare_with_budget(
        scene,
        settings,
        options,
        &aquatint::budget::MemoryBudget::for_machine(),
    )
    .unwrap();
    let image = render(&prepared, settings, &|| {});
    let gbuffer = render_gbuffer(
        &prepared.geometry,
        &prepared.camera,
        sample_offsets(1)[0],
        prepared.water.as_ref(),
        &|| {},
    );
    let water = gbuffer
        .samples
        .iter()
        .map(|s| s.kind == SurfaceKind::Water)
        .collect();
    (image, water)
}

/// The linear image and, per pixel, whether the pixel centre sees water that reflects the
/// sky: water whose flat mirror (the mirrored meshes at the same pixel, docs/reflections.md)
/// shows no mesh. Water reflecting the pier is brown, not blue, and under the pier its
/// underside, lit only by the water's upward light, is dim.
#[allow(dead_code)]
pub fn render_with_sky_reflecting_water_mask(
    scene: &Scene,
    settings: &RenderSettings,
) -> (HdrImage, Vec<bool>) {
    let (image, water) = render_with_water_mask(scene, settings);
    let prepared = prepare(scene, settings).unwrap();
    let Some(mirrored) = &prepared.mirrored else {
        return (image, water);
    };
    let reflection = render_gbuffer(
        mirrored,
        &prepared.camera,
        sample_offsets(1)[0],
        None,
        &|| {},
    );
    let mask = water
        .iter()
        .zip(&reflection.samples)
        .map(|(&w, m)| w && m.kind == SurfaceKind::Sky)
        .collect();
    (image, mask)
}

/// The render of `prepared` on a pool of `threads` worker threads.
#[allow(dead_code)] // not every test file that includes this module renders on pools
pub fn render_on_threads(
    prepared: &aquatint::render::PreparedScene,
    settings: &RenderSettings,
    threads: usize,
) -> HdrImage {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| render(prepared, settings, &|| {}))
}

/// A fresh, empty folder `<target tmp>/<group>/<name>` for a test's files.
#[allow(dead_code)]
pub fn scratch(group: &str, name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The water-leaving flux over the incident irradiance above the water, from the model's
/// radiance over a 24 × 24 rule of views of the hemisphere (hard case #21's energy balance).
#[allow(dead_code)] // not every test file that includes this module uses each helper
pub fn water_leaving_flux(
    i: &aquatint::products::radiance::RadianceInputs,
    model: aquatint::optics::model::WaterModel,
) -> f64 {
    use aquatint::shade::water::water_terms;
    use glam::DVec3;
    use std::f64::consts::PI;
    let frame = i.frame(model);
    let e_above = frame.irradiance_above().0.0[0];
    let rule = aquatint::numeric::quadrature::GaussLegendre::new(24);
    let azimuths = 24;
    let mut flux = 0.0;
    for (cos_v, w) in rule.mapped(0.0, 1.0) {
        let sin_v = (1.0 - cos_v * cos_v).sqrt();
        for k in 0..azimuths {
            let phi = 2.0 * PI * (k as f64 + 0.5) / azimuths as f64;
            let view = DVec3::new(sin_v * phi.cos(), sin_v * phi.sin(), -cos_v);
            let l = water_terms(&frame, view, DVec3::Z, i.depth_m)
                .water_leaving()
                .0
                .0[0];
            flux += l * cos_v * w * 2.0 * PI / azimuths as f64;
        }
    }
    flux / e_above
}
