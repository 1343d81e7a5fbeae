//! Sampling scattering angles from any phase function by its inverse CDF (physics.md §2.5),
//! from a table of μ at evenly spaced u = k/65536, built once by safeguarded Newton steps on
//! the exact CDF.
//!
//! - [`PhaseSampler::sample`] interpolates the table linearly. Because C is monotone and each
//!   table interval brackets the exact inverse, C(sample(u)) never differs from u by more
//!   than one interval, 1/65536: the sampled distribution is within a Kolmogorov distance of
//!   1.5·10⁻⁵ of p, far below the statistical noise of any Monte Carlo run. This is the
//!   Monte Carlo solver's hot path (no CDF evaluation per sample).
//! - [`PhaseSampler::sample_exact`] refines that start by Newton steps to |C(μ) − u| ≤ 1e-13,
//!   for tests and for callers that need the exact quantile.
//!
//! No rejection sampling: for a Beardsley–Zaneveld lobe with e_b = 0.3 that would accept only
//! 8 % of proposals.

use super::PhaseFunction;
use std::f64::consts::PI;

/// Table entries: 2¹⁶ intervals.
pub const TABLE_SIZE: usize = 65_537;

#[derive(Clone, Debug)]
pub struct PhaseSampler {
    phase: PhaseFunction,
    /// μ at u = k/(TABLE_SIZE − 1).
    inverse: Vec<f64>,
}

impl PhaseSampler {
    pub fn new(phase: &PhaseFunction) -> PhaseSampler {
        // Entries are found in order, each by a safeguarded Newton iteration started from
        // the previous one (the inverse is monotone), so building costs a few CDF
        // evaluations per entry rather than a full bisection.
        let mut inverse = Vec::with_capacity(TABLE_SIZE);
        let mut previous = -1.0_f64;
        for k in 0..TABLE_SIZE {
            let u = k as f64 / (TABLE_SIZE - 1) as f64;
            let mu = if k == 0 {
                -1.0
            } else if k == TABLE_SIZE - 1 {
                1.0
            } else {
                solve_in_bracket(phase, u, previous, 1.0, previous)
            };
            inverse.push(mu);
            previous = mu;
        }
        PhaseSampler {
            phase: phase.clone(),
            inverse,
        }
    }

    pub fn phase(&self) -> &PhaseFunction {
        &self.phase
    }

    /// The cosine of a scattering angle drawn from p, for a uniform u ∈ [0, 1): linear
    /// interpolation in the table (|C(μ) − u| ≤ 1/65536, see the module docs).
    #[inline]
    pub fn sample(&self, u: f64) -> f64 {
        let (lo, hi, f) = self.bracket(u);
        lo + (hi - lo) * f
    }

    /// The exact quantile: |C(μ) − u| ≤ 1e-13.
    pub fn sample_exact(&self, u: f64) -> f64 {
        let (lo, hi, f) = self.bracket(u);
        solve_in_bracket(&self.phase, u, lo.min(hi), hi.max(lo), lo + (hi - lo) * f)
    }

    #[inline]
    fn bracket(&self, u: f64) -> (f64, f64, f64) {
        let x = u.clamp(0.0, 1.0) * (TABLE_SIZE - 1) as f64;
        let k = (x as usize).min(TABLE_SIZE - 2);
        (self.inverse[k], self.inverse[k + 1], x - k as f64)
    }
}

/// The root of C(μ) = u in [lo, hi], from `start`: Newton steps, bisection whenever a step
/// would leave the shrinking bracket.
fn solve_in_bracket(phase: &PhaseFunction, u: f64, mut lo: f64, mut hi: f64, start: f64) -> f64 {
    let mut mu = start.clamp(lo, hi);
    for _ in 0..100 {
        let error = phase.cdf(mu) - u;
        if error.abs() <= 1e-13 {
            break;
        }
        if error > 0.0 {
            hi = mu;
        } else {
            lo = mu;
        }
        let density = 2.0 * PI * phase.value(mu);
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
