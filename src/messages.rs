//! Values quoted in error messages: cut to a readable length, numbers in short form. A bad
//! value may be megabytes long (a name, a line of a file), and `1e308` printed with `{}` is
//! 309 digits; a message must stay one readable line.

/// Longest quoted value, in characters, before it is cut.
pub const MAX_QUOTED_CHARS: usize = 60;

/// `value` in quotes (Rust debug escaping), cut after [`MAX_QUOTED_CHARS`] characters with
/// the total length stated: `"aaaa…" (65536 characters)`.
pub fn quote(value: &str) -> String {
    let count = value.chars().count();
    if count <= MAX_QUOTED_CHARS {
        return format!("{value:?}");
    }
    let head: String = value.chars().take(MAX_QUOTED_CHARS).collect();
    let quoted = format!("{head:?}");
    format!("{}…\" ({count} characters)", &quoted[..quoted.len() - 1])
}

/// `value` with at most `max` characters, cut with an ellipsis (no quotes): for names in
/// tables and file listings.
pub fn cut(value: &str, max: usize) -> String {
    if value.chars().count() <= max {
        return value.to_owned();
    }
    let head: String = value.chars().take(max.saturating_sub(1)).collect();
    format!("{head}…")
}

/// A number in short form: as written for ordinary magnitudes, in exponent form outside
/// [1e-4, 1e9), never more than about a dozen characters.
pub fn short(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if a == 0.0 || (1e-4..1e9).contains(&a) {
        let s = format!("{x}");
        if s.len() <= 14 { s } else { format!("{x:.6}") }
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_values_are_cut_with_their_length() {
        let long = "a".repeat(65_536);
        let q = quote(&long);
        assert!(q.len() < 100, "{q}");
        assert!(q.contains("65536 characters"), "{q}");
        assert_eq!(quote("pier"), "\"pier\"");
        assert_eq!(cut("abcdef", 4), "abc…");
        assert_eq!(cut("abc", 4), "abc");
    }

    #[test]
    fn numbers_print_short() {
        assert_eq!(short(1e308), "1e308");
        assert_eq!(short(-2.5), "-2.5");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(f64::NAN), "NaN");
        assert!(short(1.0 / 3.0).len() <= 14);
        assert_eq!(short(1.5e-7), "1.5e-7");
    }
}
