//! Soundings: survey points from a text file (XYZ, CSV) or the cells of a GeoTIFF grid, into
//! a [`SoundingSet`].
//!
//! Text files follow the rules of [`super::delimited`] (comments, header, delimiter). With a
//! header, the x, y and value columns are found by name (any other columns are ignored);
//! without one, the first three columns are x, y and the value. Every data line must have as
//! many fields as the first one, so a truncated or merged line is reported, not misread.
//! A point with a non-finite coordinate or value (`nan`, `inf`) is dropped and counted, not
//! an error: survey exports use NaN for "no sounding".
//!
//! Speed: a 10⁷-line file is read whole, then parsed in fixed-size chunks on the rayon pool.
//! The chunk boundaries depend only on the bytes, and the chunks are joined in file order, so
//! the result (and the first error reported) does not depend on the thread count.

use super::SurveyLoadError;
use super::delimited::{
    Delimiter, LineKind, VALUE_NAMES, X_NAMES, Y_NAMES, classify, decode_text, find_column,
    is_header, normalized_name, parse_number,
};
use super::paths::{self, Input, limits};
use crate::bathymetry::survey::{Sounding, SoundingSet};
use crate::budget::MemoryBudget;
use glam::DVec2;
use rayon::prelude::*;
use std::path::Path;

/// How many record numbers of dropped non-finite points a [`SoundingSet`] keeps for the
/// report.
pub const FIRST_NON_FINITE_KEPT: usize = 10;

/// Bytes of text per parallel chunk: large enough that the per-chunk overhead vanishes, small
/// enough that two cores share a 10 MB file evenly.
const CHUNK_BYTES: usize = 1 << 20;

/// Loads the soundings file at `path`, choosing the format by its extension (any case):
/// `.xyz`, `.csv`, `.txt` are text points; `.tif`, `.tiff` a single-band GeoTIFF grid (see
/// [`super::geotiff`]). Fails when fewer than three finite points remain.
///
/// The file is read through [`paths::read_input`]; the points (at most one per line of a
/// text file, one per cell of a grid) are charged to `budget` before they are parsed, after
/// checking that their triangulation (`bathymetry::BYTES_PER_POINT` each) would fit too.
pub fn load_soundings(path: &Path, budget: &MemoryBudget) -> Result<SoundingSet, SurveyLoadError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let set = match extension.as_deref() {
        Some("xyz" | "csv" | "txt") => {
            let input = Input::named("the soundings file", limits::SURVEY);
            let bytes = paths::read_input(path, &input, budget)?;
            let lines = bytes.iter().filter(|&&b| b == b'\n').count() as u64 + 1;
            let budget_error = |source| SurveyLoadError::Budget {
                path: path.to_owned(),
                error: source,
            };
            let what = || format!("the soundings of {lines} lines and their triangulation");
            budget
                .check(
                    what,
                    lines.saturating_mul(crate::bathymetry::BYTES_PER_POINT),
                )
                .map_err(budget_error)?;
            budget
                .charge(
                    || format!("the soundings of {lines} lines"),
                    lines.saturating_mul(std::mem::size_of::<Sounding>() as u64),
                )
                .map_err(budget_error)?;
            let text = decode_text(path, bytes)?;
            parse_soundings(path, &text)?
        }
        Some("tif" | "tiff") => super::geotiff::load_geotiff_soundings(path, budget)?,
        _ => {
            return Err(SurveyLoadError::UnsupportedFormat {
                path: path.to_owned(),
                what: "soundings",
                supported: ".xyz, .csv, .txt (text points) and .tif, .tiff (GeoTIFF grid)",
            });
        }
    };
    require_three_points(set)
}

/// The `< 3 points` check shared by the text and grid paths. (Whether the points span an
/// area, not a line, is the triangulation's check.)
fn require_three_points(set: SoundingSet) -> Result<SoundingSet, SurveyLoadError> {
    if set.points.len() < 3 {
        return Err(SurveyLoadError::TooFewPoints {
            path: set.source,
            finite: set.points.len(),
            read: set.records_read,
            dropped: set.non_finite_dropped,
        });
    }
    Ok(set)
}

/// Where the three wanted values sit in a data line.
#[derive(Clone, Copy, Debug)]
struct Columns {
    x: usize,
    y: usize,
    value: usize,
    /// Fields every data line must have (those of the first data line).
    count: usize,
    /// The line that fixed `count`, for messages.
    first_data_line: usize,
    delimiter: Delimiter,
}

/// Parses the text of a soundings file (everything but the `< 3` check).
fn parse_soundings(path: &Path, text: &str) -> Result<SoundingSet, SurveyLoadError> {
    let mut header: Option<(usize, &str)> = None;
    let mut first_data: Option<(usize, usize, &str)> = None;
    let mut offset = 0;
    for (index, raw) in text.split('\n').enumerate() {
        let line_number = index + 1;
        if let LineKind::Content(line) = classify(raw) {
            if header.is_none() && first_data.is_none() && is_header(line) {
                header = Some((line_number, line));
            } else {
                first_data = Some((line_number, offset, line));
                break;
            }
        }
        offset += raw.len() + 1;
    }
    let Some((first_data_line, data_offset, data_line)) = first_data else {
        return Err(no_data(path, text, header));
    };
    let delimiter = Delimiter::detect(data_line);
    let count = delimiter.fields(data_line).count();
    let columns = resolve_columns(path, header, delimiter, count, first_data_line)?;

    let data = &text[data_offset.min(text.len())..];
    let chunks = split_into_chunks(data, first_data_line);
    let parsed: Vec<Result<Chunk, SurveyLoadError>> = chunks
        .par_iter()
        .map(|&(chunk, first_line)| parse_chunk(path, chunk, first_line, &columns))
        .collect();

    let mut set = SoundingSet {
        source: path.to_owned(),
        points: Vec::new(),
        records_read: 0,
        non_finite_dropped: 0,
        first_non_finite: Vec::new(),
        grid_width: None,
    };
    let mut chunks_ok = Vec::with_capacity(parsed.len());
    for chunk in parsed {
        chunks_ok.push(chunk?);
    }
    set.points
        .reserve_exact(chunks_ok.iter().map(|c| c.points.len()).sum());
    for chunk in chunks_ok {
        set.points.extend_from_slice(&chunk.points);
        set.records_read += chunk.records;
        set.non_finite_dropped += chunk.dropped;
        let room = FIRST_NON_FINITE_KEPT.saturating_sub(set.first_non_finite.len());
        set.first_non_finite
            .extend(chunk.first_dropped.iter().take(room));
    }
    Ok(set)
}

/// The error for a file without data lines, saying what it does hold.
fn no_data(path: &Path, text: &str, header: Option<(usize, &str)>) -> SurveyLoadError {
    let problem = match header {
        Some((line, _)) => {
            format!("line {line} is a header (no field is a number) but no data lines follow it")
        }
        None if text.trim().is_empty() => "the file is empty".to_owned(),
        None => "the file holds only comments and blank lines, no data lines".to_owned(),
    };
    SurveyLoadError::NoData {
        path: path.to_owned(),
        problem,
    }
}

/// Finds the x, y and value columns: by header name, or the first three.
fn resolve_columns(
    path: &Path,
    header: Option<(usize, &str)>,
    delimiter: Delimiter,
    count: usize,
    first_data_line: usize,
) -> Result<Columns, SurveyLoadError> {
    let line_error = |line, problem| SurveyLoadError::Line {
        path: path.to_owned(),
        line,
        problem,
    };
    let (x, y, value) = match header {
        None => (0, 1, 2),
        Some((header_line, text)) => {
            let names: Vec<String> = delimiter.fields(text).map(normalized_name).collect();
            let found = [
                find_column(&names, X_NAMES),
                find_column(&names, Y_NAMES),
                find_column(&names, VALUE_NAMES),
            ];
            match found {
                [Some(x), Some(y), Some(value)] => {
                    if let Some(widest) = [x, y, value].into_iter().max().filter(|&c| c >= count) {
                        return Err(line_error(
                            first_data_line,
                            format!(
                                "{count} field(s) ({} separated), but the header on line \
                                 {header_line} puts a wanted column in field {}",
                                delimiter.name(),
                                widest + 1
                            ),
                        ));
                    }
                    (x, y, value)
                }
                [None, None, None] => (0, 1, 2),
                _ => {
                    let missing: Vec<&str> = ["x", "y", "value"]
                        .into_iter()
                        .zip(found)
                        .filter(|(_, f)| f.is_none())
                        .map(|(role, _)| role)
                        .collect();
                    return Err(line_error(
                        header_line,
                        format!(
                            "the header has no {} column; name the columns one of {} (x), \
                             {} (y) and {} (value), or remove the header to take the first \
                             three columns",
                            missing.join(" or "),
                            X_NAMES.join("/"),
                            Y_NAMES.join("/"),
                            VALUE_NAMES.join("/"),
                        ),
                    ));
                }
            }
        }
    };
    if header.is_none() && count < 3 {
        return Err(line_error(
            first_data_line,
            format!(
                "{count} field(s) ({} separated); a soundings line needs x, y and a value",
                delimiter.name()
            ),
        ));
    }
    Ok(Columns {
        x,
        y,
        value,
        count,
        first_data_line,
        delimiter,
    })
}

/// Cuts `data` (which starts at line `first_line`) into chunks of about [`CHUNK_BYTES`] that
/// end just after a line feed, each with the number of its first line.
fn split_into_chunks(data: &str, first_line: usize) -> Vec<(&str, usize)> {
    let bytes = data.as_bytes();
    let mut chunks = Vec::with_capacity(data.len() / CHUNK_BYTES + 1);
    let mut start = 0;
    let mut line = first_line;
    while start < bytes.len() {
        let target = (start + CHUNK_BYTES).min(bytes.len());
        let end = match bytes[target..].iter().position(|&b| b == b'\n') {
            Some(newline) => target + newline + 1,
            None => bytes.len(),
        };
        // Cutting just after a line feed (ASCII) always lands on a character boundary.
        let chunk = &data[start..end];
        chunks.push((chunk, line));
        line += chunk.bytes().filter(|&b| b == b'\n').count();
        start = end;
    }
    chunks
}

/// What one chunk of lines yielded.
struct Chunk {
    points: Vec<Sounding>,
    records: usize,
    dropped: usize,
    first_dropped: Vec<usize>,
}

fn parse_chunk(
    path: &Path,
    chunk: &str,
    first_line: usize,
    columns: &Columns,
) -> Result<Chunk, SurveyLoadError> {
    let mut out = Chunk {
        points: Vec::with_capacity(chunk.len() / 24),
        records: 0,
        dropped: 0,
        first_dropped: Vec::new(),
    };
    for (index, raw) in chunk.split('\n').enumerate() {
        let LineKind::Content(line) = classify(raw) else {
            continue;
        };
        let line_number = first_line + index;
        let mut wanted = ["", "", ""];
        let mut count = 0;
        for (i, field) in columns.delimiter.fields(line).enumerate() {
            if i == columns.x {
                wanted[0] = field;
            }
            if i == columns.y {
                wanted[1] = field;
            }
            if i == columns.value {
                wanted[2] = field;
            }
            count = i + 1;
        }
        if count != columns.count {
            return Err(SurveyLoadError::Line {
                path: path.to_owned(),
                line: line_number,
                problem: format!(
                    "{count} field(s) ({} separated), but line {} has {}",
                    columns.delimiter.name(),
                    columns.first_data_line,
                    columns.count
                ),
            });
        }
        let x = parse_number(path, line_number, columns.x, "x", wanted[0])?;
        let y = parse_number(path, line_number, columns.y, "y", wanted[1])?;
        let value = parse_number(path, line_number, columns.value, "value", wanted[2])?;
        out.records += 1;
        if x.is_finite() && y.is_finite() && value.is_finite() {
            out.points.push(Sounding {
                position: DVec2::new(x, y),
                value,
                record: line_number,
            });
        } else {
            out.dropped += 1;
            if out.first_dropped.len() < FIRST_NON_FINITE_KEPT {
                out.first_dropped.push(line_number);
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<SoundingSet, SurveyLoadError> {
        parse_soundings(Path::new("t.xyz"), text)
    }

    #[test]
    fn chunks_cover_the_text_and_count_lines() {
        let line = "1.0 2.0 3.0\n";
        let text = line.repeat(CHUNK_BYTES / line.len() * 3 + 7);
        let chunks = split_into_chunks(&text, 5);
        assert!(chunks.len() >= 3);
        assert_eq!(chunks.iter().map(|c| c.0.len()).sum::<usize>(), text.len());
        for pair in chunks.windows(2) {
            assert!(pair[0].0.ends_with('\n'));
            assert_eq!(pair[1].1, pair[0].1 + pair[0].0.matches('\n').count());
        }
        let set = parse(&text).unwrap();
        assert_eq!(set.points.len(), text.lines().count());
        // Records are line numbers, in file order, across chunk seams.
        assert!(
            set.points
                .iter()
                .enumerate()
                .all(|(i, p)| p.record == i + 1)
        );
    }

    #[test]
    fn an_error_in_a_late_chunk_names_its_absolute_line() {
        let line = "1.0 2.0 3.0\n";
        let lines = CHUNK_BYTES / line.len() * 2;
        let mut text = line.repeat(lines);
        text.push_str("1.0 oops 3.0\n");
        let err = parse(&text).unwrap_err().to_string();
        assert!(
            err.contains(&format!("line {}:", lines + 1)) && err.contains("field 2 (y)"),
            "{err}"
        );
    }

    #[test]
    fn header_columns_found_by_name() {
        // Semicolons with decimal commas, as a German spreadsheet writes them.
        let set = parse("id;Depth (m);N;E\n7;4,5;2;1\n").unwrap();
        assert_eq!(set.points[0].value, 4.5);
        let set = parse("id,depth_m,northing,easting,q\n7,4.5,2,1,9\n").unwrap();
        assert_eq!(set.points[0].position, DVec2::new(1.0, 2.0));
        assert_eq!(set.points[0].value, 4.5);
        assert_eq!(set.points[0].record, 2);
    }
}
