//! method §11.1 absolute time: RFC 3339 date-times to exact nanoseconds, and the epoch
//! shown to the user. Calendar rules (month lengths, leap years, offsets) are jiff's;
//! the shape is checked here first, because jiff also accepts ISO 8601 forms that RFC
//! 3339 does not (`20260501T100000Z`, a missing seconds field). The one count of
//! nanoseconds in a second and the one reading of a fraction of a second are here too,
//! for every format that writes times of day.

/// Nanoseconds in a second.
pub const NS_PER_S: i64 = 1_000_000_000;

/// The digits after the decimal point of a number of seconds (`"123456"` of
/// `12.123456`) as exact nanoseconds: 0 for no digits, `None` for more than 9 digits or
/// anything but ASCII digits.
#[must_use]
pub fn fraction_ns(digits: &str) -> Option<i64> {
    if digits.len() > 9 || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    if digits.is_empty() {
        return Some(0);
    }
    Some(digits.parse::<i64>().ok()? * 10i64.pow(9 - digits.len() as u32))
}

/// Nanoseconds since 1970-01-01T00:00:00Z of an RFC 3339 date-time: `T`, `t` or one
/// space between date and time, a fraction of 1–9 digits, and a required offset `Z`,
/// `z` or `±hh:mm`. UTC is POSIX time (no leap seconds).
///
/// # Errors
/// What is wrong, in a few words.
pub fn parse_rfc3339_ns(text: &str) -> Result<i64, String> {
    check_shape(text)?;
    let timestamp: jiff::Timestamp = text.parse().map_err(|e: jiff::Error| e.to_string())?;
    i64::try_from(timestamp.as_nanosecond()).map_err(|_| "out of range".to_owned())
}

fn check_shape(text: &str) -> Result<(), String> {
    let b = text.as_bytes();
    let digits = |range: std::ops::Range<usize>| {
        b.get(range.clone())
            .is_some_and(|d| d.iter().all(u8::is_ascii_digit))
    };
    let shape_ok = b.len() >= 20
        && digits(0..4)
        && b[4] == b'-'
        && digits(5..7)
        && b[7] == b'-'
        && digits(8..10)
        && matches!(b[10], b'T' | b't' | b' ')
        && digits(11..13)
        && b[13] == b':'
        && digits(14..16)
        && b[16] == b':'
        && digits(17..19);
    if !shape_ok {
        return Err("expected YYYY-MM-DDThh:mm:ss with an offset".into());
    }
    let mut rest = &b[19..];
    if rest.first() == Some(&b'.') {
        let fraction = rest[1..].iter().take_while(|d| d.is_ascii_digit()).count();
        if !(1..=9).contains(&fraction) {
            return Err("a fraction of a second has 1 to 9 digits".into());
        }
        rest = &rest[1 + fraction..];
    }
    let offset_ok = match rest {
        [b'Z' | b'z'] => true,
        [b'+' | b'-', h1, h2, b':', m1, m2] => [h1, h2, m1, m2].iter().all(|d| d.is_ascii_digit()),
        _ => false,
    };
    if offset_ok {
        Ok(())
    } else {
        Err("the offset (Z or ±hh:mm) is required".into())
    }
}

/// Days since 1970-01-01 of a proleptic Gregorian date; `None` for a date that does not
/// exist (H. Hinnant, "chrono-Compatible Low-Level Date Algorithms", days_from_civil).
#[must_use]
pub fn days_from_civil(year: i64, month: u32, day: u32) -> Option<i64> {
    let leap = year % 4 == 0 && (year % 100 != 0 || year % 400 == 0);
    let length = match month {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => return None,
    };
    if day == 0 || day > length {
        return None;
    }
    let y = if month <= 2 { year - 1 } else { year };
    let era = y.div_euclid(400);
    let year_of_era = y - era * 400;
    let m = i64::from(month);
    let day_of_year = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + i64::from(day) - 1;
    let day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
    Some(era * 146_097 + day_of_era - 719_468)
}

/// `YYYY-MM-DD` (the `--date` option) to days since 1970.
///
/// # Errors
/// Not of that shape, or a date that does not exist.
pub fn parse_date_days(text: &str) -> Result<i64, String> {
    let mut parts = text.split('-');
    let (Some(y), Some(m), Some(d), None) = (parts.next(), parts.next(), parts.next(), parts.next()) else {
        return Err(format!("`{text}` is not YYYY-MM-DD"));
    };
    let parse = |s: &str| {
        s.parse::<u32>()
            .map_err(|_| format!("`{text}` is not YYYY-MM-DD"))
    };
    days_from_civil(i64::from(parse(y)?), parse(m)?, parse(d)?)
        .ok_or_else(|| format!("`{text}` is not a date"))
}

/// A time as RFC 3339 UTC with as many fraction digits as it needs:
/// `2026-05-01T10:00:00.0078125Z`.
#[must_use]
pub fn utc_text(utc_ns: i64) -> String {
    jiff::Timestamp::from_nanosecond(i128::from(utc_ns))
        .map_or_else(|_| format!("{utc_ns} ns after 1970"), |t| t.to_string())
}

/// A day (days since 1970) as `YYYY-MM-DD`.
#[must_use]
pub fn date_text(days: i64) -> String {
    epoch_text(days * 86_400).get(..10).unwrap_or_default().to_owned()
}

/// The epoch as the summary and the workbench show it: `2026-05-01T10:00:00Z`.
#[must_use]
pub fn epoch_text(epoch_unix_s: i64) -> String {
    jiff::Timestamp::from_second(epoch_unix_s)
        .map_or_else(|_| format!("{epoch_unix_s} s after 1970"), |t| t.to_string())
}

/// `12:00:00Z`: the time of day of a time on the trial's clock (seconds rounded down).
#[must_use]
pub(crate) fn clock_of_day(epoch_unix_s: i64, time_s: f64) -> String {
    let of_day = (epoch_unix_s + time_s.floor() as i64).rem_euclid(86_400);
    format!(
        "{:02}:{:02}:{:02}Z",
        of_day / 3600,
        of_day % 3600 / 60,
        of_day % 60
    )
}

/// A span of the trial's clock as a user reads it: `12:00:00Z–12:06:10Z`, with the
/// date where it leaves the epoch's day (`2026-05-02 10:00:00Z–10:02:10Z`), or
/// `0.0–420.0 s` on a relative clock.
#[must_use]
pub fn span_text(epoch_unix_s: Option<i64>, (first, last): (f64, f64)) -> String {
    let Some(epoch) = epoch_unix_s else {
        return format!("{first:.1}–{last:.1} s");
    };
    let day_of = |time_s: f64| (epoch + time_s.floor() as i64).div_euclid(86_400);
    let dated = |time_s: f64, day_before: i64| {
        let day = day_of(time_s);
        if day == day_before {
            clock_of_day(epoch, time_s)
        } else {
            format!("{} {}", date_text(day), clock_of_day(epoch, time_s))
        }
    };
    let epoch_day = epoch.div_euclid(86_400);
    format!("{}–{}", dated(first, epoch_day), dated(last, day_of(first)))
}

/// A length of time to the unit a reader needs: `2 h 00 m`, `3 m 20 s`, `12.5 s`.
#[must_use]
pub fn duration_text(seconds: f64) -> String {
    let whole = seconds.round() as i64;
    if whole >= 3600 {
        format!("{} h {:02} m", whole / 3600, whole % 3600 / 60)
    } else if whole >= 60 {
        format!("{} m {:02} s", whole / 60, whole % 60)
    } else {
        format!("{seconds:.1} s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractions_of_a_second_are_exact_nanoseconds_of_up_to_nine_digits() {
        assert_eq!(fraction_ns(""), Some(0));
        assert_eq!(fraction_ns("5"), Some(500_000_000));
        assert_eq!(fraction_ns("123456"), Some(123_456_000));
        assert_eq!(fraction_ns("000000001"), Some(1));
        assert_eq!(fraction_ns("999999999"), Some(999_999_999));
        assert_eq!(fraction_ns("1234567890"), None);
        assert_eq!(fraction_ns("12a"), None);
        assert_eq!(fraction_ns("-1"), None);
        assert_eq!(fraction_ns(" 1"), None);
    }

    #[test]
    fn rfc3339_times_parse_to_exact_nanoseconds() {
        // date -u -d 2026-05-01T10:00:00Z +%s -> 1777629600
        assert_eq!(
            parse_rfc3339_ns("2026-05-01T10:00:00Z"),
            Ok(1_777_629_600_000_000_000)
        );
        assert_eq!(
            parse_rfc3339_ns("2026-05-01T10:00:00.25Z"),
            Ok(1_777_629_600_250_000_000)
        );
        assert_eq!(
            parse_rfc3339_ns("2026-05-01t10:00:00.000000001z"),
            Ok(1_777_629_600_000_000_001)
        );
        assert_eq!(
            parse_rfc3339_ns("2026-05-01 12:00:00+02:00"),
            Ok(1_777_629_600_000_000_000)
        );
        assert_eq!(parse_rfc3339_ns("1969-12-31T23:59:59.5Z"), Ok(-500_000_000));
        for bad in [
            "2026-05-01T10:00:00",
            "2026-13-01T10:00:00Z",
            "2026-02-30T10:00:00Z",
            "20260501T100000Z",
            "2026-05-01T10:00Z",
            "2026-05-01T10:00:00.Z",
            "2026-05-01T10:00:00.1234567891Z",
            "2026-05-01T10:00:00+0200",
            "2026-05-01T10:00:00Z ",
        ] {
            assert!(parse_rfc3339_ns(bad).is_err(), "{bad}");
        }
        assert_eq!(epoch_text(1_777_629_600), "2026-05-01T10:00:00Z");
        assert_eq!(
            utc_text(1_777_629_600_007_812_500),
            "2026-05-01T10:00:00.0078125Z"
        );
        assert_eq!(utc_text(1_777_629_600_500_000_000), "2026-05-01T10:00:00.5Z");
        assert_eq!(utc_text(1_777_629_601_000_000_000), "2026-05-01T10:00:01Z");
    }

    #[test]
    fn civil_days_agree_with_jiff_and_reject_dates_that_do_not_exist() {
        for (y, m, d) in [
            (1970, 1, 1),
            (2000, 2, 29),
            (2026, 5, 1),
            (1969, 12, 31),
            (2100, 3, 1),
        ] {
            let ours = days_from_civil(y, m, d).unwrap();
            let text = format!("{y:04}-{m:02}-{d:02}T00:00:00Z");
            assert_eq!(
                ours * 86_400_000_000_000,
                parse_rfc3339_ns(&text).unwrap(),
                "{text}"
            );
        }
        assert_eq!(days_from_civil(2026, 2, 29), None);
        assert_eq!(days_from_civil(2026, 13, 1), None);
        assert_eq!(parse_date_days("2026-05-01"), Ok(20_574));
        assert_eq!(date_text(20_574), "2026-05-01");
        let epoch = 20_574 * 86_400 + 36_000;
        assert_eq!(span_text(Some(epoch), (0.0, 130.0)), "10:00:00Z–10:02:10Z");
        assert_eq!(
            span_text(Some(epoch), (86_400.0, 86_530.5)),
            "2026-05-02 10:00:00Z–10:02:10Z"
        );
        assert_eq!(
            span_text(Some(epoch), (50_399.0, 50_401.0)),
            "23:59:59Z–2026-05-02 00:00:01Z"
        );
        assert_eq!(span_text(None, (0.0, 420.0)), "0.0–420.0 s");
        assert!(parse_date_days("2026-5").is_err());
    }
}
