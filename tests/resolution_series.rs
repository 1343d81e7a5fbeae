//! The same picture at every resolution (issue #18): a render at W×H×N samples, one at
//! 2W×2H×N/4 and one at 4W×4H×N/16, each averaged down to W×H, agree on the water — the mean
//! water radiance within 1 %, and 95 % of 16 × 16-pixel blocks within 5 % — for every shipped
//! scene with waves and for a low sun ahead of few explicit Stokes waves, the case a Gaussian
//! glint lobe gets wrong (the slopes of few sinusoids are bounded, docs/waves.md §5).
//!
//! Every render here has the same samples per area of the image, so what could differ is only
//! what the footprint filter hands from the bumped normal to the glint lobe.

use aquatint::composite::HdrImage;
use aquatint::render::RenderSettings;
use aquatint::scene::{Scene, load_scene, parse_scene};
use std::path::Path;

mod common;

/// The water of a render averaged down by `factor`: per output pixel, the mean radiance of
/// its factor² pixels (sum of R, G and B) and whether all of them see water.
fn averaged_water(image: &HdrImage, water: &[bool], factor: u32) -> (Vec<f64>, Vec<bool>) {
    let (w, h) = (image.width / factor, image.height / factor);
    let mut radiance = vec![0.0; (w * h) as usize];
    let mut all_water = vec![true; (w * h) as usize];
    for y in 0..image.height {
        for x in 0..image.width {
            let out = ((y / factor) * w + x / factor) as usize;
            let p = image.at(x, y);
            radiance[out] += (p[0] + p[1] + p[2]) as f64 / (factor * factor) as f64;
            all_water[out] &= water[(y * image.width + x) as usize];
        }
    }
    (radiance, all_water)
}

/// How a finer render, averaged down, compares with the base render on the water both see.
struct Agreement {
    /// Mean water radiance of the finer render over the base's, less one.
    mean: f64,
    /// The share of 16 × 16 blocks of water whose means agree within 5 %.
    blocks_within_5_percent: f64,
    blocks: usize,
}

fn agreement(base: &(Vec<f64>, Vec<bool>), finer: &(Vec<f64>, Vec<bool>), width: u32) -> Agreement {
    let water: Vec<bool> = base.1.iter().zip(&finer.1).map(|(a, b)| *a && *b).collect();
    let mean = |r: &[f64]| {
        let (sum, n) = r
            .iter()
            .zip(&water)
            .filter(|(_, w)| **w)
            .fold((0.0, 0usize), |(s, n), (v, _)| (s + v, n + 1));
        sum / n as f64
    };
    let height = (water.len() as u32) / width;
    let (mut within, mut blocks) = (0usize, 0usize);
    for by in 0..height / 16 {
        for bx in 0..width / 16 {
            let index = |x: u32, y: u32| ((by * 16 + y) * width + bx * 16 + x) as usize;
            let cells: Vec<usize> = (0..16)
                .flat_map(|y| (0..16).map(move |x| (x, y)))
                .map(|(x, y)| index(x, y))
                .collect();
            if !cells.iter().all(|&i| water[i]) {
                continue;
            }
            let sum = |r: &[f64]| cells.iter().map(|&i| r[i]).sum::<f64>();
            let (a, b) = (sum(&base.0), sum(&finer.0));
            blocks += 1;
            if (b / a - 1.0).abs() <= 0.05 {
                within += 1;
            }
            if std::env::var_os("SERIES_MAP").is_some() {
                eprint!("({bx},{by}) {:+.0} ", 100.0 * (b / a - 1.0));
            }
        }
    }
    Agreement {
        mean: mean(&finer.0) / mean(&base.0) - 1.0,
        blocks_within_5_percent: within as f64 / blocks.max(1) as f64,
        blocks,
    }
}

/// Renders `scene` at W×H×N, 2W×2H×N/4 and 4W×4H×N/16 and checks the two bounds:
/// the factors where they fail.
fn factors_that_disagree(
    name: &str,
    scene: &Scene,
    width: u32,
    height: u32,
    samples: u32,
) -> Vec<u32> {
    // SERIES_NO_SUN=1 renders the sky's part alone: for finding which term disagrees.
    let mut scene = scene.clone();
    if std::env::var_os("SERIES_NO_SUN").is_some() {
        scene.sun.normal_illuminance_lux = 0.0;
    }
    // SERIES_NO_MESHES=1 leaves the meshes out (the reflections of the shore and the pier).
    if std::env::var_os("SERIES_NO_MESHES").is_some() {
        scene.meshes.clear();
    }
    let scene = &scene;
    let at = |factor: u32| {
        let settings = RenderSettings {
            width: width * factor,
            height: height * factor,
            // SERIES_SPP / SERIES_BASE_SPP override the finer renders' / the base's samples.
            samples_per_pixel: std::env::var(if factor > 1 {
                "SERIES_SPP"
            } else {
                "SERIES_BASE_SPP"
            })
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(samples / (factor * factor)),
            time_s: 0.0,
        };
        // SERIES_MIRROR=1 reflects the sky in the mirror instead of the lobe: for finding
        // which term disagrees.
        let options = aquatint::render::RenderOptions {
            sky_through_lobe: std::env::var_os("SERIES_MIRROR").is_none(),
            // SERIES_NO_GRID=1 sums every wave per sample (no near-field height grid).
            near_field_grid: std::env::var_os("SERIES_NO_GRID").is_none(),
            ..Default::default()
        };
        let (image, water) = common::render_with_water_mask_and_options(scene, &settings, &options);
        averaged_water(&image, &water, factor)
    };
    let base = at(1);
    let mut failures = Vec::new();
    for factor in [2, 4] {
        let a = agreement(&base, &at(factor), width);
        eprintln!(
            "{name}: {}×{}×{} against {width}×{height}×{samples}: mean {:+.2} %, {:.1} % of {} blocks within 5 %",
            width * factor,
            height * factor,
            samples / (factor * factor),
            100.0 * a.mean,
            100.0 * a.blocks_within_5_percent,
            a.blocks
        );
        assert!(a.blocks >= 10, "{name}: only {} blocks of water", a.blocks);
        if a.mean.abs() > 0.01 || a.blocks_within_5_percent < 0.95 {
            failures.push(factor);
        }
    }
    failures
}

/// Three explicit Stokes waves of 6, 2 and 0.5 m under a sun 8° high ahead of the default
/// lake's camera (issue #18's case), over deep open water.
fn few_waves_low_sun() -> Scene {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/few-waves/few-waves.toml");
    load_scene(&path).unwrap()
}

#[test]
#[ignore = "issue #18, not yet met: measured ×2 mean −3.67 %, 90.0 % of blocks; ×4 −2.27 %, \
            59.0 % (the sun's share moves −4.3 %/−2.4 %, docs/waves.md §5)"]
fn few_explicit_waves_under_a_low_sun_look_the_same_at_every_resolution() {
    let failures = factors_that_disagree("few waves, low sun", &few_waves_low_sun(), 320, 180, 16);
    assert!(
        failures.is_empty(),
        "the finer renders ×{failures:?} disagree (see above)"
    );
}

#[test]
fn the_bay_with_waves_looks_the_same_at_every_resolution() {
    let name = "scenes/bay-waves.toml";
    let failures = factors_that_disagree(name, &load_scene(Path::new(name)).unwrap(), 320, 180, 16);
    assert!(
        failures.is_empty(),
        "{name}: the finer renders ×{failures:?} disagree (see above)"
    );
}

#[test]
#[ignore = "issue #18, not yet met: measured ×2 mean −0.11 %, 100 % of blocks; ×4 −0.61 % but \
            58.7 % of blocks within 5 % (mid rows darker, near rows brighter, the same at 16 \
            samples: docs/waves.md §5)"]
fn the_windy_lake_looks_the_same_at_every_resolution() {
    let name = "scenes/lake-wind.toml";
    let failures = factors_that_disagree(name, &load_scene(Path::new(name)).unwrap(), 320, 180, 16);
    assert!(
        failures.is_empty(),
        "{name}: the finer renders ×{failures:?} disagree (see above)"
    );
}

/// Diagnostic (not a check): the sun's share and the rest of the water, at each resolution.
#[test]
#[ignore = "a diagnostic that prints the sun's share and row bands; run with --ignored --nocapture"]
fn print_the_few_waves_terms_at_every_resolution() {
    let dark = {
        let mut s = few_waves_low_sun();
        s.sun.normal_illuminance_lux = 0.0;
        s
    };
    let factors: Vec<u32> = std::env::var("SERIES_FACTORS")
        .map(|v| v.split(',').map(|f| f.parse().unwrap()).collect())
        .unwrap_or(vec![1, 2, 4]);
    for factor in factors {
        let settings = RenderSettings {
            width: 320 * factor,
            height: 180 * factor,
            samples_per_pixel: (16 / (factor * factor)).max(1),
            time_s: 0.0,
        };
        let mean = |scene: &Scene| {
            let (image, water) = common::render_with_water_mask(scene, &settings);
            let (r, w) = averaged_water(&image, &water, factor);
            let (s, n) = r
                .iter()
                .zip(&w)
                .filter(|(_, w)| **w)
                .fold((0.0, 0), |(s, n), (v, _)| (s + v, n + 1));
            s / n as f64
        };
        let bands = |scene: &Scene| {
            let (image, water) = common::render_with_water_mask(scene, &settings);
            let (r, w) = averaged_water(&image, &water, factor);
            let mut out = vec![0.0; 12];
            for (i, (v, w)) in r.iter().zip(&w).enumerate() {
                let row = i / 320;
                if *w && row >= 84 {
                    out[(row - 84) / 8] += v / 2560.0;
                }
            }
            out
        };
        let (a, b) = (bands(&few_waves_low_sun()), bands(&dark));
        eprintln!(
            "×{factor} bands: {:?}",
            a.iter()
                .zip(&b)
                .map(|(a, b)| (a - b).round())
                .collect::<Vec<_>>()
        );
        let (all, sky) = (mean(&few_waves_low_sun()), mean(&dark));
        eprintln!(
            "×{factor}: water {all:.5}, without the sun {sky:.5}, the sun's {:.5}",
            all - sky
        );
    }
}

/// The glint of water where every wave is unresolved, so the exact density of their slopes
/// makes the lobe, against a telephoto view of the same water that resolves them all
/// (bumped normals, no lobe): the two agree within the 5 % per block. Seen from
/// 80 m up at 40° below the horizon with the sun 40° high behind the water, so the
/// masking (which the lobe has and resolved facets lack, docs/waves.md §5) is nearly 1 and
/// what is compared is the slopes' density alone. Every pixel of the wide view is at least
/// 1.65 m across on the water (all three waves, 0.5–6 m, unresolved: λ < 4L); the
/// telephoto's at most 0.072 m (the 2 and 6 m waves resolved, the 0.5 m one at least 84 %).
/// Measured 0.987; a Gaussian lobe of the same variance, 1.222 (once, with a build that
/// skipped the table; no command repeats it).
/// (At issue #18's grazing view, camera 3.6 m up and sun 8° high, the same comparison gave
/// 0.841, a Gaussian lobe 1.083: the lobe's Smith masking, G1 of the view about 0.82 there,
/// has no counterpart on the resolved facets; docs/waves.md §5.)
#[test]
fn the_glint_of_unresolved_waves_matches_a_telephoto_view_that_resolves_them() {
    let with_camera = |fov: f64, lux: f64| {
        // The sun's azimuth (30°) and the view's agree, so the box is the glint's centre.
        let (height, depression) = (80.0f64, 40f64.to_radians());
        let reach = height / depression.tan();
        let (ax, ay) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
        let mut text = format!(
            "[camera]\nposition_m = [0.0, 0.0, {height}]\nlook_at_m = [{:.4}, {:.4}, 0.0]\n",
            reach * ax,
            reach * ay
        );
        text += &format!(
            "fov_y_deg = {fov}\n[sun]\nzenith_deg = 50.0\nazimuth_deg = 30.0\ndirect_normal_illuminance_lux = {lux}\n"
        );
        text += "[sky]\nmodel = \"black\"\n[bottom]\ndepth_m = inf\n\
            [[waves]]\namplitude_m = 0.08\nwavelength_m = 6.0\ndirection_deg = 200.0\n\
            [[waves]]\namplitude_m = 0.03\nwavelength_m = 2.0\ndirection_deg = 230.0\nphase_deg = 40.0\n\
            [[waves]]\namplitude_m = 0.01\nwavelength_m = 0.5\ndirection_deg = 170.0\nphase_deg = 100.0\n";
        parse_scene(&text, Path::new("glint.toml")).unwrap()
    };
    let mean_over =
        |fov: f64, width: u32, height: u32, samples: u32, box_rows: u32, box_cols: u32| {
            let settings = RenderSettings {
                width,
                height,
                samples_per_pixel: samples,
                time_s: 0.0,
            };
            let mut out = 0.0;
            for (lux, sign) in [(100_000.0, 1.0), (0.0, -1.0)] {
                let (image, _) = common::render_with_water_mask(&with_camera(fov, lux), &settings);
                let (mut sum, mut n) = (0.0, 0);
                for y in (height - box_rows) / 2..(height + box_rows) / 2 {
                    for x in (width - box_cols) / 2..(width + box_cols) / 2 {
                        let p = image.at(x, y);
                        sum += (p[0] + p[1] + p[2]) as f64;
                        n += 1;
                    }
                }
                out += sign * sum / n as f64;
            }
            out
        };
    // 36 rows over 20°: 0.556° a pixel; the telephoto's 6.67° × 11.85° is the wide view's
    // centre 12 × 20 pixels (some 25 × 40 m of water, several periods of the longest wave),
    // at 0.0185° a pixel.
    let wide = mean_over(20.0, 64, 36, 64, 12, 20);
    let tele = mean_over(20.0 / 3.0, 640, 360, 4, 360, 640);
    eprintln!(
        "unresolved glint: wide view {wide:.1}, telephoto {tele:.1}, ratio {:.3}",
        wide / tele
    );
    assert!(
        (wide / tele - 1.0).abs() <= 0.05,
        "the unresolved waves' glint is {:.3} of the telephoto's",
        wide / tele
    );
}
