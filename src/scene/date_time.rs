//! A scene's date and time: RFC 3339's date-time (§5.6), "2026-06-21T18:30:00+01:00", the
//! zone required (a local time without its offset names no instant). Seconds may carry a
//! fraction and may be 60 (a leap second, taken as the next minute's start); the separator
//! may be 'T', 't' or a space (the RFC's note); "Z" is UTC.

/// A civil date and time with its UTC offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DateTime {
    pub year: i32,
    pub month: u32,
    pub day: u32,
    /// Seconds since the local midnight.
    pub seconds_of_day: f64,
    /// Local time minus UTC [s].
    pub offset_s: i32,
}

impl DateTime {
    /// The UTC date and seconds of the same instant (the seconds may run below 0 or past
    /// 86 400: the calendar arithmetic downstream carries them into the day).
    pub fn utc_seconds_of_day(&self) -> f64 {
        self.seconds_of_day - f64::from(self.offset_s)
    }
}

fn days_in_month(year: i32, month: u32) -> u32 {
    match month {
        2 if (year % 4 == 0 && year % 100 != 0) || year % 400 == 0 => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Parses an RFC 3339 date-time; the error says what is wrong and shows the expected form.
pub fn parse_date_time(text: &str) -> Result<DateTime, String> {
    let form = "expected an RFC 3339 date-time with its zone, e.g. \"2026-06-21T18:30:00+01:00\" \
                or \"2026-06-21T17:30:00Z\"";
    let bytes = text.as_bytes();
    let digits = |from: usize, count: usize| -> Option<u32> {
        let part = text.get(from..from + count)?;
        part.bytes()
            .all(|b| b.is_ascii_digit())
            .then(|| part.parse().ok())?
    };
    let at = |i: usize, c: u8| bytes.get(i) == Some(&c);
    let (Some(year), true, Some(month), true, Some(day)) = (
        digits(0, 4),
        at(4, b'-'),
        digits(5, 2),
        at(7, b'-'),
        digits(8, 2),
    ) else {
        return Err(format!("\"{text}\": no date YYYY-MM-DD; {form}"));
    };
    if !matches!(bytes.get(10), Some(b'T' | b't' | b' ')) {
        return Err(format!("\"{text}\": no time after the date; {form}"));
    }
    let (Some(hour), true, Some(minute), true, Some(second)) = (
        digits(11, 2),
        at(13, b':'),
        digits(14, 2),
        at(16, b':'),
        digits(17, 2),
    ) else {
        return Err(format!("\"{text}\": no time HH:MM:SS; {form}"));
    };
    let mut rest = 19;
    let mut fraction = 0.0;
    if at(rest, b'.') {
        let start = rest + 1;
        let end = start
            + bytes[start..]
                .iter()
                .take_while(|b| b.is_ascii_digit())
                .count();
        if end == start {
            return Err(format!(
                "\"{text}\": no digits after the decimal point; {form}"
            ));
        }
        fraction = format!("0.{}", &text[start..end]).parse().unwrap_or(0.0);
        rest = end;
    }
    let year = year as i32;
    if !(1..=12).contains(&month) {
        return Err(format!("\"{text}\": month {month} is not 1–12"));
    }
    if day == 0 || day > days_in_month(year, month) {
        return Err(format!("\"{text}\": {year}-{month:02} has no day {day}"));
    }
    if hour > 23 || minute > 59 || second > 60 {
        return Err(format!(
            "\"{text}\": {hour:02}:{minute:02}:{second:02} is not a time of day"
        ));
    }
    let offset_s = match &text[rest.min(text.len())..] {
        "Z" | "z" => 0,
        zone if zone.len() == 6 && matches!(zone.as_bytes()[0], b'+' | b'-') => {
            let (Some(h), true, Some(m)) =
                (digits(rest + 1, 2), at(rest + 3, b':'), digits(rest + 4, 2))
            else {
                return Err(format!(
                    "\"{text}\": the zone \"{zone}\" is not ±HH:MM; {form}"
                ));
            };
            if h > 23 || m > 59 {
                return Err(format!("\"{text}\": the zone \"{zone}\" is not an offset"));
            }
            let sign = if zone.starts_with('-') { -1 } else { 1 };
            sign * (h * 3600 + m * 60) as i32
        }
        "" => {
            return Err(format!(
                "\"{text}\": no zone: a local time needs its UTC offset (\"+01:00\", \"Z\"); {form}"
            ));
        }
        zone => {
            return Err(format!(
                "\"{text}\": the zone \"{zone}\" is not Z or ±HH:MM; {form}"
            ));
        }
    };
    Ok(DateTime {
        year,
        month,
        day,
        seconds_of_day: f64::from(hour * 3600 + minute * 60 + second) + fraction,
        offset_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_forms_rfc_3339_allows() {
        let t = parse_date_time("2026-06-21T18:30:00+01:00").unwrap();
        assert_eq!((t.year, t.month, t.day, t.offset_s), (2026, 6, 21, 3600));
        assert_eq!(t.seconds_of_day, 66_600.0);
        assert_eq!(t.utc_seconds_of_day(), 63_000.0);
        let z = parse_date_time("2003-10-17t19:30:30.25Z").unwrap();
        assert_eq!((z.offset_s, z.seconds_of_day), (0, 70_230.25));
        let west = parse_date_time("2003-10-17 12:30:30-07:00").unwrap();
        assert_eq!(west.offset_s, -25_200);
        assert_eq!(west.utc_seconds_of_day(), 70_230.0);
        assert_eq!(parse_date_time("2024-02-29T00:00:00Z").unwrap().day, 29);
    }

    #[test]
    fn what_is_refused_and_why() {
        for (text, says) in [
            ("2026-06-21T18:30:00", "no zone"),
            ("2026-06-21", "no time"),
            ("21/06/2026 18:30", "no date"),
            ("2026-13-01T00:00:00Z", "month 13"),
            ("2025-02-29T00:00:00Z", "no day 29"),
            ("2026-06-21T24:00:00Z", "not a time of day"),
            ("2026-06-21T18:30:00+1:00", "±HH:MM"),
            ("2026-06-21T18:30:00 CET", "not Z or ±HH:MM"),
            ("2026-06-21T18:30:00.Z", "no digits"),
            ("2026-06-21T18:30", "no time HH:MM:SS"),
        ] {
            let error = parse_date_time(text).unwrap_err();
            assert!(error.contains(says), "{text}: {error}");
        }
    }
}
