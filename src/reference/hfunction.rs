//! Chandrasekhar's H-function for isotropic scattering, the exact oracle of physics.md §8.2:
//! a half-space with no interface, single-scattering albedo ω0 and a collimated beam at
//! cosine μ0 reflects the plane albedo A(μ0) = E_u/E_d = 1 − H(μ0)·√(1 − ω0)
//! (Chandrasekhar 1960, *Radiative Transfer*, §§29, 47).
//!
//! H solves H(μ) = 1 / (√(1 − ω0) + (ω0/2) ∫₀¹ μ′H(μ′)/(μ + μ′) dμ′), the form of the
//! H-equation whose fixed-point iteration converges for every ω0 < 1. It is iterated on a
//! Gauss–Legendre grid of μ′; H at any other μ follows from the same equation with the
//! converged grid values (Nyström interpolation), which is as accurate as the grid: 16 nodes
//! already give A to 7 decimals, and 64 are used.

use super::ReferenceError;
use crate::numeric::quadrature::GaussLegendre;

const NODES: usize = 64;
const MAX_ITERATIONS: usize = 100_000;
const TOLERANCE: f64 = 1e-15;

/// H(μ) for isotropic scattering with albedo ω0, ready to evaluate anywhere in [0, 1].
#[derive(Clone, Debug)]
pub struct IsotropicHFunction {
    omega0: f64,
    /// √(1 − ω0).
    root_absorption: f64,
    /// Quadrature nodes μ′_i on [0, 1].
    nodes: Vec<f64>,
    /// (ω0/2)·w_i·μ′_i·H(μ′_i): the converged integrand weights.
    kernel_weights: Vec<f64>,
}

impl IsotropicHFunction {
    /// Solves the H-equation for ω0 ∈ [0, 1).
    pub fn new(omega0: f64) -> Result<IsotropicHFunction, ReferenceError> {
        if !(0.0..1.0).contains(&omega0) {
            return Err(ReferenceError::SingleScatteringAlbedo { value: omega0 });
        }
        let (nodes, weights): (Vec<f64>, Vec<f64>) =
            GaussLegendre::new(NODES).mapped(0.0, 1.0).unzip();
        let root_absorption = (1.0 - omega0).sqrt();
        let half_omega0 = 0.5 * omega0;
        let mut h = vec![1.0; NODES];
        let mut next = vec![0.0; NODES];
        for _ in 0..MAX_ITERATIONS {
            for (mu, out) in nodes.iter().zip(next.iter_mut()) {
                let integral: f64 = nodes
                    .iter()
                    .zip(&weights)
                    .zip(&h)
                    .map(|((&mu_p, &w), &h_p)| w * mu_p * h_p / (mu + mu_p))
                    .sum();
                *out = 1.0 / (root_absorption + half_omega0 * integral);
            }
            let change = h
                .iter()
                .zip(&next)
                .map(|(old, new)| (old - new).abs())
                .fold(0.0, f64::max);
            std::mem::swap(&mut h, &mut next);
            if change <= TOLERANCE {
                break;
            }
        }
        let kernel_weights = nodes
            .iter()
            .zip(&weights)
            .zip(&h)
            .map(|((&mu_p, &w), &h_p)| half_omega0 * w * mu_p * h_p)
            .collect();
        Ok(IsotropicHFunction {
            omega0,
            root_absorption,
            nodes,
            kernel_weights,
        })
    }

    pub fn omega0(&self) -> f64 {
        self.omega0
    }

    /// H(μ) for μ ∈ [0, 1].
    pub fn value(&self, mu: f64) -> f64 {
        let integral: f64 = self
            .nodes
            .iter()
            .zip(&self.kernel_weights)
            .map(|(&mu_p, &k)| k / (mu + mu_p))
            .sum();
        1.0 / (self.root_absorption + integral)
    }

    /// The plane albedo of the half-space for a beam at cosine μ0:
    /// A(μ0) = 1 − H(μ0)·√(1 − ω0).
    pub fn plane_albedo(&self, mu0: f64) -> f64 {
        1.0 - self.value(mu0) * self.root_absorption
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_the_plane_albedos_of_physics_md_8_2() {
        for (omega0, mu0, albedo) in [
            (0.5, 1.0, 0.11523),
            (0.5, 0.5, 0.16014),
            (0.9, 1.0, 0.41495),
            (0.9, 0.5, 0.50794),
            (0.99, 1.0, 0.75272),
            (0.99, 0.5, 0.81514),
        ] {
            let h = IsotropicHFunction::new(omega0).unwrap();
            let got = h.plane_albedo(mu0);
            assert!((got - albedo).abs() < 5e-6, "ω0={omega0} μ0={mu0}: {got}");
        }
    }

    #[test]
    fn satisfies_the_zeroth_moment_identity() {
        // (ω0/2)∫₀¹ H dμ = 1 − √(1 − ω0) (Chandrasekhar 1960, eq. V.12), and H(0) = 1.
        let rule = GaussLegendre::new(40);
        for omega0 in [0.0, 0.3, 0.9, 0.999] {
            let h = IsotropicHFunction::new(omega0).unwrap();
            let moment = 0.5 * omega0 * rule.integrate(0.0, 1.0, |mu| h.value(mu));
            let expected = 1.0 - (1.0 - omega0).sqrt();
            assert!((moment - expected).abs() < 1e-6, "ω0={omega0}: {moment}");
            assert!((h.value(0.0) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn conservative_and_invalid_albedos_are_rejected() {
        for omega0 in [1.0, -0.1, f64::NAN] {
            assert!(IsotropicHFunction::new(omega0).is_err());
        }
    }
}
