//! Generators of the data tables aquatint ships, and the measurements behind its docs; see
//! `src/bin/`. What several of them share lives here.

use aquatint::composite::HdrImage;
use aquatint::raster::{self, gbuffer::SurfaceKind};
use aquatint::render::{RenderSettings, prepare, render};
use aquatint::scene::Scene;
use glam::Vec2;

/// A render of `scene` and which of its pixels see water (the G-buffer of the same camera
/// at the pixel centres).
pub fn render_with_water_mask(
    scene: &Scene,
    settings: &RenderSettings,
) -> anyhow::Result<(HdrImage, Vec<bool>)> {
    let prepared = prepare(scene, settings)?;
    let image = render(&prepared, settings, &|| {});
    let gbuffer = raster::render_gbuffer(
        &prepared.geometry,
        &prepared.camera,
        Vec2::splat(0.5),
        prepared.water.as_ref(),
        &|| {},
    );
    let water = gbuffer
        .samples
        .iter()
        .map(|s| s.kind == SurfaceKind::Water)
        .collect();
    Ok((image, water))
}
