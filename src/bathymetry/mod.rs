//! Bathymetry: survey soundings and a digitised shoreline made into a constrained Delaunay
//! TIN (spade, f64) with the depth z_d at every vertex, its water/land/island classes, the
//! water-surface and bottom meshes, regular depth grids resampled from it, and the exact
//! intersection of a refracted ray with the bottom.
//!
//! The input types live in [`survey`], so that the loaders (`load/`) and the TIN share them
//! without either reaching into the other. No spade type appears in this module's public
//! interface: the TIN is plain arrays.

mod build;
mod classify;
mod error;
mod hull;
pub mod intersect;
mod memory;
mod merge;
mod options;
mod report;
mod resample;
mod spatial_order;
pub mod survey;
mod tin;

pub use build::build_tin;
pub use error::BathymetryError;
pub use intersect::BottomIntersector;
pub use memory::{BYTES_PER_POINT, KEPT_BYTES_PER_POINT, WORKING_BYTES_PER_POINT};
pub use options::BathymetryOptions;
pub use report::BuildReport;
pub use resample::{grid_covering, resample};
pub use survey::{DepthGrid, Polyline, Shoreline, Sounding, SoundingSet, ValueKind};
pub use tin::Tin;
