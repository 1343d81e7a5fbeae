//! The one error type of TIN building and resampling. Every variant that comes from a file
//! names it (soundings or shoreline) and, where known, the record (line, cell or feature).

use crate::budget::BudgetError;
use crate::messages::short;
use std::path::PathBuf;

/// Why a TIN could not be built (or a grid resampled).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BathymetryError {
    /// A coordinate or value is NaN or infinite. The loaders drop such records, so this
    /// means the set was built some other way; spade must never see it.
    #[error("{path}: {location}: non-finite {what} ({value})")]
    NonFinite {
        path: PathBuf,
        /// "line 12", "row 3, column 7", "feature 2"
        location: String,
        /// "x coordinate", "depth value", …
        what: &'static str,
        value: f64,
    },

    /// Fewer than three distinct plan positions remain after merging: no triangle exists.
    #[error(
        "{path}: only {distinct} distinct point(s) after merging those closer than \
         {tolerance_m} m ({points} sounding(s), {shoreline_vertices} shoreline vertices); \
         a TIN needs at least 3"
    )]
    TooFewPoints {
        path: PathBuf,
        points: usize,
        shoreline_vertices: usize,
        distinct: usize,
        tolerance_m: f64,
    },

    /// A shoreline file with lines but no closed ring: water is what rings enclose, so an
    /// open coastline says nothing about which side is water.
    #[error(
        "{path}: {lines} line(s) but no closed ring; water is the inside of the rings: close \
         an open coastline along the survey's limit (or give it as a Polygon)"
    )]
    NoRing { path: PathBuf, lines: usize },

    /// Every point lies on one straight line (a single survey transect, say): the
    /// triangulation has no face.
    #[error(
        "{path}: all {distinct} distinct points lie on one straight line (from {first} to \
         {last}); a depth surface needs soundings off that line"
    )]
    Collinear {
        path: PathBuf,
        distinct: usize,
        first: String,
        last: String,
    },

    /// A shoreline polyline that is too short to be one: a ring with fewer than 3 distinct
    /// vertices or a line with fewer than 2.
    #[error(
        "{path}: {location}: a {kind} needs at least {needed} distinct vertices, it has {distinct}"
    )]
    DegeneratePolyline {
        path: PathBuf,
        location: String,
        kind: &'static str,
        needed: usize,
        distinct: usize,
    },

    /// A closed ring whose vertices all lie on one line: it encloses no water, so the
    /// triangulation would draw none there, silently.
    #[error(
        "{path}: {location}: the ring encloses no area (its {vertices} vertices lie on one \
         line), so it holds no water; give the water's real outline or remove the ring"
    )]
    ZeroAreaRing {
        path: PathBuf,
        location: String,
        vertices: usize,
    },

    /// A water region enclosed by a shoreline ring holds no sounding, so its depth would be
    /// made up (0 everywhere). Usually the shoreline lies outside the survey.
    #[error(
        "{path}: {location}: the water this ring encloses holds no sounding of {soundings} \
         (is the shoreline outside the survey, or in another coordinate frame?)"
    )]
    WaterWithoutSoundings {
        path: PathBuf,
        location: String,
        soundings: PathBuf,
    },

    /// An option is out of range.
    #[error("bathymetry option {what} must be {requirement}, got {value}")]
    InvalidOption {
        what: &'static str,
        requirement: &'static str,
        value: f64,
    },

    /// A coordinate the triangulation cannot represent: larger in magnitude than spade's
    /// range (about 3.2e60), or nonzero but closer to zero than 1.8e-43. Named with the file
    /// and record it came from, shoreline or soundings.
    #[error(
        "{path}: {location}: the {axis} coordinate of {whose}, {}, {}",
        short(*.value),
        out_of_range(*.value)
    )]
    CoordinateOutOfRange {
        path: PathBuf,
        /// "line 12", "feature 2", "row 3, column 7"
        location: String,
        /// "x" or "y"
        axis: &'static str,
        /// "a shoreline vertex", "a sounding"
        whose: &'static str,
        value: f64,
    },

    /// The triangulation of this many points would take more memory than the run's budget
    /// has left.
    // The budget's message is printed in full here, so it is not also given as the source
    // (the CLI would print it twice, once as "caused by").
    #[error("{path}: {error}")]
    Budget { path: PathBuf, error: BudgetError },

    /// spade refused the points (a coordinate out of its range) or failed unexpectedly.
    #[error("{path}: the triangulation failed: {message}")]
    Triangulation { path: PathBuf, message: String },

    /// A resampling grid that cannot be made (no cells, a non-positive cell, too many cells).
    #[error("depth grid of {width} × {height} cells of {cell_m} m: {problem}")]
    InvalidGrid {
        width: usize,
        height: usize,
        cell_m: f64,
        problem: &'static str,
    },
}

/// Why spade cannot take `value`, in words.
fn out_of_range(value: f64) -> String {
    if value.abs() > spade::MAX_ALLOWED_VALUE {
        format!(
            "is too large to triangulate: coordinates must lie within ±{} (is the value a \
             placeholder, or in another unit?)",
            short(spade::MAX_ALLOWED_VALUE)
        )
    } else {
        format!(
            "is too close to zero to triangulate: a nonzero coordinate must be at least {} \
             in magnitude (write 0 for zero)",
            short(spade::MIN_ALLOWED_VALUE)
        )
    }
}
