//! Renders the paper's Fig. 5 (a–d) scenes with the corrected model (qss-ms) and with the
//! paper's printed equations, writes the images for docs/paper-fig5.md, and prints the
//! measurements that check the paper's observations, as Markdown.
//!
//!     cargo run --release -p aquatint-tools --bin paper_fig5 -- docs/images/fig5 > docs/data/fig5.md
//!
//! Every number is measured on the rendered linear image (cd m⁻², before exposure), over the
//! water pixels of three bands of image rows; the water mask comes from the G-buffer of the
//! same camera.

use aquatint::composite::{DisplayImage, HdrImage, tone::to_display};
use aquatint::diff::{CompareOptions, compare};
use aquatint::load::picture::Picture;
use aquatint::optics::model::WaterModel;
use aquatint::output::png::write_png;
use aquatint::render::RenderSettings;
use aquatint::scene::load_scene;
use std::path::{Path, PathBuf};

const SCENES: [(&str, &str); 4] = [
    ("fig5a-fine-day-8m", "(a) fine day, 8 m"),
    ("fig5b-cloudy-1m", "(b) cloudy, 1 m"),
    ("fig5c-cloudy-8m", "(c) cloudy, 8 m"),
    ("fig5d-muddy-8m", "(d) muddy, 8 m"),
];

/// Rows of the image, as fractions of its height, over which the water is averaged.
const BANDS: [(&str, f32, f32); 3] = [
    ("far", 0.40, 0.50),
    ("middle", 0.60, 0.70),
    ("near", 0.90, 1.00),
];

const WIDTH: u32 = 640;
const HEIGHT: u32 = 360;
const SAMPLES: u32 = 4;

struct Measured {
    label: &'static str,
    model: WaterModel,
    /// Mean linear RGB of the water per band.
    bands: Vec<[f64; 3]>,
    display: DisplayImage,
}

fn main() -> anyhow::Result<()> {
    let out_dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "docs/images/fig5".into()),
    );
    std::fs::create_dir_all(&out_dir)?;
    let scenes_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    let mut rows = Vec::new();
    for (name, label) in SCENES {
        let mut scene = load_scene(&scenes_dir.join(format!("{name}.toml")))?;
        for model in [WaterModel::QssMultipleScattering, WaterModel::Paper] {
            scene.water.model = model;
            let settings = RenderSettings {
                width: WIDTH,
                height: HEIGHT,
                samples_per_pixel: SAMPLES,
                time_s: 0.0,
            };
            let (image, water) = aquatint_tools::render_with_water_mask(&scene, &settings)?;
            let display = to_display(&image, scene.output.exposure_ev100, scene.output.tone_map);
            let suffix = if model == WaterModel::Paper {
                "-paper"
            } else {
                ""
            };
            write_png(&out_dir.join(format!("{name}{suffix}.png")), &display)?;
            rows.push(Measured {
                label,
                model,
                bands: BANDS
                    .iter()
                    .map(|&(_, from, to)| band_mean(&image, &water, from, to))
                    .collect(),
                display,
            });
        }
    }
    print_tables(&rows);
    Ok(())
}

/// Mean linear RGB of the water pixels in rows [from, to) × height.
fn band_mean(image: &HdrImage, water: &[bool], from: f32, to: f32) -> [f64; 3] {
    let (first, last) = (
        (from * image.height as f32) as u32,
        (to * image.height as f32) as u32,
    );
    let mut sum = [0.0f64; 3];
    let mut count = 0usize;
    for y in first..last.min(image.height) {
        for x in 0..image.width {
            let i = (y * image.width + x) as usize;
            if water[i] {
                for (total, &value) in sum.iter_mut().zip(&image.pixels[i]) {
                    *total += f64::from(value);
                }
                count += 1;
            }
        }
    }
    sum.map(|s| s / count.max(1) as f64)
}

fn luminance(rgb: [f64; 3]) -> f64 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

fn share(rgb: [f64; 3], channel: usize) -> f64 {
    rgb[channel] / (rgb[0] + rgb[1] + rgb[2])
}

fn print_tables(rows: &[Measured]) {
    println!(
        "Water pixels, mean linear radiance (luminance scale, cd m⁻²) per band of image rows \
         ({WIDTH}×{HEIGHT}, {SAMPLES} samples per pixel):\n"
    );
    print!("| scene | model |");
    for (band, from, to) in BANDS {
        print!(
            " {band} ({:.0}–{:.0} %): Y | B/(R+G+B) | G/(R+G+B) |",
            100.0 * from,
            100.0 * to
        );
    }
    println!();
    println!("|---|---|{}", "---|".repeat(3 * BANDS.len()));
    for r in rows {
        print!("| {} | `{}` |", r.label, r.model.name());
        for b in &r.bands {
            print!(
                " {:.0} | {:.3} | {:.3} |",
                luminance(*b),
                share(*b, 2),
                share(*b, 1)
            );
        }
        println!();
    }
    println!("\nWhat the printed equations change (display images, `aquatint diff` metrics):\n");
    println!("| scene | FLIP mean | ΔE2000 mean | ΔE2000 p95 | near water Y, paper / qss-ms |");
    println!("|---|---|---|---|---|");
    for pair in rows.chunks_exact(2) {
        let (ours, paper) = (&pair[0], &pair[1]);
        let c = compare(
            &Picture::from(&ours.display),
            &Picture::from(&paper.display),
            &CompareOptions::default(),
        )
        .expect("same size");
        let (_, de) = c.de2000.expect("display images");
        let near = BANDS.len() - 1;
        println!(
            "| {} | {:.4} | {:.2} | {:.2} | {:.2} |",
            ours.label,
            c.flip_mean,
            de.mean,
            de.p95,
            luminance(paper.bands[near]) / luminance(ours.bands[near])
        );
    }
}
