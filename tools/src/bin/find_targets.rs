//! Measures survey target boards in a photo: the pixel centroid of every saturated-magenta
//! board, paired with the surveyed coordinates of `targets.csv`, written as the control points
//! `aquatint calibrate` reads (`name,x,y,z,u,v`):
//! `cargo run -p aquatint-tools --bin find_targets -- PHOTO.png TARGETS.csv CONTROL.csv`.
//!
//! What a person would do by clicking, done by the image so that the surveyed example
//! (scenes/survey/) measures its control points instead of copying them from the true camera:
//!
//! * A pixel belongs to a board where its linear-light magenta excess min(R, B) − G exceeds
//!   0.05 (sky, water, grass and sand all have G ≥ min(R, B)); 4-connected pixels form one
//!   board, and blobs under 6 pixels are dropped as noise.
//! * The centroid weights each pixel's centre by its excess, so an edge pixel the board only
//!   partly covers counts for about its coverage: the board's centre to a fraction of a pixel
//!   (a board is about 12 pixels wide; its centre projects to the blob's centroid up to the
//!   perspective foreshortening of a flat square, far below a pixel at these sizes).
//! * A board's mirror image in calm water lies straight below it (same column, lower down)
//!   and has its width: a blob with another blob above it, within half a board's width
//!   across and of a width within a quarter of the wider one, is a reflection and is dropped, as a
//!   person clicking the boards would ignore it.
//! * Boards are paired with the names of `targets.csv` in the order the file gives them: left
//!   to right in the photo, as the surveyor's sketch numbers them. A different count of boards
//!   found and surveyed is an error, naming both.

use anyhow::{Context, bail};
use aquatint::load::picture::read_picture;
use aquatint::srgb;
use std::fmt::Write as _;
use std::path::Path;

const MIN_EXCESS: f32 = 0.05;
const MIN_PIXELS: usize = 6;

#[derive(Clone, Copy)]
struct Blob {
    u: f64,
    v: f64,
    pixels: usize,
    /// Columns spanned [px].
    width: usize,
}

/// Whether `blob` lies straight below another of `blobs` of its width: the water's mirror
/// image of that board.
fn is_reflection(blob: &Blob, blobs: &[Blob]) -> bool {
    blobs.iter().any(|other| {
        let (wa, wb) = (other.width as f64, blob.width as f64);
        other.v < blob.v
            && (other.u - blob.u).abs() < 0.5 * wa.max(wb)
            && (wa - wb).abs() <= 0.25 * wa.max(wb)
    })
}

fn magenta_excess(rgb: [f32; 3]) -> f32 {
    let [r, g, b] = rgb.map(srgb::decode);
    r.min(b) - g
}

fn find_blobs(width: usize, height: usize, excess: &[f32]) -> Vec<Blob> {
    let mut seen = vec![false; excess.len()];
    let mut blobs = Vec::new();
    for start in 0..excess.len() {
        if seen[start] || excess[start] <= MIN_EXCESS {
            continue;
        }
        let (mut sum_w, mut sum_u, mut sum_v, mut pixels) = (0.0f64, 0.0f64, 0.0f64, 0usize);
        let (mut min_x, mut max_x) = (usize::MAX, 0usize);
        let mut stack = vec![start];
        seen[start] = true;
        while let Some(i) = stack.pop() {
            let (x, y) = (i % width, i / width);
            (min_x, max_x) = (min_x.min(x), max_x.max(x));
            let w = excess[i] as f64;
            sum_w += w;
            sum_u += w * (x as f64 + 0.5);
            sum_v += w * (y as f64 + 0.5);
            pixels += 1;
            let mut visit = |j: usize| {
                if !seen[j] && excess[j] > MIN_EXCESS {
                    seen[j] = true;
                    stack.push(j);
                }
            };
            if x > 0 {
                visit(i - 1);
            }
            if x + 1 < width {
                visit(i + 1);
            }
            if y > 0 {
                visit(i - width);
            }
            if y + 1 < height {
                visit(i + width);
            }
        }
        if pixels >= MIN_PIXELS {
            blobs.push(Blob {
                u: sum_u / sum_w,
                v: sum_v / sum_w,
                pixels,
                width: max_x - min_x + 1,
            });
        }
    }
    blobs
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let [_, photo, targets, out] = args.as_slice() else {
        bail!("usage: find_targets PHOTO.png TARGETS.csv CONTROL.csv");
    };
    let picture = read_picture(Path::new(photo)).with_context(|| format!("reading {photo}"))?;
    let (width, height) = (picture.width as usize, picture.height as usize);
    let excess: Vec<f32> = picture.rgb.iter().map(|&p| magenta_excess(p)).collect();
    let found = find_blobs(width, height, &excess);
    let reflections = found.iter().filter(|b| is_reflection(b, &found)).count();
    let mut blobs: Vec<Blob> = found
        .iter()
        .filter(|b| !is_reflection(b, &found))
        .copied()
        .collect();
    blobs.sort_by(|a, b| a.u.total_cmp(&b.u));
    eprintln!(
        "{photo}: {} boards, {reflections} reflections dropped",
        blobs.len()
    );

    let text = std::fs::read_to_string(targets).with_context(|| format!("reading {targets}"))?;
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, header)) if header.trim() == "name,x,y,z" => {}
        _ => bail!("{targets}: line 1: the header must be `name,x,y,z`"),
    }
    let surveyed: Vec<(usize, &str)> = lines
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, l)| (n + 1, l.trim()))
        .collect();
    if surveyed.len() != blobs.len() {
        bail!(
            "{photo}: found {} boards, but {targets} surveys {}",
            blobs.len(),
            surveyed.len()
        );
    }
    let mut csv = String::from("name,x,y,z,u,v\n");
    for ((line, row), blob) in surveyed.iter().zip(&blobs) {
        let fields: Vec<&str> = row.split(',').collect();
        if fields.len() != 4 {
            bail!("{targets}: line {line}: expected name,x,y,z");
        }
        writeln!(
            csv,
            "{},{},{},{},{:.3},{:.3}",
            fields[0], fields[1], fields[2], fields[3], blob.u, blob.v
        )?;
        eprintln!(
            "{:>4}: ({:8.3}, {:8.3}) px, {} pixels",
            fields[0], blob.u, blob.v, blob.pixels
        );
    }
    aquatint::output::write_atomically(Path::new(out), |file| {
        use std::io::Write;
        file.write_all(csv.as_bytes()).map_err(|e| e.to_string())
    })
    .with_context(|| format!("writing {out}"))?;
    eprintln!("{out}: {} control points", blobs.len());
    Ok(())
}
