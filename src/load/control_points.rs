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
//! value that is not a finite number, a repeated or empty name.

use super::SurveyLoadError;
use super::delimited::{Delimiter, LineKind, decode_text, numbered_lines};
use crate::camera::calibrate::ControlPoint;
use glam::{DVec2, DVec3};
use std::collections::HashMap;
use std::path::Path;

const COLUMNS: [&str; 6] = ["name", "x", "y", "z", "u", "v"];

/// Reads the control points of `path`, in file order.
pub fn load_control_points(path: &Path) -> Result<Vec<ControlPoint>, SurveyLoadError> {
    let bytes = std::fs::read(path).map_err(|source| SurveyLoadError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_control_points(path, bytes)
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
    let mut first_line_of: HashMap<String, usize> = HashMap::new();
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
        let name = fields[columns[0]]
            .trim_matches(|c| c == '"' || c == '\'')
            .to_owned();
        if name.is_empty() {
            return Err(line_error(line, "the name is empty".to_owned()));
        }
        let mut values = [0.0; 5];
        for (k, value) in values.iter_mut().enumerate() {
            let column = COLUMNS[k + 1];
            let field = fields[columns[k + 1]];
            let v: f64 = field.parse().map_err(|_| {
                line_error(
                    line,
                    format!("{column} of {name} is \"{field}\", not a number"),
                )
            })?;
            if !v.is_finite() {
                return Err(line_error(
                    line,
                    format!("{column} of {name} is {field}: it must be finite"),
                ));
            }
            *value = v;
        }
        if let Some(first) = first_line_of.get(&name) {
            return Err(line_error(
                line,
                format!("the name {name} was already used on line {first}; names must be unique"),
            ));
        }
        first_line_of.insert(name.clone(), line);
        points.push(ControlPoint {
            name,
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
                    "the header {:?} has no column \"{want}\"; expected name,x,y,z,u,v",
                    fields.join(",")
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
