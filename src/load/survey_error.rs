//! The one error type of the survey loaders (soundings, depth grids, shorelines). Every
//! variant prints the file's path first, then where in it the problem sits (`line N`,
//! `feature N`) when that is known, so a message in a log says which of the scene's files to
//! open and where, without context from the caller.
//!
//! Corrections the loaders can make on their own (non-finite values dropped, a repeated
//! closing point removed) are not errors: they are counted in the returned sets.

use super::paths::InputError;
use crate::budget::BudgetError;
use std::path::PathBuf;

/// Why a soundings, depth-grid or shoreline file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SurveyLoadError {
    /// The file could not be read.
    #[error("{path}: cannot read the file: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    /// The file was refused by the input policy (`load::paths`): missing, a directory or
    /// device, too large, or over the run's memory budget. The message starts with the path.
    #[error(transparent)]
    Input(#[from] InputError),

    /// What the file declares (a grid's cells) would take more memory than the run's budget
    /// has left.
    // The budget's message is printed in full here, so it is not also given as the source
    // (the CLI would print it twice, once as "caused by").
    #[error("{path}: {error}")]
    Budget { path: PathBuf, error: BudgetError },

    /// The extension is none of the formats the loader knows.
    #[error(
        "{path}: unsupported {what} format; supported extensions are {supported} (case does not matter)"
    )]
    UnsupportedFormat {
        path: PathBuf,
        /// "soundings", "shoreline"
        what: &'static str,
        /// ".xyz, .csv, .txt, .tif and .tiff"
        supported: &'static str,
    },

    /// A text line that cannot be read: a field that is not a number, the wrong number of
    /// fields, a header without the needed columns, bytes that are not UTF-8. `line` is
    /// 1-based, counting every line of the file (comments and blank lines included).
    #[error("{path}: line {line}: {problem}")]
    Line {
        path: PathBuf,
        line: usize,
        problem: String,
    },

    /// A GeoJSON feature that cannot be used. `feature` is 1-based in the file's order (a
    /// file holding a single feature or a bare geometry has feature 1).
    #[error("{path}: feature {feature}: {problem}")]
    Feature {
        path: PathBuf,
        feature: usize,
        problem: String,
    },

    /// The JSON itself is malformed; `line` and `column` are 1-based, as serde_json reports
    /// them.
    #[error("{path}: line {line}, column {column}: not valid JSON: {message}")]
    JsonSyntax {
        path: PathBuf,
        line: usize,
        column: usize,
        message: String,
    },

    /// The file holds nothing to triangulate: it is empty, or only comments, or only a header.
    #[error("{path}: {problem}")]
    NoData { path: PathBuf, problem: String },

    /// Fewer than three finite points remain, too few for a triangle.
    #[error(
        "{path}: only {finite} finite point(s) out of {read} record(s) read \
         ({dropped} dropped as non-finite or no-data); at least 3 are needed"
    )]
    TooFewPoints {
        path: PathBuf,
        finite: usize,
        read: usize,
        dropped: usize,
    },

    /// A TIFF that cannot be read as a georeferenced single-band grid: corrupt or truncated
    /// data, several bands, an unsupported sample type, missing or rotated georeferencing.
    #[error("{path}: {problem}")]
    Grid { path: PathBuf, problem: String },

    /// A dependency panicked on this input. The loaders check what they can beforehand; the
    /// guard exists so that a bug shows as an error, not a crash.
    #[error("{path}: the loader failed unexpectedly on this file ({message}); please report it")]
    Internal { path: PathBuf, message: String },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_start_with_the_path_then_the_place() {
        let e = SurveyLoadError::Line {
            path: PathBuf::from("survey/bay.xyz"),
            line: 12,
            problem: "field 2 (y) is \"abc\", not a number".to_owned(),
        };
        assert_eq!(
            e.to_string(),
            "survey/bay.xyz: line 12: field 2 (y) is \"abc\", not a number"
        );
        let e = SurveyLoadError::Feature {
            path: PathBuf::from("shore.geojson"),
            feature: 3,
            problem: "x".to_owned(),
        };
        assert!(e.to_string().starts_with("shore.geojson: feature 3: "));
    }
}
