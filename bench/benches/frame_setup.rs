//! The per-frame setup of the lighting: `FrameLighting` (the refracted sky light, the sky
//! column per view direction, the path factors, the multiple-scattering correction reduced
//! to the frame's water and sun) and the spectral render's band groups, each a
//! `FrameLighting` (docs/performance.md, "Per-frame lighting setup").
//!
//!   cargo bench -p aquatint-bench --bench frame_setup

use aquatint::optics::model::WaterModel;
use aquatint::optics::sky_light::SkyLightMethod;
use aquatint::scene::{Scene, load_scene};
use aquatint::shade::water::water_radiance;
use aquatint::shade::{FrameLighting, SpectralLighting};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use std::path::Path;
use std::time::Duration;

fn scene(name: &str) -> Scene {
    load_scene(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes")
            .join(name),
    )
    .unwrap()
}

fn frame_lighting(c: &mut Criterion) {
    let lake = scene("lake.toml");
    let mut group = c.benchmark_group("frame lighting");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(5));
    let variants: [(&str, WaterModel, SkyLightMethod); 3] = [
        (
            "lake (qss-ms, sky table, 8 m)",
            WaterModel::QssMultipleScattering,
            SkyLightMethod::Table,
        ),
        ("lake, qss", WaterModel::Qss, SkyLightMethod::Table),
        (
            "lake, qss-ms, effective sun",
            WaterModel::QssMultipleScattering,
            SkyLightMethod::EffectiveSun,
        ),
    ];
    for (label, model, method) in variants {
        let mut s = lake.clone();
        s.water.model = model;
        s.water.sky_light = method;
        group.bench_function(label, |b| b.iter(|| FrameLighting::new(&s)));
    }
    // What is built on first use is built by the frame's first samples: a frame and 1024
    // samples of flat water as a camera sees it (8 m, the lake's depth).
    let views = views();
    group.bench_function("lake, then 1024 samples of flat water", |b| {
        b.iter(|| {
            let frame = FrameLighting::new(&lake);
            views
                .iter()
                .map(|v| water_radiance(&frame, *v, DVec3::Z, 8.0).0.0[1])
                .sum::<f64>()
        })
    });
    // A depth per sample: no table collapsed for one depth.
    let bay = scene("bay.toml");
    group.bench_function("bay (qss-ms, depth per sample)", |b| {
        b.iter(|| FrameLighting::new(&bay))
    });
    for bands in [8, 30] {
        group.bench_function(format!("lake, spectral, {bands} bands"), |b| {
            b.iter(|| SpectralLighting::new(&lake, bands).unwrap())
        });
    }
    group.finish();
}

/// 1024 view directions across the lower hemisphere, as a camera sees the water (those of
/// bench/benches/optics.rs).
fn views() -> Vec<DVec3> {
    (0..1024)
        .map(|k| {
            let t = (k as f64 + 0.5) / 1024.0;
            let zenith = (95.0 + 80.0 * t).to_radians();
            let azimuth = (k as f64 * 2.399_963).rem_euclid(std::f64::consts::TAU);
            DVec3::new(
                zenith.sin() * azimuth.sin(),
                zenith.sin() * azimuth.cos(),
                zenith.cos(),
            )
        })
        .collect()
}

criterion_group!(benches, frame_lighting);
criterion_main!(benches);
