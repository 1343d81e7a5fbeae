//! Waves through the renderer: the sun's glitter keeps its energy at any resolution, the
//! filtered far water converges with few samples, frames are deterministic and a sequence's
//! frame equals a single render at the same time.

use aquatint::composite::HdrImage;
use aquatint::render::{RenderSettings, prepare, render};
use aquatint::scene::{Scene, parse_scene};
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

/// Flat open water, deep and dark, a low sun straight ahead and a 5 m/s wind: the sun's
/// glitter path runs down the middle of the frame. The sky is black so that the glitter is
/// most of the image.
fn glitter_scene(extra: &str, sun_lux: f64) -> Scene {
    let text = format!(
        "[camera]\nposition_m = [0.0, 0.0, 6.0]\nlook_at_m = [0.0, 200.0, 0.0]\nfov_y_deg = 40.0\n\
         [sun]\nzenith_deg = 70.0\nazimuth_deg = 0.0\ndirect_normal_illuminance_lux = {sun_lux}\n\
         [sky]\nmodel = \"black\"\n\
         [bottom]\ndepth_m = inf\n\
         [wind]\nspeed_m_s = 5.0\ndirection_deg = 180.0\nseed = 3\nspectrum = \"jonswap\"\nfetch_m = 5000.0\n\
         {extra}"
    );
    parse_scene(&text, Path::new("glitter.toml")).unwrap()
}

fn rendered(scene: &Scene, width: u32, height: u32, samples: u32, time_s: f64) -> HdrImage {
    let settings = RenderSettings {
        width,
        height,
        samples_per_pixel: samples,
        time_s,
    };
    let prepared = prepare(scene, &settings).unwrap();
    render(&prepared, &settings, &|| {})
}

/// The mean of each channel over the image: what averaging down to any size preserves.
fn mean_radiance(image: &HdrImage) -> [f64; 3] {
    let mut sum = [0.0f64; 3];
    for p in &image.pixels {
        for c in 0..3 {
            sum[c] += p[c] as f64;
        }
    }
    sum.map(|s| s / image.pixels.len() as f64)
}

/// The sun's part of the image: the render with the sun minus the render without it.
fn glitter_energy(width: u32, height: u32, samples: u32) -> f64 {
    let with_sun = mean_radiance(&rendered(
        &glitter_scene("", 100_000.0),
        width,
        height,
        samples,
        0.0,
    ));
    let without = mean_radiance(&rendered(
        &glitter_scene("", 0.0),
        width,
        height,
        samples,
        0.0,
    ));
    (0..3).map(|c| with_sun[c] - without[c]).sum()
}

#[test]
fn the_glitter_keeps_its_energy_across_resolutions() {
    // Averaging an image down to 320 × 180 keeps its mean, so the energies compare by their
    // means. Each halving of the pixel footprint moves waves from the glint lobe to the
    // bumped normal; the total slope variance is kept, so the reflected sun's energy is too.
    let small = glitter_energy(320, 180, 1);
    assert!(small > 0.0);
    for (w, h) in [(640, 360), (1280, 720)] {
        let e = glitter_energy(w, h, 1);
        assert!(
            // The bound. Measured −0.5 % at 640 × 360 and −1.7 % at 1280 × 720 (with
            // the footprint ramp at 4L–8L; 0.3 % with the first ramp at 2L–4L). Without the
            // projected-area weight it falls with each halving of the pixel: measured −4.3 % at
            // 1280 × 720, which fails here.
            (e / small - 1.0).abs() < 0.02,
            "{w}×{h}: glitter energy {e} against {small} at 320×180"
        );
    }
}

#[test]
fn the_glitter_keeps_its_energy_across_sample_counts() {
    // With several samples per pixel the slope is summed once per pixel and extrapolated
    // to the samples (water_surface::wave_jets); the unresolved variance is the pixel's. The sun's
    // energy must not move with the sample count either. Measured +0.87 % at 4 and
    // +0.76 % at 16 samples per pixel against 1.
    let one = glitter_energy(320, 180, 1);
    for samples in [4, 16] {
        let e = glitter_energy(320, 180, samples);
        eprintln!("{samples} spp: {:+.3} %", 100.0 * (e / one - 1.0));
        assert!(
            (e / one - 1.0).abs() < 0.02,
            "{samples} spp: glitter energy {e} against {one} at 1 spp"
        );
    }
}

#[test]
fn the_far_filtered_water_needs_one_sample_per_pixel() {
    // A telephoto view of water 95–230 m away at 1–2.4° below the horizon, across a fully
    // developed 6 m/s sea whose longest waves (30–100 m) are only partly resolved by
    // footprints of 20–70 m. Every wave shorter than four footprints is in the glint lobe;
    // a wave on the normal changes its phase by at most π/2 across a pixel (π/4 once fully
    // resolved), so a single sample per pixel stays near the pixel's mean. What remains is
    // the partly resolved band: measured 1.5 % rms against 64 samples (2.1 % when every
    // sample summed the waves at its own footprint, before water_surface::wave_jets; 7.6 % when the
    // filter kept waves from two footprints, see waves::footprint). The bound leaves a
    // margin of half the measured value for other seeds and platforms' last bits.
    let scene = parse_scene(
        "[camera]\nposition_m = [0.0, 0.0, 4.0]\nlook_at_m = [0.0, 600.0, 0.0]\nfov_y_deg = 4.0\n\
         [sun]\nzenith_deg = 65.0\nazimuth_deg = 10.0\n\
         [wind]\nspeed_m_s = 6.0\ndirection_deg = 200.0\nseed = 2\n",
        Path::new("far.toml"),
    )
    .unwrap();
    let one = rendered(&scene, 160, 90, 1, 0.0);
    let many = rendered(&scene, 160, 90, 64, 0.0);
    // Rows 60–89 are water only, away from the horizon's edge (row 46): what is compared
    // is the water, not the antialiasing of the skyline.
    let (mut sum_sq, mut sum_ref) = (0.0f64, 0.0f64);
    for y in 60..90 {
        for x in 0..160 {
            let (a, b) = (one.at(x, y), many.at(x, y));
            for c in 0..3 {
                sum_sq += ((a[c] - b[c]) as f64).powi(2);
                sum_ref += (b[c] as f64).powi(2);
            }
        }
    }
    let relative_rms = (sum_sq / sum_ref).sqrt();
    eprintln!("1 spp against 64 spp: relative rms {relative_rms:.4}");
    assert!(relative_rms < 0.03, "relative rms {relative_rms}");
}

#[test]
fn a_frame_is_the_same_on_one_two_and_eight_threads() {
    let scene = glitter_scene("", 100_000.0);
    let settings = RenderSettings {
        width: 200,
        height: 112,
        samples_per_pixel: 2,
        time_s: 1.5,
    };
    let prepared = prepare(&scene, &settings).unwrap();
    let with_threads = |n: usize| common::render_on_threads(&prepared, &settings, n);
    let one = with_threads(1);
    assert_eq!(one, with_threads(2));
    assert_eq!(one, with_threads(8));
}

#[test]
fn the_waves_move_with_time() {
    let scene = glitter_scene("", 100_000.0);
    assert_ne!(
        rendered(&scene, 120, 68, 1, 0.0),
        rendered(&scene, 120, 68, 1, 0.5)
    );
}

/// `scenes/lake-wind.toml` and settings for 960 × 540 at `samples` per pixel and `time_s`.
fn lake_wind_at_960x540(samples: u32, time_s: f64) -> (Scene, RenderSettings) {
    let scene = aquatint::scene::load_scene(Path::new("scenes/lake-wind.toml")).unwrap();
    let settings = RenderSettings {
        width: 960,
        height: 540,
        samples_per_pixel: samples,
        time_s,
    };
    (scene, settings)
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("waves-render", name)
}

#[test]
fn frame_n_of_a_sequence_equals_a_single_render_at_its_time() {
    let dir = scratch("frames");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lake-wind.toml");
    let run = |args: &[&str]| {
        let result = Command::new(env!("CARGO_BIN_EXE_aquatint"))
            .arg("render")
            .arg(&scene)
            .args([
                "--width",
                "96",
                "--height",
                "54",
                "--samples",
                "1",
                "--quiet",
            ])
            .args(args)
            .output()
            .unwrap();
        assert!(
            result.status.success(),
            "{}",
            String::from_utf8_lossy(&result.stderr)
        );
    };
    let pattern = dir.join("seq-###.png");
    run(&[
        "-o",
        pattern.to_str().unwrap(),
        "--frames",
        "2..4",
        "--fps",
        "8",
        "--time",
        "1.0",
    ]);
    for n in 2..=4 {
        assert!(dir.join(format!("seq-{n:03}.png")).exists(), "frame {n}");
    }
    assert!(!dir.join("seq-001.png").exists());
    // Frame 3 is at 1.0 + 3/8 s.
    let single = dir.join("single.png");
    run(&["-o", single.to_str().unwrap(), "--time", "1.375"]);
    let frame = std::fs::read(dir.join("seq-003.png")).unwrap();
    assert_eq!(frame, std::fs::read(&single).unwrap());
    assert_ne!(frame, std::fs::read(dir.join("seq-002.png")).unwrap());
}

#[test]
fn per_pixel_jets_give_the_per_sample_normals_to_within_the_expansion() {
    // Every water sample's normal from its pixel's jet (water_surface::wave_jets) against the
    // components summed at the sample itself, over the lake's wind sea at 960 × 540 and an
    // off-centre sample offset. The first-order expansion drops at most 7.7 % of the
    // shortest fully resolved wave's slope (docs/waves.md §6), and the jet takes the pixel
    // centre's footprint: the normals differ by thousandths. Measured: mean 0.0010, worst
    // 0.0053; the bounds leave a factor of 5 and 10 for other seeds and platforms.
    use aquatint::raster::gbuffer::SurfaceKind;
    use aquatint::raster::{RasterTarget, sample_offsets};
    use aquatint::render::{frame_waves, gbuffer_pass, wave_jets};
    use aquatint::water_surface::wave_normals::bump_water_normals;
    let (scene, settings) = lake_wind_at_960x540(4, 0.0);
    let mut prepared = prepare(&scene, &settings).unwrap();
    // With the direct sums, and with the near field's grid (whose Hessian the jets then
    // take): per sample and per jet from the same source, so only the expansion differs.
    for grid in [false, true] {
        prepared.near_field_grid = grid;
        let offset = sample_offsets(4)[1];
        let mut target = RasterTarget::new(settings.width, settings.height);
        gbuffer_pass(&prepared, &settings, offset, &mut target, &|| {});
        let per_sample = target.gbuffer.samples.clone();
        let waves = frame_waves(&prepared, &settings, &target.gbuffer);
        assert_eq!(waves.near_field.is_some(), grid);
        let jets = wave_jets(&prepared, &waves, &target.gbuffer);
        bump_water_normals(
            &mut target.gbuffer,
            &prepared.camera,
            &waves,
            prepared.wind_slope_variance,
            Some(&jets),
        );
        let (mut sum, mut worst, mut water) = (0.0f64, 0.0f32, 0usize);
        for (a, b) in per_sample.iter().zip(&target.gbuffer.samples) {
            if a.kind != SurfaceKind::Water {
                continue;
            }
            let d = (a.normal - b.normal).length();
            sum += d as f64;
            worst = worst.max(d);
            water += 1;
        }
        let mean = sum / water as f64;
        eprintln!("grid {grid}: jets against per-sample normals: mean {mean:.4}, worst {worst:.4}");
        assert!(water > 100_000 && mean > 0.0, "{water} water samples");
        assert!(mean < 0.005 && worst < 0.05, "mean {mean}, worst {worst}");
    }
}

#[test]
fn the_near_field_grid_gives_the_direct_sums_normals() {
    // The lake's wind sea with and without the near field's grid (waves::near_field), sample
    // by sample at 1 spp and as whole 4-spp frames. Where the grid is read, the normals may
    // differ by the cubic spline's interpolation error of the baked components' slopes,
    // bounded by Hall & Meyer (1976) at Σ 2 a κ (κh)³/24 over their harmonics (the map from
    // slope to unit normal does not lengthen differences, except where the facing clamp of
    // `bumped_normal` tilts a normal back; the check covers every sample all the same), and
    // elsewhere not at all.
    use aquatint::raster::gbuffer::SurfaceKind;
    use aquatint::raster::{RasterTarget, sample_offsets};
    use aquatint::render::{frame_waves, gbuffer_pass};
    use aquatint::waves::near_field::{SAMPLES_PER_WAVELENGTH, shortest_wavelength_m};
    let (scene, settings) = lake_wind_at_960x540(1, 3.0);
    let mut prepared = prepare(&scene, &settings).unwrap();
    let offset = sample_offsets(1)[0];
    let mut target = RasterTarget::new(settings.width, settings.height);
    gbuffer_pass(&prepared, &settings, offset, &mut target, &|| {});
    let with_grid = target.gbuffer.samples.clone();
    let plan = frame_waves(&prepared, &settings, &target.gbuffer)
        .near_field
        .expect("the lake's near field is baked")
        .plan()
        .clone();
    let mut bound = 1e-6; // the fast sin/cos and f32 normals
    for wave in &prepared.waves {
        if shortest_wavelength_m(wave) >= SAMPLES_PER_WAVELENGTH * plan.spacing_m * (1.0 - 1e-12) {
            for (n, a) in wave.harmonics().iter().enumerate() {
                let kappa = (n + 1) as f64 * wave.wave_number();
                bound += 2.0 * a * kappa * (kappa * plan.spacing_m).powi(3) / 24.0;
            }
        }
    }
    prepared.near_field_grid = false;
    gbuffer_pass(&prepared, &settings, offset, &mut target, &|| {});
    let (mut sum, mut worst, mut water, mut differ) = (0.0f64, 0.0f32, 0usize, 0usize);
    let camera_site = prepared.camera.position_site();
    for (a, b) in with_grid.iter().zip(&target.gbuffer.samples) {
        assert_eq!(a.kind, b.kind);
        if a.kind != SurfaceKind::Water {
            continue;
        }
        let d = (a.normal - b.normal).length();
        sum += d as f64;
        worst = worst.max(d);
        water += 1;
        if d > 0.0 {
            // Only the grid's region reads the grid.
            differ += 1;
            let site = camera_site + a.position.as_dvec3();
            let plan_position = glam::DVec2::new(site.x, site.y);
            assert!(
                plan_position.cmpge(plan.region_min).all()
                    && plan_position.cmple(plan.region_max).all(),
                "{plan_position} outside {plan:?}"
            );
        }
    }
    eprintln!("{plan:?}");
    eprintln!(
        "grid against direct: {differ} of {water} water samples differ, mean {:.2e}, worst \
         {worst:.2e}, bound {bound:.2e}",
        sum / water as f64
    );
    assert!(plan.baked_components >= 4, "{plan:?}");
    assert!(differ * 10 > water, "{differ} of {water}");
    assert!((worst as f64) <= bound, "worst {worst} > bound {bound}");

    // Whole frames at 4 spp, where the grid also gives the pixels' jets their Hessian. The
    // frames agree to a few millionths in the mean. A few samples differ wholly: those whose
    // reflected ray meets the edge of the mirrored shore, where a normal change of 3·10⁻⁶
    // turns the lookup from the shore to the sky (measured: 156 of 1.56 M channel values
    // more than 1 % apart, relative L1 difference 2.8·10⁻⁶; with the sky mirrored instead
    // of through the lobe, 154 and 5.0·10⁻⁶).
    let settings = RenderSettings {
        samples_per_pixel: 4,
        ..settings
    };
    let direct = render(&prepared, &settings, &|| {});
    prepared.near_field_grid = true;
    let gridded = render(&prepared, &settings, &|| {});
    let (mut apart, mut difference, mut total, mut values) = (0usize, 0.0f64, 0.0f64, 0usize);
    for (a, b) in direct.pixels.iter().zip(&gridded.pixels) {
        for (x, y) in a.iter().zip(b) {
            apart += ((x - y).abs() > 0.01 * x.abs().max(1e-3)) as usize;
            difference += (x - y).abs() as f64;
            total += x.abs() as f64;
            values += 1;
        }
    }
    let relative = difference / total;
    eprintln!(
        "4-spp frames: {apart} of {values} values over 1 % apart, relative L1 {relative:.2e}"
    );
    assert!(relative < 1e-4, "relative L1 difference {relative}");
    assert!(apart * 1000 < values, "{apart} of {values}");
}

#[test]
fn a_frame_with_the_near_field_grid_is_the_same_on_one_two_and_eight_threads() {
    // The census is folded per thread and the grid's rows are baked and solved in parallel:
    // neither may depend on how the work is split.
    use aquatint::raster::{RasterTarget, sample_offsets};
    use aquatint::render::{frame_waves, gbuffer_pass};
    let (scene, settings) = lake_wind_at_960x540(2, 0.5);
    let prepared = prepare(&scene, &settings).unwrap();
    let mut target = RasterTarget::new(settings.width, settings.height);
    gbuffer_pass(
        &prepared,
        &settings,
        sample_offsets(2)[0],
        &mut target,
        &|| {},
    );
    let plan_on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                frame_waves(&prepared, &settings, &target.gbuffer)
                    .near_field
                    .map(|grid| grid.plan().clone())
            })
    };
    let plan = plan_on(1).expect("the lake's near field is baked");
    assert_eq!(Some(plan.clone()), plan_on(2));
    assert_eq!(Some(plan), plan_on(8));
    let with_threads = |n: usize| common::render_on_threads(&prepared, &settings, n);
    let one = with_threads(1);
    assert_eq!(one, with_threads(2));
    assert_eq!(one, with_threads(8));
}

#[test]
fn per_pixel_sky_lobes_give_the_per_sample_lobes_to_within_a_bound() {
    // The sky through the glint lobe, taken once per pixel at its jet's centre
    // (shade::sky_lobes), against each sample's own lobe, over the lake's wind sea at
    // 960 × 540 and 4 samples per pixel, the passes made as `render` makes them (jets from
    // the first pass) and each shaded both ways. One sample's lobe differs from its pixel's
    // to first order in its offset (the resolved normal moves by H·δ); over the pixel's
    // point-symmetric offsets that cancels to second order. Measured: one pass's samples
    // differ by 3.1 % (relative L1) and up to 28 %; the pixels' means by 1.1·10⁻³ and up
    // to 9.4 % (in a pixel all of whose samples see water). The bounds on the means,
    // 5·10⁻³ and 15 %, leave room for other platforms.
    use aquatint::raster::gbuffer::SurfaceKind;
    use aquatint::raster::{RasterTarget, sample_offsets};
    use aquatint::render::{frame_waves, gbuffer_pass, wave_jets};
    use aquatint::shade::{MeshLight, PixelSkyLobes, SunOnWater, shade_into_with};
    use aquatint::water_surface::wave_normals::bump_water_normals;
    let (scene, settings) = lake_wind_at_960x540(4, 0.0);
    let prepared = prepare(&scene, &settings).unwrap();
    assert_eq!(prepared.sun_on_water(), SunOnWater::Lobe);
    let pixels = (settings.width * settings.height) as usize;
    let (mut per_pixel, mut per_sample) = (vec![[0.0f32; 3]; pixels], vec![[0.0f32; 3]; pixels]);
    let mut water = vec![0u8; pixels];
    let mut first = None;
    for offset in sample_offsets(4) {
        let mut target = RasterTarget::new(settings.width, settings.height);
        gbuffer_pass(&prepared, &settings, offset, &mut target, &|| {});
        let waves = frame_waves(&prepared, &settings, &target.gbuffer);
        let (jets, lobes) = first.get_or_insert_with(|| {
            let jets = wave_jets(&prepared, &waves, &target.gbuffer);
            let lobes =
                PixelSkyLobes::compute(&jets, &prepared.lighting, prepared.level_render as f64)
                    .expect("RGB lighting keeps the pixels' lobes");
            (jets, lobes)
        });
        bump_water_normals(
            &mut target.gbuffer,
            &prepared.camera,
            &waves,
            prepared.wind_slope_variance,
            Some(jets),
        );
        for (into, lobes) in [(&mut per_pixel, Some(&*lobes)), (&mut per_sample, None)] {
            shade_into_with(
                &target.gbuffer,
                &prepared.camera,
                offset,
                &prepared.lighting,
                SunOnWater::Lobe,
                &MeshLight::NONE,
                lobes,
                0.25,
                into,
            );
        }
        for (w, g) in water.iter_mut().zip(&target.gbuffer.samples) {
            *w += (g.kind == SurfaceKind::Water) as u8;
        }
    }
    let (mut difference, mut total, mut count) = (0.0f64, 0.0f64, 0usize);
    let (mut worst, mut worst_inside) = (0.0f64, 0.0f64);
    for ((a, b), &w) in per_pixel
        .iter()
        .zip(&per_sample)
        .zip(&water)
        .filter(|(_, w)| **w > 0)
    {
        let (la, lb) = (a.iter().sum::<f32>() as f64, b.iter().sum::<f32>() as f64);
        difference += (la - lb).abs();
        total += lb;
        let error = (la / lb - 1.0).abs();
        worst = worst.max(error);
        if w == 4 {
            worst_inside = worst_inside.max(error);
        }
        count += 1;
    }
    let relative = difference / total;
    eprintln!(
        "per-pixel against per-sample lobes: relative L1 {relative:.2e}, worst {worst:.4} \
         ({worst_inside:.4} where every sample is water)"
    );
    let lobes = &first.as_ref().expect("a first pass").1;
    assert!(count > 100_000, "{count} water pixels");
    assert!(
        lobes.filled() > 100_000,
        "{} pixels hold a lobe",
        lobes.filled()
    );
    assert!(relative > 0.0 && relative < 5e-3, "relative L1 {relative}");
    assert!(worst < 0.15, "worst {worst}");
}

#[test]
fn the_sky_through_the_lobe_darkens_the_far_water_and_keeps_the_near() {
    // The lake's breeze with the sky mirrored about each sample's normal and through the
    // lobe of its unresolved slopes. Far off, the mirror sees the bright horizon with
    // Fresnel's grazing reflectance; the lobe's visible facets are tilted toward the camera
    // (lower Fresnel) and reflect higher, darker sky, and what the others reflect is masked
    // (sky::rough_reflection: 1.9–3.1 × less at 1.5–4° elevation for σ² = 0.0286). Near the
    // camera, where the reflectance is small anyway, the two agree more closely.
    let (scene, mut settings) = lake_wind_at_960x540(1, 0.0);
    (settings.width, settings.height) = (320, 180);
    let mut prepared = prepare(&scene, &settings).unwrap();
    assert!(prepared.sky_through_lobe, "the lobe is the default");
    let lobe = render(&prepared, &settings, &|| {});
    prepared.sky_through_lobe = false;
    let mirror = render(&prepared, &settings, &|| {});
    let mean = |image: &HdrImage, rows: std::ops::Range<u32>, columns: std::ops::Range<u32>| {
        let mut sum = 0.0;
        for y in rows.clone() {
            for x in columns.clone() {
                let pixel = image.pixels[(y * image.width + x) as usize];
                sum += pixel.iter().map(|&c| c as f64).sum::<f64>();
            }
        }
        sum / (rows.len() * columns.len()) as f64
    };
    // Water below the far shore's reflection, and water near the camera left of the beach.
    let (far, near) = ((100..110, 0..100), (160..175, 0..50));
    let far_ratio = mean(&lobe, far.0.clone(), far.1.clone()) / mean(&mirror, far.0, far.1);
    let near_ratio = mean(&lobe, near.0.clone(), near.1.clone()) / mean(&mirror, near.0, near.1);
    eprintln!("lobe / mirror: far water {far_ratio:.3}, near water {near_ratio:.3}");
    assert!(far_ratio < 0.9, "far water {far_ratio}");
    assert!(far_ratio < near_ratio, "far {far_ratio}, near {near_ratio}");
}
