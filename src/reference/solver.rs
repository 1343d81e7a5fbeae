//! Running the walk over many photons: fixed chunks, each with its own random stream, run in
//! parallel and reduced in chunk order, so that a seed fixes the answer bit for bit on any
//! number of threads. Each chunk is one batch of the batch-means standard errors.

use super::ReferenceError;
use super::problem::SlabProblem;
use super::seed::chunk_rng;
use super::solution::{SlabSolution, ViewReflectance};
use super::statistics::ratio_estimate;
use super::tally::Tally;
use super::transport::Transport;
use crate::optics::phase::PhaseSampler;
use rayon::prelude::*;
use std::time::Instant;

/// Batch means need enough batches for the spread of their residuals to be a usable σ.
pub const MIN_BATCHES: usize = 32;

/// How many photons to trace, in how many batches, from which seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SolverSettings {
    pub photons: u64,
    /// Chunks of (almost) equal size: the first `photons % batches` get one photon more.
    /// Also the unit of parallel work, so keep it a few times the thread count.
    pub batches: usize,
    pub seed: u64,
}

impl Default for SolverSettings {
    fn default() -> SolverSettings {
        SolverSettings {
            photons: 1_000_000,
            batches: 64,
            seed: 1,
        }
    }
}

impl SolverSettings {
    pub fn validate(&self) -> Result<(), ReferenceError> {
        if self.photons == 0 {
            return Err(ReferenceError::NoPhotons);
        }
        if self.batches < MIN_BATCHES {
            return Err(ReferenceError::TooFewBatches {
                batches: self.batches,
                minimum: MIN_BATCHES,
            });
        }
        if self.photons < self.batches as u64 {
            return Err(ReferenceError::FewerPhotonsThanBatches {
                photons: self.photons,
                batches: self.batches,
            });
        }
        Ok(())
    }

    pub(crate) fn photons_in_chunk(&self, chunk: usize) -> u64 {
        let batches = self.batches as u64;
        let base = self.photons / batches;
        base + u64::from((chunk as u64) < self.photons % batches)
    }
}

/// Solves one slab problem by Monte Carlo (physics.md §8.1). Runs on the current rayon
/// pool; the result does not depend on its size.
pub fn solve(
    problem: &SlabProblem,
    settings: &SolverSettings,
) -> Result<SlabSolution, ReferenceError> {
    problem.validate()?;
    settings.validate()?;
    let started = Instant::now();
    let sampler = PhaseSampler::new(&problem.phase);
    let transport = Transport::new(problem, &sampler);

    // `collect` keeps chunk order whatever thread ran each chunk.
    let tallies: Vec<Tally> = (0..settings.batches)
        .into_par_iter()
        .map(|chunk| {
            let mut rng = chunk_rng(settings.seed, chunk as u64);
            let mut tally = Tally::new(transport.views());
            for _ in 0..settings.photons_in_chunk(chunk) {
                transport.trace_photon(&mut rng, &mut tally);
            }
            tally
        })
        .collect();

    Ok(summarise(problem, &tallies, started))
}

/// Turns the per-batch sums into ratio estimates (see `statistics`).
fn summarise(problem: &SlabProblem, tallies: &[Tally], started: Instant) -> SlabSolution {
    let batch = |f: &dyn Fn(&Tally) -> f64| -> Vec<f64> { tallies.iter().map(f).collect() };
    let downwelling = batch(&|t| t.downwelling());
    let beam = batch(&|t| t.photons as f64);
    let per_downwelling = |numerator: Vec<f64>| ratio_estimate(&numerator, &downwelling);

    let views = problem
        .views
        .iter()
        .enumerate()
        .map(|(v, &view)| ViewReflectance {
            view,
            total: per_downwelling(batch(&|t| t.column[v] + t.bottom[v])),
            column: per_downwelling(batch(&|t| t.column[v])),
            bottom: per_downwelling(batch(&|t| t.bottom[v])),
        })
        .collect();

    SlabSolution {
        irradiance_reflectance: per_downwelling(batch(&|t| t.upwelling)),
        views,
        escaped_fraction: ratio_estimate(&batch(&|t| t.escaped), &beam),
        downwelling_over_beam: ratio_estimate(&downwelling, &beam),
        photons: tallies.iter().map(|t| t.photons).sum(),
        batches: tallies.len(),
        truncated_photons: tallies.iter().map(|t| t.truncated).sum(),
        wall_time: started.elapsed(),
    }
}
