//! Issue #15's reproducers for images: a few hundred bytes that claim gigabytes of pixels.
//! Each runs the real command with its address space capped (`ulimit -v`), so an input that
//! made the process allocate what its header claims would abort instead of passing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The address-space cap of the commands, KiB: 1 GiB, well under the 2 GiB.
const CAP_KIB: u64 = 1 << 20;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("hostile-images")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `aquatint ARGS` under `ulimit -v CAP_KIB`.
fn capped(args: &[&str]) -> Output {
    let mut script = format!("ulimit -v {CAP_KIB}; exec \"$0\"");
    for i in 1..=args.len() {
        script += &format!(" \"${i}\"");
    }
    Command::new("bash")
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_aquatint"))
        .args(args)
        .output()
        .unwrap()
}

fn text(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout)
}

/// A small real JPEG whose SOF0 header is patched to claim `width × height`.
fn jpeg_claiming(width: u16, height: u16) -> Vec<u8> {
    let img = image::RgbImage::from_pixel(8, 8, image::Rgb([90, 100, 110]));
    let mut bytes = Vec::new();
    image::DynamicImage::ImageRgb8(img)
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Jpeg,
        )
        .unwrap();
    let sof = bytes.windows(2).position(|w| w == [0xFF, 0xC0]).unwrap();
    bytes[sof + 5..sof + 7].copy_from_slice(&height.to_be_bytes());
    bytes[sof + 7..sof + 9].copy_from_slice(&width.to_be_bytes());
    bytes
}

fn solid_png(path: &Path, width: u32, height: u32, value: u8) {
    image::RgbImage::from_pixel(width, height, image::Rgb([value, value / 2, 30]))
        .save(path)
        .unwrap();
}

/// Reproducer 3: an EXR whose display window is 16384² around a 2 × 1 data window was
/// sized by the display window (9.4 GB).
#[test]
fn an_exr_is_compared_over_its_data_window() {
    use exr::prelude::*;
    let dir = scratch("exr-window");
    let path = dir.join("window.exr");
    let layer = Layer::new(
        (2, 1),
        LayerAttributes::default(),
        Encoding::UNCOMPRESSED,
        SpecificChannels::rgb(|p: Vec2<usize>| (0.1f32 * p.x() as f32, 0.5f32, 0.25f32)),
    );
    let mut img = Image::from_layer(layer);
    img.attributes.display_window = IntegerBounds::new((0, 0), (16384, 16384));
    img.write().to_file(&path).unwrap();
    assert!(std::fs::metadata(&path).unwrap().len() < 1000);
    let p = path.to_str().unwrap();
    let out = capped(&["diff", p, p, "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["rmse"], 0.0);
}

/// Reproducer 4: a JPEG header claiming 16384 × 16384 as a montage's `[photo]` was decoded
/// (5.6 GB) before the renderer refused its size; now it is refused from its header.
#[test]
fn a_photo_claiming_16384_squared_is_refused_from_its_header() {
    let dir = scratch("huge-photo");
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/kodim16");
    let scene_text = std::fs::read_to_string(scenes.join("montage.toml"))
        .unwrap()
        .replace("path = \"photo.png\"", "path = \"huge.jpg\"");
    let scene_text = scene_text.replace(
        "file = \"camera.toml\"",
        &format!("file = {:?}", scenes.join("camera.toml")),
    );
    // Every other file the scene names, from the repository.
    let scene_text = scene_text.replace("\"../../", &format!("\"{}/", env!("CARGO_MANIFEST_DIR")));
    std::fs::write(dir.join("montage.toml"), scene_text).unwrap();
    std::fs::write(dir.join("huge.jpg"), jpeg_claiming(16384, 16384)).unwrap();
    let output = dir.join("montage.png");
    let out = capped(&[
        "render",
        dir.join("montage.toml").to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
    ]);
    let message = text(&out);
    assert_eq!(out.status.code(), Some(1), "{message}");
    assert!(
        message.contains("huge.jpg") && message.contains("16384"),
        "{message}"
    );
    assert!(!output.exists());
}

/// Reproducer 4, calibration: `calibrate --photo` needs the photo's size and EXIF only, so it
/// no longer decodes its pixels (2.3 GB for the same header).
#[test]
fn calibrate_reads_only_the_photos_header() {
    let dir = scratch("huge-calibrate");
    let photo = dir.join("huge.jpg");
    std::fs::write(&photo, jpeg_claiming(16384, 16384)).unwrap();
    let points = dir.join("points.csv");
    // Too few points: the run ends at the points, after reading the photo's header.
    std::fs::write(&points, "name,x,y,z,u,v\na,0,0,0,10,10\n").unwrap();
    let out = capped(&[
        "calibrate",
        "--photo",
        photo.to_str().unwrap(),
        "--points",
        points.to_str().unwrap(),
        "-o",
        dir.join("camera.toml").to_str().unwrap(),
    ]);
    let message = text(&out);
    // A clean error about the points, not an abort (a signal has no exit code).
    assert_eq!(out.status.code(), Some(1), "{message}");
    assert!(message.contains("points.csv"), "{message}");
    assert!(!dir.join("camera.toml").exists());
}

/// Reproducer 5: `diff --metric rmse` computed FLIP (and failed on its limit) and held
/// three copies of each image: 3.4 GB for two 8192² PNGs. Now only the metric asked for is
/// computed, over one f32 copy of each. At 4096² under the 1 GiB cap: the two pictures and
/// the exact metrics' map take about 470 MB; FLIP's planes would add about 1.4 GB.
#[test]
fn diff_computes_only_the_metric_asked_for() {
    let dir = scratch("diff-rmse");
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    solid_png(&a, 4096, 4096, 100);
    solid_png(&b, 4096, 4096, 101);
    let out = capped(&[
        "diff",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--metric",
        "rmse",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(json["rmse"].as_f64().unwrap() > 0.0);
    assert!(json["flip_mean"].is_null(), "{json}");
}

/// Reproducer 5, FLIP beyond its limit: refused from the header, before either image is
/// decoded, with what to do instead; `--metric all` skips it with a note.
#[test]
fn flip_beyond_its_limit_is_refused_before_decoding() {
    let dir = scratch("diff-flip");
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    // 6000 × 6000 is beyond FLIP's 2^34 filter work at 67 ppd (about 28.5 Mpixel).
    solid_png(&a, 6000, 6000, 100);
    solid_png(&b, 6000, 6000, 101);
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let out = capped(&["diff", a, b, "--metric", "flip"]);
    let message = text(&out);
    assert_eq!(out.status.code(), Some(2), "{message}");
    assert!(
        message.contains("FLIP cannot compare 6000 × 6000") && message.contains("--metric rmse"),
        "{message}"
    );
    // At 4000 pixels per degree the limit bites at 800 × 800 already.
    let (c, d) = (dir.join("c.png"), dir.join("d.png"));
    solid_png(&c, 800, 800, 100);
    solid_png(&d, 800, 800, 101);
    let (c, d) = (c.to_str().unwrap(), d.to_str().unwrap());
    let out = capped(&["diff", c, d, "--ppd", "4000"]);
    let message = text(&out);
    assert_eq!(out.status.code(), Some(1), "{message}");
    assert!(message.contains("FLIP is not computed"), "{message}");
    assert!(message.contains("rmse"), "{message}");
}
