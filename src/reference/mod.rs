//! Monte Carlo ground truth for the water column (physics.md §8): a plane-parallel slab
//! solver with a flat Fresnel surface (or none), Lambertian bottom and any phase function,
//! giving R(0⁻) and r_rs(0⁻) in any in-water view direction with standard errors, plus the
//! exact oracles it is checked against (Chandrasekhar's H-function, §8.2).
//!
//! This is the reference the fast analytic model (`optics::qss`) is judged against; it is
//! for validation only and must not be used by rendering (design.md, "Rooms").
//!
//! Files, one concept each: `problem` (the slab, validated), `transport` (one photon's walk
//! with its local estimates, §8.1), `solver` (chunks in parallel, reduced in chunk order:
//! a seed gives the same bits on any number of threads), `statistics` (batch-means standard
//! errors of ratio estimates), `solution` (what comes back), `hfunction` (the exact oracle),
//! and the small helpers `direction`, `seed`, `tally` and `error`.
//!
//! ```
//! use aquatint::optics::phase::PhaseFunction;
//! use aquatint::reference::{BeamDirection, SlabProblem, SolverSettings, Surface, ViewDirection, solve};
//!
//! let problem = SlabProblem {
//!     absorption: 0.1,
//!     scattering: 0.1,
//!     phase: PhaseFunction::beardsley_zaneveld(0.9, 0.6).unwrap(),
//!     depth_m: f64::INFINITY,
//!     bottom_albedo: 0.0,
//!     surface: Surface::Fresnel { refractive_index: 1.34 },
//!     source: BeamDirection::vertical(),
//!     views: vec![ViewDirection::nadir()],
//!     first_order_only: false,
//! };
//! let settings = SolverSettings { photons: 20_000, batches: 32, seed: 7 };
//! let solution = solve(&problem, &settings).unwrap();
//! let r_rs = solution.views[0].total;
//! assert!(r_rs.value > 0.0 && r_rs.std_error < r_rs.value);
//! ```

mod bottom_return;
mod direction;
mod error;
mod hfunction;
mod problem;
mod seed;
mod solution;
mod solver;
mod statistics;
mod tally;
mod transport;
pub mod validation;

pub use bottom_return::bottom_return_fraction;
pub use error::ReferenceError;
pub use hfunction::IsotropicHFunction;
pub use problem::{BeamDirection, MIN_DEEP_ABSORPTION, SlabProblem, Surface, ViewDirection};
pub use solution::{SlabSolution, ViewReflectance};
pub use solver::{MIN_BATCHES, SolverSettings, solve};
pub use statistics::Estimate;
