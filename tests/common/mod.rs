//! Helpers shared by the end-to-end tests.

use aquatint::composite::HdrImage;
use aquatint::raster::gbuffer::SurfaceKind;
use aquatint::raster::{render_gbuffer, sample_offsets};
use aquatint::render::{RenderSettings, prepare, render};
use aquatint::scene::Scene;

/// The linear image and, per pixel, whether the pixel centre sees water.
#[allow(dead_code)] // not every test file that includes this module uses each helper
pub fn render_with_water_mask(scene: &Scene, settings: &RenderSettings) -> (HdrImage, Vec<bool>) {
    let prepared = prepare(scene, settings).unwrap();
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
/// shows no mesh. Water reflecting the pier is brown, not blue, and under the pier's black
/// underside only its dim water-leaving light remains.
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
