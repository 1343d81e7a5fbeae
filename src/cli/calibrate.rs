//! `aquatint calibrate --photo P --points control.csv [--focal-mm F --sensor-width-mm W]
//! [--json] -o camera.toml`: the camera of a photo from surveyed control points, with a
//! residual report, written as a `[camera]` block a scene can include
//! (`[camera] file = "camera.toml"`). docs/calibration.md explains the method and the
//! report.

use aquatint::budget::MemoryBudget;
use aquatint::camera::calibrate::{
    Calibration, CalibrationError, CalibrationOptions, ControlPoint, FocalLength, Method, calibrate,
};
use aquatint::load::load_control_points;
use aquatint::load::photo::{PhotoExif, photo_focal_px, read_photo_header};
use aquatint::messages::{cut, quote, short};
use aquatint::output::write_atomically;
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// The photo (PNG or JPEG). Its size fixes the image frame of the control points.
    #[arg(long)]
    photo: PathBuf,
    /// Control points: CSV with the header name,x,y,z,u,v (site metres; pixels from the
    /// photo's top-left corner, x right, y down).
    #[arg(long)]
    points: PathBuf,
    /// The lens's focal length in mm, with --sensor-width-mm: held fixed, and the pose
    /// alone is solved (4 points suffice, coplanar or not).
    #[arg(long, value_name = "F", requires = "sensor_width_mm")]
    focal_mm: Option<f64>,
    /// The sensor's width in mm (its long side), for --focal-mm. A photo the EXIF
    /// orientation turned a quarter has its height along that side.
    #[arg(long, value_name = "W", requires = "focal_mm")]
    sensor_width_mm: Option<f64>,
    /// The 35 mm-equivalent focal length instead (defined on the diagonal, 43.27 mm): held
    /// fixed like --focal-mm.
    #[arg(long, value_name = "F35", conflicts_with = "focal_mm")]
    focal_35mm: Option<f64>,
    /// Fit the principal point too (it otherwise stays at the image centre). Needs points
    /// spread over the frame and in depth.
    #[arg(long)]
    refine_principal_point: bool,
    /// Hold k1 at 0 (no radial distortion).
    #[arg(long)]
    no_k1: bool,
    /// A point whose leave-one-out error exceeds this (and 5σ of the others) is flagged as
    /// mis-clicked and left out [px].
    #[arg(long, value_name = "PX", default_value_t = 3.0)]
    outlier_px: f64,
    /// Print the result as JSON on stdout instead of the table.
    #[arg(long)]
    json: bool,
    /// Memory the run may use (e.g. 2GiB; default half of the machine's memory).
    #[arg(long, value_name = "SIZE")]
    memory_limit: Option<String>,
    /// Where to write the [camera] block (TOML).
    #[arg(short, long)]
    output: PathBuf,
}

/// The oriented photo's size (EXIF orientation applied, so that the control points' pixels
/// and the camera agree) and its EXIF tags, which give the starting focal length and which
/// side of the photo lay along the sensor's width. The photo's warnings (a non-sRGB profile,
/// unreadable EXIF) are printed.
fn photo_size_and_exif(
    path: &Path,
    budget: &MemoryBudget,
) -> anyhow::Result<((u32, u32), PhotoExif)> {
    // The header only: a calibration needs the size and the EXIF tags, not the pixels.
    let header = read_photo_header(path, budget)?;
    for warning in &header.warnings {
        eprintln!("warning: {warning}");
    }
    Ok(((header.width, header.height), header.exif))
}

/// Longest point name shown in the report's table and the camera file's header: the loader
/// allows 256 characters, which would make a table line unreadable.
const SHOWN_NAME_CHARS: usize = 32;

pub fn run(args: CalibrateArgs) -> anyhow::Result<()> {
    let budget = crate::cli::memory_budget(args.memory_limit.as_deref())?;
    let ((width, height), exif) = photo_size_and_exif(&args.photo, &budget)?;
    let points = load_control_points(&args.points, &budget)?;
    check_points_in_photo(&points, &args.photo, width, height)?;
    let positive = |name: &str, v: f64| {
        anyhow::ensure!(
            v.is_finite() && v > 0.0,
            "{name} {v}: must be a positive number"
        );
        Ok(v)
    };
    // The lens given on the command line goes through the same conversion as EXIF's
    // (load::photo::photo_focal_px): the real focal length over the side that lay along the
    // sensor's width (the oriented height after a quarter turn), or the 35 mm equivalent on
    // the diagonal.
    let given = |focal_mm: Option<f64>, focal_35mm_mm: Option<f64>| PhotoExif {
        focal_mm,
        focal_35mm_mm,
        ..exif.clone()
    };
    let focal = if let (Some(f), Some(w)) = (args.focal_mm, args.sensor_width_mm) {
        let (f, w) = (
            positive("--focal-mm", f)?,
            positive("--sensor-width-mm", w)?,
        );
        FocalLength::Known(
            photo_focal_px(&given(Some(f), None), width, height, Some(w)).ok_or_else(|| {
                anyhow::anyhow!(
                    "--focal-mm {f} with --sensor-width-mm {w}: no focal length in pixels"
                )
            })?,
        )
    } else if let Some(f35) = args.focal_35mm {
        let f35 = positive("--focal-35mm", f35)?;
        FocalLength::Known(
            photo_focal_px(&given(None, Some(f35)), width, height, None)
                .ok_or_else(|| anyhow::anyhow!("--focal-35mm {f35}: no focal length in pixels"))?,
        )
    } else if let Some(f) = photo_focal_px(&exif, width, height, None) {
        FocalLength::Guess(f)
    } else {
        FocalLength::Unknown
    };
    anyhow::ensure!(
        args.outlier_px.is_finite() && args.outlier_px > 0.0,
        "--outlier-px {}: must be a positive number of pixels",
        args.outlier_px
    );
    let options = CalibrationOptions {
        focal,
        refine_principal_point: args.refine_principal_point,
        refine_k1: !args.no_k1,
        outlier_threshold_px: args.outlier_px,
    };
    let cal = calibrate(&points, width, height, &options).map_err(|e| match e {
        // The size is the photo's, not the control points'.
        CalibrationError::ImageSize(..) => anyhow::anyhow!(
            "{}: the photo is {width}×{height} pixels; calibration needs 1 to {} per side",
            args.photo.display(),
            aquatint::camera::MAX_IMAGE_SIDE
        ),
        e => anyhow::anyhow!("{}: {e}", args.points.display()),
    })?;
    // Everything is formatted before anything is written, so that a report that cannot be
    // made leaves no camera file behind.
    let toml = camera_toml(&cal, &points, &args.photo, &args.points);
    let report = if args.json {
        format!(
            "{}\n",
            serde_json::to_string_pretty(&json_report(&cal, &points))?
        )
    } else {
        table(&cal, &points)
    };
    write_atomically(&args.output, |w| {
        w.write_all(toml.as_bytes()).map_err(|e| e.to_string())
    })?;
    print!("{report}");
    if !args.json {
        eprintln!("wrote {}", args.output.display());
    }
    Ok(())
}

/// Refuses control points clicked outside the photo: they were measured on another image
/// (a resized or cropped copy), and the fit would blame them for the photo's size.
fn check_points_in_photo(
    points: &[ControlPoint],
    photo: &Path,
    width: u32,
    height: u32,
) -> anyhow::Result<()> {
    let (w, h) = (f64::from(width), f64::from(height));
    if let Some(p) = points
        .iter()
        .find(|p| !(0.0..=w).contains(&p.pixel.x) || !(0.0..=h).contains(&p.pixel.y))
    {
        anyhow::bail!(
            "control point {} at pixel ({}, {}) lies outside the photo {}, which is \
             {width}×{height} pixels (after its EXIF orientation): were the points clicked \
             on another size of the photo?",
            quote(&p.name),
            short(p.pixel.x),
            short(p.pixel.y),
            photo.display()
        );
    }
    Ok(())
}

fn flagged_names<'p>(cal: &Calibration, points: &'p [ControlPoint]) -> Vec<&'p str> {
    cal.flagged
        .iter()
        .map(|f| points[f.index].name.as_str())
        .collect()
}

/// The flagged points' names, each cut to [`SHOWN_NAME_CHARS`], for the table and the
/// camera file's header.
fn shown_flagged_names(cal: &Calibration, points: &[ControlPoint]) -> String {
    flagged_names(cal, points)
        .iter()
        .map(|n| cut(n, SHOWN_NAME_CHARS))
        .collect::<Vec<_>>()
        .join(", ")
}

fn method_name(cal: &Calibration) -> String {
    match cal.method {
        Method::Dlt { initial_focal_px } => {
            format!(
                "normalised DLT (initial focal {initial_focal_px:.1} px), then Levenberg-Marquardt"
            )
        }
        Method::Pose { focal_px } => {
            format!("pose for the fixed focal length {focal_px:.1} px, then Levenberg-Marquardt")
        }
    }
}

/// The report as text: one line per point, then the summary.
fn table(cal: &Calibration, points: &[ControlPoint]) -> String {
    let mut out = String::new();
    // Names are cut, and the width counted in characters (as `{:<w$}` pads), so the width
    // stays a small number whatever the file holds.
    let names: Vec<String> = points
        .iter()
        .map(|p| cut(&p.name, SHOWN_NAME_CHARS))
        .collect();
    let name_width = names
        .iter()
        .map(|n| n.chars().count())
        .max()
        .unwrap_or(4)
        .max(5);
    out += &format!("{:<name_width$}  {:>12}  note\n", "point", "residual px");
    for (i, (name, r)) in names.iter().zip(&cal.residuals_px).enumerate() {
        let note = match cal.flagged.iter().find(|f| f.index == i) {
            Some(f) => format!(
                "FLAGGED: left out; {:.1} px from where the other points put it",
                f.leave_one_out_px
            ),
            None => String::new(),
        };
        let line = format!("{name:<name_width$}  {r:>12.3}  {note}");
        out += line.trim_end();
        out += "\n";
    }
    let p = &cal.parameters;
    let o = p.orientation();
    let used = points.len() - cal.flagged.len();
    out += &format!(
        "\nRMS {:.3} px, worst {:.3} px over {used} of {} points; flagged: {}\n",
        cal.rms_px,
        cal.max_px,
        points.len(),
        if cal.flagged.is_empty() {
            "none".to_owned()
        } else {
            shown_flagged_names(cal, points)
        }
    );
    out += &format!("method: {}\n", method_name(cal));
    out += &format!(
        "position_m [{:.3}, {:.3}, {:.3}]{}\n",
        p.position_m.x,
        p.position_m.y,
        p.position_m.z,
        cal.position_sigma_m
            .map(|s| format!("  ± [{:.3}, {:.3}, {:.3}] (1σ)", s.x, s.y, s.z))
            .unwrap_or_default()
    );
    out += &format!(
        "yaw {:.4}°, pitch {:.4}°, roll {:.4}°\n",
        o.yaw_deg, o.pitch_deg, o.roll_deg
    );
    out += &format!(
        "focal_px {:.2}{}{}\n",
        p.focal_px,
        cal.focal_sigma_px
            .map(|s| format!(" ± {s:.2} (1σ)"))
            .unwrap_or_default(),
        if cal.refined_focal {
            ""
        } else {
            " (held fixed)"
        }
    );
    out += &format!(
        "principal_point_px [{:.2}, {:.2}]{}\n",
        p.principal_point_px.x,
        p.principal_point_px.y,
        if cal.refined_principal_point {
            ""
        } else {
            " (held at the image centre)"
        }
    );
    out += &format!(
        "k1 {:.5}{}{}\n",
        p.lens.k1,
        cal.k1_sigma
            .map(|s| format!(" ± {s:.5} (1σ)"))
            .unwrap_or_default(),
        if cal.refined_k1 { "" } else { " (held)" }
    );
    for note in &cal.notes {
        out += &format!("note: {note}\n");
    }
    out
}

fn json_report(cal: &Calibration, points: &[ControlPoint]) -> serde_json::Value {
    let p = &cal.parameters;
    let o = p.orientation();
    serde_json::json!({
        "focal_px": p.focal_px,
        "principal_point_px": [p.principal_point_px.x, p.principal_point_px.y],
        "position_m": [p.position_m.x, p.position_m.y, p.position_m.z],
        "k1": p.lens.k1,
        "rms_px": cal.rms_px,
        "max_px": cal.max_px,
        "residuals_px": cal.residuals_px,
        "flagged": flagged_names(cal, points),
        "names": points.iter().map(|p| p.name.as_str()).collect::<Vec<_>>(),
        "yaw_deg": o.yaw_deg,
        "pitch_deg": o.pitch_deg,
        "roll_deg": o.roll_deg,
        "image_size_px": [p.width, p.height],
        "method": method_name(cal),
        "refined": {
            "focal": cal.refined_focal,
            "principal_point": cal.refined_principal_point,
            "k1": cal.refined_k1,
        },
        "sigma": {
            "position_m": cal.position_sigma_m.map(|s| [s.x, s.y, s.z]),
            "focal_px": cal.focal_sigma_px,
            "k1": cal.k1_sigma,
        },
        "flagged_leave_one_out_px": cal.flagged.iter().map(|f| f.leave_one_out_px).collect::<Vec<_>>(),
        "notes": cal.notes,
    })
}

/// The `[camera]` block, every number written in Rust's shortest round-trip form so the
/// scene reads back exactly the fitted values.
fn camera_toml(cal: &Calibration, points: &[ControlPoint], photo: &Path, csv: &Path) -> String {
    let p = &cal.parameters;
    let o = p.orientation();
    let mut out = String::new();
    out += &format!(
        "# Written by aquatint calibrate from {} ({} control points{}) for {} ({}×{} px).\n",
        csv.display(),
        points.len(),
        if cal.flagged.is_empty() {
            String::new()
        } else {
            format!(
                ", flagged and left out: {}",
                shown_flagged_names(cal, points)
            )
        },
        photo.display(),
        p.width,
        p.height
    );
    out += &format!(
        "# RMS residual {:.3} px, worst {:.3} px. yaw: bearing of the view clockwise from north;\n# pitch: above the horizontal; roll: clockwise about the view as seen from behind\n# (docs/calibration.md).\n",
        cal.rms_px, cal.max_px
    );
    out += "[camera]\n";
    out += &format!(
        "position_m = [{:?}, {:?}, {:?}]\n",
        p.position_m.x, p.position_m.y, p.position_m.z
    );
    out += &format!("yaw_deg = {:?}\n", o.yaw_deg);
    out += &format!("pitch_deg = {:?}\n", o.pitch_deg);
    out += &format!("roll_deg = {:?}\n", o.roll_deg);
    out += &format!("focal_px = {:?}\n", p.focal_px);
    out += &format!(
        "principal_point_px = [{:?}, {:?}]\n",
        p.principal_point_px.x, p.principal_point_px.y
    );
    out += &format!("k1 = {:?}\n", p.lens.k1);
    out += &format!("image_size_px = [{}, {}]\n", p.width, p.height);
    out
}
