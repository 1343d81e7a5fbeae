//! Finding where in the TOML text a field was written, so that an error found after parsing
//! (a value out of range, a missing file) can still name the line. This reads the simple
//! layout scene files have — `[table]`, `[[array]]`, `key = value` — and gives up (returns
//! `None`) on anything fancier, in which case the error names the field only.

/// 1-based line and column of `key` inside `table` (the `index`-th `[[table]]` for arrays),
/// or of the table's header when `key` is `None`.
pub fn locate(
    text: &str,
    table: &str,
    index: Option<usize>,
    key: Option<&str>,
) -> Option<(usize, usize)> {
    let mut current: Option<(String, usize)> = None;
    let mut array_counts: std::collections::HashMap<String, usize> = Default::default();
    for (number, raw) in text.lines().enumerate() {
        let line = raw.trim_start();
        let indent = raw.len() - line.len();
        if let Some(rest) = line.strip_prefix("[[") {
            let name = rest.split("]]").next()?.trim().to_owned();
            let count = array_counts.entry(name.clone()).or_insert(0);
            current = Some((name.clone(), *count));
            *count += 1;
            if key.is_none() && name == table && index == Some(current.as_ref()?.1) {
                return Some((number + 1, indent + 1));
            }
            continue;
        }
        if let Some(rest) = line.strip_prefix('[') {
            let name = rest.split(']').next()?.trim().to_owned();
            current = Some((name.clone(), 0));
            if key.is_none() && name == table && index.is_none() {
                return Some((number + 1, indent + 1));
            }
            continue;
        }
        let Some(wanted) = key else { continue };
        let Some((name, i)) = &current else { continue };
        if name != table || index.is_some_and(|want| want != *i) {
            continue;
        }
        if let Some((k, _)) = line.split_once('=')
            && k.trim().trim_matches('"') == wanted
        {
            return Some((number + 1, indent + 1));
        }
    }
    None
}

/// 1-based line and column of a byte offset.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str =
        "[camera]\nfov_y_deg = 0\n\n[[mesh]]\npath = \"a.obj\"\n[[mesh]]\n  path = \"b.obj\"\n";

    #[test]
    fn finds_keys_in_tables_and_arrays() {
        assert_eq!(
            locate(TEXT, "camera", None, Some("fov_y_deg")),
            Some((2, 1))
        );
        assert_eq!(locate(TEXT, "mesh", Some(1), Some("path")), Some((7, 3)));
        assert_eq!(locate(TEXT, "mesh", Some(1), None), Some((6, 1)));
        assert_eq!(locate(TEXT, "sun", None, Some("zenith_deg")), None);
    }

    #[test]
    fn offsets_become_lines_and_columns() {
        assert_eq!(line_column("ab\ncd", 4), (2, 2));
        assert_eq!(line_column("ab", 0), (1, 1));
    }
}
