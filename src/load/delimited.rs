//! The small tokenizer that the soundings and the shoreline text formats share: lines with
//! their 1-based numbers, comments, blank lines, a header, and the field delimiter.
//!
//! The rules, one set for every text file the survey loaders read:
//! - The bytes must be UTF-8 (ASCII is); a UTF-8 byte-order mark at the start is skipped.
//!   Lines end in LF or CRLF.
//! - A line whose first non-blank characters are `#`, `%` or `//` is a comment. A line of
//!   nothing but spaces and tabs is blank. Both still count for line numbers.
//! - The delimiter is detected once per file, from the first data line: a semicolon if the
//!   line has one (so European files with decimal commas, `1,5;2,5;3`, are not split at the
//!   commas, and a number with one decimal comma is read), else a comma if it has one, else
//!   runs of spaces and tabs. Fields are trimmed of spaces and tabs around a comma or
//!   semicolon.
//! - The first non-comment line is a header when *none* of its fields is a number. (A line
//!   with some numbers and a typo, `1.0,2.x,3`, is data, so the typo is reported rather than
//!   the line taken for a header.) Header names are matched loosely: case is ignored, quotes
//!   are removed, and only the leading letters count, so `Depth (m)`, `depth_m` and `DEPTH`
//!   all name a depth column.

use super::SurveyLoadError;
use std::path::Path;

/// How the fields of a line are separated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Delimiter {
    Comma,
    Semicolon,
    /// One or more spaces or tabs, in any mix.
    Whitespace,
}

impl Delimiter {
    /// The delimiter a data line uses.
    pub(crate) fn detect(line: &str) -> Delimiter {
        if line.contains(';') {
            Delimiter::Semicolon
        } else if line.contains(',') {
            Delimiter::Comma
        } else {
            Delimiter::Whitespace
        }
    }

    /// The fields of `line`, trimmed.
    pub(crate) fn fields(self, line: &str) -> Fields<'_> {
        Fields {
            rest: Some(line),
            delimiter: self,
        }
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            Delimiter::Comma => "comma",
            Delimiter::Semicolon => "semicolon",
            Delimiter::Whitespace => "spaces or tabs",
        }
    }
}

fn is_blank(c: char) -> bool {
    c == ' ' || c == '\t'
}

/// The fields of one line (see [`Delimiter::fields`]).
pub(crate) struct Fields<'a> {
    rest: Option<&'a str>,
    delimiter: Delimiter,
}

impl<'a> Iterator for Fields<'a> {
    type Item = &'a str;

    // Byte searches, not `char` patterns: this runs for every field of a 10⁷-line file, and
    // every byte it looks for is ASCII, so the cuts always land on character boundaries.
    fn next(&mut self) -> Option<&'a str> {
        let rest = self.rest?;
        let bytes = rest.as_bytes();
        let is_blank_byte = |b: &u8| *b == b' ' || *b == b'\t';
        match self.delimiter {
            Delimiter::Whitespace => {
                let Some(start) = bytes.iter().position(|b| !is_blank_byte(b)) else {
                    self.rest = None;
                    return None;
                };
                let end = bytes[start..]
                    .iter()
                    .position(is_blank_byte)
                    .map_or(bytes.len(), |len| start + len);
                self.rest = Some(&rest[end..]);
                Some(&rest[start..end])
            }
            Delimiter::Comma | Delimiter::Semicolon => {
                let separator = if self.delimiter == Delimiter::Comma {
                    b','
                } else {
                    b';'
                };
                let field = match bytes.iter().position(|&b| b == separator) {
                    Some(end) => {
                        self.rest = Some(&rest[end + 1..]);
                        &rest[..end]
                    }
                    None => {
                        self.rest = None;
                        rest
                    }
                };
                Some(field.trim_matches(is_blank))
            }
        }
    }
}

/// What a line holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LineKind<'a> {
    Blank,
    Comment,
    /// A header or data line, without its line ending.
    Content(&'a str),
}

/// Classifies one line (LF already removed; a CR before it is removed here).
pub(crate) fn classify(line: &str) -> LineKind<'_> {
    let line = line.strip_suffix('\r').unwrap_or(line);
    let start = line.trim_start_matches(is_blank);
    if start.is_empty() {
        LineKind::Blank
    } else if start.starts_with('#') || start.starts_with('%') || start.starts_with("//") {
        LineKind::Comment
    } else {
        LineKind::Content(line)
    }
}

/// The lines of `text` with their 1-based numbers.
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, LineKind<'_>)> {
    text.split('\n')
        .enumerate()
        .map(|(index, line)| (index + 1, classify(line)))
}

/// The file's text: UTF-8 checked (the error names the line of the first bad byte), a
/// byte-order mark removed.
pub(crate) fn decode_text(path: &Path, bytes: Vec<u8>) -> Result<String, SurveyLoadError> {
    let text = String::from_utf8(bytes).map_err(|error| {
        let valid = error.utf8_error().valid_up_to();
        let line = error.as_bytes()[..valid]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        SurveyLoadError::Line {
            path: path.to_owned(),
            line,
            problem: format!(
                "byte {} of the file is not UTF-8 text; save the file as UTF-8 or ASCII",
                valid + 1
            ),
        }
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    })
}

/// Whether the first content line is a header: none of its fields is a number.
pub(crate) fn is_header(line: &str) -> bool {
    !Delimiter::detect(line)
        .fields(line)
        .any(|field| field.parse::<f64>().is_ok())
}

/// A header name reduced for matching: quotes removed, lower case, leading letters only.
pub(crate) fn normalized_name(field: &str) -> String {
    field
        .trim_matches(|c: char| c == '"' || c == '\'' || is_blank(c))
        .chars()
        .take_while(|c| c.is_alphabetic())
        .flat_map(char::to_lowercase)
        .collect()
}

/// The 0-based index of the first header field whose name is one of `accepted`.
pub(crate) fn find_column(names: &[String], accepted: &[&str]) -> Option<usize> {
    names
        .iter()
        .position(|name| accepted.contains(&name.as_str()))
}

/// Names accepted for the x (east) column.
pub(crate) const X_NAMES: &[&str] = &["x", "easting", "east", "e", "lon", "long", "longitude"];
/// Names accepted for the y (north) column.
pub(crate) const Y_NAMES: &[&str] = &["y", "northing", "north", "n", "lat", "latitude"];
/// Names accepted for the value column.
pub(crate) const VALUE_NAMES: &[&str] = &[
    "z",
    "depth",
    "elevation",
    "elev",
    "value",
    "h",
    "height",
    "sounding",
];

/// Parses field `index` (0-based) of a data line as a number (NaN and infinities included;
/// the caller decides about those). A single decimal comma is accepted.
pub(crate) fn parse_number(
    path: &Path,
    line: usize,
    index: usize,
    role: &str,
    field: &str,
) -> Result<f64, SurveyLoadError> {
    if let Ok(number) = field.parse::<f64>() {
        return Ok(number);
    }
    // A decimal comma (`4,5` in a semicolon-separated file from a German or French
    // spreadsheet): tried only after the usual parse failed, so it costs nothing otherwise.
    if field.matches(',').count() == 1
        && !field.contains('.')
        && let Ok(number) = field.replace(',', ".").parse::<f64>()
    {
        return Ok(number);
    }
    Err(SurveyLoadError::Line {
        path: path.to_owned(),
        line,
        problem: if field.is_empty() {
            format!("field {} ({role}) is empty", index + 1)
        } else {
            format!(
                "field {} ({role}) is {}, not a number",
                index + 1,
                crate::messages::quote(field)
            )
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(line: &str) -> Vec<&str> {
        Delimiter::detect(line).fields(line).collect()
    }

    #[test]
    fn delimiters_split_and_trim() {
        assert_eq!(fields("1,2 , 3"), ["1", "2", "3"]);
        assert_eq!(fields("1,5;2,5;3"), ["1,5", "2,5", "3"]);
        assert_eq!(fields("  1 \t 2\t\t3  "), ["1", "2", "3"]);
        assert_eq!(fields("1,,3"), ["1", "", "3"]);
        assert_eq!(fields("1,2,3,"), ["1", "2", "3", ""]);
        assert_eq!(fields(""), Vec::<&str>::new());
    }

    #[test]
    fn lines_are_classified_with_crlf_and_comments() {
        assert_eq!(classify("1 2 3\r"), LineKind::Content("1 2 3"));
        assert_eq!(classify(" \t\r"), LineKind::Blank);
        assert_eq!(classify("  # note"), LineKind::Comment);
        assert_eq!(classify("% matlab"), LineKind::Comment);
        assert_eq!(classify("// c"), LineKind::Comment);
        assert_eq!(classify("/2"), LineKind::Content("/2"));
    }

    #[test]
    fn header_needs_no_number_and_names_match_loosely() {
        assert!(is_header("Easting,Northing,Depth (m)"));
        assert!(!is_header("1.0,2.x,3"));
        assert!(!is_header("1 2 3"));
        assert_eq!(normalized_name("\"Depth (m)\""), "depth");
        assert_eq!(normalized_name("x_m"), "x");
        let names: Vec<String> = ["id", "E", "N", "Z"].map(normalized_name).to_vec();
        assert_eq!(find_column(&names, X_NAMES), Some(1));
        assert_eq!(find_column(&names, VALUE_NAMES), Some(3));
    }

    #[test]
    fn std_parser_reads_non_finite_spellings() {
        for text in ["nan", "NaN", "inf", "-inf", "Infinity", "+inf"] {
            assert!(!text.parse::<f64>().unwrap().is_finite(), "{text}");
        }
    }

    #[test]
    fn bad_utf8_names_its_line() {
        let err = decode_text(Path::new("a.xyz"), b"1 2 3\n4 \xff 6\n".to_vec()).unwrap_err();
        assert!(err.to_string().starts_with("a.xyz: line 2: "), "{err}");
        let text = decode_text(Path::new("a.xyz"), "\u{feff}x,y,z".as_bytes().to_vec()).unwrap();
        assert_eq!(text, "x,y,z");
    }
}
