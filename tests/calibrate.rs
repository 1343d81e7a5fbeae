//! Camera calibration against synthetic ground truth: control points through a known camera,
//! clicked with seeded Gaussian pixel noise.

use aquatint::camera::calibrate::{
    CalibrationError, CalibrationOptions, ControlPoint, FocalLength, calibrate,
};
use aquatint::camera::distortion::RadialK1;
use aquatint::camera::{CameraParameters, PinholeCamera, YawPitchRoll};
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

const WIDTH: u32 = 1600;
const HEIGHT: u32 = 1200;
const NOISE_PX: f64 = 0.5;

/// A georeferenced camera (UTM-like eastings and northings), looking north-north-east and a
/// little down over a shore, 1800 px focal length (a 50 mm-equivalent lens is 1600·50/36 ≈
/// 2200 px at this width).
fn truth(k1: f64, principal_point_px: DVec2) -> PinholeCamera {
    PinholeCamera::from_parameters(&CameraParameters {
        position_m: DVec3::new(500_123.25, 6_700_456.5, 12.0),
        camera_from_site: YawPitchRoll {
            yaw_deg: 30.0,
            pitch_deg: -5.0,
            roll_deg: 1.0,
        }
        .camera_from_site(),
        focal_px: 1800.0,
        principal_point_px,
        lens: RadialK1 { k1 },
        width: WIDTH,
        height: HEIGHT,
    })
    .unwrap()
}

fn centre() -> DVec2 {
    DVec2::new(WIDTH as f64, HEIGHT as f64) * 0.5
}

fn gaussian(rng: &mut Pcg64Mcg) -> f64 {
    // Box–Muller.
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// `n` points seen by `camera`, 40–250 m away, heights −2…15 m (the shore, quays, roofs),
/// spread over the frame, with their pixels perturbed by N(0, noise²) per coordinate.
/// With `flat`, every point lies on the water level z = 0.
fn points(
    camera: &PinholeCamera,
    n: usize,
    noise_px: f64,
    seed: u64,
    flat: bool,
) -> Vec<ControlPoint> {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let mut out = Vec::new();
    let (w, h) = (camera.width() as f64, camera.height() as f64);
    let border = w / 40.0;
    while out.len() < n {
        let pixel = DVec2::new(
            rng.random_range(border..w - border),
            rng.random_range(border..h - border),
        );
        let d = camera.ray_direction(pixel);
        let site = if flat {
            // Where the ray meets z = 0, if it does within range.
            if d.z >= -1e-3 {
                continue;
            }
            camera.position_site() + d * (-camera.position_site().z / d.z)
        } else {
            let distance = rng.random_range(40.0..250.0);
            let p = camera.position_site() + d * distance;
            let p = DVec3::new(p.x, p.y, rng.random_range(-2.0..15.0));
            // Keep it in the frame after the height change.
            match camera.project(p) {
                Some((q, _))
                    if q.x > 20.0
                        && q.y > 20.0
                        && q.x < WIDTH as f64 - 20.0
                        && q.y < HEIGHT as f64 - 20.0 =>
                {
                    p
                }
                _ => continue,
            }
        };
        if (site - camera.position_site()).length() > 400.0 {
            continue;
        }
        let (q, _) = camera.project(site).unwrap();
        let clicked = q + DVec2::new(gaussian(&mut rng), gaussian(&mut rng)) * noise_px;
        out.push(ControlPoint {
            name: format!("P{}", out.len() + 1),
            site_m: site,
            pixel: clicked,
        });
    }
    out
}

/// The fit's reported one-σ position uncertainty as a length.
fn sigma_m(cal: &aquatint::camera::calibrate::Calibration) -> f64 {
    cal.position_sigma_m.unwrap().length()
}

/// Tolerances, derived: a click error of 0.5 px at 1800 px focal length is 0.28 mrad, 4 cm
/// across a ray at the points' mean range of ~150 m. n rays fix the centre across the view
/// to about 4 cm·√(2/n); along the view the error is larger by the ratio of range to the
/// points' depth spread (≈ 3 here) and by the focal length's coupling to distance
/// (Δd/d ≈ Δf/f, 0.1 % of 150 m = 0.15 m for a 1.8 px focal error). The bound 0.3 m covers
/// that with margin; the fit's own covariance must also account for the error (≤ 4σ).
/// k1's lever is the corners: the frame's half-diagonal is at r = 0.56, where k1 = 0.01
/// moves a point by 1800·0.56³·0.01 ≈ 3 px, six times the noise, so 30 points fix k1 to a
/// few thousandths.
const POSITION_TOLERANCE_M: f64 = 0.3;

#[test]
fn focal_position_and_k1_are_recovered_from_noisy_points() {
    let camera = truth(-0.06, centre());
    let pts = points(&camera, 30, NOISE_PX, 7, false);
    let cal = calibrate(&pts, WIDTH, HEIGHT, &CalibrationOptions::default()).unwrap();
    let p = cal.parameters;
    let focal_error = (p.focal_px / camera.focal_px() - 1.0).abs();
    let position_error = (p.position_m - camera.position_site()).length();
    let k1_sigma = cal.k1_sigma.unwrap();
    eprintln!(
        "focal {:.2} px ({:.3} %), position error {:.3} m (σ {:.3} m), k1 {:.5} (σ {:.5}), rms {:.3} px",
        p.focal_px,
        focal_error * 100.0,
        position_error,
        sigma_m(&cal),
        p.lens.k1,
        k1_sigma,
        cal.rms_px,
    );
    assert!(focal_error < 0.005, "focal {} vs 1800", p.focal_px);
    assert!(
        position_error < POSITION_TOLERANCE_M,
        "position off by {position_error} m"
    );
    assert!(position_error < 4.0 * sigma_m(&cal));
    assert!(
        (p.lens.k1 + 0.06).abs() < 4.0 * k1_sigma,
        "k1 {}",
        p.lens.k1
    );
    assert!(k1_sigma < 0.004, "k1 is barely determined: σ {k1_sigma}");
    assert!(cal.flagged.is_empty());
    // The RMS of 2-D residuals of N(0, σ²) clicks is about σ√2 (less the fit's 8 parameters).
    assert!(
        (cal.rms_px / (NOISE_PX * 2f64.sqrt()) - 1.0).abs() < 0.3,
        "rms {}",
        cal.rms_px
    );
    // The orientation too.
    let angle = (p.camera_from_site * camera.parameters().camera_from_site.transpose())
        .to_cols_array()
        .iter()
        .step_by(4)
        .sum::<f64>();
    let angle_rad = ((angle - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
    assert!(angle_rad < 1e-3, "rotation off by {angle_rad} rad");
}

#[test]
fn the_principal_point_is_found_when_asked_for() {
    let camera = truth(0.0, DVec2::new(830.0, 585.0));
    let pts = points(&camera, 30, NOISE_PX, 11, false);
    let options = CalibrationOptions {
        refine_principal_point: true,
        ..Default::default()
    };
    let cal = calibrate(&pts, WIDTH, HEIGHT, &options).unwrap();
    let p = cal.parameters;
    assert!(cal.refined_principal_point);
    assert!(
        (p.focal_px / 1800.0 - 1.0).abs() < 0.005,
        "focal {}",
        p.focal_px
    );
    // The principal point trades off against the rotation; 30 points over the frame fix it
    // to a few pixels.
    assert!(
        (p.principal_point_px - DVec2::new(830.0, 585.0)).length() < 10.0,
        "{}",
        p.principal_point_px
    );
    assert!(cal.rms_px < 1.0);
}

#[test]
fn a_point_moved_by_30_px_is_flagged_and_the_refit_matches_the_clean_fit() {
    let camera = truth(-0.03, centre());
    let clean = points(&camera, 20, NOISE_PX, 3, false);
    let mut bad = clean.clone();
    bad[6].pixel += DVec2::new(24.0, -18.0); // 30 px
    let options = CalibrationOptions::default();
    let reference = calibrate(&clean, WIDTH, HEIGHT, &options).unwrap();
    let cal = calibrate(&bad, WIDTH, HEIGHT, &options).unwrap();
    assert_eq!(cal.flagged.len(), 1, "{:?}", cal.flagged);
    assert_eq!(cal.flagged[0].index, 6);
    assert!(cal.flagged[0].leave_one_out_px > 20.0);
    // Its residual against the final camera shows the mistake.
    assert!(cal.residuals_px[6] > 25.0);
    assert!(reference.flagged.is_empty());
    // As good as without it: the refit's RMS over 19 points and its camera match the clean
    // fit of 20 to within the noise.
    assert!(
        cal.rms_px < reference.rms_px * 1.15,
        "{} vs {}",
        cal.rms_px,
        reference.rms_px
    );
    assert!(cal.max_px < 5.0 * NOISE_PX);
    assert!((cal.parameters.focal_px / reference.parameters.focal_px - 1.0).abs() < 0.003);
    assert!((cal.parameters.position_m - camera.position_site()).length() < POSITION_TOLERANCE_M);
    // Without screening, the moved point drags the fit.
    assert!(reference.max_px < 3.0);
}

#[test]
fn collinear_points_are_refused_with_the_reason() {
    let camera = truth(0.0, centre());
    let pts: Vec<ControlPoint> = (0..8)
        .map(|i| {
            let site = camera.position_site()
                + DVec3::new(10.0 + 3.0 * i as f64, 60.0 + 5.0 * i as f64, -4.0);
            ControlPoint {
                name: format!("L{i}"),
                site_m: site,
                pixel: camera.project(site).unwrap().0,
            }
        })
        .collect();
    let err = calibrate(&pts, WIDTH, HEIGHT, &CalibrationOptions::default()).unwrap_err();
    assert!(matches!(err, CalibrationError::Collinear { .. }), "{err}");
    assert!(err.to_string().contains("one line"));
    // A known focal length does not help a line.
    let known = CalibrationOptions {
        focal: FocalLength::Known(1800.0),
        ..Default::default()
    };
    assert!(matches!(
        calibrate(&pts, WIDTH, HEIGHT, &known),
        Err(CalibrationError::Collinear { .. })
    ));
}

#[test]
fn coplanar_points_are_refused_for_the_dlt_and_solved_with_a_known_focal_length() {
    let camera = truth(0.0, centre());
    let pts = points(&camera, 12, NOISE_PX, 5, true);
    let err = calibrate(&pts, WIDTH, HEIGHT, &CalibrationOptions::default()).unwrap_err();
    assert!(
        matches!(err, CalibrationError::CoplanarNeedsFocal { .. }),
        "{err}"
    );
    assert!(err.to_string().contains("one plane") && err.to_string().contains("--focal-mm"));
    let known = CalibrationOptions {
        focal: FocalLength::Known(1800.0),
        ..Default::default()
    };
    let cal = calibrate(&pts, WIDTH, HEIGHT, &known).unwrap();
    assert!(!cal.refined_focal);
    assert_eq!(cal.parameters.focal_px, 1800.0);
    assert!((cal.parameters.position_m - camera.position_site()).length() < POSITION_TOLERANCE_M);
    assert!(cal.rms_px < 1.0);
    // An EXIF guess serves the same way when the DLT cannot run, and says so.
    let guess = CalibrationOptions {
        focal: FocalLength::Guess(1800.0),
        ..Default::default()
    };
    let cal = calibrate(&pts, WIDTH, HEIGHT, &guess).unwrap();
    assert!(cal.notes.iter().any(|n| n.contains("coplanar")));
}

#[test]
fn four_points_and_a_known_focal_length_give_the_pose() {
    let camera = truth(0.0, centre());
    let pts = points(&camera, 4, 0.0, 21, false);
    let known = CalibrationOptions {
        focal: FocalLength::Known(1800.0),
        ..Default::default()
    };
    let cal = calibrate(&pts, WIDTH, HEIGHT, &known).unwrap();
    assert!((cal.parameters.position_m - camera.position_site()).length() < 1e-4);
    assert!(cal.max_px < 1e-4);
    assert!(!cal.refined_k1 && cal.notes.iter().any(|n| n.contains("k1 is held")));
    // Without the focal length, four points are too few.
    let err = calibrate(&pts, WIDTH, HEIGHT, &CalibrationOptions::default()).unwrap_err();
    assert!(
        matches!(err, CalibrationError::TooFewPoints { given: 4, .. }),
        "{err}"
    );
    let err = calibrate(&pts[..3], WIDTH, HEIGHT, &known).unwrap_err();
    assert!(
        matches!(err, CalibrationError::TooFewPoints { given: 3, .. }),
        "{err}"
    );
}

#[test]
fn the_pose_solver_finds_cameras_looking_any_way() {
    // The orthogonal iteration starts from a spread of orientations, so no direction of
    // view is special: sweep the yaw round the compass and a steep pitch.
    for (yaw, pitch) in [(0.0, -5.0), (97.0, -30.0), (-160.0, 10.0), (250.0, -60.0)] {
        let camera = PinholeCamera::from_parameters(&CameraParameters {
            camera_from_site: YawPitchRoll {
                yaw_deg: yaw,
                pitch_deg: pitch,
                roll_deg: -3.0,
            }
            .camera_from_site(),
            ..truth(0.0, centre()).parameters()
        })
        .unwrap();
        // Exact clicks: any error left is the solver's, not the noise's.
        let pts = points(&camera, 8, 0.0, 40, false);
        let known = CalibrationOptions {
            focal: FocalLength::Known(1800.0),
            ..Default::default()
        };
        let cal = calibrate(&pts, WIDTH, HEIGHT, &known).unwrap();
        assert!(
            cal.max_px < 1e-4,
            "yaw {yaw} pitch {pitch}: {} px",
            cal.max_px
        );
        assert!(
            (cal.parameters.position_m - camera.position_site()).length() < 1e-4,
            "yaw {yaw} pitch {pitch}: {}",
            cal.parameters.position_m - camera.position_site()
        );
    }
}

#[test]
fn non_finite_input_is_refused() {
    let camera = truth(0.0, centre());
    let mut pts = points(&camera, 8, NOISE_PX, 2, false);
    pts[3].site_m.z = f64::NAN;
    let err = calibrate(&pts, WIDTH, HEIGHT, &CalibrationOptions::default()).unwrap_err();
    assert!(err.to_string().contains("P4"), "{err}");
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("calibrate-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_csv(path: &std::path::Path, points: &[ControlPoint]) {
    let mut text = String::from("# surveyed control points\nname,x,y,z,u,v\n");
    for p in points {
        text += &format!(
            "{},{:?},{:?},{:?},{:?},{:?}\n",
            p.name, p.site_m.x, p.site_m.y, p.site_m.z, p.pixel.x, p.pixel.y
        );
    }
    std::fs::write(path, text).unwrap();
}

mod csv {
    use aquatint::load::control_points::parse_control_points;
    use std::path::Path;

    fn parse(text: &str) -> Result<Vec<aquatint::camera::calibrate::ControlPoint>, String> {
        parse_control_points(Path::new("site/control.csv"), text.as_bytes().to_vec())
            .map_err(|e| e.to_string())
    }

    #[test]
    fn a_good_file_is_read_in_order_with_comments_and_any_column_order() {
        let pts =
            parse("# header next\n\nName, u, v, x, y, z\nA,10.5,20,1,2,3\r\n# note\nB,1,2,4,5,6\n")
                .unwrap();
        assert_eq!(pts.len(), 2);
        assert_eq!(pts[0].name, "A");
        assert_eq!(pts[0].site_m.to_array(), [1.0, 2.0, 3.0]);
        assert_eq!(pts[0].pixel.to_array(), [10.5, 20.0]);
        assert_eq!(pts[1].site_m.to_array(), [4.0, 5.0, 6.0]);
    }

    #[test]
    fn errors_name_the_file_and_the_line() {
        let header = "name,x,y,z,u,v\n";
        let e = parse(&format!("{header}A,1,2,3,4,5\n\nB,1,2,x3,4,5\n")).unwrap_err();
        assert!(e.starts_with("site/control.csv: line 4: "), "{e}");
        assert!(e.contains("z of B") && e.contains("x3"), "{e}");
        let e = parse(&format!("{header}A,1,2,3,4,5\nA,1,2,3,4,6\n")).unwrap_err();
        assert!(
            e.starts_with("site/control.csv: line 3: ") && e.contains("line 2"),
            "{e}"
        );
        let e = parse(&format!("{header}A,1,2,NaN,4,5\n")).unwrap_err();
        assert!(
            e.starts_with("site/control.csv: line 2: ") && e.contains("finite"),
            "{e}"
        );
        let e = parse(&format!("{header}A,1,2,3,inf,5\n")).unwrap_err();
        assert!(e.contains("line 2") && e.contains("finite"), "{e}");
        let e = parse(&format!("{header}A,1,2,3,4\n")).unwrap_err();
        assert!(
            e.starts_with("site/control.csv: line 2: 5 comma-separated"),
            "{e}"
        );
        let e = parse("name,x,y,z,u,w\nA,1,2,3,4,5\n").unwrap_err();
        assert!(
            e.starts_with("site/control.csv: line 1: ") && e.contains("\"v\""),
            "{e}"
        );
        let e = parse(&format!("{header},1,2,3,4,5\n")).unwrap_err();
        assert!(e.contains("line 2") && e.contains("empty"), "{e}");
        let e = parse("").unwrap_err();
        assert!(
            e.starts_with("site/control.csv: ") && e.contains("empty"),
            "{e}"
        );
        let e = parse(header).unwrap_err();
        assert!(e.contains("no control points"), "{e}");
        let e = parse(&format!("{header}{},1,2,3,4,5\n", "a".repeat(257))).unwrap_err();
        assert!(
            e.starts_with("site/control.csv: line 2: ") && e.contains("longer than 256"),
            "{e}"
        );
        assert!(parse(&format!("{header}{},1,2,3,4,5\n", "a".repeat(256))).is_ok());
        let e = parse(&format!("{header}a\u{7}b,1,2,3,4,5\n")).unwrap_err();
        assert!(
            e.contains("line 2") && e.contains("control character"),
            "{e}"
        );
        let e = parse(&format!("{header}A,1,2,{},4,5\n", "9".repeat(10_000))).unwrap_err();
        assert!(e.contains("finite") && e.len() < 300, "{e}");
    }
}

const PHOTO_W: u32 = 320;
const PHOTO_H: u32 = 240;

/// A small photo's camera: 300 px focal length (a 56° horizontal view), barrel distortion.
fn photo_truth() -> PinholeCamera {
    PinholeCamera::from_parameters(&CameraParameters {
        position_m: DVec3::new(2_000.0, 5_000.0, 6.0),
        camera_from_site: YawPitchRoll {
            yaw_deg: -20.0,
            pitch_deg: 4.0,
            roll_deg: 0.5,
        }
        .camera_from_site(),
        focal_px: 300.0,
        principal_point_px: DVec2::new(160.0, 120.0),
        lens: RadialK1 { k1: -0.12 },
        width: PHOTO_W,
        height: PHOTO_H,
    })
    .unwrap()
}

/// Runs `aquatint calibrate` on a generated photo and control points; returns the folder,
/// the points and the parsed JSON.
fn calibrate_on_the_command_line(
    name: &str,
) -> (std::path::PathBuf, Vec<ControlPoint>, serde_json::Value) {
    let dir = scratch(name);
    let photo = dir.join("photo.png");
    image::RgbImage::from_pixel(PHOTO_W, PHOTO_H, image::Rgb([90, 120, 160]))
        .save(&photo)
        .unwrap();
    let camera = photo_truth();
    let pts = points(&camera, 24, 0.3, 17, false);
    write_csv(&dir.join("control.csv"), &pts);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_aquatint"))
        .current_dir(&dir)
        .args([
            "calibrate",
            "--photo",
            "photo.png",
            "--points",
            "control.csv",
            "--json",
            "-o",
            "camera.toml",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    (dir, pts, json)
}

#[test]
fn the_command_line_calibrates_a_photo_and_writes_the_camera() {
    let (dir, pts, json) = calibrate_on_the_command_line("cli");
    for key in [
        "focal_px",
        "principal_point_px",
        "position_m",
        "k1",
        "rms_px",
        "max_px",
        "residuals_px",
        "flagged",
    ] {
        assert!(json.get(key).is_some(), "missing {key} in {json}");
    }
    let focal = json["focal_px"].as_f64().unwrap();
    assert!((focal / 300.0 - 1.0).abs() < 0.005, "focal {focal}");
    let residuals = json["residuals_px"].as_array().unwrap();
    assert_eq!(residuals.len(), pts.len());
    assert!(json["flagged"].as_array().unwrap().is_empty());
    let k1 = json["k1"].as_f64().unwrap();
    assert!((k1 + 0.12).abs() < 0.02, "k1 {k1}");
    let rms = json["rms_px"].as_f64().unwrap();
    let max = json["max_px"].as_f64().unwrap();
    let worst = residuals
        .iter()
        .map(|r| r.as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(worst, max);
    assert!(rms < 1.0 && rms <= max);
    let position: Vec<f64> = json["position_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!((DVec3::from_slice(&position) - photo_truth().position_site()).length() < 0.5);
    // Only the camera file beside the inputs: the temporary was renamed.
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["camera.toml", "control.csv", "photo.png"]);
    // The table, without --json, lists each point and the summary.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_aquatint"))
        .current_dir(&dir)
        .args([
            "calibrate",
            "--photo",
            "photo.png",
            "--points",
            "control.csv",
            "-o",
            "camera2.toml",
        ])
        .output()
        .unwrap();
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("P1 ") && table.contains("P24 ") && table.contains("RMS"),
        "{table}"
    );
}

#[test]
fn the_command_line_reports_a_bad_line_and_writes_nothing() {
    let dir = scratch("cli-bad");
    image::RgbImage::new(64, 48)
        .save(dir.join("photo.png"))
        .unwrap();
    std::fs::write(
        dir.join("control.csv"),
        "name,x,y,z,u,v\nA,1,2,3,4,5\nB,1,2,3,4\n",
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_aquatint"))
        .current_dir(&dir)
        .args([
            "calibrate",
            "--photo",
            "photo.png",
            "--points",
            "control.csv",
            "-o",
            "camera.toml",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("control.csv: line 3"), "{stderr}");
    assert!(!dir.join("camera.toml").exists());
}

/// Runs `aquatint calibrate` in `dir` on its photo.png and control.csv (the table, not
/// JSON).
fn calibrate_in(dir: &std::path::Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_aquatint"))
        .current_dir(dir)
        .args([
            "calibrate",
            "--photo",
            "photo.png",
            "--points",
            "control.csv",
            "-o",
            "camera.toml",
        ])
        .output()
        .unwrap()
}

/// Issue #15, reproducer 1: a name of 65 536 bytes made the table's formatting panic after
/// camera.toml was written. Now the loader refuses it with the line, and nothing is written.
#[test]
fn a_name_of_65536_bytes_is_refused_with_its_line_and_nothing_is_written() {
    let dir = scratch("cli-long-name");
    image::RgbImage::from_pixel(PHOTO_W, PHOTO_H, image::Rgb([90, 120, 160]))
        .save(dir.join("photo.png"))
        .unwrap();
    let mut pts = points(&photo_truth(), 24, 0.3, 17, false);
    pts[3].name = "N".repeat(65_536);
    write_csv(&dir.join("control.csv"), &pts);
    let out = calibrate_in(&dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    // The header comment and the column line come first: the fourth point is on line 6.
    assert!(
        stderr.contains("control.csv: line 6: ") && stderr.contains("longer than 256"),
        "{stderr}"
    );
    assert!(stderr.contains("(65536 characters)"), "{stderr}");
    assert!(stderr.len() < 1000, "the message quotes the name whole");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(!left.iter().any(|n| n.starts_with("camera")), "{left:?}");
}

/// A long name the loader accepts is cut in the table and in the camera file's header, so
/// the report stays readable; the camera file is written and reads back.
#[test]
fn a_long_accepted_name_is_cut_in_the_table() {
    let dir = scratch("cli-cut-name");
    image::RgbImage::from_pixel(PHOTO_W, PHOTO_H, image::Rgb([90, 120, 160]))
        .save(dir.join("photo.png"))
        .unwrap();
    let mut pts = points(&photo_truth(), 24, 0.3, 17, false);
    pts[3].name = format!("quay-{}", "x".repeat(250));
    write_csv(&dir.join("control.csv"), &pts);
    let out = calibrate_in(&dir);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let longest = stdout.lines().map(|l| l.chars().count()).max().unwrap();
    assert!(longest < 120, "a table line of {longest} characters");
    assert!(
        stdout.contains("quay-xxx") && stdout.contains('…'),
        "{stdout}"
    );
    assert!(dir.join("camera.toml").is_file());
}

/// The control points are read under the input policy: a symlink to a device is refused
/// unread, a directory is named as one.
#[cfg(unix)]
#[test]
fn control_points_behind_a_symlink_to_dev_zero_are_refused_unread() {
    use aquatint::budget::MemoryBudget;
    let dir = scratch("points-dev-zero");
    let link = dir.join("control.csv");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    let budget = MemoryBudget::new(1 << 20);
    let e = aquatint::load::load_control_points(&link, &budget).unwrap_err();
    assert!(e.to_string().contains("a character device"), "{e}");
    assert_eq!(budget.used(), 0);
    let e = aquatint::load::load_control_points(&dir, &budget).unwrap_err();
    assert!(e.to_string().contains("a directory"), "{e}");
}

/// Points clicked on another size of the photo are blamed on the photo's size, by name.
#[test]
fn points_outside_the_photo_name_the_photo_and_its_size() {
    let dir = scratch("cli-outside");
    // Half the size the points were clicked on.
    image::RgbImage::new(PHOTO_W / 2, PHOTO_H / 2)
        .save(dir.join("photo.png"))
        .unwrap();
    let pts = points(&photo_truth(), 24, 0.3, 17, false);
    write_csv(&dir.join("control.csv"), &pts);
    let out = calibrate_in(&dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("outside the photo photo.png, which is 160×120 pixels"),
        "{stderr}"
    );
    assert!(!dir.join("camera.toml").exists());
}

#[test]
fn the_written_camera_drops_into_a_scene_and_projects_onto_the_clicks() {
    let (dir, pts, json) = calibrate_on_the_command_line("scene");
    std::fs::write(
        dir.join("scene.toml"),
        "[output]\nsamples_per_pixel = 1\n\n[camera]\nfile = \"camera.toml\"\n",
    )
    .unwrap();
    let scene = aquatint::scene::load_scene(&dir.join("scene.toml")).unwrap();
    // The output size defaults to the calibration's.
    assert_eq!(
        (scene.output.width, scene.output.height),
        (PHOTO_W, PHOTO_H)
    );
    let settings = aquatint::render::RenderSettings::from_scene(&scene);
    let prepared = aquatint::render::prepare(&scene, &settings).unwrap();
    let camera = prepared.photo_camera;
    assert_eq!(camera.k1(), json["k1"].as_f64().unwrap());
    for (p, r) in pts.iter().zip(json["residuals_px"].as_array().unwrap()) {
        let (q, _) = camera.project(p.site_m).unwrap();
        let distance = (q - p.pixel).length();
        assert!(
            (distance - r.as_f64().unwrap()).abs() < 1e-6,
            "{}: {distance} px from its click, the report said {r}",
            p.name
        );
    }
    // It renders, at the photo's size, through the lens warp.
    let image = aquatint::render::render(&prepared, &settings, &|| {});
    assert_eq!((image.width, image.height), (PHOTO_W, PHOTO_H));
    assert!(prepared.camera.is_linear() && !camera.is_linear());
    // Barrel distortion: the undistorted cover is the larger image.
    assert!(prepared.camera.width() > PHOTO_W && prepared.camera.height() > PHOTO_H);
    assert!(
        image
            .pixels
            .iter()
            .all(|p| p.iter().all(|v| v.is_finite() && *v >= 0.0))
    );
    // At twice the size the intrinsics scale: the same point lands at twice the pixel.
    let double = aquatint::render::RenderSettings {
        width: 2 * PHOTO_W,
        height: 2 * PHOTO_H,
        ..settings
    };
    let prepared2 = aquatint::render::prepare(&scene, &double).unwrap();
    assert!(
        prepared2
            .warnings
            .iter()
            .any(|w| w.contains("scaled by 2.0000")),
        "{:?}",
        prepared2.warnings
    );
    assert!(prepared.warnings.is_empty());
    let (q1, _) = camera.project(pts[0].site_m).unwrap();
    let (q2, _) = prepared2.photo_camera.project(pts[0].site_m).unwrap();
    assert!((q2 - 2.0 * q1).length() < 1e-9);
    // Another aspect ratio is refused, naming the scene.
    let stretched = aquatint::render::RenderSettings {
        width: PHOTO_W,
        height: PHOTO_W,
        ..settings
    };
    let err = aquatint::render::prepare(&scene, &stretched)
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("scene.toml") && err.contains("aspect ratio"),
        "{err}"
    );
}

/// The luminance-like sum of an HDR pixel.
fn brightness(p: [f32; 3]) -> f64 {
    p.iter().map(|&v| v as f64).sum()
}

#[test]
fn a_distorted_render_puts_a_marker_where_the_lens_projects_it() {
    // A black 2 m square against the sky near the top-left corner, where k1 = −0.12 moves
    // points by ≈ 4 px: the dark blob's centroid must sit at the distorted projection of
    // the square's centre, not at the linear one.
    let dir = scratch("marker");
    let camera = photo_truth();
    let p = camera.parameters();
    let o = p.orientation();
    let target = DVec2::new(50.0, 40.0);
    let d = camera.ray_direction(target);
    let centre = camera.position_site() + d * 60.0;
    let right = p.camera_from_site.row(0);
    let down = p.camera_from_site.row(1);
    let corner = |a: f64, b: f64| centre + right * a + down * b;
    let mut obj = String::new();
    for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let v = corner(a, b);
        obj += &format!("v {:?} {:?} {:?}\n", v.x, v.y, v.z);
    }
    obj += "f 1 2 3\nf 1 3 4\n";
    std::fs::write(dir.join("marker.obj"), obj).unwrap();
    let scene_text = format!(
        "[output]\nsamples_per_pixel = 16\n\n[camera]\nposition_m = [{:?}, {:?}, {:?}]\nyaw_deg = {:?}\npitch_deg = {:?}\nroll_deg = {:?}\nfocal_px = {:?}\nprincipal_point_px = [{:?}, {:?}]\nk1 = {:?}\nimage_size_px = [{}, {}]\n\n[[mesh]]\npath = \"marker.obj\"\nalbedo = [0.0, 0.0, 0.0]\n",
        p.position_m.x,
        p.position_m.y,
        p.position_m.z,
        o.yaw_deg,
        o.pitch_deg,
        o.roll_deg,
        p.focal_px,
        p.principal_point_px.x,
        p.principal_point_px.y,
        p.lens.k1,
        p.width,
        p.height
    );
    std::fs::write(dir.join("scene.toml"), scene_text).unwrap();
    let scene = aquatint::scene::load_scene(&dir.join("scene.toml")).unwrap();
    let settings = aquatint::render::RenderSettings::from_scene(&scene);
    let prepared = aquatint::render::prepare(&scene, &settings).unwrap();
    let image = aquatint::render::render(&prepared, &settings, &|| {});
    let (expected, _) = camera.project(centre).unwrap();
    let linear = PinholeCamera::from_parameters(&CameraParameters {
        lens: RadialK1::NONE,
        ..p
    })
    .unwrap()
    .project(centre)
    .unwrap()
    .0;
    assert!((expected - target).length() < 1e-6);
    assert!(
        (linear - expected).length() > 3.0,
        "the lens must move the marker visibly"
    );
    // Darkness-weighted centroid in a window around the marker: w = 1 − L / L_sky, with
    // L_sky the median of the pixel's row in the window (the sky varies with elevation; the
    // marker covers a quarter of a row at most).
    let (x0, y0) = (30u32, 20u32);
    let (mut sum, mut weight) = (DVec2::ZERO, 0.0);
    let mut rows = Vec::new();
    for y in y0..y0 + 40 {
        let mut row: Vec<f64> = (x0..x0 + 40).map(|x| brightness(image.at(x, y))).collect();
        let values = row.clone();
        row.sort_by(f64::total_cmp);
        let sky = row[20];
        let mut text = String::new();
        for (x, l) in (x0..x0 + 40).zip(values) {
            let w = (1.0 - l / sky).max(0.0);
            // Ignore the sky's own variation along the row.
            let w = if w > 0.05 { w } else { 0.0 };
            text.push(if w > 0.5 {
                '#'
            } else if w > 0.0 {
                '+'
            } else {
                '.'
            });
            sum += DVec2::new(x as f64 + 0.5, y as f64 + 0.5) * w;
            weight += w;
        }
        rows.push(text);
    }
    let centroid = sum / weight;
    eprintln!(
        "marker centroid {centroid}, distorted projection {expected} ({:.3} px off), linear projection {linear} ({:.3} px off)",
        (centroid - expected).length(),
        (centroid - linear).length()
    );
    // The marker is 2 m at 60 m, 10 px across: ~100 px of darkness.
    assert!(
        weight > 60.0 && weight < 150.0,
        "dark weight {weight}:\n{}",
        rows.join("\n")
    );
    assert!(
        (centroid - expected).length() < 0.5,
        "marker at {centroid}, the lens projects it to {expected} (linear: {linear})"
    );
}

mod scene_camera {
    use aquatint::scene::{CameraSpec, load_scene, parse_scene};
    use std::path::Path;

    const CALIBRATED: &str = "[camera]\nposition_m = [10.0, 20.0, 5.0]\nyaw_deg = 45.0\npitch_deg = -3.0\nroll_deg = 0.25\nfocal_px = 1000.0\nprincipal_point_px = [640.5, 359.0]\nk1 = -0.05\nimage_size_px = [1280, 720]\n";

    fn parse(text: &str) -> Result<aquatint::scene::Scene, String> {
        parse_scene(text, Path::new("/sites/bay/scene.toml")).map_err(|e| e.to_string())
    }

    #[test]
    fn the_calibrated_form_is_read_exactly() {
        let scene = parse(CALIBRATED).unwrap();
        let CameraSpec::Calibrated(p) = scene.camera else {
            panic!("expected the calibrated form");
        };
        assert_eq!(p.focal_px, 1000.0);
        assert_eq!(p.principal_point_px.to_array(), [640.5, 359.0]);
        assert_eq!(p.lens.k1, -0.05);
        assert_eq!((p.width, p.height), (1280, 720));
        let o = p.orientation();
        assert!((o.yaw_deg - 45.0).abs() < 1e-12 && (o.pitch_deg + 3.0).abs() < 1e-12);
        assert!((o.roll_deg - 0.25).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_file_line_and_field() {
        let e = parse(&CALIBRATED.replace("focal_px = 1000.0\n", "")).unwrap_err();
        assert!(
            e.contains("/sites/bay/scene.toml") && e.contains("camera.focal_px"),
            "{e}"
        );
        assert!(e.contains("required"), "{e}");
        let e = parse(&CALIBRATED.replace("k1 = -0.05", "k1 = -3.0")).unwrap_err();
        assert!(
            e.starts_with("/sites/bay/scene.toml:8:")
                && e.contains("camera.k1")
                && e.contains("folds"),
            "{e}"
        );
        let e = parse(&format!("{CALIBRATED}fov_y_deg = 40.0\n")).unwrap_err();
        assert!(
            e.contains("camera.fov_y_deg") && e.contains("one form"),
            "{e}"
        );
        let e = parse(&CALIBRATED.replace("pitch_deg = -3.0", "pitch_deg = 95.0")).unwrap_err();
        assert!(e.contains("camera.pitch_deg"), "{e}");
        // [output] of another shape than the calibration is refused.
        let e = parse(&format!(
            "[output]\nwidth = 1000\nheight = 1000\n\n{CALIBRATED}"
        ))
        .unwrap_err();
        assert!(
            e.contains("output.width") && e.contains("aspect ratio"),
            "{e}"
        );
        // The same shape is scaled: accepted.
        let scene = parse(&format!(
            "[output]\nwidth = 640\nheight = 360\n\n{CALIBRATED}"
        ))
        .unwrap();
        assert_eq!(scene.output.width, 640);
    }

    #[test]
    fn a_camera_file_is_read_relative_to_the_scene_and_its_errors_name_it() {
        let dir = super::scratch("camera-file");
        std::fs::create_dir_all(dir.join("cal")).unwrap();
        std::fs::write(dir.join("cal/camera.toml"), CALIBRATED).unwrap();
        std::fs::write(
            dir.join("scene.toml"),
            "[camera]\nfile = \"cal/camera.toml\"\n",
        )
        .unwrap();
        let scene = load_scene(&dir.join("scene.toml")).unwrap();
        assert!(matches!(scene.camera, CameraSpec::Calibrated(_)));
        assert_eq!((scene.output.width, scene.output.height), (1280, 720));
        // An error inside the camera file names that file, its line and the field.
        std::fs::write(
            dir.join("cal/camera.toml"),
            CALIBRATED.replace("focal_px = 1000.0", "focal_px = -1.0"),
        )
        .unwrap();
        let e = load_scene(&dir.join("scene.toml")).unwrap_err().to_string();
        assert!(
            e.contains("cal/camera.toml:6:") && e.contains("camera.focal_px"),
            "{e}"
        );
        std::fs::write(
            dir.join("cal/camera.toml"),
            format!("{CALIBRATED}zoom = 2\n"),
        )
        .unwrap();
        let e = load_scene(&dir.join("scene.toml")).unwrap_err().to_string();
        assert!(
            e.contains("cal/camera.toml:10") && e.contains("zoom"),
            "{e}"
        );
        // A missing file names the scene's field; fields beside `file` are refused.
        std::fs::write(
            dir.join("scene.toml"),
            "[camera]\nfile = \"nowhere.toml\"\n",
        )
        .unwrap();
        let e = load_scene(&dir.join("scene.toml")).unwrap_err().to_string();
        assert!(
            e.contains("scene.toml:2") && e.contains("camera.file") && e.contains("nowhere.toml"),
            "{e}"
        );
        std::fs::write(
            dir.join("scene.toml"),
            "[camera]\nfile = \"cal/camera.toml\"\nfocal_px = 3.0\n",
        )
        .unwrap();
        let e = load_scene(&dir.join("scene.toml")).unwrap_err().to_string();
        assert!(e.contains("camera.focal_px") && e.contains("file"), "{e}");
    }
}

#[test]
fn coplanar_points_on_the_command_line_need_and_use_the_focal_length() {
    let dir = scratch("cli-coplanar");
    image::RgbImage::new(PHOTO_W, PHOTO_H)
        .save(dir.join("photo.png"))
        .unwrap();
    let camera = PinholeCamera::from_parameters(&CameraParameters {
        lens: RadialK1::NONE,
        camera_from_site: YawPitchRoll {
            yaw_deg: -20.0,
            pitch_deg: -12.0,
            roll_deg: 0.5,
        }
        .camera_from_site(),
        ..photo_truth().parameters()
    })
    .unwrap();
    let pts = points(&camera, 10, 0.2, 9, true);
    write_csv(&dir.join("control.csv"), &pts);
    let run = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_aquatint"))
            .current_dir(&dir)
            .args([
                "calibrate",
                "--photo",
                "photo.png",
                "--points",
                "control.csv",
                "--json",
                "-o",
                "camera.toml",
            ])
            .args(extra)
            .output()
            .unwrap()
    };
    let out = run(&[]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("control.csv") && stderr.contains("one plane"),
        "{stderr}"
    );
    assert!(!dir.join("camera.toml").exists());
    // 30 mm on a 32 mm-wide sensor at 320 px is f = 30·320/32 = 300 px, the truth.
    let out = run(&["--focal-mm", "30", "--sensor-width-mm", "32"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["focal_px"].as_f64().unwrap(), 300.0);
    let position: Vec<f64> = json["position_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        (DVec3::from_slice(&position) - camera.position_site()).length() < POSITION_TOLERANCE_M
    );
    // --focal-mm without the sensor width is a usage error.
    assert!(!run(&["--focal-mm", "30"]).status.success());
}

#[test]
fn a_distorted_render_does_not_depend_on_the_thread_count() {
    let (dir, _, _) = calibrate_on_the_command_line("threads");
    std::fs::write(
        dir.join("scene.toml"),
        "[output]\nsamples_per_pixel = 2\n\n[camera]\nfile = \"camera.toml\"\n",
    )
    .unwrap();
    let scene = aquatint::scene::load_scene(&dir.join("scene.toml")).unwrap();
    let settings = aquatint::render::RenderSettings::from_scene(&scene);
    let prepared = aquatint::render::prepare(&scene, &settings).unwrap();
    assert!(!prepared.photo_camera.is_linear());
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| aquatint::render::render(&prepared, &settings, &|| {}))
    };
    let one = on(1);
    assert_eq!(one.pixels, on(8).pixels);
}
