//! Draws issue #18's resolution series for docs/waves.md §5: each scene rendered at
//! W×H×N, 2W×2H×N/4 and 4W×4H×N/16 (the same samples per area of the image), the two finer
//! ones averaged down to W×H in linear light, side by side with the ratio of the finest to
//! the base (blue darker, red brighter, white within 5 %, black not water in all three).
//! Prints each scene's mean water ratio and the share of 16 × 16 blocks within 5 %, the
//! figures tests/resolution_series.rs checks.
//!
//!     cargo run --release -p aquatint-tools --bin resolution_series -- docs/images/resolution-series.png \
//!         tests/fixtures/few-waves/few-waves.toml scenes/lake-wind.toml scenes/bay-waves.toml

use aquatint::composite::{DisplayImage, HdrImage, tone::to_display};
use aquatint::output::png::write_png;
use aquatint::render::RenderSettings;
use aquatint::scene::load_scene;
use std::path::PathBuf;

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;
const SAMPLES: u32 = 16;
const FACTORS: [u32; 3] = [1, 2, 4];
/// Pixels between the panels.
const GAP: u32 = 4;

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(args.next().ok_or_else(|| {
        anyhow::anyhow!("usage: resolution_series OUT.png SCENE.toml [SCENE.toml …]")
    })?);
    let scenes: Vec<PathBuf> = args.map(PathBuf::from).collect();
    anyhow::ensure!(!scenes.is_empty(), "no scene given");
    let panels = FACTORS.len() as u32 + 1;
    let sheet_width = panels * WIDTH + (panels - 1) * GAP;
    let sheet_height = scenes.len() as u32 * HEIGHT + (scenes.len() as u32 - 1) * GAP;
    let mut sheet = DisplayImage {
        width: sheet_width,
        height: sheet_height,
        rgb8: vec![255; (sheet_width * sheet_height * 3) as usize],
    };
    for (row, path) in scenes.iter().enumerate() {
        let scene = load_scene(path)?;
        let mut averaged = Vec::new();
        for factor in FACTORS {
            let settings = RenderSettings {
                width: WIDTH * factor,
                height: HEIGHT * factor,
                samples_per_pixel: (SAMPLES / (factor * factor)).max(1),
                time_s: 0.0,
            };
            let (image, water) = aquatint_tools::render_with_water_mask(&scene, &settings)?;
            averaged.push(box_down(&image, &water, factor));
        }
        let top = row as u32 * (HEIGHT + GAP);
        for (panel, (image, _)) in averaged.iter().enumerate() {
            let display = to_display(image, scene.output.exposure_ev100, scene.output.tone_map);
            paste(&mut sheet, &display, panel as u32 * (WIDTH + GAP), top);
        }
        let (base, finest) = (&averaged[0], &averaged[FACTORS.len() - 1]);
        paste(
            &mut sheet,
            &ratio_map(base, finest),
            FACTORS.len() as u32 * (WIDTH + GAP),
            top,
        );
        for (factor, finer) in FACTORS.iter().zip(&averaged).skip(1) {
            let (mean, within, blocks) = agreement(base, finer);
            println!(
                "{}: ×{factor} mean {:+.2} %, {:.1} % of {blocks} blocks within 5 %",
                path.display(),
                100.0 * mean,
                100.0 * within
            );
        }
    }
    write_png(&out, &sheet)?;
    Ok(())
}

/// The image averaged down by `factor` in linear light, and which output pixels are water
/// in all their factor² pixels.
fn box_down(image: &HdrImage, water: &[bool], factor: u32) -> (HdrImage, Vec<bool>) {
    let (w, h) = (image.width / factor, image.height / factor);
    let mut out = HdrImage::new(w, h);
    let mut all_water = vec![true; (w * h) as usize];
    let weight = 1.0 / (factor * factor) as f32;
    for y in 0..h * factor {
        for x in 0..w * factor {
            let i = ((y / factor) * w + x / factor) as usize;
            let p = image.pixels[(y * image.width + x) as usize];
            for (o, v) in out.pixels[i].iter_mut().zip(p) {
                *o += v * weight;
            }
            all_water[i] &= water[(y * image.width + x) as usize];
        }
    }
    (out, all_water)
}

fn sum(p: [f32; 3]) -> f64 {
    f64::from(p[0] + p[1] + p[2])
}

/// finest/base per pixel: white within ±5 %, toward red where brighter and blue where
/// darker (full at ±25 %), black where either is not water.
fn ratio_map(base: &(HdrImage, Vec<bool>), finest: &(HdrImage, Vec<bool>)) -> DisplayImage {
    let (w, h) = (base.0.width, base.0.height);
    let mut rgb8 = Vec::with_capacity((w * h * 3) as usize);
    for i in 0..(w * h) as usize {
        if !(base.1[i] && finest.1[i]) {
            rgb8.extend([0, 0, 0]);
            continue;
        }
        let ratio = sum(finest.0.pixels[i]) / sum(base.0.pixels[i]).max(1e-12) - 1.0;
        let strength = ((ratio.abs() - 0.05).max(0.0) / 0.20).min(1.0);
        let fade = (255.0 * (1.0 - strength)).round() as u8;
        rgb8.extend(if ratio > 0.0 {
            [255, fade, fade]
        } else {
            [fade, fade, 255]
        });
    }
    DisplayImage {
        width: w,
        height: h,
        rgb8,
    }
}

/// The mean water ratio less one, the share of full-water 16 × 16 blocks within 5 %, and
/// their count (as tests/resolution_series.rs).
fn agreement(base: &(HdrImage, Vec<bool>), finer: &(HdrImage, Vec<bool>)) -> (f64, f64, usize) {
    let w = base.0.width;
    let water: Vec<bool> = base.1.iter().zip(&finer.1).map(|(a, b)| *a && *b).collect();
    let mean = |image: &HdrImage| {
        let (s, n) = image
            .pixels
            .iter()
            .zip(&water)
            .filter(|(_, w)| **w)
            .fold((0.0, 0usize), |(s, n), (p, _)| (s + sum(*p), n + 1));
        s / n.max(1) as f64
    };
    let (mut within, mut blocks) = (0usize, 0usize);
    for by in 0..base.0.height / 16 {
        for bx in 0..w / 16 {
            let cells: Vec<usize> = (0..16)
                .flat_map(|y| (0..16).map(move |x| ((by * 16 + y) * w + bx * 16 + x) as usize))
                .collect();
            if !cells.iter().all(|&i| water[i]) {
                continue;
            }
            let total = |image: &HdrImage| cells.iter().map(|&i| sum(image.pixels[i])).sum::<f64>();
            blocks += 1;
            if (total(&finer.0) / total(&base.0) - 1.0).abs() <= 0.05 {
                within += 1;
            }
        }
    }
    (
        mean(&finer.0) / mean(&base.0) - 1.0,
        within as f64 / blocks.max(1) as f64,
        blocks,
    )
}

fn paste(sheet: &mut DisplayImage, panel: &DisplayImage, left: u32, top: u32) {
    for y in 0..panel.height {
        for x in 0..panel.width {
            let from = ((y * panel.width + x) * 3) as usize;
            let to = (((top + y) * sheet.width + left + x) * 3) as usize;
            sheet.rgb8[to..to + 3].copy_from_slice(&panel.rgb8[from..from + 3]);
        }
    }
}
