//! Golden images: small renders of the shipped scenes, compared with the references committed
//! in tests/golden/ by the metrics of `aquatint diff`.
//!
//! The stages that exist are covered: the flat lake with each water model and sky-light
//! method, the spectral mode, the paper's Fig. 5 scenes (clear and overcast skies, 1 m and
//! 8 m, two waters), the surveyed bay (exact and flat bottom), and waves (wind on the lake,
//! swell and wind on the bay). Every case has meshes (the shore, the pier, the bay's land
//! faces), so every case also covers their reflection in the water and their shadows
//! (docs/reflections.md). Montage and depth maps get their cases when they exist.
//!
//! On failure the actual image, an amplified difference and a FLIP heat map are written to
//! `target/golden/<case>/`. `BLESS=1 cargo test --test golden` rewrites the references
//! (CI never sets it).
//!
//! The references are 16-bit PNGs, so that a change well below one 8-bit step still shows.
//! Tolerance (`within_tolerance`): at most 0.1 % of the pixels may differ by more than two
//! 16-bit codes (3·10⁻⁵ of full scale), and the mean FLIP must stay below 0.0005. The same
//! build on the same machine gives identical bytes (the renderer is deterministic for any
//! thread count), so the slack is only for floating-point differences between compilers, CPUs
//! and libm versions, which move a code here and there at a rounding boundary (the raster
//! stage is fixed-point, so coverage cannot change); `the_tolerance_sees_a_small_change`
//! shows that a change of 1 % in the scattering of one channel fails it (it moves 1.9 % of the
//! pixels by more than two codes, 19 times the limit).

use aquatint::composite::{DisplayImage16, tone::to_display_16bit};
use aquatint::diff::{self, CompareOptions, Comparison, HeatmapScale};
use aquatint::load::picture::{Picture, read_picture};
use aquatint::optics::model::WaterModel;
use aquatint::optics::sky_light::SkyLightMethod;
use aquatint::output::png::{write_png, write_png16};
use aquatint::render::{RenderSettings, prepare, render};
use aquatint::scene::{Scene, load_scene};
use std::path::{Path, PathBuf};

const SETTINGS: RenderSettings = RenderSettings {
    width: 240,
    height: 135,
    samples_per_pixel: 2,
    time_s: 0.0,
};

/// One golden case: a shipped scene, with what the case changes in it.
struct Case {
    name: &'static str,
    scene: &'static str,
    adjust: fn(&mut Scene),
}

const CASES: &[Case] = &[
    Case {
        name: "lake",
        scene: "lake",
        adjust: |_| {},
    },
    Case {
        name: "lake-qss",
        scene: "lake",
        adjust: |s| s.water.model = WaterModel::Qss,
    },
    Case {
        name: "lake-paper",
        scene: "lake",
        adjust: |s| s.water.model = WaterModel::Paper,
    },
    Case {
        name: "lake-effective-sun",
        scene: "lake",
        adjust: |s| s.water.sky_light = SkyLightMethod::EffectiveSun,
    },
    Case {
        name: "lake-spectral-8",
        scene: "lake",
        adjust: |s| s.output.spectral_bands = 8,
    },
    Case {
        name: "fig5a-fine-day-8m",
        scene: "fig5a-fine-day-8m",
        adjust: |_| {},
    },
    Case {
        name: "fig5b-cloudy-1m",
        scene: "fig5b-cloudy-1m",
        adjust: |_| {},
    },
    Case {
        name: "fig5c-cloudy-8m",
        scene: "fig5c-cloudy-8m",
        adjust: |_| {},
    },
    Case {
        name: "fig5d-muddy-8m",
        scene: "fig5d-muddy-8m",
        adjust: |_| {},
    },
    Case {
        name: "bay",
        scene: "bay",
        adjust: |_| {},
    },
    Case {
        name: "bay-flat-bottom",
        scene: "bay",
        adjust: |s| {
            if let Some(b) = &mut s.bathymetry {
                b.bottom_path = aquatint::scene::BottomPath::Flat;
            }
        },
    },
    Case {
        name: "bay-waves",
        scene: "bay-waves",
        adjust: |_| {},
    },
    Case {
        name: "lake-wind",
        scene: "lake-wind",
        adjust: |_| {},
    },
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scene(name: &str) -> Scene {
    load_scene(&root().join("scenes").join(format!("{name}.toml"))).unwrap()
}

fn render_display(scene: &Scene) -> DisplayImage16 {
    let prepared = prepare(scene, &SETTINGS).unwrap();
    let image = render(&prepared, &SETTINGS, &|| {});
    to_display_16bit(&image, scene.output.exposure_ev100, scene.output.tone_map)
}

/// Two 16-bit codes, with room for the f32 rounding of code/65535.
const TWO_CODES: f64 = 2.0 / 65535.0 + 1e-7;
const MAX_PERCENT_OVER_TWO_CODES: f64 = 0.1;
const MAX_FLIP_MEAN: f64 = 0.0005;

fn compare(reference: &Picture, actual: &Picture) -> Comparison {
    let options = CompareOptions {
        pixel_tolerance: TWO_CODES,
        ..CompareOptions::default()
    };
    diff::compare(reference, actual, &options).unwrap()
}

fn within_tolerance(c: &Comparison) -> bool {
    c.exact.percent_over_tolerance <= MAX_PERCENT_OVER_TWO_CODES && c.flip_mean <= MAX_FLIP_MEAN
}

/// Writes actual, difference (×64, so one 8-bit code is a quarter of the scale) and FLIP heat
/// map under target/golden/<case>/.
fn write_failure_images(name: &str, actual: &DisplayImage16, c: &Comparison) -> PathBuf {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).parent().unwrap();
    let dir = target.join("golden").join(name);
    std::fs::create_dir_all(&dir).unwrap();
    write_png16(&dir.join("actual.png"), actual).unwrap();
    let amplified: Vec<f32> = c.exact.per_pixel_max_abs.iter().map(|d| d * 64.0).collect();
    write_png(
        &dir.join("diff.png"),
        &diff::heatmap(c.width, c.height, &amplified, HeatmapScale::UpTo(1.0)),
    )
    .unwrap();
    write_png(
        &dir.join("heatmap.png"),
        &diff::heatmap(c.width, c.height, &c.flip, HeatmapScale::Unit),
    )
    .unwrap();
    dir
}

#[test]
fn renders_match_their_golden_images() {
    let bless = std::env::var_os("BLESS").is_some_and(|v| v == "1");
    let mut failures = Vec::new();
    for case in CASES {
        let mut s = scene(case.scene);
        (case.adjust)(&mut s);
        let actual = render_display(&s);
        let reference_path = root()
            .join("tests/golden")
            .join(format!("{}.png", case.name));
        if bless {
            write_png16(&reference_path, &actual).unwrap();
            continue;
        }
        let reference = match read_picture(&reference_path) {
            Ok(r) => r,
            Err(e) => {
                failures.push(format!(
                    "{}: no reference ({e}); make it with BLESS=1 cargo test --test golden",
                    case.name
                ));
                continue;
            }
        };
        let c = compare(&reference, &Picture::from(&actual));
        if !within_tolerance(&c) {
            let dir = write_failure_images(case.name, &actual, &c);
            failures.push(format!(
                "{}: {:.3} % of pixels differ by more than two 16-bit codes (limit {MAX_PERCENT_OVER_TWO_CODES} %), \
                 FLIP mean {:.5} (limit {MAX_FLIP_MEAN}), worst pixel ({}, {}) by {:.4}; images in {}",
                case.name,
                c.exact.percent_over_tolerance,
                c.flip_mean,
                c.exact.worst_pixel.x,
                c.exact.worst_pixel.y,
                c.exact.worst_pixel.max_abs,
                dir.display()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "golden images differ:\n  {}",
        failures.join("\n  ")
    );
}

/// Every case has a committed reference and every committed reference a case: a renamed
/// case cannot leave a stale image behind that nothing compares against.
#[test]
fn every_reference_has_a_case() {
    let mut committed: Vec<String> = std::fs::read_dir(root().join("tests/golden"))
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".png").map(str::to_owned)
        })
        .collect();
    committed.sort();
    let mut cases: Vec<String> = CASES.iter().map(|c| c.name.to_owned()).collect();
    cases.sort();
    assert_eq!(committed, cases);
}

/// The tolerance is tight enough to matter: 1 % more scattering in the green channel of the
/// default scene's water must fail it.
#[test]
fn the_tolerance_sees_a_small_change() {
    let base = scene("lake");
    let mut changed = base.clone();
    changed.water.scattering_per_m.0[1] *= 1.01;
    let (a, b) = (render_display(&base), render_display(&changed));
    assert!(within_tolerance(&compare(
        &Picture::from(&a),
        &Picture::from(&a)
    )));
    let c = compare(&Picture::from(&a), &Picture::from(&b));
    assert!(
        !within_tolerance(&c),
        "a 1 % change passed: {:.3} % of pixels over two codes, FLIP {:.5}",
        c.exact.percent_over_tolerance,
        c.flip_mean
    );
}
