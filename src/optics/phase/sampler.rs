//! Sampling scattering angles from any phase function by its inverse CDF (physics.md §2.5):
//! a table of μ at evenly spaced u brackets the answer and its linear interpolation starts a
//! safeguarded Newton iteration on the exact CDF (bisection whenever a step leaves the
//! bracket). Interpolation alone is not enough: for a sharply forward lobe the first table
//! interval spans μ from −1 to about 0.8, and a linear guess there would pile the whole back
//! tail into one bin. No rejection sampling either: for a Beardsley–Zaneveld lobe with
//! e_b = 0.3 that would accept only 8 % of proposals.

use super::PhaseFunction;
use std::f64::consts::PI;

const TABLE_SIZE: usize = 4097;

#[derive(Clone, Debug)]
pub struct PhaseSampler {
    phase: PhaseFunction,
    /// μ at u = k/(TABLE_SIZE − 1).
    inverse: Vec<f64>,
}

impl PhaseSampler {
    pub fn new(phase: &PhaseFunction) -> PhaseSampler {
        let inverse = (0..TABLE_SIZE)
            .map(|k| {
                let u = k as f64 / (TABLE_SIZE - 1) as f64;
                invert_by_bisection(phase, u)
            })
            .collect();
        PhaseSampler {
            phase: phase.clone(),
            inverse,
        }
    }

    pub fn phase(&self) -> &PhaseFunction {
        &self.phase
    }

    /// The cosine of a scattering angle drawn from p, for a uniform u ∈ [0, 1).
    #[inline]
    pub fn sample(&self, u: f64) -> f64 {
        let x = u.clamp(0.0, 1.0) * (TABLE_SIZE - 1) as f64;
        let k = (x as usize).min(TABLE_SIZE - 2);
        let f = x - k as f64;
        let lo = self.inverse[k];
        let hi = self.inverse[k + 1];
        let (mut lo, mut hi) = (lo.min(hi), hi.max(lo));
        let mut mu = lo + (hi - lo) * f;
        for _ in 0..60 {
            let error = self.phase.cdf(mu) - u;
            if error.abs() <= 1e-13 {
                break;
            }
            if error > 0.0 {
                hi = mu;
            } else {
                lo = mu;
            }
            let density = 2.0 * PI * self.phase.value(mu);
            let newton = mu - error / density;
            mu = if density > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo < 1e-15 {
                break;
            }
        }
        mu
    }
}

fn invert_by_bisection(phase: &PhaseFunction, u: f64) -> f64 {
    let (mut lo, mut hi) = (-1.0_f64, 1.0_f64);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if phase.cdf(mid) < u {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
