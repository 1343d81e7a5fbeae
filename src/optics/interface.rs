//! Radiance and irradiance crossing the flat air–water surface.
//!
//! The paper folds these factors into eq. 8 (4/(n(n+1)²) = T(0)/n², erratum E3) and leaves
//! them out of eq. 15 (E4). Here they are applied once, where light crosses the surface:
//! - irradiance going down: E(0⁻) = T(θ) E(0⁺) (the n² of the radiance law cancels against the
//!   narrowing of the beam, so irradiance needs no n²);
//! - radiance going up: L(0⁺) = (T/n²) L(0⁻), the n² radiance law (physics.md §1.3).

use super::fresnel;
use crate::radiometry::Radiance;

/// L_w(0⁺) for radiance `below` leaving along an air-side direction of cosine `cos_air`.
/// By reciprocity the water → air transmittance at θj equals the air → water one at θi, and
/// the air-side cosine cannot be past the critical angle.
#[inline]
pub fn radiance_leaving_water(below: Radiance, cos_air: f64, n: f64) -> Radiance {
    below * (fresnel::transmittance(cos_air, n) / (n * n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::radiometry::Rgb;

    #[test]
    fn nadir_exit_factor_is_t0_over_n_squared() {
        // physics.md §1.4: T(0)/n² = 4/(n(n+1)²) = 0.5513 for n = 1.333.
        let n = 1.333;
        let l = radiance_leaving_water(Radiance(Rgb::ONE), 1.0, n);
        let expected = 4.0 / (n * (n + 1.0) * (n + 1.0));
        assert!((l.0.0[0] - expected).abs() < 1e-15);
        assert!((expected - 0.5513).abs() < 1e-4);
    }
}
