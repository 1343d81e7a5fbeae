//! The frame is rendered as tiles of rows (`render::frame`): no pixel may depend on the
//! tiles or on the number of threads. Each shipped scene below exercises one of the things a
//! tile reads beyond its own rows: the shadow maps fitted to the whole frame (lake: the
//! pier's shadow on land and water), the mirrored view looked up along wave-tilted rays
//! across tile seams and the near field's wave grid planned from the whole frame (lake-wind),
//! the surveyed bottom under swell and wind (bay-waves), and the lens warp of a calibrated
//! camera with k1 ≠ 0 (survey), whose undistorted cover is resampled after the tiles.
//!
//! Every image is compared bit for bit with the one-tile, one-thread render, over tile
//! heights of 16 and 64 rows and the whole frame, at 1, 2 and 8 threads. The sizes are odd
//! (the last tile is short) and small, so that 16-row tiles make many seams.

use aquatint::products::layers::render_layers_tiled;
use aquatint::render::frame::Tiling;
use aquatint::render::{PreparedScene, RenderSettings, prepare, render_tiled};
use aquatint::scene::load_scene;
use std::path::Path;

const TILE_ROWS: [u32; 3] = [16, 64, u32::MAX];
const THREADS: [usize; 3] = [1, 2, 8];

fn prepared(scene: &str, width: u32, height: u32, samples: u32) -> (PreparedScene, RenderSettings) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(scene);
    let scene = load_scene(&path).unwrap();
    let settings = RenderSettings {
        width,
        height,
        samples_per_pixel: samples,
        time_s: 0.7,
    };
    let prepared = prepare(&scene, &settings).unwrap();
    (prepared, settings)
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

fn bits(pixels: &[[f32; 3]]) -> Vec<u32> {
    pixels.iter().flatten().map(|v| v.to_bits()).collect()
}

/// The beauty image of every tiling and thread count against the whole-frame render.
fn same_image_for_any_tiles(scene: &str, width: u32, height: u32, samples: u32) {
    let (prepared, settings) = prepared(scene, width, height, samples);
    let whole = Tiling {
        tile_rows: Some(u32::MAX),
        ..Tiling::default()
    };
    let reference = in_pool(1, || render_tiled(&prepared, &settings, whole, &|| {}));
    assert!(
        reference.pixels.iter().flatten().any(|&v| v > 0.0),
        "{scene}: the render shows something"
    );
    for rows in TILE_ROWS {
        for threads in THREADS {
            let tiling = Tiling {
                tile_rows: Some(rows),
                ..Tiling::default()
            };
            let image = in_pool(threads, || {
                render_tiled(&prepared, &settings, tiling, &|| {})
            });
            assert_eq!(
                (image.width, image.height),
                (reference.width, reference.height)
            );
            let (a, b) = (bits(&reference.pixels), bits(&image.pixels));
            let differing = a.iter().zip(&b).filter(|(x, y)| x != y).count();
            assert_eq!(
                differing, 0,
                "{scene}: {rows}-row tiles on {threads} threads change {differing} channel values"
            );
        }
    }
}

#[test]
fn the_lake_with_its_shadows_and_reflections_does_not_depend_on_the_tiles() {
    same_image_for_any_tiles("lake.toml", 203, 117, 2);
}

#[test]
fn waves_reflecting_the_pier_across_tile_seams_do_not_depend_on_the_tiles() {
    same_image_for_any_tiles("lake-wind.toml", 203, 117, 3);
}

#[test]
fn the_surveyed_bay_under_waves_does_not_depend_on_the_tiles() {
    same_image_for_any_tiles("bay-waves.toml", 161, 93, 2);
}

#[test]
fn the_lens_warp_of_a_calibrated_camera_does_not_depend_on_the_tiles() {
    same_image_for_any_tiles("survey/montage.toml", 208, 117, 2);
}

/// The montage's layers and the EXR's channels, gathered per tile, are those of one tile.
#[test]
fn the_layers_do_not_depend_on_the_tiles() {
    for (scene, width, height) in [
        ("lake-wind.toml", 150, 85),
        ("survey/montage.toml", 160, 90),
    ] {
        let (prepared, settings) = prepared(scene, width, height, 2);
        let layers = |rows: u32, threads: usize| {
            in_pool(threads, || {
                render_layers_tiled(
                    &prepared,
                    &settings,
                    Tiling {
                        tile_rows: Some(rows),
                        ..Tiling::default()
                    },
                    &|| {},
                )
            })
        };
        let reference = layers(u32::MAX, 1);
        for (rows, threads) in [(16, 2), (64, 8)] {
            let other = layers(rows, threads);
            assert_eq!(bits(&other.beauty.pixels), bits(&reference.beauty.pixels));
            let m = (&other.montage, &reference.montage);
            assert_eq!(bits(&m.0.water_radiance), bits(&m.1.water_radiance));
            assert_eq!(bits(&m.0.model_radiance), bits(&m.1.model_radiance));
            assert_eq!(m.0.water_cover, m.1.water_cover);
            assert_eq!(m.0.model_cover, m.1.model_cover);
            let c = (&other.channels, &reference.channels);
            assert_eq!(c.0.depth_m, c.1.depth_m, "{scene}: depth");
            assert_eq!(c.0.normal, c.1.normal, "{scene}: normals");
            assert_eq!(c.0.water_depth_m, c.1.water_depth_m);
            assert_eq!(c.0.water_mask, c.1.water_mask);
        }
    }
}

/// The frame's bound on how far a wave-tilted reflection lookup may land from its row
/// (which lets a tile's mirrored pass cover less than the frame) cuts no lookup: with the
/// bound and without it, the image is the same.
#[test]
fn the_mirrors_reach_cuts_no_reflection() {
    // Large enough that the waves' resolved slopes turn reflections by several rows.
    for (scene, width, height) in [("lake-wind.toml", 640, 360), ("bay-waves.toml", 640, 360)] {
        let (prepared, settings) = prepared(scene, width, height, 1);
        let reach = aquatint::render::frame::mirror_reach_rows(&prepared);
        let bounded = render_tiled(
            &prepared,
            &settings,
            Tiling {
                tile_rows: Some(16),
                ..Tiling::default()
            },
            &|| {},
        );
        let unbounded = render_tiled(
            &prepared,
            &settings,
            Tiling {
                tile_rows: Some(16),
                mirror_reach_rows: Some(height),
            },
            &|| {},
        );
        assert_eq!(
            bits(&bounded.pixels),
            bits(&unbounded.pixels),
            "{scene}: a reach of {reach} rows cuts reflections"
        );
        // A reach far too short does cut them: the comparison can fail.
        {
            let short = render_tiled(
                &prepared,
                &settings,
                Tiling {
                    tile_rows: Some(16),
                    mirror_reach_rows: Some(1),
                },
                &|| {},
            );
            let cut = bits(&short.pixels)
                .iter()
                .zip(bits(&unbounded.pixels))
                .filter(|(a, b)| **a != *b)
                .count();
            eprintln!("{scene}: a reach of 1 row changes {cut} channel values");
            assert!(cut > 0, "{scene}: a reach of 1 row changes nothing");
        }
    }
}

/// The files `aquatint render` writes — the streamed PNG (each tile encoded as soon as it is
/// done) and the EXR with its channels — are byte-identical for any `--tile-rows` and
/// `--threads`.
#[test]
fn the_written_files_do_not_depend_on_tiles_or_threads() {
    let dir = std::env::temp_dir().join(format!("aquatint-tiles-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lake-wind.toml");
    for extension in ["png", "exr"] {
        let mut files = Vec::new();
        for (rows, threads) in [("16", "1"), ("64", "2"), ("100000", "8"), ("48", "3")] {
            let out = dir.join(format!("lake-{rows}-{threads}.{extension}"));
            let result = std::process::Command::new(env!("CARGO_BIN_EXE_aquatint"))
                .args([
                    "render",
                    scene.to_str().unwrap(),
                    "-o",
                    out.to_str().unwrap(),
                ])
                .args([
                    "--width",
                    "190",
                    "--height",
                    "101",
                    "--samples",
                    "2",
                    "--quiet",
                ])
                .args(["--tile-rows", rows, "--threads", threads])
                .output()
                .unwrap();
            assert!(
                result.status.success(),
                "{}",
                String::from_utf8_lossy(&result.stderr)
            );
            files.push(std::fs::read(&out).unwrap());
        }
        assert!(
            files.windows(2).all(|w| w[0] == w[1]),
            "{extension}: the bytes differ between tilings"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
