//! The `aquatint` command as a user runs it.

use std::path::{Path, PathBuf};
use std::process::Command;

fn aquatint() -> Command {
    Command::new(env!("CARGO_BIN_EXE_aquatint"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn render_writes_a_png_of_the_requested_size_and_a_summary() {
    let dir = scratch("render");
    let out = dir.join("lake.png");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lake.toml");
    let result = aquatint()
        .args(["render"])
        .arg(&scene)
        .arg("-o")
        .arg(&out)
        .args([
            "--width",
            "96",
            "--height",
            "54",
            "--samples",
            "1",
            "--threads",
            "2",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stderr}");
    assert!(
        stderr.contains("96×54") && stderr.contains("1 sample/pixel"),
        "{stderr}"
    );
    let image = image::open(&out).unwrap();
    assert_eq!((image.width(), image.height()), (96, 54));
    // Nothing but the PNG and its JSON sidecar: the temporary files were renamed, not left
    // behind.
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["lake.png", "lake.png.json"]);
}

#[test]
fn a_bad_scene_fails_with_the_file_and_line_and_writes_nothing() {
    let dir = scratch("bad");
    let scene = dir.join("bad.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition_m = [0.0, 0.0, 2.0]\nlook_at_m = [0.0, 9.0, 0.0]\nfov_y_deg = 500.0\n",
    )
    .unwrap();
    let out = dir.join("never.png");
    let result = aquatint()
        .arg("render")
        .arg(&scene)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(result.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(stderr.contains("bad.toml:4:"), "{stderr}");
    assert!(stderr.contains("camera.fov_y_deg"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn quiet_prints_nothing_on_success() {
    let dir = scratch("quiet");
    let scene = dir.join("water.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition_m = [0.0, 0.0, 2.0]\nlook_at_m = [0.0, 50.0, 0.0]\n",
    )
    .unwrap();
    let result = aquatint()
        .arg("render")
        .arg(&scene)
        .arg("-o")
        .arg(dir.join("w.png"))
        .args(["--width", "32", "--height", "18", "--quiet"])
        .output()
        .unwrap();
    assert!(result.status.success());
    assert!(result.stderr.is_empty() && result.stdout.is_empty());
}

#[test]
fn the_output_format_follows_the_file_name() {
    let dir = scratch("formats");
    let scene = dir.join("water.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition_m = [0.0, 0.0, 2.0]\nlook_at_m = [0.0, 50.0, 0.0]\n",
    )
    .unwrap();
    let render = |out: &Path, extra: &[&str]| {
        aquatint()
            .arg("render")
            .arg(&scene)
            .arg("-o")
            .arg(out)
            .args(["--width", "24", "--height", "12", "--quiet"])
            .args(extra)
            .output()
            .unwrap()
    };
    // EXR: linear light, beyond what an 8-bit display value could hold.
    let exr = dir.join("w.exr");
    assert!(render(&exr, &[]).status.success());
    let linear = aquatint::load::picture::read_picture(&exr).unwrap();
    assert_eq!(
        linear.encoding,
        aquatint::load::picture::Encoding::LinearLight
    );
    assert!(
        linear.rgb.iter().flatten().any(|&v| v > 1.0),
        "cd m⁻² values"
    );
    // 16-bit PNG.
    let png16 = dir.join("w16.png");
    assert!(render(&png16, &["--bits", "16"]).status.success());
    assert_eq!(
        aquatint::load::picture::read_picture(&png16)
            .unwrap()
            .bits_per_channel,
        16
    );
    // Refused before any work, with nothing written.
    for (out, extra) in [
        (dir.join("w.tif"), vec![]),
        (dir.join("x.exr"), vec!["--bits", "16"]),
    ] {
        let result = render(&out, &extra);
        assert_eq!(result.status.code(), Some(1));
        assert!(!out.exists());
    }
}

/// Issue #15, reproducer 11: a photo whose shape does not fit the calibrated camera was
/// blamed on `[camera]`; the message names the photo and its size.
#[test]
fn a_photo_of_the_wrong_shape_is_named_with_its_size() {
    let dir = scratch("photo-shape");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(
        root.join("scenes/survey/camera.toml"),
        dir.join("camera.toml"),
    )
    .unwrap();
    image::RgbImage::new(64, 64)
        .save(dir.join("square.png"))
        .unwrap();
    std::fs::write(
        dir.join("scene.toml"),
        "[camera]\nfile = \"camera.toml\"\n\n[photo]\npath = \"square.png\"\n\n[photo.water]\npolygons = [[[0, 40], [64, 40], [64, 64], [0, 64]]]\n",
    )
    .unwrap();
    let out = dir.join("never.png");
    let result = aquatint()
        .arg("render")
        .arg(dir.join("scene.toml"))
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("square.png: the photo is 64 × 64 pixels") && stderr.contains("1280 × 720"),
        "{stderr}"
    );
    assert!(!out.exists());
}
