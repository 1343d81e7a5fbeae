//! Levenberg–Marquardt refinement of the reprojection error (Hartley & Zisserman §A6.2;
//! Marquardt's scaling of the damping by diag(JᵀJ), so the step does not depend on the
//! units of the parameters).
//!
//! The residuals are the 2n pixel differences projected − measured. The parameters are an
//! axis-angle increment δω of the rotation (R ← exp([δω]×) R, so there is no singularity of
//! a global angle set), the position, and, each when asked for, the focal length, the
//! principal point and k1. The Jacobian is by central differences: the problems are small
//! (≤ 10 parameters), and a difference quotient cannot disagree with the projection it
//! differentiates.

use super::estimate::{Estimate, orthonormalised, rotation_from_axis_angle};
use super::linalg::{Square, inverse, solve};
use glam::{DVec2, DVec3};

/// Which intrinsics the refinement may change (the pose always moves).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Free {
    pub focal: bool,
    pub principal_point: bool,
    pub k1: bool,
}

impl Free {
    pub fn count(&self) -> usize {
        6 + self.focal as usize + 2 * self.principal_point as usize + self.k1 as usize
    }
}

/// The refined estimate and the covariance of its parameters, from σ̂² (JᵀJ)⁻¹ with σ̂² the
/// residual variance per coordinate; `None` when there are no spare equations.
pub struct Refined {
    pub estimate: Estimate,
    /// Standard deviations: position (x, y, z) [m], then focal [px] when free.
    pub position_sigma_m: Option<DVec3>,
    pub focal_sigma_px: Option<f64>,
    pub k1_sigma: Option<f64>,
}

/// A residual for a point behind the camera: large, so a step that puts one there is
/// rejected.
const BEHIND_PX: f64 = 1e6;

/// The 2n residuals projected − measured, (u, v) per point, into `out`.
pub(super) fn residuals(e: &Estimate, site: &[DVec3], pixels: &[DVec2], out: &mut Vec<f64>) {
    out.clear();
    for (p, px) in site.iter().zip(pixels) {
        match e.project(*p) {
            Some(q) => {
                out.push(q.x - px.x);
                out.push(q.y - px.y);
            }
            None => {
                out.push(BEHIND_PX);
                out.push(BEHIND_PX);
            }
        }
    }
}

fn apply(e: &Estimate, free: Free, delta: &[f64]) -> Estimate {
    let mut out = *e;
    out.camera_from_site = orthonormalised(
        rotation_from_axis_angle(DVec3::new(delta[0], delta[1], delta[2])) * e.camera_from_site,
    );
    out.position += DVec3::new(delta[3], delta[4], delta[5]);
    let mut k = 6;
    if free.focal {
        out.focal_px += delta[k];
        k += 1;
    }
    if free.principal_point {
        out.principal_point_px += DVec2::new(delta[k], delta[k + 1]);
        k += 2;
    }
    if free.k1 {
        out.k1 += delta[k];
    }
    out
}

/// Step sizes of the difference quotients, one per parameter.
fn steps(e: &Estimate, free: Free, scale_m: f64) -> Vec<f64> {
    let mut h = vec![1e-6; 3];
    h.extend([1e-6 * scale_m; 3]);
    if free.focal {
        h.push(1e-6 * e.focal_px);
    }
    if free.principal_point {
        h.extend([1e-4; 2]);
    }
    if free.k1 {
        h.push(1e-6);
    }
    h
}

/// The Jacobian of the residuals at `e` by central differences, as one row of 2n partial
/// derivatives per free parameter (the layout [`apply`] reads its increments in).
pub(super) fn jacobian(
    e: &Estimate,
    site: &[DVec3],
    pixels: &[DVec2],
    free: Free,
    scale_m: f64,
) -> Vec<Vec<f64>> {
    let mut jac = vec![vec![0.0; 2 * site.len()]; free.count()];
    jacobian_into(
        e,
        site,
        pixels,
        free,
        scale_m,
        &mut jac,
        (&mut Vec::new(), &mut Vec::new()),
    );
    jac
}

/// [`jacobian`] into `jac`, with scratch space for the two displaced residual vectors.
fn jacobian_into(
    e: &Estimate,
    site: &[DVec3],
    pixels: &[DVec2],
    free: Free,
    scale_m: f64,
    jac: &mut [Vec<f64>],
    (plus, minus): (&mut Vec<f64>, &mut Vec<f64>),
) {
    let m = free.count();
    let h = steps(e, free, scale_m);
    for j in 0..m {
        let mut d = vec![0.0; m];
        d[j] = h[j];
        residuals(&apply(e, free, &d), site, pixels, plus);
        d[j] = -h[j];
        residuals(&apply(e, free, &d), site, pixels, minus);
        for (k, out) in jac[j].iter_mut().enumerate() {
            *out = (plus[k] - minus[k]) / (2.0 * h[j]);
        }
    }
}

/// Refines `start` on the (centred) points; `scale_m` is their spread, for step sizes.
pub fn refine(
    start: &Estimate,
    site: &[DVec3],
    pixels: &[DVec2],
    free: Free,
    scale_m: f64,
) -> Refined {
    let m = free.count();
    let mut e = *start;
    let mut r = Vec::new();
    residuals(&e, site, pixels, &mut r);
    let mut cost: f64 = r.iter().map(|x| x * x).sum();
    let mut lambda = 1e-3;
    let mut jac = vec![vec![0.0; 2 * site.len()]; m];
    let (mut plus, mut minus) = (Vec::new(), Vec::new());
    for _ in 0..200 {
        jacobian_into(
            &e,
            site,
            pixels,
            free,
            scale_m,
            &mut jac,
            (&mut plus, &mut minus),
        );
        let jtj = normal_matrix(&jac);
        let jtr: Vec<f64> = jac
            .iter()
            .map(|row| row.iter().zip(&r).map(|(x, y)| x * y).sum())
            .collect();
        let mut improved = false;
        for _ in 0..30 {
            let mut damped = jtj.clone();
            for a in 0..m {
                *damped.at_mut(a, a) += lambda * jtj.at(a, a).max(1e-12);
            }
            let Some(step) = solve(&damped, &jtr.iter().map(|v| -v).collect::<Vec<_>>()) else {
                lambda *= 10.0;
                continue;
            };
            let candidate = apply(&e, free, &step);
            let mut rc = Vec::new();
            residuals(&candidate, site, pixels, &mut rc);
            let c: f64 = rc.iter().map(|x| x * x).sum();
            if c < cost {
                let relative = (cost - c) / cost.max(1e-300);
                e = candidate;
                r = rc;
                cost = c;
                lambda = (lambda / 10.0).max(1e-12);
                improved = relative > 1e-14;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    // Covariance σ̂² (JᵀJ)⁻¹ at the solution (Hartley & Zisserman §5.2.3).
    let spare = (2 * site.len()).saturating_sub(m);
    let covariance = (spare > 0)
        .then(|| {
            jacobian_into(
                &e,
                site,
                pixels,
                free,
                scale_m,
                &mut jac,
                (&mut plus, &mut minus),
            );
            let jtj = normal_matrix(&jac);
            inverse(&jtj).map(|inv| (inv, cost / spare as f64))
        })
        .flatten();
    let sigma = |k: usize| {
        covariance
            .as_ref()
            .map(|(inv, s2)| (inv.at(k, k).max(0.0) * s2).sqrt())
    };
    let k1_index = 6 + free.focal as usize + 2 * free.principal_point as usize;
    Refined {
        estimate: e,
        position_sigma_m: match (sigma(3), sigma(4), sigma(5)) {
            (Some(x), Some(y), Some(z)) => Some(DVec3::new(x, y, z)),
            _ => None,
        },
        focal_sigma_px: free.focal.then(|| sigma(6)).flatten(),
        k1_sigma: free.k1.then(|| sigma(k1_index)).flatten(),
    }
}
/// JᵀJ of the Jacobian held row by row (one row per free parameter).
fn normal_matrix(jac: &[Vec<f64>]) -> Square {
    let m = jac.len();
    let mut jtj = Square::zeros(m);
    for a in 0..m {
        for b in a..m {
            let v: f64 = jac[a].iter().zip(&jac[b]).map(|(x, y)| x * y).sum();
            *jtj.at_mut(a, b) = v;
            *jtj.at_mut(b, a) = v;
        }
    }
    jtj
}
