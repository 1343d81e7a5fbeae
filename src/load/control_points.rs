//! Control points for camera calibration: a CSV file with the header `name,x,y,z,u,v`.
//! x, y, z are site coordinates in metres (x east, y north, z up); u, v are the pixel where
//! the point appears in the photo, measured from the top-left corner of the *oriented*
//! photo (as a viewer shows it after applying its EXIF orientation), u to the right, v down,
//! in the continuous convention where pixel (i, j) covers [i, i+1) × [j, j+1).
//!
//! The file follows the survey loaders' text rules (delimited.rs): UTF-8, a byte-order mark
//! skipped, `#` comment lines and blank lines ignored but counted. The delimiter is a comma;
//! columns may come in any order but all six must be named in the header (case and quotes
//! ignored). Every error names the file and the 1-based line: a missing or extra field, a
//! value that is not a finite number, a repeated, empty or over-long name
//! ([`MAX_NAME_CHARS`]).
//!
//! The file is read under the input policy (`load::paths`): a regular file of at most
//! [`limits::TEXT`] bytes, charged to the run's budget, so a symlink to `/dev/zero` is
//! refused unread. What is kept per point beyond the text is small and bounded by the
//! file's size (a name of ≤ 256 characters, five numbers).

use super::SurveyLoadError;
use super::delimited::{Delimiter, LineKind, decode_text, numbered_lines};
use super::paths::{Input, InputError, limits, read_input};
use crate::budget::MemoryBudget;
use crate::camera::calibrate::ControlPoint;
use crate::messages::quote;
use glam::{DVec2, DVec3};
use std::collections::HashMap;
use std::path::Path;

const COLUMNS: [&str; 6] = ["name", "x", "y", "z", "u", "v"];

/// Longest control-point name, in characters. A name is a label on a survey board ("T01",
/// "quay corner NE"); it is printed in the report's table and in the camera file's header,
/// so one of megabytes would make both unreadable.
pub const MAX_NAME_CHARS: usize = 256;

/// Most control points one file may hold. A photo's survey has tens of points; a hundred
/// thousand is already a generated file, and the calibration's cost grows with the count.
pub const MAX_POINTS: usize = 100_000;

/// Why a control-point file could not be loaded: it could not be read under the input
/// policy, or its text is wrong (with the line).
#[derive(Debug, thiserror::Error)]
pub enum ControlPointsError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Parse(#[from] SurveyLoadError),
}

/// Reads the control points of `path`, in file order, charging the file's bytes to
/// `budget`.
pub fn load_control_points(
    path: &Path,
    budget: &MemoryBudget,
) -> Result<Vec<ControlPoint>, ControlPointsError> {
    let bytes = read_input(
        path,
        &Input::named("the control-point file", limits::TEXT),
        budget,
    )?;
    Ok(parse_control_points(path, bytes)?)
}

/// Parses control-point CSV `bytes`; `path` names the file in errors.
pub fn parse_control_points(
    path: &Path,
    bytes: Vec<u8>,
) -> Result<Vec<ControlPoint>, SurveyLoadError> {
    let text = decode_text(path, bytes)?;
    let line_error = |line: usize, problem: String| SurveyLoadError::Line {
        path: path.to_owned(),
        line,
        problem,
    };
    let mut columns: Option<[usize; 6]> = None;
    let mut points: Vec<ControlPoint> = Vec::new();
    // Names borrowed from the text, not copied: a 256 MiB file of short lines holds millions.
    let mut first_line_of: HashMap<&str, usize> = HashMap::new();
    for (line, kind) in numbered_lines(&text) {
        let LineKind::Content(content) = kind else {
            continue;
        };
        let fields: Vec<&str> = Delimiter::Comma.fields(content).collect();
        let Some(columns) = columns else {
            columns = Some(header(&fields).map_err(|p| line_error(line, p))?);
            continue;
        };
        if fields.len() != COLUMNS.len() {
            return Err(line_error(
                line,
                format!(
                    "{} comma-separated fields, expected 6 (name,x,y,z,u,v)",
                    fields.len()
                ),
            ));
        }
        let name = fields[columns[0]].trim_matches(|c| c == '"' || c == '\'');
        if name.is_empty() {
            return Err(line_error(line, "the name is empty".to_owned()));
        }
        if name.chars().any(char::is_control) {
            return Err(line_error(
                line,
                format!(
                    "the name {} holds a control character; names are printed in the report \
                     and in the camera file",
                    quote(name)
                ),
            ));
        }
        if name.chars().count() > MAX_NAME_CHARS {
            return Err(line_error(
                line,
                format!(
                    "the name {} is longer than {MAX_NAME_CHARS} characters",
                    quote(name)
                ),
            ));
        }
        let mut values = [0.0; 5];
        for (k, value) in values.iter_mut().enumerate() {
            let column = COLUMNS[k + 1];
            let field = fields[columns[k + 1]];
            let v: f64 = field.parse().map_err(|_| {
                line_error(
                    line,
                    format!("{column} of {name} is {}, not a number", quote(field)),
                )
            })?;
            if !v.is_finite() {
                return Err(line_error(
                    line,
                    format!("{column} of {name} is {}: it must be finite", quote(field)),
                ));
            }
            *value = v;
        }
        if let Some(first) = first_line_of.get(name) {
            return Err(line_error(
                line,
                format!("the name {name} was already used on line {first}; names must be unique"),
            ));
        }
        first_line_of.insert(name, line);
        if points.len() == MAX_POINTS {
            return Err(line_error(
                line,
                format!("more than {MAX_POINTS} control points; a calibration needs tens"),
            ));
        }
        points.push(ControlPoint {
            name: name.to_owned(),
            site_m: DVec3::new(values[0], values[1], values[2]),
            pixel: DVec2::new(values[3], values[4]),
        });
    }
    if columns.is_none() {
        return Err(SurveyLoadError::NoData {
            path: path.to_owned(),
            problem: "the file is empty; expected the header name,x,y,z,u,v and one line per control point".to_owned(),
        });
    }
    if points.is_empty() {
        return Err(SurveyLoadError::NoData {
            path: path.to_owned(),
            problem: "the file has a header but no control points".to_owned(),
        });
    }
    Ok(points)
}

/// The column of each of name, x, y, z, u, v.
fn header(fields: &[&str]) -> Result<[usize; 6], String> {
    let names: Vec<String> = fields
        .iter()
        .map(|f| {
            f.trim_matches(|c: char| c == '"' || c == '\'' || c == ' ')
                .to_lowercase()
        })
        .collect();
    let mut out = [0; 6];
    for (k, want) in COLUMNS.iter().enumerate() {
        let found: Vec<usize> = (0..names.len()).filter(|&i| names[i] == *want).collect();
        match found.as_slice() {
            [i] => out[k] = *i,
            [] => {
                return Err(format!(
                    "the header {} has no column \"{want}\"; expected name,x,y,z,u,v",
                    quote(&fields.join(","))
                ));
            }
            _ => return Err(format!("the header names the column \"{want}\" twice")),
        }
    }
    if names.len() != COLUMNS.len() {
        return Err(format!(
            "the header has {} columns; expected exactly name,x,y,z,u,v",
            names.len()
        ));
    }
    Ok(out)
}
