//! Measures the sea horizon in a photo and the camera pitch and roll it implies, for a photo
//! without a surveyed camera (the kodim16 montage example, docs/montage-examples.md):
//! `cargo run -p aquatint-tools --bin horizon_line -- PHOTO X0 X1 Y0 Y1 FOCAL_PX HEIGHT_M`.
//!
//! In each column x of [X0, X1) the horizon is the row in [Y0, Y1) where the luminance falls
//! most steeply from sky to sea, refined to a fraction of a pixel by a parabola through the
//! steepest step and its neighbours. A least-squares line v = a + b (u − c_x) through those
//! rows gives, for a camera of focal length FOCAL_PX with the principal point at the image
//! centre (c_x, c_y):
//!
//! * roll = −atan(b): the horizon rises to the right (b < 0) when the camera's right side
//!   tips down;
//! * pitch = atan((v_c − c_y)/f) − dip, v_c the horizon's row at the centre column (rotated
//!   back by the roll), dip = √(2h/R) the angle the sea horizon lies below the horizontal for
//!   an eye HEIGHT_M above the water (R = 6 371 km; refraction ignored, under 0.01° here).
//!
//! Positive pitch looks up, as in the scene's calibrated `[camera]`; roll as there.
//! The residual rms of the line says whether the columns saw a clean horizon.

use anyhow::{Context, bail};
use aquatint::load::picture::read_picture;

const EARTH_RADIUS_M: f64 = 6_371_000.0;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 8 {
        bail!("usage: horizon_line PHOTO X0 X1 Y0 Y1 FOCAL_PX HEIGHT_M");
    }
    let number = |i: usize| -> anyhow::Result<f64> {
        args[i]
            .parse::<f64>()
            .with_context(|| format!("argument {i}: `{}` is not a number", args[i]))
    };
    let picture = read_picture(std::path::Path::new(&args[1]))
        .with_context(|| format!("reading {}", args[1]))?;
    let pixel = |i: usize| -> anyhow::Result<usize> {
        args[i]
            .parse::<usize>()
            .with_context(|| format!("argument {i}: `{}` is not a pixel index", args[i]))
    };
    let (x0, x1, y0, y1) = (pixel(2)?, pixel(3)?, pixel(4)?, pixel(5)?);
    let (focal_px, height_m) = (number(6)?, number(7)?);
    let (width, height) = (picture.width as usize, picture.height as usize);
    if !(x0 < x1 && x1 <= width && y0 < height && y0 + 3 <= y1 && y1 <= height) {
        bail!("the window [{x0}, {x1}) × [{y0}, {y1}) must lie inside the {width}×{height} photo");
    }
    let luminance = |x: usize, y: usize| {
        let [r, g, b] = picture.rgb[y * width + x].map(aquatint::srgb::decode);
        0.2126 * r as f64 + 0.7152 * g as f64 + 0.0722 * b as f64
    };
    let mut points = Vec::new();
    for x in x0..x1 {
        // step[k]: the fall from row y0+k to y0+k+1, placed at y0 + k + 1 (the boundary
        // between the two pixel rows).
        let steps: Vec<f64> = (y0..y1 - 1)
            .map(|y| luminance(x, y) - luminance(x, y + 1))
            .collect();
        let (k, _) = steps
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("the window has at least three rows");
        if k == 0 || k + 1 == steps.len() {
            continue;
        }
        let (a, b, c) = (steps[k - 1], steps[k], steps[k + 1]);
        let denominator = a - 2.0 * b + c;
        let offset = if denominator.abs() > 1e-12 {
            0.5 * (a - c) / denominator
        } else {
            0.0
        };
        points.push((x as f64 + 0.5, (y0 + k + 1) as f64 + offset));
    }
    if points.len() < 2 {
        bail!("no horizon found in the window");
    }
    let (cx, cy) = (0.5 * width as f64, 0.5 * height as f64);
    let n = points.len() as f64;
    let mean_u = points.iter().map(|p| p.0 - cx).sum::<f64>() / n;
    let mean_v = points.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut suv, mut suu) = (0.0, 0.0);
    for &(u, v) in &points {
        suv += (u - cx - mean_u) * (v - mean_v);
        suu += (u - cx - mean_u).powi(2);
    }
    let slope = suv / suu;
    let intercept = mean_v - slope * mean_u;
    let rms = (points
        .iter()
        .map(|&(u, v)| (v - intercept - slope * (u - cx)).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let roll = -slope.atan();
    // The horizon's distance below the centre, measured perpendicular to the tilted line.
    let offset_px = (intercept - cy) * roll.cos();
    let dip = (2.0 * height_m / EARTH_RADIUS_M).sqrt();
    let pitch = (offset_px / focal_px).atan() - dip;
    println!("columns     {} of {}..{}", points.len(), x0, x1);
    println!("line        v = {intercept:.3} + {slope:.6} (u − {cx})  (rms {rms:.3} px)");
    println!(
        "dip         {:.4}° for an eye {height_m} m above the sea",
        dip.to_degrees()
    );
    println!("roll_deg    {:.3}", roll.to_degrees());
    println!("pitch_deg   {:.3}", pitch.to_degrees());
    Ok(())
}
