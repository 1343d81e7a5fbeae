//! Shorelines and breaklines: polylines from a CSV file or a GeoJSON file, into a
//! [`Shoreline`].
//!
//! CSV (`.csv`, `.txt`, `.xyz`): one `x,y` point per line, with the comment, header and
//! delimiter rules of `delimited.rs` (a header names the columns x/easting/…,
//! y/northing/…; without one the first two columns are taken; further columns are ignored).
//! A blank line ends a polyline. **Every CSV polyline is a closed ring** (a shoreline or an
//! island): the scene format describes the CSV shoreline as "x,y with a blank line between
//! rings". The closing segment back to the first point is implied, and a last point written
//! equal to the first is accepted and dropped. CSV has no way to say "open"; an open
//! breakline needs GeoJSON. A ring needs three distinct points.
//!
//! GeoJSON (`.geojson`, `.json`): a FeatureCollection, a single Feature or a bare geometry.
//! A LineString is an open breakline unless its last point equals its first (then a closed
//! ring); every ring of a Polygon (outer boundary and holes alike) becomes a closed ring;
//! Multi- and GeometryCollection geometries contribute each of their parts. A position may
//! carry a third value (z), which is ignored. Coordinates are taken as site-frame metres as
//! written; RFC 7946 prescribes longitude/latitude, but projected files are what a site
//! survey holds. Records are 1-based feature numbers (a bare geometry is feature 1).
//!
//! Crossing or self-crossing lines are not rejected here: the triangulation splits them and
//! reports it.

use super::SurveyLoadError;
use super::delimited::{
    Delimiter, LineKind, X_NAMES, Y_NAMES, decode_text, find_column, is_header, normalized_name,
    numbered_lines, parse_number,
};
use super::paths::{self, Input, limits};
use crate::bathymetry::survey::{Polyline, Shoreline};
use crate::budget::MemoryBudget;
use glam::DVec2;
use serde_json::Value;
use std::path::Path;

/// Loads the shoreline file at `path`, choosing the format by its extension (any case),
/// read through [`paths::read_input`]. (Its points are bounded by the file's size, which the
/// read charges; their triangulation is charged by `build_tin`.)
pub fn load_shoreline(path: &Path, budget: &MemoryBudget) -> Result<Shoreline, SurveyLoadError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let geojson = match extension.as_deref() {
        Some("csv" | "txt" | "xyz") => false,
        Some("geojson" | "json") => true,
        _ => {
            return Err(SurveyLoadError::UnsupportedFormat {
                path: path.to_owned(),
                what: "shoreline",
                supported: ".csv, .txt, .xyz (x,y rings) and .geojson, .json",
            });
        }
    };
    let bytes = paths::read_input(
        path,
        &Input::named("the shoreline file", limits::SURVEY),
        budget,
    )?;
    let lines = if geojson {
        // serde_json's `Value` tree is many times its text (a number is a 32-byte value, an
        // object a map): held while the features are read.
        let _parsed = budget
            .reserve(
                || "parsing the GeoJSON".to_owned(),
                super::json_cost::parsed_bytes(&bytes, super::json_cost::VALUE_TREE),
            )
            .map_err(|error| SurveyLoadError::Budget {
                path: path.to_owned(),
                error,
            })?;
        parse_geojson(path, &bytes)?
    } else {
        parse_csv(path, &decode_text(path, bytes)?)?
    };
    if lines.is_empty() {
        return Err(SurveyLoadError::NoData {
            path: path.to_owned(),
            problem: "the file holds no polylines".to_owned(),
        });
    }
    Ok(Shoreline {
        source: path.to_owned(),
        lines,
        records_are_features: geojson,
    })
}

/// Turns the points of one ring or line into a [`Polyline`]: a repeated closing point is
/// dropped (and makes an open line closed); a ring needs three distinct points, an open line
/// two. `Err` carries the problem without the place, which the caller knows.
fn make_polyline(
    mut points: Vec<DVec2>,
    mut closed: bool,
    record: usize,
) -> Result<Polyline, String> {
    if points.len() >= 2 && points.first() == points.last() {
        points.pop();
        closed = true;
    }
    let distinct = count_distinct_up_to_3(&points);
    if closed && distinct < 3 {
        return Err(format!(
            "a closed ring needs at least 3 distinct points, this one has {distinct}"
        ));
    }
    if !closed && distinct < 2 {
        return Err(format!(
            "a line needs at least 2 distinct points, this one has {distinct}"
        ));
    }
    Ok(Polyline {
        points,
        closed,
        record,
    })
}

/// The number of distinct points, counted up to 3 (all a validity check needs).
fn count_distinct_up_to_3(points: &[DVec2]) -> usize {
    let mut seen: Vec<DVec2> = Vec::with_capacity(3);
    for &p in points {
        if !seen.contains(&p) {
            seen.push(p);
            if seen.len() == 3 {
                break;
            }
        }
    }
    seen.len()
}

fn parse_csv(path: &Path, text: &str) -> Result<Vec<Polyline>, SurveyLoadError> {
    let line_error = |line, problem| SurveyLoadError::Line {
        path: path.to_owned(),
        line,
        problem,
    };
    let mut header: Option<(usize, &str)> = None;
    // Fixed by the first data line: delimiter, field count, x and y columns, its number.
    let mut layout: Option<(Delimiter, usize, usize, usize, usize)> = None;
    let mut lines = Vec::new();
    let mut ring: Vec<DVec2> = Vec::new();
    let mut ring_start = 0;
    let mut finish_ring = |ring: &mut Vec<DVec2>, start: usize| -> Result<(), SurveyLoadError> {
        if !ring.is_empty() {
            let polyline = make_polyline(std::mem::take(ring), true, start).map_err(|problem| {
                line_error(start, format!("the ring starting here: {problem}"))
            })?;
            lines.push(polyline);
        }
        Ok(())
    };
    for (number, kind) in numbered_lines(text) {
        let line = match kind {
            LineKind::Comment => continue,
            LineKind::Blank => {
                finish_ring(&mut ring, ring_start)?;
                continue;
            }
            LineKind::Content(line) => line,
        };
        if header.is_none() && layout.is_none() && is_header(line) {
            header = Some((number, line));
            continue;
        }
        let (delimiter, count, ix, iy, first) = match layout {
            Some(layout) => layout,
            None => {
                let delimiter = Delimiter::detect(line);
                let count = delimiter.fields(line).count();
                let (ix, iy) = csv_columns(path, header, delimiter)?;
                if ix.max(iy) >= count {
                    return Err(line_error(
                        number,
                        format!(
                            "{count} field(s) ({} separated); a shoreline line needs x and y{}",
                            delimiter.name(),
                            if header.is_some() {
                                " in the columns its header names"
                            } else {
                                ""
                            }
                        ),
                    ));
                }
                *layout.insert((delimiter, count, ix, iy, number))
            }
        };
        let mut x_field = "";
        let mut y_field = "";
        let mut fields = 0;
        for (i, field) in delimiter.fields(line).enumerate() {
            if i == ix {
                x_field = field;
            }
            if i == iy {
                y_field = field;
            }
            fields = i + 1;
        }
        if fields != count {
            return Err(line_error(
                number,
                format!(
                    "{fields} field(s) ({} separated), but line {first} has {count}",
                    delimiter.name()
                ),
            ));
        }
        let x = parse_number(path, number, ix, "x", x_field)?;
        let y = parse_number(path, number, iy, "y", y_field)?;
        if !(x.is_finite() && y.is_finite()) {
            return Err(line_error(
                number,
                format!(
                    "the point ({}, {}) is not finite; a shoreline needs every point",
                    crate::messages::cut(x_field, crate::messages::MAX_QUOTED_CHARS),
                    crate::messages::cut(y_field, crate::messages::MAX_QUOTED_CHARS)
                ),
            ));
        }
        if ring.is_empty() {
            ring_start = number;
        }
        ring.push(DVec2::new(x, y));
    }
    finish_ring(&mut ring, ring_start)?;
    if lines.is_empty() {
        let problem = match header {
            Some((line, _)) => {
                format!("line {line} is a header but no points follow it")
            }
            None if text.trim().is_empty() => "the file is empty".to_owned(),
            None => "the file holds only comments and blank lines, no points".to_owned(),
        };
        return Err(SurveyLoadError::NoData {
            path: path.to_owned(),
            problem,
        });
    }
    Ok(lines)
}

/// The x and y columns: by header name, or the first two.
fn csv_columns(
    path: &Path,
    header: Option<(usize, &str)>,
    delimiter: Delimiter,
) -> Result<(usize, usize), SurveyLoadError> {
    let Some((line, text)) = header else {
        return Ok((0, 1));
    };
    let names: Vec<String> = delimiter.fields(text).map(normalized_name).collect();
    match (find_column(&names, X_NAMES), find_column(&names, Y_NAMES)) {
        (Some(x), Some(y)) => Ok((x, y)),
        (None, None) => Ok((0, 1)),
        (x, _) => Err(SurveyLoadError::Line {
            path: path.to_owned(),
            line,
            problem: format!(
                "the header has no {} column; name the columns one of {} (x) and {} (y), or \
                 remove the header to take the first two columns",
                if x.is_none() { "x" } else { "y" },
                X_NAMES.join("/"),
                Y_NAMES.join("/"),
            ),
        }),
    }
}

fn parse_geojson(path: &Path, bytes: &[u8]) -> Result<Vec<Polyline>, SurveyLoadError> {
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let root: Value = serde_json::from_slice(bytes).map_err(|e| {
        if e.is_eof() && bytes.iter().all(u8::is_ascii_whitespace) {
            SurveyLoadError::NoData {
                path: path.to_owned(),
                problem: "the file is empty".to_owned(),
            }
        } else {
            // serde_json's message ends in " at line L column C", which the variant prints
            // in front instead.
            let message = e.to_string();
            let position = format!(" at line {} column {}", e.line(), e.column());
            SurveyLoadError::JsonSyntax {
                path: path.to_owned(),
                line: e.line(),
                column: e.column(),
                message: message
                    .strip_suffix(&position)
                    .unwrap_or(&message)
                    .to_owned(),
            }
        }
    })?;
    let feature_error = |feature, problem| SurveyLoadError::Feature {
        path: path.to_owned(),
        feature,
        problem,
    };
    let mut lines = Vec::new();
    match type_of(&root) {
        Some("FeatureCollection") => {
            let features = root
                .get("features")
                .and_then(Value::as_array)
                .ok_or_else(|| SurveyLoadError::NoData {
                    path: path.to_owned(),
                    problem: "the FeatureCollection has no \"features\" array".to_owned(),
                })?;
            for (index, feature) in features.iter().enumerate() {
                let number = index + 1;
                read_feature(feature, number, &mut lines).map_err(|p| feature_error(number, p))?;
            }
        }
        Some("Feature") => read_feature(&root, 1, &mut lines).map_err(|p| feature_error(1, p))?,
        _ => read_geometry(&root, 1, &mut lines).map_err(|p| feature_error(1, p))?,
    }
    Ok(lines)
}

fn type_of(value: &Value) -> Option<&str> {
    value.get("type").and_then(Value::as_str)
}

fn read_feature(feature: &Value, record: usize, out: &mut Vec<Polyline>) -> Result<(), String> {
    if type_of(feature) != Some("Feature") {
        return Err(match type_of(feature) {
            Some(other) => format!("is a {other:?}, not a \"Feature\""),
            None => "is not a GeoJSON Feature (no \"type\": \"Feature\")".to_owned(),
        });
    }
    match feature.get("geometry") {
        None | Some(Value::Null) => Err(
            "has no geometry; give it a LineString or Polygon, or remove the feature".to_owned(),
        ),
        Some(geometry) => read_geometry(geometry, record, out),
    }
}

fn read_geometry(geometry: &Value, record: usize, out: &mut Vec<Polyline>) -> Result<(), String> {
    let coordinates = || {
        geometry
            .get("coordinates")
            .ok_or_else(|| "the geometry has no \"coordinates\"".to_owned())
    };
    match type_of(geometry) {
        Some("LineString") => out.push(line_string(coordinates()?, false, record)?),
        Some("MultiLineString") => {
            for (i, line) in array(coordinates()?, "MultiLineString coordinates")?
                .iter()
                .enumerate()
            {
                out.push(
                    line_string(line, false, record)
                        .map_err(|p| format!("line {} of the MultiLineString: {p}", i + 1))?,
                );
            }
        }
        Some("Polygon") => polygon(coordinates()?, record, out)?,
        Some("MultiPolygon") => {
            for (i, rings) in array(coordinates()?, "MultiPolygon coordinates")?
                .iter()
                .enumerate()
            {
                polygon(rings, record, out)
                    .map_err(|p| format!("polygon {} of the MultiPolygon: {p}", i + 1))?;
            }
        }
        Some("GeometryCollection") => {
            let geometries = geometry
                .get("geometries")
                .ok_or("the GeometryCollection has no \"geometries\"")?;
            for (i, part) in array(geometries, "GeometryCollection geometries")?
                .iter()
                .enumerate()
            {
                read_geometry(part, record, out)
                    .map_err(|p| format!("geometry {} of the GeometryCollection: {p}", i + 1))?;
            }
        }
        Some(other @ ("Point" | "MultiPoint")) => {
            return Err(format!(
                "a {other} is not a shoreline; use LineString, MultiLineString, Polygon or \
                 MultiPolygon"
            ));
        }
        Some(other) => {
            return Err(format!(
                "unsupported geometry type {other:?}; use LineString, MultiLineString, \
                 Polygon or MultiPolygon"
            ));
        }
        None => return Err("is not a GeoJSON geometry (no \"type\")".to_owned()),
    }
    Ok(())
}

fn array<'a>(value: &'a Value, what: &str) -> Result<&'a Vec<Value>, String> {
    value
        .as_array()
        .ok_or_else(|| format!("the {what} are not an array"))
}

fn polygon(rings: &Value, record: usize, out: &mut Vec<Polyline>) -> Result<(), String> {
    for (i, ring) in array(rings, "Polygon rings")?.iter().enumerate() {
        let which = if i == 0 {
            "the outer ring".to_owned()
        } else {
            format!("hole {i}")
        };
        out.push(line_string(ring, true, record).map_err(|p| format!("{which}: {p}"))?);
    }
    Ok(())
}

fn line_string(positions: &Value, closed: bool, record: usize) -> Result<Polyline, String> {
    let positions = array(positions, "coordinates")?;
    let mut points = Vec::with_capacity(positions.len());
    for (i, position) in positions.iter().enumerate() {
        let numbers = position.as_array().map(|p| {
            p.iter()
                .take(2)
                .map(Value::as_f64)
                .collect::<Option<Vec<f64>>>()
        });
        match numbers {
            Some(Some(xy)) if xy.len() == 2 => points.push(DVec2::new(xy[0], xy[1])),
            _ => {
                return Err(format!(
                    "position {} is {}, not [x, y] or [x, y, z]",
                    i + 1,
                    crate::messages::cut(&position.to_string(), crate::messages::MAX_QUOTED_CHARS)
                ));
            }
        }
    }
    make_polyline(points, closed, record)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closing_repeat_is_dropped_and_closes_a_line() {
        let square = vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y, DVec2::ZERO];
        let p = make_polyline(square, false, 4).unwrap();
        assert!(p.closed);
        assert_eq!(p.points.len(), 4);
        assert_eq!(p.record, 4);
        let open = make_polyline(vec![DVec2::ZERO, DVec2::X], false, 1).unwrap();
        assert!(!open.closed);
        assert!(make_polyline(vec![DVec2::ZERO, DVec2::X, DVec2::X], true, 1).is_err());
        assert!(make_polyline(vec![DVec2::ZERO, DVec2::ZERO], false, 1).is_err());
    }
}
