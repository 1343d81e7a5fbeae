//! Measured depth through the renderer: the TIN's water faces carry the depth to every
//! sample, the refracted rays find the real bottom, the colour follows the depth, and
//! `depthmap` makes the plan-view map and the GeoTIFF.

use aquatint::raster::RasterTarget;
use aquatint::raster::gbuffer::SurfaceKind;
use aquatint::raster::sample_offsets;
use aquatint::render::{RenderSettings, gbuffer_pass, prepare, render};
use aquatint::scene::{load_scene, parse_scene};
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

fn scratch(name: &str) -> PathBuf {
    common::scratch("bathymetry-render", name)
}

fn bay() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bay.toml")
}

const SMALL: RenderSettings = RenderSettings {
    width: 240,
    height: 135,
    samples_per_pixel: 1,
    time_s: 0.0,
};

/// A bottom sloping down to the east, depth = SLOPE·x for x ≥ 0 (soundings on a grid), and
/// a camera over it looking east and north-east.
const SLOPE: f64 = 0.05;

fn slope_scene(dir: &Path, bottom_path: &str) -> aquatint::scene::Scene {
    let mut xyz = String::from("x y depth\n");
    for i in 0..=60 {
        for j in -30..=30 {
            let (x, y) = (i as f64 * 10.0, j as f64 * 10.0);
            xyz.push_str(&format!("{x} {y} {}\n", SLOPE * x));
        }
    }
    std::fs::write(dir.join("slope.xyz"), xyz).unwrap();
    let text = format!(
        "[output]\nwidth = 240\nheight = 135\n\
         [camera]\nposition_m = [-20.0, -40.0, 12.0]\nlook_at_m = [200.0, 60.0, 0.0]\n\
         [bathymetry]\nsoundings = \"slope.xyz\"\nbottom_path = \"{bottom_path}\"\n"
    );
    let path = dir.join("slope.toml");
    std::fs::write(&path, &text).unwrap();
    parse_scene(&text, &path).unwrap()
}

#[test]
fn the_exact_bottom_depth_is_where_the_refracted_ray_meets_a_known_slope() {
    let dir = scratch("slope");
    let exact = prepare(&slope_scene(&dir, "exact"), &SMALL).unwrap();
    let flat = prepare(&slope_scene(&dir, "flat"), &SMALL).unwrap();
    let offset = sample_offsets(1)[0];
    let mut with_exact = RasterTarget::new(SMALL.width, SMALL.height);
    let mut with_flat = RasterTarget::new(SMALL.width, SMALL.height);
    gbuffer_pass(&exact, &SMALL, offset, &mut with_exact, &|| {});
    gbuffer_pass(&flat, &SMALL, offset, &mut with_flat, &|| {});
    let camera = exact.camera.position_site();
    let n = 1.333;
    let (mut checked, mut worst_flat_error) = (0, 0.0f64);
    for (e, f) in with_exact
        .gbuffer
        .samples
        .iter()
        .zip(&with_flat.gbuffer.samples)
    {
        if e.kind != SurfaceKind::Water {
            continue;
        }
        let p = camera + e.position.as_dvec3();
        // The interpolated depth under P is exact for a plane.
        let z_p = SLOPE * p.x;
        assert!(
            (f.water_depth_m as f64 - z_p).abs() < 1e-3 * (1.0 + z_p),
            "{f:?}"
        );
        if z_p < 0.5 {
            continue;
        }
        // Snell: the refracted direction d; Q = P + r d on depth = SLOPE·x, depth = r μ:
        // r μ = SLOPE (x_P + r d_x) → r = SLOPE x_P / (μ − SLOPE d_x), z_Q = r μ.
        let view = e.position.as_dvec3().normalize();
        let d = aquatint::optics::fresnel::refract(view, glam::DVec3::Z, n).unwrap();
        let mu = -d.z;
        let r = SLOPE * p.x / (mu - SLOPE * d.x);
        let z_q = r * mu;
        let q = p + d * r;
        let outside = |margin: f64| q.x > 600.0 + margin || q.y.abs() > 300.0 + margin;
        if outside(1.0) {
            // The ray leaves the surveyed bottom first; the sample keeps the depth under P.
            assert_eq!(e.water_depth_m, f.water_depth_m);
            continue;
        }
        if outside(-1.0) {
            continue;
        }
        assert!(
            (e.water_depth_m as f64 / z_q - 1.0).abs() < 2e-4,
            "exact depth {} vs analytic {z_q} at {p}",
            e.water_depth_m
        );
        worst_flat_error = worst_flat_error.max((z_p / z_q - 1.0).abs());
        checked += 1;
    }
    assert!(checked > 5000, "{checked} water samples checked");
    // Looking down-slope, the bottom falls away under the ray: the flat approximation's
    // path is too short by the factor (μ − s d_x)/μ, which grows toward the horizon.
    assert!(worst_flat_error > 0.05, "{worst_flat_error}");
}

#[test]
fn across_the_bay_the_colour_follows_the_depth() {
    // Within one image row the views meet the water at about the same angle, so the
    // reflected sky is about the same; what changes is the depth. The pale sand shows
    // through shallow water and red is absorbed first: the red share of the water's colour
    // must fall with depth along the rows. This holds where light from below is a large part
    // of what the camera sees, the lower third of the image (views within about 60° of the
    // nadir here). Toward the horizon the Fresnel reflection takes over, and there the
    // sky's own variation across the row (the sun is behind the viewer's left) moves the
    // red share by more than the depth does (measured: 0.265 shallow against 0.270 deep on
    // row 65 of 135).
    let scene = load_scene(&bay()).unwrap();
    let prepared = prepare(&scene, &SMALL).unwrap();
    let image = render(&prepared, &SMALL, &|| {});
    let mut target = RasterTarget::new(SMALL.width, SMALL.height);
    gbuffer_pass(&prepared, &SMALL, sample_offsets(1)[0], &mut target, &|| {});
    let (mut rows_tested, mut rows_agreeing) = (0, 0);
    for y in (2 * SMALL.height / 3)..SMALL.height {
        let mut row: Vec<(f64, f64)> = (0..SMALL.width)
            .filter_map(|x| {
                let g = target.gbuffer.at(x, y);
                (g.kind == SurfaceKind::Water).then(|| {
                    let [r, gr, b] = image.at(x, y).map(f64::from);
                    (g.water_depth_m as f64, r / (r + gr + b))
                })
            })
            .collect();
        if row.len() < 40 {
            continue;
        }
        row.sort_by(|a, b| a.0.total_cmp(&b.0));
        let third = row.len() / 3;
        let shallow = &row[..third];
        let deep = &row[row.len() - third..];
        if deep[0].0 - shallow[third - 1].0 < 2.0 {
            continue;
        }
        let mean = |s: &[(f64, f64)]| s.iter().map(|v| v.1).sum::<f64>() / s.len() as f64;
        rows_tested += 1;
        if mean(shallow) > mean(deep) {
            rows_agreeing += 1;
        }
    }
    assert!(rows_tested >= 30, "{rows_tested} rows with a depth spread");
    assert_eq!(
        rows_agreeing, rows_tested,
        "rows where shallow water is redder"
    );
}

#[test]
fn the_bay_renders_the_same_on_one_two_and_eight_threads() {
    let scene = load_scene(&bay()).unwrap();
    let settings = RenderSettings {
        samples_per_pixel: 2,
        ..SMALL
    };
    let prepared = prepare(&scene, &settings).unwrap();
    let with_threads = |n: usize| common::render_on_threads(&prepared, &settings, n);
    let one = with_threads(1);
    assert_eq!(one, with_threads(2));
    assert_eq!(one, with_threads(8));
}

fn aquatint() -> Command {
    Command::new(env!("CARGO_BIN_EXE_aquatint"))
}

#[test]
fn depthmap_writes_the_map_and_a_georeferenced_depth_grid() {
    let dir = scratch("depthmap");
    let (map, raw) = (dir.join("bay-map.png"), dir.join("bay-depth.tif"));
    let result = aquatint()
        .arg("depthmap")
        .arg(bay())
        .arg("-o")
        .arg(&map)
        .args(["--resolution-m", "4", "--raw"])
        .arg(&raw)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stderr}");
    assert!(stderr.contains("36256 read"), "{stderr}");
    let picture = aquatint::load::picture::read_picture(&map).unwrap();
    assert!(
        picture.width > 340 && picture.height > 210,
        "{}×{}",
        picture.width,
        picture.height
    );
    // The grid reads back with its georeferencing: every cell centre on the 4 m lattice,
    // the depth ≥ 0 in water and NaN on land, and the world file's numbers agree.
    let grid =
        aquatint::load::load_geotiff_grid(&raw, &aquatint::budget::MemoryBudget::for_machine())
            .unwrap();
    let finite: Vec<f64> = grid
        .values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    assert!(finite.len() > grid.width * grid.height / 3, "water cells");
    assert!(finite.iter().all(|&d| (0.0..16.0).contains(&d)));
    assert!(grid.values.iter().any(|v| v.is_nan()), "land is NaN");
    assert_eq!(grid.step, glam::DVec2::new(4.0, -4.0));
    let tfw = std::fs::read_to_string(dir.join("bay-depth.tfw")).unwrap();
    let numbers: Vec<f64> = tfw.lines().map(|l| l.trim().parse().unwrap()).collect();
    assert_eq!(numbers[0], 4.0);
    assert_eq!(numbers[3], -4.0);
    let centre = grid.cell_centre(0, 0);
    assert!((numbers[4] - centre.x).abs() < 1e-6 && (numbers[5] - centre.y).abs() < 1e-6);
    // The deepest cell is in the basin, not on the shelf: deeper than 12 m.
    assert!(finite.iter().fold(0.0f64, |m, &d| m.max(d)) > 12.0);
}

#[test]
fn depthmap_refuses_a_scene_without_bathymetry_and_writes_nothing() {
    let dir = scratch("no-bathymetry");
    let map = dir.join("map.png");
    let lake = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lake.toml");
    let result = aquatint()
        .arg("depthmap")
        .arg(&lake)
        .arg("-o")
        .arg(&map)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(!result.status.success());
    assert!(
        stderr.contains("lake.toml") && stderr.contains("[bathymetry]"),
        "{stderr}"
    );
    assert!(!map.exists());
}

#[test]
fn a_bad_sounding_names_its_file_and_line_and_no_image_is_written() {
    let dir = scratch("bad-sounding");
    std::fs::write(dir.join("s.xyz"), "0 0 1\n10 0 2\n0 10 abc\n10 10 3\n").unwrap();
    std::fs::write(
        dir.join("scene.toml"),
        "[camera]\nposition_m = [0.0, -20.0, 5.0]\nlook_at_m = [5.0, 5.0, 0.0]\n\
         [bathymetry]\nsoundings = \"s.xyz\"\n",
    )
    .unwrap();
    for command in ["render", "depthmap"] {
        let out = dir.join(format!("{command}.png"));
        let result = aquatint()
            .arg(command)
            .arg(dir.join("scene.toml"))
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert!(!result.status.success(), "{command}");
        assert!(
            stderr.contains("s.xyz") && stderr.contains("line 3"),
            "{command}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!out.exists());
    }
}

#[test]
fn collinear_soundings_are_an_error_not_a_panic() {
    let dir = scratch("collinear");
    std::fs::write(dir.join("s.xyz"), "0 0 1\n10 0 2\n20 0 3\n30 0 4\n").unwrap();
    std::fs::write(
        dir.join("scene.toml"),
        "[camera]\nposition_m = [0.0, -20.0, 5.0]\nlook_at_m = [5.0, 5.0, 0.0]\n\
         [bathymetry]\nsoundings = \"s.xyz\"\n",
    )
    .unwrap();
    let result = aquatint()
        .arg("render")
        .arg(dir.join("scene.toml"))
        .arg("-o")
        .arg(dir.join("out.png"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(!result.status.success());
    assert!(
        stderr.contains("s.xyz") && stderr.contains("collinear"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// A shallow flat bottom with an albedo map: pale sand west of x = 0, dark mud east of it.
fn albedo_map_scene(
    dir: &Path,
    with_map: bool,
    world: &str,
) -> Result<aquatint::scene::Scene, String> {
    let image = image::RgbImage::from_fn(400, 400, |x, _| {
        if x < 200 {
            image::Rgb([230, 215, 180])
        } else {
            image::Rgb([40, 35, 30])
        }
    });
    image.save(dir.join("bottom.png")).unwrap();
    std::fs::write(dir.join("bottom.pgw"), world).unwrap();
    let map = if with_map {
        "albedo_map = \"bottom.png\"\n"
    } else {
        ""
    };
    let text = format!(
        "[output]\nwidth = 160\nheight = 90\nsamples_per_pixel = 1\n\
         [camera]\nposition_m = [0.0, -30.0, 6.0]\nlook_at_m = [0.0, 30.0, 0.0]\n\
         [sun]\nzenith_deg = 30.0\nazimuth_deg = 180.0\n\
         [bottom]\ndepth_m = 1.5\nalbedo = [0.2, 0.2, 0.2]\n{map}"
    );
    let path = dir.join("scene.toml");
    std::fs::write(&path, &text).unwrap();
    load_scene(&path).map_err(|e| e.to_string())
}

const NORTH_UP_WORLD: &str = "1.0\n0.0\n0.0\n-1.0\n-199.5\n199.5\n";

/// Mean of the left and right fifths of the water rows: (west, east) luminance-ish sums.
fn west_east(scene: &aquatint::scene::Scene) -> (f64, f64) {
    let settings = RenderSettings::from_scene(scene);
    let prepared = prepare(scene, &settings).unwrap();
    let image = render(&prepared, &settings, &|| {});
    let (mut west, mut east) = (0.0, 0.0);
    for y in 60..90 {
        for x in 0..32 {
            west += image.at(x, y).iter().map(|&v| v as f64).sum::<f64>();
            east += image.at(159 - x, y).iter().map(|&v| v as f64).sum::<f64>();
        }
    }
    (west, east)
}

#[test]
fn a_georeferenced_albedo_map_colours_the_bottom_where_the_view_reaches_it() {
    let dir = scratch("albedo-map");
    // Without the map the view is symmetric about x = 0 (sun due south): west = east.
    let (west, east) = west_east(&albedo_map_scene(&dir, false, NORTH_UP_WORLD).unwrap());
    assert!((west / east - 1.0).abs() < 0.01, "{west} {east}");
    // With it, the pale west is brighter and the dark east darker than the grey bottom.
    let (map_west, map_east) = west_east(&albedo_map_scene(&dir, true, NORTH_UP_WORLD).unwrap());
    assert!(map_west > 1.3 * map_east, "{map_west} {map_east}");
    assert!(map_west > west && map_east < east);
}

#[test]
fn an_albedo_map_without_a_usable_world_file_is_refused() {
    let dir = scratch("albedo-map-bad");
    let rotated = "1.0\n0.5\n0.0\n-1.0\n-199.5\n199.5\n";
    let scene = albedo_map_scene(&dir, true, rotated).unwrap();
    let settings = RenderSettings::from_scene(&scene);
    let error = prepare(&scene, &settings).err().unwrap().to_string();
    assert!(
        error.contains("bottom.pgw") && error.contains("line 2"),
        "{error}"
    );
    std::fs::remove_file(dir.join("bottom.pgw")).unwrap();
    let scene = load_scene(&dir.join("scene.toml")).unwrap();
    let error = prepare(&scene, &settings).err().unwrap().to_string();
    assert!(
        error.contains("bottom.png") && error.contains("world file"),
        "{error}"
    );
}
