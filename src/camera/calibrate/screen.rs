//! Screening for a mis-clicked control point by leave-one-out: each point in turn is left
//! out, the camera refitted on the others, and the point's distance from where that camera
//! puts it measured. A good point lands near its click; a mis-clicked one lands far from it,
//! and, unlike its residual in the full fit, this distance is not shrunk by the point
//! pulling the camera toward itself.
//!
//! The point with the largest leave-one-out error is flagged when that error exceeds both
//! the threshold in pixels and 5 σ̂, σ̂ the residual standard deviation per coordinate of
//! the refit (σ̂² = Σr² / (2m − p) over its m points and p parameters): for Gaussian click
//! noise the length of a 2-D error exceeds 5σ with probability e^(−12.5) ≈ 4·10⁻⁶. It is
//! then dropped, and the screening repeats while enough points remain.

use super::estimate::Estimate;
use super::refine::{Free, Refined, refine};
use glam::{DVec2, DVec3};

/// A point taken out, with its leave-one-out error [px].
#[derive(Clone, Debug, PartialEq)]
pub struct Flag {
    pub index: usize,
    pub leave_one_out_px: f64,
}

pub struct Screened {
    pub refined: Refined,
    pub flags: Vec<Flag>,
}

/// Screens `site`/`pixels` starting from the fit `start` of all of them; keeps at least
/// `min_points` and two spare equations.
pub fn screen(
    start: Refined,
    site: &[DVec3],
    pixels: &[DVec2],
    free: Free,
    scale_m: f64,
    threshold_px: f64,
    min_points: usize,
) -> Screened {
    let mut active: Vec<usize> = (0..site.len()).collect();
    let mut current = start;
    let mut flags = Vec::new();
    let p = free.count();
    while active.len() > min_points && 2 * (active.len() - 1) >= p + 2 {
        let mut worst: Option<(f64, f64, usize, Refined)> = None;
        for (k, &i) in active.iter().enumerate() {
            let others: Vec<usize> = active.iter().copied().filter(|&j| j != i).collect();
            let s: Vec<DVec3> = others.iter().map(|&j| site[j]).collect();
            let x: Vec<DVec2> = others.iter().map(|&j| pixels[j]).collect();
            let refit = refine(&current.estimate, &s, &x, free, scale_m);
            let error = leave_one_out_error(&refit.estimate, site[i], pixels[i]);
            let ssr: f64 = s
                .iter()
                .zip(&x)
                .map(|(a, b)| leave_one_out_error(&refit.estimate, *a, *b).powi(2))
                .sum();
            let sigma = (ssr / (2 * others.len() - p) as f64).sqrt();
            if worst.as_ref().is_none_or(|w| error > w.0) {
                worst = Some((error, sigma, k, refit));
            }
        }
        let Some((error, sigma, k, refit)) = worst else {
            break;
        };
        if !(error > threshold_px && error > 5.0 * sigma) {
            break;
        }
        flags.push(Flag {
            index: active.remove(k),
            leave_one_out_px: error,
        });
        current = refit;
    }
    Screened {
        refined: current,
        flags,
    }
}

fn leave_one_out_error(e: &Estimate, site: DVec3, pixel: DVec2) -> f64 {
    e.project(site)
        .map_or(f64::INFINITY, |q| (q - pixel).length())
}
