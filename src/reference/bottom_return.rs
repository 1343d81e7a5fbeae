//! ρ, the fraction of a Lambertian bottom's upward flux that the slab above it returns — by
//! scattering in the water and reflection at the underside of the surface, to all orders —
//! by Monte Carlo. The multiple-scattering correction uses it for the bottom's
//! interreflection 1/(1 − R_b ρ) (`optics::multiple_scattering`); for water that does not
//! scatter it is the closed form `optics::bottom::surface_return_fraction`, which tests the
//! walk.

use super::seed::chunk_rng;
use super::solver::SolverSettings;
use super::statistics::{Estimate, ratio_estimate};
use super::transport::Transport;
use super::{ReferenceError, SlabProblem};
use crate::optics::phase::PhaseSampler;
use rayon::prelude::*;

/// ρ of the problem's slab (its water, depth and surface; source, views and bottom albedo
/// play no part). Deterministic for a seed on any number of threads.
pub fn bottom_return_fraction(
    problem: &SlabProblem,
    settings: &SolverSettings,
) -> Result<Estimate, ReferenceError> {
    problem.validate()?;
    settings.validate()?;
    if !problem.depth_m.is_finite() {
        return Err(ReferenceError::NoBottom);
    }
    let sampler = PhaseSampler::new(&problem.phase);
    let transport = Transport::new(problem, &sampler);
    let chunks: Vec<(f64, f64, u64)> = (0..settings.batches)
        .into_par_iter()
        .map(|chunk| {
            let mut rng = chunk_rng(settings.seed, chunk as u64);
            let photons = settings.photons_in_chunk(chunk);
            let (mut returned, mut truncated) = (0.0, 0u64);
            for _ in 0..photons {
                match transport.trace_from_bottom(&mut rng) {
                    Some(weight) => returned += weight,
                    None => truncated += 1,
                }
            }
            (returned, photons as f64, truncated)
        })
        .collect();
    let truncated: u64 = chunks.iter().map(|c| c.2).sum();
    if truncated > 0 {
        // A cut-off walk would bias ρ low; refuse rather than drop it silently.
        return Err(ReferenceError::TruncatedWalks { count: truncated });
    }
    let (returned, photons): (Vec<f64>, Vec<f64>) = chunks.iter().map(|c| (c.0, c.1)).unzip();
    Ok(ratio_estimate(&returned, &photons))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::bottom::surface_return_fraction;
    use crate::optics::phase::PhaseFunction;
    use crate::reference::{BeamDirection, Surface};

    fn slab(absorption: f64, scattering: f64, depth_m: f64) -> SlabProblem {
        SlabProblem {
            absorption,
            scattering,
            phase: PhaseFunction::beardsley_zaneveld(0.87, 0.45).unwrap(),
            depth_m,
            bottom_albedo: 0.0,
            surface: Surface::Fresnel {
                refractive_index: 1.333,
            },
            source: BeamDirection {
                mu: 1.0,
                azimuth_rad: 0.0,
            },
            views: vec![],
            first_order_only: false,
        }
    }

    const SETTINGS: SolverSettings = SolverSettings {
        photons: 1_000_000,
        batches: 40,
        seed: 1,
    };

    #[test]
    fn without_scattering_it_is_the_surface_return_closed_form() {
        for (absorption, depth) in [(0.2, 0.0001), (0.2, 1.0), (0.5, 2.0)] {
            let rho = bottom_return_fraction(&slab(absorption, 0.0, depth), &SETTINGS).unwrap();
            let exact = surface_return_fraction(1.333, absorption * depth);
            assert!(
                rho.sigmas_from(exact).abs() < 4.0 && (rho.value - exact).abs() < 3e-3,
                "a {absorption}, H {depth}: MC {} ± {} against {exact}",
                rho.value,
                rho.std_error
            );
        }
    }

    #[test]
    fn scattering_returns_more_than_the_surface_alone() {
        let clear = bottom_return_fraction(&slab(0.2, 0.0, 2.0), &SETTINGS).unwrap();
        let turbid = bottom_return_fraction(&slab(0.2, 1.5, 2.0), &SETTINGS).unwrap();
        assert!(turbid.value > clear.value + 10.0 * turbid.std_error);
    }

    #[test]
    fn the_estimate_does_not_depend_on_the_thread_count() {
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| bottom_return_fraction(&slab(0.2, 1.0, 1.0), &SETTINGS).unwrap())
        };
        assert_eq!(run(1).value.to_bits(), run(3).value.to_bits());
    }
}
