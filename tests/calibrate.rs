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
    while out.len() < n {
        let pixel = DVec2::new(
            rng.random_range(40.0..WIDTH as f64 - 40.0),
            rng.random_range(40.0..HEIGHT as f64 - 40.0),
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
