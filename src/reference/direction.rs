//! Sampling new photon directions (z up, as in physics.md §3.1): turning a direction by a
//! scattering angle, and the cosine-weighted re-emission of a Lambertian bottom.

use glam::DVec3;
use rand::RngExt;
use std::f64::consts::TAU;

/// The direction at polar angle acos(`cos_theta`) from the unit vector `incident`, at the
/// azimuth about it whose (cos φ, sin φ) is `azimuth`.
///
/// The frame around `incident` is the branch-free orthonormal basis of Duff et al. (2017,
/// "Building an Orthonormal Basis, Revisited"), via `DVec3::any_orthonormal_pair`. Unlike the
/// classic formula with 1/√(1 − u_z²) (`mc.py`'s `rotate`), it needs no special case as
/// |u_z| → 1 and loses no accuracy near it.
#[inline]
pub(crate) fn scatter(incident: DVec3, cos_theta: f64, azimuth: (f64, f64)) -> DVec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (cos_phi, sin_phi) = azimuth;
    let (first, second) = incident.any_orthonormal_pair();
    renormalise(sin_theta * (cos_phi * first + sin_phi * second) + cos_theta * incident)
}

/// Pulls a vector of length 1 + δ back to length 1 + O(δ²) with one Newton step for
/// 1/|v| (v·(3 − |v|²)/2). The rotation above is exact up to rounding, so δ ~ 1e-16 and one
/// step per scattering keeps |v| = 1 to machine precision over any number of scatterings,
/// without the square root and division of a full normalisation on the walk's critical path.
#[inline]
fn renormalise(v: DVec3) -> DVec3 {
    v * (1.5 - 0.5 * v.length_squared())
}

/// (cos φ, sin φ) of a uniform azimuth, from a point drawn uniformly in the unit disc by
/// rejection from its square (von Neumann 1951): (x² − y², 2xy)/r² is the point at twice
/// its polar angle on the unit circle, which is uniform as well. About 2.5 uniforms and no
/// trigonometry per azimuth; the walk draws one per scattering.
#[inline]
pub(crate) fn random_azimuth(rng: &mut impl RngExt) -> (f64, f64) {
    loop {
        let x = 2.0 * rng.random::<f64>() - 1.0;
        let y = 2.0 * rng.random::<f64>() - 1.0;
        let r2 = x * x + y * y;
        if r2 <= 1.0 && r2 > 1e-200 {
            return ((x * x - y * y) / r2, 2.0 * x * y / r2);
        }
    }
}

/// An upward direction from a Lambertian reflector: cosine-weighted, μ = √u1, uniform azimuth.
#[inline]
pub(crate) fn cosine_weighted_upward(u1: f64, u2: f64) -> DVec3 {
    let mu = u1.sqrt();
    let sin_theta = (1.0 - u1).max(0.0).sqrt();
    let (sin_phi, cos_phi) = (TAU * u2).sin_cos();
    DVec3::new(sin_theta * cos_phi, sin_theta * sin_phi, mu)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn azimuth(phi: f64) -> (f64, f64) {
        (phi.cos(), phi.sin())
    }

    #[test]
    fn random_azimuths_are_unit_and_uniform() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        let (samples, bins) = (160_000usize, 16usize);
        let mut counts = vec![0usize; bins];
        for _ in 0..samples {
            let (c, s) = random_azimuth(&mut rng);
            assert!((c * c + s * s - 1.0).abs() < 1e-15);
            let phi = s.atan2(c).rem_euclid(TAU);
            counts[((phi / TAU * bins as f64) as usize).min(bins - 1)] += 1;
        }
        let expected = (samples / bins) as f64;
        for count in counts {
            // Binomial σ ≈ √(expected); 5σ leaves no room for a real non-uniformity.
            assert!(
                (count as f64 - expected).abs() < 5.0 * expected.sqrt(),
                "{count}"
            );
        }
    }

    #[test]
    fn scattering_keeps_the_angle_and_the_unit_length_even_along_the_vertical() {
        for incident in [
            DVec3::Z,
            DVec3::NEG_Z,
            DVec3::new(1e-9, 0.0, -1.0).normalize(),
            DVec3::new(0.3, -0.4, 0.5).normalize(),
            DVec3::X,
        ] {
            for (cos_theta, phi) in [(0.9, 0.3), (-0.7, 2.0), (0.0, 4.0), (1.0, 1.0), (-1.0, 5.0)] {
                let out = scatter(incident, cos_theta, azimuth(phi));
                assert!((out.length() - 1.0).abs() < 1e-14);
                assert!(
                    (out.dot(incident) - cos_theta).abs() < 1e-12,
                    "{incident} {out}"
                );
            }
        }
    }

    #[test]
    fn a_long_walk_stays_on_the_unit_sphere() {
        let mut d = DVec3::new(0.3, -0.4, 0.5).normalize();
        for k in 0..1_000_000 {
            let u = (k as f64 * 0.618_033_988_749_895).fract();
            d = scatter(d, 2.0 * u - 1.0, azimuth(7.0 * u));
        }
        assert!((d.length() - 1.0).abs() < 1e-14, "{}", d.length() - 1.0);
    }

    #[test]
    fn azimuths_half_a_turn_apart_are_mirror_images_about_the_incident_direction() {
        let incident = DVec3::new(0.2, 0.1, -0.9).normalize();
        let a = scatter(incident, 0.5, azimuth(1.0));
        let b = scatter(incident, 0.5, azimuth(1.0 + std::f64::consts::PI));
        let mirrored = 2.0 * 0.5 * incident - a;
        assert!((b - mirrored).length() < 1e-12);
    }

    #[test]
    fn lambertian_directions_point_up() {
        let d = cosine_weighted_upward(0.25, 0.1);
        assert!((d.z - 0.5).abs() < 1e-15 && (d.length() - 1.0).abs() < 1e-15);
        assert_eq!(cosine_weighted_upward(0.0, 0.7).z, 0.0);
    }
}
