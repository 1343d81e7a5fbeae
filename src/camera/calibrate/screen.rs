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
//!
//! Refitting once per point made the screening quadratic (10 000 points took over a minute),
//! so the points are first *ranked* in closed form: one Gauss–Newton step from the full fit
//! without point i moves its residual r_i to (I − H_ii)⁻¹ r_i, H_ii = J_i (JᵀJ)⁻¹ J_iᵀ the
//! point's 2×2 block of the hat matrix (the deletion formula of linear least squares, Cook &
//! Weisberg, *Residuals and Influence in Regression*, 1982, §2.2; for a nonlinear fit it is
//! the linearisation at the solution). That costs one Jacobian for all points. Only the
//! [`CANDIDATES`] points ranked worst are then refitted exactly, as before, and the decision
//! and the reported error come from those refits, so the screening's answer is the exact
//! leave-one-out one whenever the worst point is among the candidates. A point the
//! linearisation cannot judge (leverage near 1, behind the camera) ranks as infinitely bad,
//! so it is always refitted rather than missed.

use super::estimate::Estimate;
use super::linalg::inverse;
use super::refine::{Free, Refined, jacobian, refine, residuals};
use glam::{DVec2, DVec3};

/// How many of the points the closed form ranks worst are refitted exactly per round. The
/// linearised ranking puts a mis-clicked point first by a wide margin (its error is many σ,
/// the others' are noise), so a handful covers any disagreement among the worst few.
pub const CANDIDATES: usize = 8;

/// A point taken out, with its leave-one-out error [px].
#[derive(Clone, Debug, PartialEq)]
pub struct Flag {
    pub index: usize,
    pub leave_one_out_px: f64,
}

/// Most points the screening flags. Each flag is a round of refits over all the points; a
/// survey with more mis-clicks than this needs cleaning by hand, and the rest of its errors
/// show in the residual table.
pub const MAX_FLAGGED: usize = 50;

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
    while active.len() > min_points && 2 * (active.len() - 1) >= p + 2 && flags.len() < MAX_FLAGGED
    {
        let s: Vec<DVec3> = active.iter().map(|&j| site[j]).collect();
        let x: Vec<DVec2> = active.iter().map(|&j| pixels[j]).collect();
        let predicted = predicted_leave_one_out_px(&current.estimate, &s, &x, free, scale_m);
        // The candidates in input order, so that an exact tie goes to the first point, as
        // when every point was refitted.
        let mut candidates: Vec<usize> = (0..active.len()).collect();
        if candidates.len() > CANDIDATES {
            candidates.select_nth_unstable_by(CANDIDATES - 1, |&a, &b| {
                predicted[b].total_cmp(&predicted[a])
            });
            candidates.truncate(CANDIDATES);
            candidates.sort_unstable();
        }
        let mut worst: Option<(f64, f64, usize, Refined)> = None;
        for k in candidates {
            let i = active[k];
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

/// Each point's leave-one-out error [px] predicted in closed form from the fit `e` of all
/// of `site`/`pixels`: |(I − H_ii)⁻¹ r_i| (see the module's notes); infinite where the
/// linearisation cannot tell.
pub fn predicted_leave_one_out_px(
    e: &Estimate,
    site: &[DVec3],
    pixels: &[DVec2],
    free: Free,
    scale_m: f64,
) -> Vec<f64> {
    let n = site.len();
    let m = free.count();
    let jac = jacobian(e, site, pixels, free, scale_m);
    let mut r = Vec::with_capacity(2 * n);
    residuals(e, site, pixels, &mut r);
    let mut jtj = super::linalg::Square::zeros(m);
    for a in 0..m {
        for b in a..m {
            let v: f64 = jac[a].iter().zip(&jac[b]).map(|(x, y)| x * y).sum();
            *jtj.at_mut(a, b) = v;
            *jtj.at_mut(b, a) = v;
        }
    }
    let Some(inv) = inverse(&jtj) else {
        return vec![f64::INFINITY; n];
    };
    (0..n)
        .map(|i| {
            // J_i: the point's two rows (u, v), one column per parameter.
            let row = |c: usize| -> Vec<f64> { (0..m).map(|a| jac[a][2 * i + c]).collect() };
            let (ju, jv) = (row(0), row(1));
            let quad = |x: &[f64], y: &[f64]| -> f64 {
                x.iter()
                    .enumerate()
                    .map(|(a, xa)| {
                        xa * y
                            .iter()
                            .enumerate()
                            .map(|(b, yb)| inv.at(a, b) * yb)
                            .sum::<f64>()
                    })
                    .sum()
            };
            let (huu, huv, hvv) = (quad(&ju, &ju), quad(&ju, &jv), quad(&jv, &jv));
            // (I − H_ii)⁻¹ r_i for the symmetric 2×2 I − H_ii.
            let (a, b, d) = (1.0 - huu, -huv, 1.0 - hvv);
            let det = a * d - b * b;
            // NaN too: a Jacobian that is not finite cannot rank the point.
            if det.is_nan() || det <= 1e-12 {
                return f64::INFINITY;
            }
            let (ru, rv) = (r[2 * i], r[2 * i + 1]);
            let eu = (d * ru - b * rv) / det;
            let ev = (a * rv - b * ru) / det;
            let error = eu.hypot(ev);
            if error.is_finite() {
                error
            } else {
                f64::INFINITY
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::YawPitchRoll;

    /// 40 points seen by a known camera with deterministic sub-pixel noise, point 5 moved
    /// by 30 px.
    fn problem() -> (Estimate, Vec<DVec3>, Vec<DVec2>) {
        let truth = Estimate {
            camera_from_site: YawPitchRoll {
                yaw_deg: 30.0,
                pitch_deg: -5.0,
                roll_deg: 1.0,
            }
            .camera_from_site(),
            position: DVec3::new(-20.0, -90.0, 8.0),
            focal_px: 1000.0,
            principal_point_px: DVec2::new(640.0, 360.0),
            k1: 0.0,
        };
        let noise = |k: usize| ((k as f64 * 12.9898).sin() * 43758.5453).rem_euclid(1.0) - 0.5;
        let (mut site, mut pixels) = (Vec::new(), Vec::new());
        for i in 0..40 {
            let (u, v, z) = (
                60.0 + 1160.0 * (0.5 + noise(3 * i)),
                40.0 + 640.0 * (0.5 + noise(3 * i + 1)),
                50.0 + 150.0 * (0.5 + noise(3 * i + 2)),
            );
            let c = DVec3::new((u - 640.0) / 1000.0 * z, (v - 360.0) / 1000.0 * z, z);
            let p = truth.camera_from_site.transpose() * c + truth.position;
            let mut click =
                truth.project(p).unwrap() + DVec2::new(noise(100 + 2 * i), noise(101 + 2 * i));
            if i == 5 {
                click.x += 30.0;
            }
            site.push(p);
            pixels.push(click);
        }
        (truth, site, pixels)
    }

    #[test]
    fn the_closed_form_matches_exact_refits_and_ranks_the_misclick_first() {
        let (truth, site, pixels) = problem();
        let free = Free {
            focal: true,
            principal_point: false,
            k1: false,
        };
        let full = refine(&truth, &site, &pixels, free, 100.0);
        let predicted = predicted_leave_one_out_px(&full.estimate, &site, &pixels, free, 100.0);
        for i in 0..site.len() {
            let s: Vec<DVec3> = (0..site.len())
                .filter(|&j| j != i)
                .map(|j| site[j])
                .collect();
            let x: Vec<DVec2> = (0..site.len())
                .filter(|&j| j != i)
                .map(|j| pixels[j])
                .collect();
            let refit = refine(&full.estimate, &s, &x, free, 100.0);
            let exact = leave_one_out_error(&refit.estimate, site[i], pixels[i]);
            // One Gauss–Newton step is exact to second order in the refit's step: well
            // within 2 % (or 0.02 px for the good points' sub-pixel errors).
            assert!(
                (predicted[i] - exact).abs() <= 0.02 * exact + 0.02,
                "point {i}: predicted {} px, exact {exact} px",
                predicted[i]
            );
        }
        let worst = (0..site.len())
            .max_by(|&a, &b| predicted[a].total_cmp(&predicted[b]))
            .unwrap();
        assert_eq!(worst, 5);
        assert!(predicted[5] > 25.0, "{}", predicted[5]);
    }

    #[test]
    fn the_misclick_is_flagged_with_its_exact_error() {
        let (truth, site, pixels) = problem();
        let free = Free {
            focal: true,
            principal_point: false,
            k1: false,
        };
        let full = refine(&truth, &site, &pixels, free, 100.0);
        let screened = screen(full, &site, &pixels, free, 100.0, 3.0, 6);
        assert_eq!(screened.flags.len(), 1);
        assert_eq!(screened.flags[0].index, 5);
        let s: Vec<DVec3> = (0..40).filter(|&j| j != 5).map(|j| site[j]).collect();
        let x: Vec<DVec2> = (0..40).filter(|&j| j != 5).map(|j| pixels[j]).collect();
        let start = refine(&truth, &site, &pixels, free, 100.0);
        let refit = refine(&start.estimate, &s, &x, free, 100.0);
        assert_eq!(
            screened.flags[0].leave_one_out_px,
            leave_one_out_error(&refit.estimate, site[5], pixels[5])
        );
    }
}
