//! What a reference run returns (physics.md §8.1, "Outputs"): reflectances just below the
//! surface, normalised by the downwelling irradiance E_d(0⁻), each with its standard error.

use super::problem::ViewDirection;
use super::statistics::Estimate;
use std::time::Duration;

/// The remote-sensing reflectance r_rs(0⁻) = L_u(0⁻)/E_d(0⁻) [sr⁻¹] in one view direction,
/// split by where the local estimates came from. L_u(0⁻) is the upward radiance just below
/// the surface (before any exit transmittance), and E_d(0⁻) the whole downwelling
/// irradiance there: the beam plus what the surface reflects back down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewReflectance {
    pub view: ViewDirection,
    /// All of L_u(0⁻)/E_d(0⁻): `column` + `bottom`.
    pub total: Estimate,
    /// From collision estimates: light scattered in the water (including light that met the
    /// bottom or the surface earlier in its walk).
    pub column: Estimate,
    /// From bottom estimates: light whose last event before the view was the bottom.
    pub bottom: Estimate,
}

/// The solution of one slab problem.
#[derive(Clone, Debug, PartialEq)]
pub struct SlabSolution {
    /// R(0⁻) = E_u(0⁻)/E_d(0⁻), the irradiance reflectance just below the surface.
    pub irradiance_reflectance: Estimate,
    /// One entry per view of the problem, in the same order.
    pub views: Vec<ViewReflectance>,
    /// The fraction of the beam's in-water irradiance E_d,beam(0⁻) that leaves into the air
    /// (water-leaving flux over incident flux, both just below the surface).
    pub escaped_fraction: Estimate,
    /// E_d(0⁻)/E_d,beam(0⁻): 1 plus the flux the surface reflects back down.
    pub downwelling_over_beam: Estimate,
    /// Photons traced.
    pub photons: u64,
    /// Independent batches behind the standard errors.
    pub batches: usize,
    /// Photons stopped by the cap of 10⁶ events per photon. 0 for natural waters; if not,
    /// the estimates miss whatever those photons would still have contributed.
    pub truncated_photons: u64,
    /// Wall-clock time of the run, for throughput reports only: the one output that is not
    /// reproducible.
    pub wall_time: Duration,
}
