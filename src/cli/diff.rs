//! `aquatint diff A B`: compares a test image B against a reference A, prints the metrics,
//! optionally writes a heat map, and answers with the exit code: 0 pass, 1 fail, 2 error.

use aquatint::diff::{self, CompareOptions, Comparison, HeatmapScale};
use aquatint::load::picture::{Encoding, read_picture_size, read_picture_within};
use aquatint::output::png::write_png;
use clap::{Args, ValueEnum};
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Metric {
    /// Root-mean-square difference over pixels and channels.
    Rmse,
    /// Peak signal-to-noise ratio in dB (peak 1 for PNG, the reference's largest value for EXR).
    Psnr,
    /// Largest difference in any channel of any pixel.
    Max,
    /// Mean FLIP (LDR for PNG, HDR for EXR).
    Flip,
    /// Mean CIEDE2000 (PNG only).
    De2000,
    /// Every metric.
    All,
}

#[derive(Args, Debug)]
pub struct DiffArgs {
    /// The reference image (PNG 8/16 bit, or EXR).
    reference: PathBuf,
    /// The image to test against it (same size and kind).
    test: PathBuf,
    /// Which metric to print, to test with --fail-above, and to draw with --heatmap.
    #[arg(long, value_enum, default_value_t = Metric::All)]
    metric: Metric,
    /// Fail when the chosen metric exceeds X (for psnr: when it falls below X dB). Needs one
    /// metric, not `all`.
    #[arg(long, value_name = "X")]
    fail_above: Option<f64>,
    /// Fail when more than P percent of the pixels differ by more than --pixel-tolerance.
    #[arg(long, value_name = "P", requires = "pixel_tolerance")]
    fail_percent: Option<f64>,
    /// A pixel differs when a channel differs by more than T (PNG: in [0, 1], so 1/255 is one
    /// 8-bit code; EXR: linear units).
    #[arg(long, value_name = "T", requires = "fail_percent")]
    pixel_tolerance: Option<f64>,
    /// Write a heat map of the chosen metric per pixel (PNG; FLIP for `all`).
    #[arg(long, value_name = "OUT.png")]
    heatmap: Option<PathBuf>,
    /// FLIP's viewing condition in pixels per degree (NVIDIA's default 67.02: a 0.7 m wide
    /// 3840-pixel monitor at 0.7 m).
    #[arg(long, default_value_t = diff::DEFAULT_PIXELS_PER_DEGREE)]
    ppd: f32,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Memory the comparison may use (e.g. 4GiB; default half of the machine's memory).
    #[arg(long, value_name = "SIZE")]
    memory_limit: Option<String>,
}

/// Full-scale value of the ΔE2000 heat map: a difference of 10 is clearly visible on any
/// display, so it saturates there.
const DE2000_HEATMAP_TOP: f32 = 10.0;

/// Runs the comparison; a problem with the inputs is exit code 2, after a message.
pub fn run(args: DiffArgs) -> ExitCode {
    match compare_and_report(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(2)
        }
    }
}

/// Compares, prints and writes the heat map; `Ok(pass)`.
fn compare_and_report(args: &DiffArgs) -> anyhow::Result<bool> {
    check_arguments(args)?;
    let budget = crate::cli::memory_budget(args.memory_limit.as_deref())?;
    // FLIP's filters have a work limit: known from the header, before anything is decoded.
    let (width, height) = read_picture_size(&args.reference, &budget)?;
    let flip_possible = diff::flip_fits(width, height, args.ppd);
    if args.metric == Metric::Flip && !flip_possible {
        anyhow::bail!(
            "{}: FLIP cannot compare {width} × {height} pixels at {} pixels per degree (its \
             filters are limited to 2^34 operations, about 28 million pixels at the default \
             67.02); compare a crop, lower --ppd, or use --metric rmse|psnr|max|de2000",
            args.reference.display(),
            args.ppd
        );
    }
    let a = read_picture_within(&args.reference, &budget)?;
    let b = read_picture_within(&args.test, &budget)?;
    // Only the metrics asked for: FLIP alone keeps several full-size planes.
    let flip = matches!(args.metric, Metric::All | Metric::Flip) && flip_possible;
    if args.metric == Metric::All && !flip_possible && !args.json {
        eprintln!(
            "note: FLIP is not computed: {width} × {height} pixels at {} pixels per degree is \
             beyond its filters' limit (about 28 million pixels at the default 67.02)",
            args.ppd
        );
    }
    let options = CompareOptions {
        pixel_tolerance: args.pixel_tolerance.unwrap_or(0.0),
        pixels_per_degree: args.ppd,
        flip,
        de2000: matches!(args.metric, Metric::All | Metric::De2000),
    };
    // The metrics' own buffers, and the heat map, before they are allocated.
    let heatmap_bytes = if args.heatmap.is_some() {
        u64::from(width) * u64::from(height) * 4
    } else {
        0
    };
    let _working = budget.reserve(
        || format!("comparing {width} × {height} pixels"),
        diff::working_bytes(width, height, &options) + heatmap_bytes,
    )?;
    let comparison = diff::compare(&a, &b, &options)?;
    if a.bits_per_channel != b.bits_per_channel && !args.json {
        eprintln!(
            "note: A has {} bits per channel, B {}: differences below one step of the coarser \
             one are quantisation",
            a.bits_per_channel, b.bits_per_channel
        );
    }
    if args.metric == Metric::De2000 && comparison.de2000.is_none() {
        anyhow::bail!(
            "--metric de2000: ΔE2000 is defined for display images (PNG); these are linear-light \
             EXRs, use flip, rmse, psnr or max"
        );
    }
    if args.metric == Metric::Psnr
        && args.fail_above.is_some()
        && comparison.exact.psnr_db.is_none()
        && comparison.exact.rmse > 0.0
    {
        anyhow::bail!(
            "--metric psnr: PSNR is undefined, the reference {} has no positive value to be its \
             peak; use rmse or max",
            args.reference.display()
        );
    }
    let verdict = verdict(args, &comparison);
    if let Some(path) = &args.heatmap {
        write_png(path, &heatmap(args.metric, &comparison))?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&to_json(args, &comparison, &verdict))?
        );
    } else {
        print_text(args, &comparison, &verdict);
    }
    Ok(verdict.pass)
}

fn check_arguments(args: &DiffArgs) -> anyhow::Result<()> {
    if args.fail_above.is_some() && args.metric == Metric::All {
        anyhow::bail!("--fail-above needs one metric: add --metric rmse|psnr|max|flip|de2000");
    }
    for (flag, value) in [
        ("--fail-above", args.fail_above),
        ("--fail-percent", args.fail_percent),
        ("--pixel-tolerance", args.pixel_tolerance),
    ] {
        if let Some(v) = value {
            anyhow::ensure!(v.is_finite(), "{flag} {v}: must be a finite number");
        }
    }
    if let Some(p) = args.fail_percent {
        anyhow::ensure!(
            (0.0..=100.0).contains(&p),
            "--fail-percent {p}: must lie in [0, 100]"
        );
    }
    if let Some(t) = args.pixel_tolerance {
        anyhow::ensure!(t >= 0.0, "--pixel-tolerance {t}: must be at least 0");
    }
    anyhow::ensure!(
        args.ppd.is_finite() && args.ppd > 0.0,
        "--ppd {}: must be a positive number",
        args.ppd
    );
    Ok(())
}

/// The value `--metric` names (PSNR of identical images is +∞).
fn metric_value(metric: Metric, c: &Comparison) -> Option<f64> {
    match metric {
        Metric::Rmse => Some(c.exact.rmse),
        Metric::Psnr => Some(c.exact.psnr_db.unwrap_or(f64::INFINITY)),
        Metric::Max => Some(c.exact.max_abs),
        Metric::Flip => Some(c.flip_mean),
        Metric::De2000 => c.de2000.as_ref().map(|(_, s)| s.mean),
        Metric::All => None,
    }
}

struct Verdict {
    pass: bool,
    /// One line per test applied, saying what was compared with what, and whether it passed.
    reasons: Vec<(bool, String)>,
}

/// Applies the criteria given; without any, the images must be identical.
fn verdict(args: &DiffArgs, c: &Comparison) -> Verdict {
    let mut reasons = Vec::new();
    let mut pass = true;
    if let (Some(limit), Some(value)) = (args.fail_above, metric_value(args.metric, c)) {
        let name = metric_name(args.metric);
        let ok = if args.metric == Metric::Psnr {
            value >= limit
        } else {
            value <= limit
        };
        let relation = match (args.metric == Metric::Psnr, ok) {
            (true, true) => ">=",
            (true, false) => "<",
            (false, true) => "<=",
            (false, false) => ">",
        };
        reasons.push((ok, format!("{name} {value:.6} {relation} {limit}")));
        pass &= ok;
    }
    if let Some(percent) = args.fail_percent {
        let ok = c.exact.percent_over_tolerance <= percent;
        reasons.push((
            ok,
            format!(
                "{:.4} % of pixels over tolerance {} {} {percent} %",
                c.exact.percent_over_tolerance,
                c.exact.pixel_tolerance,
                if ok { "<=" } else { ">" },
            ),
        ));
        pass &= ok;
    }
    if args.fail_above.is_none() && args.fail_percent.is_none() {
        let ok = c.exact.max_abs == 0.0;
        reasons.push((
            ok,
            if ok {
                "identical (no criterion given: any difference fails)".to_owned()
            } else {
                "the images differ (no criterion given: any difference fails)".to_owned()
            },
        ));
        pass &= ok;
    }
    Verdict { pass, reasons }
}

fn metric_name(metric: Metric) -> &'static str {
    match metric {
        Metric::Rmse => "rmse",
        Metric::Psnr => "psnr_db",
        Metric::Max => "max_abs",
        Metric::Flip => "flip_mean",
        Metric::De2000 => "de2000_mean",
        Metric::All => "all",
    }
}

fn heatmap(metric: Metric, c: &Comparison) -> aquatint::composite::DisplayImage {
    let exact = (
        &c.exact.per_pixel_max_abs,
        HeatmapScale::UpTo(c.exact.max_abs as f32),
    );
    let (values, scale) = match (metric, &c.de2000) {
        (Metric::De2000, Some((map, _))) => (map, HeatmapScale::UpTo(DE2000_HEATMAP_TOP)),
        (Metric::Rmse | Metric::Psnr | Metric::Max, _) => exact,
        // `all` draws FLIP, or the exact differences where FLIP was beyond its limit.
        _ if c.flip.is_empty() => exact,
        _ => (&c.flip, HeatmapScale::Unit),
    };
    diff::heatmap(c.width, c.height, values, scale)
}

fn print_text(args: &DiffArgs, c: &Comparison, verdict: &Verdict) {
    let show = |m: Metric| args.metric == Metric::All || args.metric == m;
    println!(
        "{} × {} pixels, {}",
        c.width,
        c.height,
        diff::encoding_name(c.encoding)
    );
    if show(Metric::Rmse) {
        println!("rmse        {:.6}", c.exact.rmse);
    }
    if show(Metric::Psnr) {
        match c.exact.psnr_db {
            Some(p) => println!("psnr        {p:.2} dB (peak {})", c.exact.peak),
            None if c.exact.rmse == 0.0 => println!("psnr        ∞ (identical)"),
            None => println!("psnr        undefined (the reference has no positive value)"),
        }
    }
    if show(Metric::Max) {
        let w = c.exact.worst_pixel;
        println!(
            "max |Δ|     {:.6} at pixel ({}, {})",
            c.exact.max_abs, w.x, w.y
        );
    }
    if show(Metric::Flip) && !c.flip_mean.is_nan() {
        let kind = match c.encoding {
            Encoding::DisplaySrgb => "LDR",
            Encoding::LinearLight => "HDR",
        };
        println!(
            "FLIP mean   {:.6} ({kind}-FLIP, {} ppd)",
            c.flip_mean, args.ppd
        );
    }
    if let (true, Some((_, s))) = (show(Metric::De2000), &c.de2000) {
        println!(
            "ΔE2000      mean {:.4}, p95 {:.4}, max {:.4}",
            s.mean, s.p95, s.max
        );
    }
    println!(
        "over tol.   {:.4} % of pixels differ by more than {}",
        c.exact.percent_over_tolerance, c.exact.pixel_tolerance
    );
    for (ok, reason) in &verdict.reasons {
        println!("{}: {reason}", if *ok { "pass" } else { "fail" });
    }
    println!("{}", if verdict.pass { "PASS" } else { "FAIL" });
}

fn to_json(args: &DiffArgs, c: &Comparison, verdict: &Verdict) -> serde_json::Value {
    let de = c.de2000.as_ref().map(|(_, s)| s);
    json!({
        "inputs": {
            "reference": args.reference,
            "test": args.test,
            "metric": metric_name(args.metric),
            "fail_above": args.fail_above,
            "fail_percent": args.fail_percent,
            "pixel_tolerance": c.exact.pixel_tolerance,
            "ppd": args.ppd,
        },
        "width": c.width,
        "height": c.height,
        "encoding": match c.encoding {
            Encoding::DisplaySrgb => "display-srgb",
            Encoding::LinearLight => "linear-light",
        },
        "units": {
            "rmse": "image values: encoded [0, 1] for PNG, linear for EXR",
            "psnr_db": "dB against psnr_peak; null when the images are identical, or when an EXR reference has no positive value",
            "flip_mean": "FLIP in [0, 1]",
            "de2000": "CIEDE2000; null for EXR",
            "percent_over_tolerance": "percent of pixels",
        },
        "rmse": c.exact.rmse,
        "psnr_db": c.exact.psnr_db,
        "psnr_peak": c.exact.peak,
        "max_abs": c.exact.max_abs,
        "flip_mean": (!c.flip_mean.is_nan()).then_some(c.flip_mean),
        "de2000_mean": de.map(|s| s.mean),
        "de2000_p95": de.map(|s| s.p95),
        "de2000_max": de.map(|s| s.max),
        "percent_over_tolerance": c.exact.percent_over_tolerance,
        "worst_pixel": {
            "x": c.exact.worst_pixel.x,
            "y": c.exact.worst_pixel.y,
            "max_abs": c.exact.worst_pixel.max_abs,
        },
        "criteria": verdict
            .reasons
            .iter()
            .map(|(ok, reason)| json!({"pass": ok, "test": reason}))
            .collect::<Vec<_>>(),
        "pass": verdict.pass,
    })
}
