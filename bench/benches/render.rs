//! Frame-time benchmarks of the default scene (docs/performance.md). Not run in CI.
//!
//!   cargo bench -p aquatint-bench --bench render

use aquatint::raster::{render_gbuffer, sample_offsets};
use aquatint::render::{RenderSettings, prepare, render};
use aquatint::scene::load_scene;
use aquatint::shade::shade_into;
use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

fn default_scene() -> aquatint::scene::Scene {
    load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/lake.toml")).unwrap()
}

fn frame(c: &mut Criterion) {
    let scene = default_scene();
    let settings = RenderSettings {
        width: 1920,
        height: 1080,
        samples_per_pixel: 4,
        time_s: 0.0,
    };
    let prepared = prepare(&scene, &settings).unwrap();
    let mut group = c.benchmark_group("default scene 1920x1080");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    group.bench_function("frame, 4 samples per pixel", |b| {
        b.iter(|| render(&prepared, &settings, &|| {}))
    });
    let offset = sample_offsets(1)[0];
    group.bench_function("raster pass (one sample per pixel)", |b| {
        b.iter(|| {
            render_gbuffer(
                &prepared.geometry,
                &prepared.camera,
                offset,
                prepared.water.as_ref(),
                &|| {},
            )
        })
    });
    let gbuffer = render_gbuffer(
        &prepared.geometry,
        &prepared.camera,
        offset,
        prepared.water.as_ref(),
        &|| {},
    );
    let mut accumulator = vec![[0.0f32; 3]; (settings.width * settings.height) as usize];
    group.bench_function("shade pass (one sample per pixel)", |b| {
        b.iter(|| {
            shade_into(
                &gbuffer,
                &prepared.camera,
                offset,
                &prepared.lighting,
                prepared.sun_on_water(),
                1.0,
                &mut accumulator,
            )
        })
    });
    group.finish();
}

fn setup(c: &mut Criterion) {
    let scene = default_scene();
    let settings = RenderSettings {
        width: 1920,
        height: 1080,
        samples_per_pixel: 4,
        time_s: 0.0,
    };
    let mut group = c.benchmark_group("default scene setup");
    group.sample_size(10);
    group.bench_function("load meshes and per-frame lighting", |b| {
        b.iter(|| prepare(&scene, &settings).unwrap())
    });
    group.finish();
}

fn scene_named(name: &str) -> aquatint::scene::Scene {
    load_scene(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenes")
            .join(name),
    )
    .unwrap()
}

/// The bay's TIN (52 k water faces with depth per vertex, 22 k land faces) scan-converted at
/// 1080p: the bathymetry issue's 100 ms budget; and its frame with the exact bottom.
fn bathymetry(c: &mut Criterion) {
    let scene = scene_named("bay.toml");
    let settings = RenderSettings {
        width: 1920,
        height: 1080,
        samples_per_pixel: 1,
        time_s: 0.0,
    };
    let prepared = prepare(&scene, &settings).unwrap();
    let mut group = c.benchmark_group("bay 1920x1080");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    let offset = sample_offsets(1)[0];
    let mut target = aquatint::raster::RasterTarget::new(settings.width, settings.height);
    group.bench_function("raster the TIN with depth (one sample per pixel)", |b| {
        b.iter(|| {
            aquatint::raster::render_gbuffer_into(
                &prepared.geometry,
                &prepared.camera,
                offset,
                None,
                &mut target,
                &|| {},
            )
        })
    });
    group.bench_function("G-buffer pass with the exact bottom", |b| {
        b.iter(|| aquatint::render::gbuffer_pass(&prepared, &settings, offset, &mut target, &|| {}))
    });
    group.bench_function("frame, 1 sample per pixel", |b| {
        b.iter(|| render(&prepared, &settings, &|| {}))
    });
    group.finish();
}

/// The default scene with and without 16 wind-wave components, 1080p at 4 samples: the
/// waves issue's +30 % budget; and the near field's height grid against the direct sums.
fn waves(c: &mut Criterion) {
    let settings = RenderSettings {
        width: 1920,
        height: 1080,
        samples_per_pixel: 4,
        time_s: 0.0,
    };
    let mut group = c.benchmark_group("waves 1920x1080");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(30));
    for (label, name, grid, sky_through_lobe) in [
        ("still water", "lake.toml", true, true),
        ("16 wind components", "lake-wind.toml", true, true),
        (
            "16 wind components, sky mirrored",
            "lake-wind.toml",
            true,
            false,
        ),
        (
            "16 wind components, no near-field grid",
            "lake-wind.toml",
            false,
            true,
        ),
    ] {
        let mut prepared = prepare(&scene_named(name), &settings).unwrap();
        prepared.near_field_grid = grid;
        prepared.sky_through_lobe = sky_through_lobe;
        group.bench_function(format!("frame, 4 samples per pixel, {label}"), |b| {
            b.iter(|| render(&prepared, &settings, &|| {}))
        });
    }
    group.finish();

    // The budget's own measure: the still frame and the wind's rendered in turn, so that
    // the machine's drift between two benchmarks (on a shared machine, often more than the
    // waves' cost) does not enter their ratio; the order alternates, so that drift within a
    // pair cancels too. Criterion's figure is the time the waves add to a frame (clamped at
    // zero per sample, as a Duration must be; the clamps are counted). The ratio to the
    // still frames of the same, measured, samples is printed at the end.
    let still = prepare(&scene_named("lake.toml"), &settings).unwrap();
    let wind = prepare(&scene_named("lake-wind.toml"), &settings).unwrap();
    const SAMPLES: usize = 10;
    let calls = std::cell::RefCell::new(Vec::<(Duration, Duration)>::new());
    let pairs = std::cell::Cell::new(0u64);
    let warmed = std::cell::Cell::new(false);
    let mut group = c.benchmark_group("waves 1920x1080, interleaved");
    group
        .sample_size(SAMPLES)
        .sampling_mode(SamplingMode::Flat)
        .measurement_time(Duration::from_secs(40));
    group.bench_function(
        "time 16 wind components add to a frame (4 samples per pixel)",
        |b| {
            if !warmed.replace(true) {
                // Once each, untimed: the process's one-off tables (the lobe's Gauss rules)
                // are built before anything is timed.
                black_box(render(&still, &settings, &|| {}));
                black_box(render(&wind, &settings, &|| {}));
            }
            b.iter_custom(|iters| {
                let (mut still_time, mut wind_time) = (Duration::ZERO, Duration::ZERO);
                let timed = |prepared, into: &mut Duration| {
                    let start = Instant::now();
                    black_box(render(prepared, &settings, &|| {}));
                    *into += start.elapsed();
                };
                for _ in 0..iters {
                    // Alternating over all calls' pairs: a call is often a single pair.
                    pairs.set(pairs.get() + 1);
                    if pairs.get().is_multiple_of(2) {
                        timed(&still, &mut still_time);
                        timed(&wind, &mut wind_time);
                    } else {
                        timed(&wind, &mut wind_time);
                        timed(&still, &mut still_time);
                    }
                }
                calls.borrow_mut().push((still_time, wind_time));
                wind_time.saturating_sub(still_time)
            })
        },
    );
    group.finish();
    // Criterion's measured samples are its last calls (the earlier ones are its warm-up).
    let calls = calls.into_inner();
    let measured = &calls[calls.len().saturating_sub(SAMPLES)..];
    let still_time: f64 = measured.iter().map(|c| c.0.as_secs_f64()).sum();
    let wind_time: f64 = measured.iter().map(|c| c.1.as_secs_f64()).sum();
    let clamped = measured.iter().filter(|c| c.1 < c.0).count();
    if still_time > 0.0 {
        eprintln!(
            "interleaved, criterion's {} measured samples: still water {still_time:.3} s, 16 \
             wind components {wind_time:.3} s in all: {:+.1} % ({clamped} samples clamped)",
            measured.len(),
            100.0 * (wind_time / still_time - 1.0)
        );
    }
}

/// The waves' own stage of a 1080p `lake-wind` frame: planning and baking the near field's
/// grid, then the per-pixel jets over the first pass's water; against the jets summed
/// directly. This isolates what the grid changes from the rest of the frame.
fn wave_stage(c: &mut Criterion) {
    let settings = RenderSettings {
        width: 1920,
        height: 1080,
        samples_per_pixel: 4,
        time_s: 0.0,
    };
    let mut group = c.benchmark_group("wave stage 1920x1080");
    group.sample_size(20);
    let mut prepared = prepare(&scene_named("lake-wind.toml"), &settings).unwrap();
    let mut target = aquatint::raster::RasterTarget::new(settings.width, settings.height);
    let offset = aquatint::raster::sample_offsets(settings.samples_per_pixel)[0];
    aquatint::render::gbuffer_pass(&prepared, &settings, offset, &mut target, &|| {});
    for grid in [true, false] {
        prepared.near_field_grid = grid;
        let label = if grid {
            "near-field grid"
        } else {
            "direct sums"
        };
        group.bench_function(
            format!("lake-wind: plan, bake and per-pixel jets, {label}"),
            |b| {
                b.iter(|| {
                    let waves =
                        aquatint::render::frame_waves(&prepared, &settings, &target.gbuffer);
                    aquatint::render::wave_jets(&prepared, &waves, &target.gbuffer)
                })
            },
        );
    }
    prepared.near_field_grid = true;
    group.bench_function("lake-wind: plan and bake the grid alone", |b| {
        b.iter(|| aquatint::render::frame_waves(&prepared, &settings, &target.gbuffer))
    });
    group.finish();
}

/// The default scene with its meshes reflected in the water and casting shadows, against
/// the same frame with both passes switched off (the water reflecting only the sky, no
/// shadows: the renderer before them), and with the shadows alone.
fn reflections(c: &mut Criterion) {
    let settings = RenderSettings {
        width: 1920,
        height: 1080,
        samples_per_pixel: 4,
        time_s: 0.0,
    };
    let mut group = c.benchmark_group("reflections 1920x1080");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(30));
    let scene = default_scene();
    for (label, reflect, shadow) in [
        ("neither pass", false, false),
        ("shadows only", false, true),
        ("reflections and shadows", true, true),
    ] {
        let mut prepared = prepare(&scene, &settings).unwrap();
        if !reflect {
            prepared.mirrored = None;
        }
        if !shadow {
            prepared.shadow_sun = None;
        }
        group.bench_function(format!("frame, 4 samples per pixel, {label}"), |b| {
            b.iter(|| render(&prepared, &settings, &|| {}))
        });
    }
    group.finish();
}

/// The tiled frame (render::frame): 1 against 4 samples per pixel, 1 against 2 threads,
/// the per-frame setup (pre-pass, shadow maps, wave grid) alone, and the tile height's cost
/// (the image does not depend on it).
fn tiles(c: &mut Criterion) {
    use aquatint::render::frame::{Tiling, setup_frame};
    use aquatint::render::render_tiled;
    let scene = default_scene();
    let settings = RenderSettings {
        width: 1920,
        height: 1080,
        samples_per_pixel: 4,
        time_s: 0.0,
    };
    let prepared = prepare(&scene, &settings).unwrap();
    let mut group = c.benchmark_group("tiled frame 1920x1080");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for samples in [1, 4] {
            let settings = RenderSettings {
                samples_per_pixel: samples,
                ..settings
            };
            group.bench_function(format!("{samples} spp, {threads} threads"), |b| {
                b.iter(|| pool.install(|| render(&prepared, &settings, &|| {})))
            });
        }
    }
    group.bench_function("frame setup (pre-pass, shadow maps)", |b| {
        b.iter(|| {
            black_box(
                setup_frame(&prepared, &settings, Tiling::default())
                    .offsets
                    .len(),
            )
        })
    });
    for rows in [16, 64, 256] {
        let tiling = Tiling {
            tile_rows: Some(rows),
            ..Tiling::default()
        };
        group.bench_function(format!("4 spp, tiles of {rows} rows"), |b| {
            b.iter(|| render_tiled(&prepared, &settings, tiling, &|| {}))
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    frame,
    tiles,
    setup,
    bathymetry,
    waves,
    wave_stage,
    reflections
);
criterion_main!(benches);
