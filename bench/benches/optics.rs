//! Cost of the water model per RGB sample (docs/accuracy.md, docs/performance.md).
//!
//!   cargo bench -p aquatint-bench --bench optics

use aquatint::optics::model::WaterModel;
use aquatint::optics::sky_light::SkyLightMethod;
use aquatint::radiometry::Rgb;
use aquatint::shade::FrameLighting;
use aquatint::shade::water::water_radiance;
use aquatint::sky::Sky;
use aquatint::sky::cie::CieDistribution;
use aquatint::sky::colour::SkyColour;
use aquatint::sky::sun::Sun;
use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec3;
use std::hint::black_box;

fn frame(model: WaterModel, method: SkyLightMethod, constant_depth: Option<f64>) -> FrameLighting {
    let sun = Sun::new(40f64.to_radians(), 200f64.to_radians(), 90_000.0, 5800.0);
    let sky = Sky::from_horizontal_illuminance(
        CieDistribution::Clear,
        15_000.0,
        SkyColour::new(20_000.0, 8_000.0),
        sun.direction(),
    );
    let water = aquatint::optics::water::WaterOptics::new(
        1.333,
        Rgb::new(0.37736, 0.07353, 0.03744),
        Rgb::new(0.03399, 0.035, 0.03719),
        0.87,
        0.45,
    )
    .unwrap();
    FrameLighting::from_parts(
        sun,
        sky,
        water,
        Rgb::new(0.1, 0.075, 0.05),
        constant_depth,
        model,
        method,
    )
}

/// 1024 view directions across the lower hemisphere, as a camera sees the water.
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

fn per_sample(c: &mut Criterion) {
    let views = views();
    let mut group = c.benchmark_group("water model, 1024 RGB samples");
    for (name, model, method, constant) in [
        (
            "qss-ms (multiple-scattering correction), frame's depth",
            WaterModel::QssMultipleScattering,
            SkyLightMethod::Table,
            Some(8.0),
        ),
        (
            "qss-ms, depth per sample",
            WaterModel::QssMultipleScattering,
            SkyLightMethod::Table,
            None,
        ),
        (
            "qss, sky table collapsed for the frame's depth",
            WaterModel::Qss,
            SkyLightMethod::Table,
            Some(8.0),
        ),
        (
            "qss, sky table per ring (depth per sample)",
            WaterModel::Qss,
            SkyLightMethod::Table,
            None,
        ),
        (
            "qss, effective sun",
            WaterModel::Qss,
            SkyLightMethod::EffectiveSun,
            None,
        ),
        (
            "paper (printed equations)",
            WaterModel::Paper,
            SkyLightMethod::Table,
            Some(8.0),
        ),
    ] {
        let f = frame(model, method, constant);
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut sum = 0.0;
                for v in &views {
                    sum += water_radiance(&f, *v, DVec3::Z, black_box(8.0)).0.0[1];
                }
                sum
            })
        });
    }
    group.finish();
}

criterion_group!(benches, per_sample);
criterion_main!(benches);
