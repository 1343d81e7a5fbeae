//! End to end: the default scene through every stage, at small sizes.

use aquatint::composite::HdrImage;
use aquatint::raster::gbuffer::SurfaceKind;
use aquatint::raster::{render_gbuffer, sample_offsets};
use aquatint::render::{RenderSettings, prepare, render};
use aquatint::scene::{Scene, parse_scene};
use std::path::{Path, PathBuf};

mod common;
use common::render_with_water_mask;

fn default_scene_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lake.toml")
}

/// The default scene with some lines replaced (`key = …` lines whose key matches).
fn default_scene_with(replacements: &[(&str, &str)]) -> Scene {
    let path = default_scene_path();
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (key, line) in replacements {
        let old = text
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{key} =")))
            .unwrap_or_else(|| panic!("no `{key}` in lake.toml"))
            .to_owned();
        text = text.replace(&old, line);
    }
    parse_scene(&text, &path).unwrap()
}

const SMALL: RenderSettings = RenderSettings {
    width: 160,
    height: 90,
    samples_per_pixel: 1,
    time_s: 0.0,
};

fn mean_over(image: &HdrImage, mask: &[bool]) -> [f64; 3] {
    let mut sum = [0.0; 3];
    let mut n = 0usize;
    for (p, &m) in image.pixels.iter().zip(mask) {
        if m {
            for c in 0..3 {
                sum[c] += p[c] as f64;
            }
            n += 1;
        }
    }
    assert!(n > 0, "no water in the image");
    sum.map(|s| s / n as f64)
}

#[test]
fn the_default_scene_shows_blue_water_shore_and_sky() {
    let scene = aquatint::scene::load_scene(&default_scene_path()).unwrap();
    let (image, water) = render_with_water_mask(&scene, &SMALL);
    // The water that reflects the sky is blue (where it reflects the pier it is brown).
    let (_, sky_water) = common::render_with_sky_reflecting_water_mask(&scene, &SMALL);
    let water_share = water.iter().filter(|&&w| w).count() as f64 / water.len() as f64;
    assert!(
        (0.2..0.8).contains(&water_share),
        "water covers {water_share:.2} of the image"
    );
    let bluer = image
        .pixels
        .iter()
        .zip(&sky_water)
        .filter(|(p, w)| **w && p[2] > p[0])
        .count();
    let total = sky_water.iter().filter(|&&w| w).count();
    let all_water = water.iter().filter(|&&w| w).count();
    assert!(
        total as f64 > 0.5 * all_water as f64,
        "{total} of {all_water} water pixels reflect the sky"
    );
    assert!(
        bluer as f64 >= 0.99 * total as f64,
        "{bluer} of {total} water pixels are bluer than red"
    );
    assert!(
        image
            .pixels
            .iter()
            .all(|p| p.iter().all(|v| v.is_finite() && *v >= 0.0))
    );
}

#[test]
fn deeper_water_is_darker_in_green_and_blue_under_a_cloudy_sky() {
    // The paper's Fig. 5 (b)/(c): same water, same camera, overcast sky, 1 m against 8 m.
    let cloudy = [
        ("model", "model = \"cie-overcast\""),
        (
            "direct_normal_illuminance_lux",
            "direct_normal_illuminance_lux = 0.0",
        ),
        (
            "horizontal_illuminance_lux",
            "horizontal_illuminance_lux = 20000.0",
        ),
        ("zenith_cct_k", "zenith_cct_k = 6500.0"),
        ("horizon_cct_k", "horizon_cct_k = 6500.0"),
    ];
    let at_depth = |d: &str| {
        let line = format!("depth_m = {d}");
        let mut replacements = cloudy.to_vec();
        replacements.push(("depth_m", &line));
        let (image, water) = render_with_water_mask(&default_scene_with(&replacements), &SMALL);
        mean_over(&image, &water)
    };
    let shallow = at_depth("1.0");
    let deep = at_depth("8.0");
    assert!(
        deep[1] < shallow[1],
        "green: 8 m {} vs 1 m {}",
        deep[1],
        shallow[1]
    );
    assert!(
        deep[2] < shallow[2],
        "blue: 8 m {} vs 1 m {}",
        deep[2],
        shallow[2]
    );
}

#[test]
fn the_image_does_not_depend_on_the_thread_count() {
    let scene = aquatint::scene::load_scene(&default_scene_path()).unwrap();
    let settings = RenderSettings {
        samples_per_pixel: 2,
        ..SMALL
    };
    let prepared = prepare(&scene, &settings).unwrap();
    let with_threads = |n: usize| common::render_on_threads(&prepared, &settings, n);
    let one = with_threads(1);
    let bits = |img: &HdrImage| {
        img.pixels
            .iter()
            .flat_map(|p| p.map(f32::to_bits))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&one), bits(&with_threads(2)));
    assert_eq!(bits(&one), bits(&with_threads(8)));
}

#[test]
fn progress_is_reported_for_every_band_of_every_pass() {
    let scene = aquatint::scene::load_scene(&default_scene_path()).unwrap();
    let settings = RenderSettings {
        samples_per_pixel: 3,
        ..SMALL
    };
    let prepared = prepare(&scene, &settings).unwrap();
    let count = std::sync::atomic::AtomicU64::new(0);
    render(&prepared, &settings, &|| {
        count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    });
    assert_eq!(
        count.into_inner(),
        aquatint::render::progress_total(&settings)
    );
}

#[test]
fn a_spectral_render_agrees_with_the_rgb_render_of_rgb_defined_water() {
    // The default scene's water, sky and materials are given in RGB; spread over 12 bands
    // and converted back through the CIE 1931 functions, the water must keep its colour up
    // to the band discretisation (D65 through 10 bands is within 1.5 %): compared over the
    // water pixels, per channel.
    let rgb_scene = aquatint::scene::load_scene(&default_scene_path()).unwrap();
    let mut spectral_scene = rgb_scene.clone();
    spectral_scene.output.spectral_bands = 12;
    // Over the water that reflects the sky: where it reflects the pier's black underside
    // only the dim water-leaving light remains, whose red is a small difference of large
    // band contributions (out of gamut, −19 against +3 in RGB at one such pixel).
    let (rgb, water) = common::render_with_sky_reflecting_water_mask(&rgb_scene, &SMALL);
    let (spectral, _) = render_with_water_mask(&spectral_scene, &SMALL);
    let (rgb_mean, spectral_mean) = (mean_over(&rgb, &water), mean_over(&spectral, &water));
    for c in 0..3 {
        assert!(
            (spectral_mean[c] / rgb_mean[c] - 1.0).abs() < 0.03,
            "water, channel {c}: spectral {} rgb {}",
            spectral_mean[c],
            rgb_mean[c]
        );
    }
    // And pixel by pixel: no water pixel's channel strays by more than 5 % of the pixel's
    // brightest channel (relative to its own value, a dim red channel of deep water would
    // magnify the band discretisation).
    let worst = rgb
        .pixels
        .iter()
        .zip(&spectral.pixels)
        .zip(&water)
        .filter(|(_, w)| **w)
        .flat_map(|((a, b), _)| {
            let scale = a[0].max(a[1]).max(a[2]);
            (0..3).map(move |c| (b[c] - a[c]).abs() / scale)
        })
        .fold(0.0f32, f32::max);
    assert!(
        worst < 0.05,
        "worst water pixel channel differs by {worst} of the pixel's brightest"
    );
}

#[test]
fn the_frames_depth_tables_are_found_for_depths_that_are_not_f32_numbers() {
    // 0.3 m is not exactly an f32: the G-buffer's depth and the frame's table depth must
    // still be the same number, or every water sample silently takes the slow path.
    let scene = default_scene_with(&[("depth_m", "depth_m = 0.3")]);
    let prepared = prepare(&scene, &SMALL).unwrap();
    let gbuffer = render_gbuffer(
        &prepared.geometry,
        &prepared.camera,
        sample_offsets(1)[0],
        prepared.water.as_ref(),
        &|| {},
    );
    let water_depth = gbuffer
        .samples
        .iter()
        .find(|s| s.kind == SurfaceKind::Water)
        .unwrap()
        .water_depth_m as f64;
    let aquatint::shade::Lighting::Rgb(frame) = &prepared.lighting else {
        panic!("an RGB scene has RGB lighting")
    };
    assert_eq!(
        frame.constant_depth.as_ref().map(|d| d.depth_m),
        Some(water_depth)
    );
    assert_eq!(
        frame.sky_at_depth.as_ref().map(|d| d.depth_m),
        Some(water_depth)
    );
    let ms = frame
        .multiple_scattering
        .as_ref()
        .and_then(|m| m.at_constant_depth.as_ref());
    assert_eq!(ms.map(|d| d.depth_m), Some(water_depth));
}
