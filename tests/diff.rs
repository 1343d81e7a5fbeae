//! `aquatint diff` as a user runs it: exit codes, JSON, heat maps, errors; and our FLIP
//! against NVIDIA's implementation on a documented pair.

use image::{ImageBuffer, Rgb};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn aquatint() -> Command {
    Command::new(env!("CARGO_BIN_EXE_aquatint"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("diff-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/flip-pair")
        .join(name)
}

/// A 40 × 30 8-bit gradient, the same every time.
fn gradient() -> ImageBuffer<Rgb<u8>, Vec<u8>> {
    ImageBuffer::from_fn(40, 30, |x, y| Rgb([(6 * x) as u8, (8 * y) as u8, 128]))
}

fn diff(args: &[&str], a: &Path, b: &Path) -> Output {
    aquatint()
        .arg("diff")
        .arg(a)
        .arg(b)
        .args(args)
        .output()
        .unwrap()
}

fn json(output: &Output) -> Value {
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}): {}{}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        )
    })
}

#[test]
fn identical_images_pass_with_exit_code_0() {
    let dir = scratch("identical");
    let a = dir.join("a.png");
    gradient().save(&a).unwrap();
    let out = diff(&["--json"], &a, &a);
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(v["pass"], true);
    assert_eq!(v["rmse"], 0.0);
    assert_eq!(v["psnr_db"], Value::Null, "infinite PSNR is null");
    assert_eq!(v["flip_mean"], 0.0);
    assert_eq!(v["de2000_max"], 0.0);
}

#[test]
fn one_changed_pixel_is_found_at_its_location_and_fails() {
    let dir = scratch("one-pixel");
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    gradient().save(&a).unwrap();
    let mut changed = gradient();
    changed.put_pixel(23, 17, Rgb([0, 255, 0]));
    changed.save(&b).unwrap();
    let heat = dir.join("heat.png");
    let out = diff(
        &[
            "--json",
            "--metric",
            "max",
            "--heatmap",
            heat.to_str().unwrap(),
        ],
        &a,
        &b,
    );
    assert_eq!(
        out.status.code(),
        Some(1),
        "any difference fails without a criterion"
    );
    let v = json(&out);
    assert_eq!(v["worst_pixel"]["x"], 23);
    assert_eq!(v["worst_pixel"]["y"], 17);
    // Gradient at (23, 17) is (138, 136, 128); the new pixel (0, 255, 0): largest change 138.
    assert!((v["max_abs"].as_f64().unwrap() - 138.0 / 255.0).abs() < 1e-6);
    assert!((v["percent_over_tolerance"].as_f64().unwrap() - 100.0 / 1200.0).abs() < 1e-9);
    // The heat map is bright at that pixel and dark everywhere else.
    let map = image::open(&heat).unwrap().to_rgb8();
    let brightness = |x, y| map.get_pixel(x, y).0.iter().map(|&c| c as u32).sum::<u32>();
    assert!(brightness(23, 17) > 500);
    assert!(brightness(5, 5) < 20 && brightness(24, 17) < 20);
}

#[test]
fn thresholds_decide_the_exit_code() {
    let dir = scratch("thresholds");
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    gradient().save(&a).unwrap();
    // Every pixel one 8-bit code brighter in red (no channel saturates: red ≤ 234).
    let mut brighter = gradient();
    brighter.pixels_mut().for_each(|p| p.0[0] += 1);
    brighter.save(&b).unwrap();
    let code = |args: &[&str]| diff(args, &a, &b).status.code();
    // rmse = (1/255)/√3 = 0.002264 over the three channels.
    assert_eq!(
        code(&["--metric", "rmse", "--fail-above", "0.0023"]),
        Some(0)
    );
    assert_eq!(
        code(&["--metric", "rmse", "--fail-above", "0.0022"]),
        Some(1)
    );
    // PSNR = 20 log10(255 √3) = 52.93 dB; for psnr the test is "below".
    assert_eq!(code(&["--metric", "psnr", "--fail-above", "52.9"]), Some(0));
    assert_eq!(code(&["--metric", "psnr", "--fail-above", "53.0"]), Some(1));
    // All pixels differ by 1/255 = 0.00392: over a tolerance of 0.003, not of 0.004.
    assert_eq!(
        code(&["--fail-percent", "99", "--pixel-tolerance", "0.003"]),
        Some(1)
    );
    assert_eq!(
        code(&["--fail-percent", "0", "--pixel-tolerance", "0.004"]),
        Some(0)
    );
    // Usage errors are exit code 2.
    assert_eq!(
        code(&["--fail-above", "1"]),
        Some(2),
        "--fail-above needs one metric"
    );
    assert_eq!(
        code(&["--fail-percent", "5"]),
        Some(2),
        "needs --pixel-tolerance"
    );
    assert_eq!(code(&["--metric", "rmse", "--fail-above", "NaN"]), Some(2));
}

#[test]
fn metrics_of_a_crafted_pair_match_the_hand_computed_values() {
    let dir = scratch("crafted");
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    // A: black and white; B: white and white. Per channel differences 1, 1, 1, 0, 0, 0.
    ImageBuffer::from_fn(2, 1, |x, _| Rgb([if x == 0 { 0u8 } else { 255 }; 3]))
        .save(&a)
        .unwrap();
    ImageBuffer::from_fn(2, 1, |_, _| Rgb([255u8; 3]))
        .save(&b)
        .unwrap();
    let v = json(&diff(&["--json"], &a, &b));
    assert!((v["rmse"].as_f64().unwrap() - 0.5f64.sqrt()).abs() < 1e-12);
    assert!((v["psnr_db"].as_f64().unwrap() - 10.0 * 2f64.log10()).abs() < 1e-9);
    assert_eq!(v["max_abs"], 1.0);
    assert_eq!(v["percent_over_tolerance"], 50.0);
    // ΔE2000 of black against white is 100 (ΔL* = 100, S_L = 1): mean 50, max 100.
    assert!((v["de2000_max"].as_f64().unwrap() - 100.0).abs() < 0.01);
    assert!((v["de2000_mean"].as_f64().unwrap() - 50.0).abs() < 0.01);
    assert!((v["de2000_p95"].as_f64().unwrap() - 100.0).abs() < 0.01);
}

#[test]
fn sixteen_bit_pngs_are_compared_at_their_precision() {
    let dir = scratch("sixteen");
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    ImageBuffer::from_fn(4, 4, |_, _| Rgb([30000u16; 3]))
        .save(&a)
        .unwrap();
    ImageBuffer::from_fn(4, 4, |x, y| Rgb([30000 + u16::from(x == 1 && y == 2); 3]))
        .save(&b)
        .unwrap();
    let v = json(&diff(&["--json"], &a, &b));
    assert!((v["max_abs"].as_f64().unwrap() - 1.0 / 65535.0).abs() < 1e-9);
    assert_eq!(
        (v["worst_pixel"]["x"].clone(), v["worst_pixel"]["y"].clone()),
        (1.into(), 2.into())
    );
}

#[test]
fn unreadable_or_mismatched_inputs_are_errors_with_exit_code_2() {
    let dir = scratch("errors");
    let (a, small, text, exr) = (
        dir.join("a.png"),
        dir.join("small.png"),
        dir.join("notes.png"),
        fixture("reference.exr"),
    );
    gradient().save(&a).unwrap();
    ImageBuffer::from_fn(20, 30, |_, _| Rgb([0u8; 3]))
        .save(&small)
        .unwrap();
    std::fs::write(&text, "not an image").unwrap();
    let stderr = |out: &Output| String::from_utf8_lossy(&out.stderr).into_owned();

    let out = diff(&[], &a, &small);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("40 × 30") && stderr(&out).contains("20 × 30"),
        "{}",
        stderr(&out)
    );

    let out = diff(&[], &a, &text);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("notes.png"), "{}", stderr(&out));

    let out = diff(&[], &a, &dir.join("missing.png"));
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("missing.png"));

    let out = diff(&[], &fixture("reference.png"), &exr);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("linear-light") || stderr(&out).contains("linear light"));

    let out = diff(&["--metric", "de2000"], &exr, &exr);
    assert_eq!(out.status.code(), Some(2), "ΔE2000 is for display images");
}

/// The documented pair (tests/fixtures/flip-pair/README.md): the default scene at 160 × 90,
/// 16 samples against 1. `nvidia-flip.json` holds the means NVIDIA's own implementation
/// (flip-evaluator 1.7) gives for it, made and re-checked by docs/scripts/nvidia_flip.py.
#[test]
fn flip_agrees_with_nvidias_implementation_on_the_documented_pair() {
    let nvidia: Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("nvidia-flip.json")).unwrap())
            .unwrap();
    for (ext, key) in [("png", "ldr_mean"), ("exr", "hdr_mean")] {
        let v = json(&diff(
            &["--json"],
            &fixture(&format!("reference.{ext}")),
            &fixture(&format!("test.{ext}")),
        ));
        let ours = v["flip_mean"].as_f64().unwrap();
        let theirs = nvidia[key].as_f64().unwrap();
        assert!(
            (ours - theirs).abs() <= 1e-6 * theirs,
            "{ext}: our FLIP {ours} against NVIDIA's {theirs}"
        );
    }
}
