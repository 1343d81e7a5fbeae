//! Scattering by water molecules (Morel 1974): p(γ) = 0.06225 (1 + 0.835 cos²γ) sr⁻¹, with
//! half the light scattered backward (physics.md §4.2).

use std::f64::consts::PI;

/// Depolarisation-corrected Rayleigh-like shape factor of water.
const SHAPE: f64 = 0.835;
/// 1/(2π(2 + 2·0.835/3)) = 0.06225 sr⁻¹: the normalisation.
const NORM: f64 = 1.0 / (2.0 * PI * (2.0 + 2.0 * SHAPE / 3.0));

#[inline]
pub fn value(cos_gamma: f64) -> f64 {
    NORM * (1.0 + SHAPE * cos_gamma * cos_gamma)
}

/// P(cos γ ≤ μ).
pub fn cdf(mu: f64) -> f64 {
    let mu = mu.clamp(-1.0, 1.0);
    2.0 * PI * NORM * ((mu + 1.0) + SHAPE * (mu * mu * mu + 1.0) / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normalisation_is_morels_constant() {
        assert!((NORM - 0.06225).abs() < 5e-6);
        assert!((cdf(1.0) - 1.0).abs() < 1e-15);
        assert!((cdf(0.0) - 0.5).abs() < 1e-15);
    }
}
