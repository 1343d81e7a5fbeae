//! Photo montages end to end, through `aquatint render`: a synthetic photo, water and
//! foreground polygons, a proposed box standing in the water. The invariants: every pixel
//! outside the re-rendered water and the model keeps the photo's exact codes (8 and 16 bit);
//! the foreground restores the photo; the exposure match recovers a known exposure; the EXR
//! channels hold the geometry's closed-form values; sidecar and page name their inputs.

mod common;

use aquatint::composite::mask::polygon_coverage;
use aquatint::products::layers::render_layers;
use aquatint::render::{RenderSettings, prepare};
use aquatint::scene::load_scene;
use common::scratch;
use image::{ImageBuffer, Rgb};
use std::path::{Path, PathBuf};
use std::process::Command;

const W: u32 = 64;
const H: u32 = 48;

/// Water polygon: the lower part of the photo below v = 26 (the horizon is near v = 24 for
/// this camera). Foreground: a small rectangle over the box's foot.
const WATER: &str = "[[0, 26], [64, 26], [64, 48], [0, 48]]";
const FOREGROUND: &str = "[[30, 33], [34, 33], [34, 37], [30, 37]]";

/// A 2 m × 2 m × 4 m box whose base is 1 m under water, 20 m ahead of the camera.
fn write_box(dir: &Path) {
    let (x0, x1, y0, y1, z0, z1) = (-1.0, 1.0, 19.0, 21.0, -1.0, 3.0);
    let mut obj = String::new();
    for (x, y, z) in [
        (x0, y0, z0),
        (x1, y0, z0),
        (x1, y1, z0),
        (x0, y1, z0),
        (x0, y0, z1),
        (x1, y0, z1),
        (x1, y1, z1),
        (x0, y1, z1),
    ] {
        obj.push_str(&format!("v {x} {y} {z}\n"));
    }
    obj.push_str("f 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nf 5 6 7 8\nf 1 4 3 2\n");
    std::fs::write(dir.join("box.obj"), obj).unwrap();
}

/// A deterministic noise photo: every pixel's codes differ from its neighbours', so a
/// single changed code anywhere shows.
fn write_noise_photo(path: &Path, bits: u32) {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    if bits == 16 {
        let img: ImageBuffer<Rgb<u16>, Vec<u16>> =
            ImageBuffer::from_fn(W, H, |_, _| Rgb([0; 3].map(|_: u16| next() as u16)));
        img.save(path).unwrap();
    } else {
        let img: ImageBuffer<Rgb<u8>, Vec<u8>> =
            ImageBuffer::from_fn(W, H, |_, _| Rgb([0; 3].map(|_: u8| next() as u8)));
        img.save(path).unwrap();
    }
}

fn write_scene(dir: &Path, photo: &str, extra: &str) -> PathBuf {
    let text = format!(
        r#"[output]
samples_per_pixel = 4
exposure_ev100 = 14.0
tone_map = "clip"

[camera]
position_m = [0.0, 0.0, 3.0]
look_at_m = [0.0, 40.0, 0.0]
fov_y_deg = 40.0

[bottom]
depth_m = 5.0

[[mesh]]
path = "box.obj"

[photo]
path = "{photo}"
[photo.water]
polygons = [{WATER}]
[photo.foreground]
polygons = [{FOREGROUND}]
{extra}"#
    );
    let path = dir.join("montage.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn aquatint(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_aquatint"))
        .args(args)
        .output()
        .unwrap()
}

fn render(scene: &Path, out: &Path, more: &[&str]) -> String {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "render".as_ref(),
        scene.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--threads".as_ref(),
        "2".as_ref(),
    ];
    args.extend(more.iter().map(|s| std::ffi::OsStr::new(*s)));
    let result = aquatint(&args);
    let stderr = String::from_utf8_lossy(&result.stderr).into_owned();
    assert!(result.status.success(), "{stderr}");
    stderr
}

/// Per pixel: does any render sample see the proposed box? (From the library, at the
/// photo's size: the G-buffer, not the compositor.)
fn model_pixels(scene: &Path) -> Vec<bool> {
    let scene = load_scene(scene).unwrap();
    let settings = RenderSettings {
        width: W,
        height: H,
        ..RenderSettings::from_scene(&scene)
    };
    let prepared = prepare(&scene, &settings).unwrap();
    let layers = render_layers(&prepared, &settings, &|| {});
    layers
        .montage
        .model_cover
        .iter()
        .map(|&c| c > 0.0)
        .collect()
}

fn rings(text: &str) -> Vec<Vec<[f64; 2]>> {
    let ring: Vec<[f64; 2]> = serde_json::from_str(text).unwrap();
    vec![ring]
}

fn codes16(path: &Path) -> Vec<u16> {
    image::open(path).unwrap().to_rgb16().into_raw()
}

/// The calibrated form of the test camera, with barrel distortion.
const DISTORTED_CAMERA: &str = "[camera]
position_m = [0.0, 0.0, 3.0]
yaw_deg = 0.0
pitch_deg = -4.289153328819018
roll_deg = 0.0
focal_px = 65.93945806691094
principal_point_px = [32.0, 24.0]
k1 = -0.1
image_size_px = [64, 48]
";

/// The invariant, for one photo depth and one output depth.
fn untouched_pixels_are_bit_identical(photo_bits: u32, out_bits: Option<&str>) {
    untouched_pixels_are_bit_identical_with(photo_bits, out_bits, None);
}

fn untouched_pixels_are_bit_identical_with(
    photo_bits: u32,
    out_bits: Option<&str>,
    camera: Option<&str>,
) {
    let dir = scratch(
        "montage",
        &format!("identical-{photo_bits}-{out_bits:?}-{}", camera.is_some()),
    );
    write_box(&dir);
    write_noise_photo(&dir.join("photo.png"), photo_bits);
    let scene = write_scene(&dir, "photo.png", "");
    if let Some(camera) = camera {
        let text = std::fs::read_to_string(&scene).unwrap().replace(
            "[camera]\nposition_m = [0.0, 0.0, 3.0]\nlook_at_m = [0.0, 40.0, 0.0]\nfov_y_deg = 40.0\n",
            camera,
        );
        assert!(text.contains("k1"));
        std::fs::write(&scene, text).unwrap();
    }
    let out = dir.join("out.png");
    let more: Vec<&str> = out_bits.map_or(vec![], |b| vec!["--bits", b]);
    render(&scene, &out, &more);

    let written = image::open(&out).unwrap();
    assert_eq!((written.width(), written.height()), (W, H));
    if camera.is_some() {
        // The sidecar reports the photo's camera, lens included, not the undistorted cover.
        let sidecar: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("out.png.json")).unwrap())
                .unwrap();
        assert_eq!(sidecar["camera"]["k1"], -0.1);
        assert_eq!(sidecar["camera"]["width"], W);
        assert_eq!(sidecar["camera"]["principal_point_px"][0], 32.0);
    }
    let expected_bits = out_bits.map_or(photo_bits, |b| b.parse().unwrap());
    let is_16 = matches!(written, image::DynamicImage::ImageRgb16(_));
    assert_eq!(is_16, expected_bits == 16);
    // Both as 16-bit codes: 8-bit codes c read as c·257, exactly.
    let photo = codes16(&dir.join("photo.png"));
    let montage = codes16(&out);

    let water = polygon_coverage(W, H, &rings(WATER));
    let foreground = polygon_coverage(W, H, &rings(FOREGROUND));
    let model = model_pixels(&scene);
    let (mut kept, mut changed_inside) = (0, 0);
    for i in 0..(W * H) as usize {
        let same = montage[3 * i..3 * i + 3] == photo[3 * i..3 * i + 3];
        let rendered_here = water.values[i] > 0.0 || model[i];
        if !rendered_here || foreground.values[i] >= 1.0 {
            assert!(same, "pixel {} {}: changed", i as u32 % W, i as u32 / W);
            kept += 1;
        } else if !same {
            changed_inside += 1;
        }
    }
    // Not vacuous: the sky half is kept, most of the water and the box are re-rendered.
    assert!(kept > (W * H / 2) as usize, "kept {kept}");
    assert!(
        changed_inside > (W * 18) as usize,
        "changed {changed_inside}"
    );
    assert!(
        model.iter().filter(|&&m| m).count() > 20,
        "the box is in view"
    );
}

#[test]
fn an_8_bit_photo_stays_bit_identical_outside_water_and_model() {
    untouched_pixels_are_bit_identical(8, None);
}

#[test]
fn a_16_bit_photo_stays_bit_identical_outside_water_and_model() {
    untouched_pixels_are_bit_identical(16, None);
}

#[test]
fn an_8_bit_photo_montaged_to_16_bits_keeps_its_codes_times_257() {
    untouched_pixels_are_bit_identical(8, Some("16"));
}

/// With k1 ≠ 0 the passes draw the undistorted cover and the layers are resampled to the
/// photo's pixels: the photo still keeps its codes outside water and model.
#[test]
fn a_photo_under_a_distorted_camera_stays_bit_identical_outside_water_and_model() {
    untouched_pixels_are_bit_identical_with(8, None, Some(DISTORTED_CAMERA));
}

#[test]
fn the_exposure_match_recovers_the_photos_exposure() {
    let dir = scratch("montage", "exposure");
    write_box(&dir);
    // The "photo": this very scene rendered without a photo at EV 12 as a 16-bit PNG.
    let plain = std::fs::read_to_string(write_scene(&dir, "unused.png", "")).unwrap();
    let plain = plain[..plain.find("[photo]").unwrap()]
        .replace("exposure_ev100 = 14.0", "exposure_ev100 = 12.0");
    let plain_scene = dir.join("plain.toml");
    std::fs::write(&plain_scene, format!("{plain}\n")).unwrap();
    let photo = dir.join("photo.png");
    render(
        &plain_scene,
        &photo,
        &["--width", "64", "--height", "48", "--bits", "16"],
    );
    let scene = write_scene(
        &dir,
        "photo.png",
        "[photo.exposure_match]\npolygons = [[[0, 30], [64, 30], [64, 48], [0, 48]]]\n",
    );
    let out = dir.join("out.png");
    let stderr = render(&scene, &out, &[]);
    assert!(stderr.contains("exposure matched"), "{stderr}");
    let sidecar: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out.png.json")).unwrap()).unwrap();
    let ev = sidecar["montage"]["exposure_match"]["exposure_ev100"]
        .as_f64()
        .unwrap();
    // 16-bit quantisation of the photo moves the median by far less than 0.001 EV.
    assert!((ev - 12.0).abs() < 1e-3, "fitted EV {ev}");
    // The re-rendered water then matches the photo it replaced, in linear light, to the
    // fitted scale's error (< 0.01 EV, 0.7 %) and the 16-bit steps.
    let linear = |c: u16| aquatint::srgb::decode(f32::from(c) / 65535.0);
    let (a, b) = (codes16(&photo), codes16(&out));
    let row = 40 * W as usize;
    for x in 0..W as usize {
        for c in 0..3 {
            let (p, m) = (linear(a[3 * (row + x) + c]), linear(b[3 * (row + x) + c]));
            assert!(
                (m - p).abs() <= 0.007 * p + 1e-4,
                "x {x}: photo {p}, montage {m}"
            );
        }
    }
}

#[test]
fn the_exr_channels_hold_the_closed_form_depths_and_normals() {
    use exr::prelude::{ReadChannels, ReadLayers, read};
    let dir = scratch("montage", "exr");
    write_box(&dir);
    write_noise_photo(&dir.join("photo.png"), 8);
    let scene = write_scene(&dir, "photo.png", "");
    let out = dir.join("render.exr");
    render(&scene, &out, &["--samples", "1"]);
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(&out)
        .unwrap();
    let get = |name: &str| -> Vec<f32> {
        image
            .layer_data
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .unwrap()
            .sample_data
            .values_as_f32()
            .collect()
    };
    let (z, mask, nz, depth) = (get("Z"), get("water.mask"), get("N.Z"), get("water.depth"));
    // The pinhole camera at height h = 3 m looking at (0, 40, 0): a pixel centre's ray
    // d = forward + (u − cx)/f·right + (v − cy)/f·down meets the plane z = 0 at t = h/(−d_z),
    // and its view depth is t (d·forward = 1 for this unnormalised d).
    let forward = glam::DVec3::new(0.0, 40.0, -3.0).normalize();
    let right = forward.cross(glam::DVec3::Z).normalize();
    let down = forward.cross(right);
    let f = 0.5 * H as f64 / (20f64.to_radians()).tan();
    let (mut water_pixels, mut sky_pixels) = (0, 0);
    let box_pixels = model_pixels(&scene);
    for y in 0..H {
        for x in 0..W {
            let i = (y * W + x) as usize;
            let d = forward
                + (x as f64 + 0.5 - 0.5 * W as f64) / f * right
                + (y as f64 + 0.5 - 0.5 * H as f64) / f * down;
            if box_pixels[i] {
                continue;
            }
            if d.z < 0.0 {
                let t = 3.0 / -d.z;
                assert!(
                    (f64::from(z[i]) - t).abs() < 1e-3 * t,
                    "({x}, {y}): Z {} vs {t}",
                    z[i]
                );
                assert_eq!(mask[i], 1.0);
                assert!((nz[i] - 1.0).abs() < 1e-6);
                assert_eq!(depth[i], 5.0);
                water_pixels += 1;
            } else if d.z > 1e-3 {
                assert_eq!(z[i], f32::INFINITY);
                assert_eq!(mask[i], 0.0);
                sky_pixels += 1;
            }
        }
    }
    assert!(
        water_pixels > 500 && sky_pixels > 500,
        "{water_pixels} {sky_pixels}"
    );
}

#[test]
fn the_sidecar_hashes_the_inputs_and_the_page_shows_both_images() {
    use sha2::Digest;
    let dir = scratch("montage", "sidecar");
    write_box(&dir);
    write_noise_photo(&dir.join("photo.png"), 8);
    let scene = write_scene(&dir, "photo.png", "");
    let out = dir.join("out.png");
    let page = dir.join("compare.html");
    render(&scene, &out, &["--html", page.to_str().unwrap()]);
    let sidecar: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out.png.json")).unwrap()).unwrap();
    let photo_hash = format!(
        "{:x}",
        sha2::Sha256::digest(std::fs::read(dir.join("photo.png")).unwrap())
    );
    let inputs = sidecar["inputs"].as_array().unwrap();
    let photo_entry = inputs.iter().find(|e| e["field"] == "photo.path").unwrap();
    assert_eq!(photo_entry["sha256"], photo_hash.as_str());
    assert!(inputs.iter().any(|e| e["field"] == "mesh[0].path"));
    assert_eq!(sidecar["camera"]["width"], W);
    assert_eq!(sidecar["program"]["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(
        sidecar["scene"]["sha256"],
        format!("{:x}", sha2::Sha256::digest(std::fs::read(&scene).unwrap())).as_str()
    );
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains(r#"src="compare.photo.png""#), "{html}");
    assert!(html.contains(r#"src="out.png""#));
    assert!(html.contains(r#"type="range""#));
    // The page's "before" is the photo, code for code.
    assert_eq!(
        codes16(&dir.join("compare.photo.png")),
        codes16(&dir.join("photo.png"))
    );
}

#[test]
fn a_size_that_conflicts_with_the_photo_is_refused() {
    let dir = scratch("montage", "size");
    write_box(&dir);
    write_noise_photo(&dir.join("photo.png"), 8);
    let scene = write_scene(&dir, "photo.png", "");
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("[output]\n", "[output]\nwidth = 100\n");
    std::fs::write(&scene, text).unwrap();
    let out = dir.join("out.png");
    let result = aquatint(&[
        "render".as_ref(),
        scene.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(!result.status.success());
    assert!(
        stderr.contains("output.width = 100") && stderr.contains("64 × 48"),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn an_existing_mesh_hides_water_but_never_paints_over_the_photo() {
    let dir = scratch("montage", "existing");
    write_box(&dir);
    write_noise_photo(&dir.join("photo.png"), 8);
    let scene = write_scene(&dir, "photo.png", "");
    let box_pixels = model_pixels(&scene);
    let text = std::fs::read_to_string(&scene).unwrap().replace(
        "path = \"box.obj\"\n",
        "path = \"box.obj\"\nrole = \"existing\"\n",
    );
    std::fs::write(&scene, text).unwrap();
    let out = dir.join("out.png");
    render(&scene, &out, &[]);
    let (photo, montage) = (codes16(&dir.join("photo.png")), codes16(&out));
    // Where every sample saw the box, no sample saw water: the photo's codes stay.
    let full = polygon_coverage(W, H, &rings(WATER));
    let layers = {
        let scene = load_scene(&scene).unwrap();
        let settings = RenderSettings {
            width: W,
            height: H,
            ..RenderSettings::from_scene(&scene)
        };
        render_layers(&prepare(&scene, &settings).unwrap(), &settings, &|| {})
    };
    let mut hidden = 0;
    for i in 0..(W * H) as usize {
        if box_pixels[i] && layers.montage.water_cover[i] == 0.0 {
            assert_eq!(
                montage[3 * i..3 * i + 3],
                photo[3 * i..3 * i + 3],
                "pixel {i}"
            );
            hidden += 1;
        }
        assert_eq!(
            layers.montage.model_cover[i], 0.0,
            "an existing mesh is no model"
        );
    }
    assert!(hidden > 20, "{hidden}");
    assert!(full.values.iter().any(|&c| c > 0.0));
}

#[test]
fn the_montage_does_not_depend_on_the_thread_count() {
    let dir = scratch("montage", "threads");
    write_box(&dir);
    write_noise_photo(&dir.join("photo.png"), 16);
    let scene = write_scene(&dir, "photo.png", "");
    let (one, eight) = (dir.join("one.png"), dir.join("eight.png"));
    for (out, threads) in [(&one, "1"), (&eight, "8")] {
        let result = aquatint(&[
            "render".as_ref(),
            scene.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
            "--threads".as_ref(),
            threads.as_ref(),
        ]);
        assert!(result.status.success());
    }
    assert_eq!(std::fs::read(&one).unwrap(), std::fs::read(&eight).unwrap());
}

/// `render_layers`' colour is `render`'s, bit for bit, with and without lens distortion.
#[test]
fn the_layered_render_is_the_plain_render() {
    for camera in [None, Some(DISTORTED_CAMERA)] {
        let dir = scratch("montage", &format!("layered-{}", camera.is_some()));
        write_box(&dir);
        let scene = write_scene(&dir, "unused.png", "");
        let mut text = std::fs::read_to_string(&scene).unwrap();
        text.truncate(text.find("[photo]").unwrap());
        if let Some(camera) = camera {
            text = text.replace(
                "[camera]\nposition_m = [0.0, 0.0, 3.0]\nlook_at_m = [0.0, 40.0, 0.0]\nfov_y_deg = 40.0\n",
                camera,
            );
        }
        std::fs::write(&scene, text).unwrap();
        let scene = load_scene(&scene).unwrap();
        let settings = RenderSettings {
            width: W,
            height: H,
            ..RenderSettings::from_scene(&scene)
        };
        let prepared = prepare(&scene, &settings).unwrap();
        let plain = aquatint::render::render(&prepared, &settings, &|| {});
        let layered = render_layers(&prepared, &settings, &|| {});
        assert_eq!(layered.beauty, plain);
        assert_eq!((layered.montage.width, layered.montage.height), (W, H));
    }
}

/// Differential water (`water_mode = "differential"`). Over a photo that *is* the render
/// of the site without the box, it must give what the plain replacement gives: the photo's
/// light times (with box)/(without box) is the render with the box, up to the photo's 8-bit
/// quantisation. Over a photo of the site one stop darker than the render, it must keep the
/// photo's own water wherever the box changes nothing (the replacement would brighten it),
/// and still change the photo where the box reflects and hides the water.
#[test]
fn differential_water_keeps_the_photo_and_adds_what_the_box_changes() {
    let dir = scratch("montage", "differential");
    write_box(&dir);
    let site = |ev: f64| {
        format!(
            r#"[output]
samples_per_pixel = 4
exposure_ev100 = {ev}
tone_map = "clip"

[camera]
position_m = [0.0, 0.0, 3.0]
look_at_m = [0.0, 40.0, 0.0]
fov_y_deg = 40.0

[sun]
zenith_deg = 50.0

[bottom]
depth_m = 5.0

[wind]
speed_m_s = 3.0
direction_deg = 200.0
seed = 3
"#
        )
    };
    let read = |p: &Path| image::open(p).unwrap().to_rgb8().into_raw();
    let montage = |photo_ev: f64, mode: &str| {
        let name = format!("{mode}-{photo_ev}");
        let baseline_scene = dir.join(format!("site-{name}.toml"));
        let sized = site(photo_ev).replace(
            "[output]\n",
            &format!("[output]\nwidth = {W}\nheight = {H}\n"),
        );
        std::fs::write(&baseline_scene, sized).unwrap();
        let photo = dir.join(format!("photo-{name}.png"));
        render(&baseline_scene, &photo, &["--quiet"]);
        let scene = dir.join(format!("{name}.toml"));
        std::fs::write(
            &scene,
            format!(
                "{}\n[[mesh]]\npath = \"box.obj\"\n\n[photo]\npath = \"photo-{name}.png\"\n\
                 water_mode = \"{mode}\"\n[photo.water]\npolygons = [{WATER}]\n",
                site(14.0)
            ),
        )
        .unwrap();
        let out = dir.join(format!("{name}.png"));
        render(&scene, &out, &["--quiet"]);
        (read(&photo), read(&out))
    };
    let codes_apart = |a: &[u8], b: &[u8], by: u8| {
        a.iter()
            .zip(b)
            .filter(|(x, y)| x.abs_diff(**y) > by)
            .count()
    };

    let (_, replaced) = montage(14.0, "replace");
    let (photo, differential) = montage(14.0, "differential");
    let worst = replaced
        .iter()
        .zip(&differential)
        .map(|(a, b)| a.abs_diff(*b))
        .max()
        .unwrap();
    assert!(
        worst <= 2,
        "differential differs from replacement by {worst} codes"
    );
    let changed = codes_apart(&photo, &differential, 3);
    assert!(
        changed > 20,
        "the box changed only {changed} samples of the photo"
    );

    let (dark, replaced) = montage(15.0, "replace");
    let (_, differential) = montage(15.0, "differential");
    let water_rows = 3 * (W as usize) * 26..;
    let kept = codes_apart(
        &dark[water_rows.clone()],
        &differential[water_rows.clone()],
        1,
    );
    let brightened = codes_apart(&dark[water_rows.clone()], &replaced[water_rows.clone()], 1);
    let water_samples = dark[water_rows].len();
    eprintln!(
        "differential {worst} codes from replacement; of {water_samples} water samples of the \
         darker photo, differential moved {kept} and replacement {brightened}"
    );
    assert!(
        kept * 5 < water_samples && brightened * 2 > water_samples,
        "of {water_samples} water samples, differential moved {kept} and replacement {brightened}"
    );
    assert!(codes_apart(&dark, &differential, 3) > 20);
}
