//! The Bessel function J₀: the characteristic function of the arcsine law, E[e^{i t A sin φ}]
//! = J₀(A t) for φ uniform, which is how the slopes of waves a pixel does not resolve add up
//! (`waves::slope_density`).

/// J₀(x) by the rational and asymptotic approximations of Hart et al. (1968) as printed in
/// Numerical Recipes (2nd ed., `bessj0`): |error| below 10⁻⁸ for every real x.
pub fn bessel_j0(x: f64) -> f64 {
    let ax = x.abs();
    if ax < 8.0 {
        let y = x * x;
        let numerator = 57_568_490_574.0
            + y * (-13_362_590_354.0
                + y * (651_619_640.7
                    + y * (-11_214_424.18 + y * (77_392.330_17 + y * -184.905_245_6))));
        let denominator = 57_568_490_411.0
            + y * (1_029_532_985.0
                + y * (9_494_680.718 + y * (59_272.648_53 + y * (267.853_271_2 + y))));
        numerator / denominator
    } else {
        let z = 8.0 / ax;
        let y = z * z;
        let xx = ax - std::f64::consts::FRAC_PI_4;
        let p = 1.0
            + y * (-0.109_862_862_7e-2
                + y * (0.273_451_040_7e-4 + y * (-0.207_337_063_9e-5 + y * 0.209_388_721_1e-6)));
        let q = -0.156_249_999_5e-1
            + y * (0.143_048_876_5e-3
                + y * (-0.691_114_765_1e-5 + y * (0.762_109_516_1e-6 - y * 0.934_935_152e-7)));
        (std::f64::consts::FRAC_2_PI / ax).sqrt() * (xx.cos() * p - z * xx.sin() * q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// J₀(x) = (1/π) ∫₀^π cos(x sin θ) dθ, by the midpoint rule (spectrally accurate for a
    /// periodic integrand with enough points per oscillation).
    fn by_integral(x: f64) -> f64 {
        let n = 4000;
        (0..n)
            .map(|i| (x * (PI * (i as f64 + 0.5) / n as f64).sin()).cos())
            .sum::<f64>()
            / n as f64
    }

    #[test]
    fn j0_matches_its_integral_and_known_values() {
        assert!((bessel_j0(0.0) - 1.0).abs() < 1e-8);
        // The first zero and tabulated values (Abramowitz & Stegun table 9.1).
        assert!(bessel_j0(2.404_825_557_695_773).abs() < 1e-8);
        assert!((bessel_j0(1.0) - 0.765_197_686_557_966_6).abs() < 1e-8);
        assert!((bessel_j0(10.0) + 0.245_935_764_451_348_3).abs() < 1e-8);
        for i in 0..200 {
            let x = -30.0 + 0.3 * i as f64;
            let (a, b) = (bessel_j0(x), by_integral(x));
            assert!((a - b).abs() < 2e-8, "J0({x}) = {a}, integral {b}");
        }
    }
}
