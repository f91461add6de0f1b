//! How a file writes its clock times, when an import profile says so: another layout
//! than RFC 3339 (`01.05.2026 10:00:00.25`, seconds of the day with the date given
//! once) and the UTC offset of times that carry none. Without a profile a time must be
//! RFC 3339 with its offset: a time without one is never guessed to be UTC.

use boresight_core::clock::{days_from_civil, parse_date_days, parse_rfc3339_ns};

use boresight_core::clock::NS_PER_S;

/// The layouts a profile may name in `time_format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimePattern {
    /// `2026-05-01T10:00:00.25Z`; with a profile's offset, the offset may be left out.
    #[default]
    Rfc3339,
    /// `%d.%m.%Y %H:%M:%S` (also with `/` or `-` between the date's fields), seconds
    /// with an optional fraction.
    DayMonthYear,
    /// `%m/%d/%Y %H:%M:%S`, as US spreadsheets write it.
    MonthDayYear,
    /// Seconds since midnight (`36000.25`) of the profile's `date`.
    SecondsOfDay { date_days: i64 },
}

/// The names `time_format` accepts, as the docs list them.
pub const TIME_FORMATS: [&str; 4] = [
    "rfc3339",
    "%d.%m.%Y %H:%M:%S",
    "%m/%d/%Y %H:%M:%S",
    "seconds_of_day",
];

/// A file's clock-time layout and the UTC offset of times that carry none.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TimeStyle {
    pub pattern: TimePattern,
    /// Seconds east of UTC.
    pub offset_s: Option<i32>,
}

impl TimeStyle {
    /// The style a profile's `time_format`, `utc_offset` and `date` give.
    ///
    /// # Errors
    /// An unknown format or offset, a date that is not YYYY-MM-DD, seconds of day without
    /// a date, or a layout with no offset of its own and no `utc_offset`. The message
    /// names the field.
    pub fn of_profile(
        time_format: Option<&str>,
        utc_offset: Option<&str>,
        date: Option<&str>,
    ) -> Result<Self, (&'static str, String)> {
        let offset_s = utc_offset
            .map(|text| {
                if text.trim().is_empty() {
                    return Err((
                        "utc_offset",
                        "is empty: give the UTC offset of times written without one (UTC, +02:00, …), or delete the line".to_owned(),
                    ));
                }
                parse_offset(text).ok_or(("utc_offset", format!("`{text}` is not an offset: UTC, Z, +hh:mm or -hh:mm")))
            })
            .transpose()?;
        let date_days = date
            .map(|text| parse_date_days(text).map_err(|why| ("date", why)))
            .transpose()?;
        let pattern = match time_format.map(str::trim) {
            None | Some("rfc3339") => TimePattern::Rfc3339,
            Some("%d.%m.%Y %H:%M:%S") => TimePattern::DayMonthYear,
            Some("%m/%d/%Y %H:%M:%S") => TimePattern::MonthDayYear,
            Some("seconds_of_day") => TimePattern::SecondsOfDay {
                date_days: date_days.ok_or((
                    "time_format",
                    "seconds_of_day needs the day: give \"date\": \"YYYY-MM-DD\"".to_owned(),
                ))?,
            },
            Some(other) => {
                return Err((
                    "time_format",
                    format!(
                        "`{other}` is not a time format Boresight reads ({})",
                        TIME_FORMATS.join(", ")
                    ),
                ));
            }
        };
        if pattern != TimePattern::Rfc3339 && offset_s.is_none() {
            return Err((
                "utc_offset",
                "these times carry no offset: say which with \"utc_offset\" (\"UTC\", \"+02:00\", …)"
                    .to_owned(),
            ));
        }
        Ok(TimeStyle { pattern, offset_s })
    }

    /// Whether this is plain RFC 3339 with its own offsets (no profile needed).
    #[must_use]
    pub fn is_plain(self) -> bool {
        self == TimeStyle::default()
    }

    /// [`TimeStyle::parse_ns`] of a time in a file whose decimal mark is a comma (`;`-
    /// or tab-separated, method §11.4): its seconds may be written `50,110`.
    ///
    /// # Errors
    /// As [`TimeStyle::parse_ns`].
    pub fn parse_ns_in(self, text: &str, decimal_comma: bool) -> Result<i64, String> {
        if decimal_comma && let Some(with_point) = self.fraction_with_point(text) {
            return self.parse_ns(&with_point);
        }
        self.parse_ns(text)
    }

    /// `text` with the comma of its seconds' fraction made a point, when it has one
    /// comma and that is where it stands: right after the seconds (`:50,110`, or
    /// `36000,25` for seconds of the day) and before a digit. A comma anywhere else is
    /// left for the parser to refuse, so a damaged date is never read as another.
    fn fraction_with_point(self, text: &str) -> Option<String> {
        let bytes = text.as_bytes();
        let comma = text.find(',')?;
        if text[comma + 1..].contains(',') || !bytes.get(comma + 1).is_some_and(u8::is_ascii_digit) {
            return None;
        }
        let digit = |i: usize| bytes.get(i).is_some_and(u8::is_ascii_digit);
        let after_seconds = match self.pattern {
            TimePattern::SecondsOfDay { .. } => comma >= 1 && digit(comma - 1),
            _ => comma >= 3 && digit(comma - 1) && digit(comma - 2) && bytes[comma - 3] == b':',
        };
        after_seconds.then(|| format!("{}.{}", &text[..comma], &text[comma + 1..]))
    }

    /// A time as nanoseconds since 1970-01-01T00:00:00Z.
    ///
    /// # Errors
    /// What is wrong with the text, for the caller to place.
    pub fn parse_ns(self, text: &str) -> Result<i64, String> {
        let offset_ns = i64::from(self.offset_s.unwrap_or(0)) * NS_PER_S;
        match self.pattern {
            TimePattern::Rfc3339 => match (parse_rfc3339_ns(text), self.offset_s) {
                (Ok(ns), _) => Ok(ns),
                (Err(_), Some(_)) => {
                    // No offset of its own: the profile's.
                    parse_rfc3339_ns(&format!("{text}Z")).map(|ns| ns - offset_ns)
                }
                (Err(why), None) => Err(why),
            },
            TimePattern::DayMonthYear | TimePattern::MonthDayYear => {
                let (date, time) = text
                    .trim()
                    .split_once(' ')
                    .ok_or_else(|| format!("expected `{}`", self.format_text()))?;
                let fields: Vec<&str> = date.split(['.', '/', '-']).collect();
                let [a, b, year] = fields[..] else {
                    return Err(format!("expected `{}`", self.format_text()));
                };
                let (day, month) = if self.pattern == TimePattern::DayMonthYear {
                    (a, b)
                } else {
                    (b, a)
                };
                let number = |s: &str| {
                    s.parse::<u32>()
                        .map_err(|_| format!("expected `{}`", self.format_text()))
                };
                let days = days_from_civil(i64::from(number(year)?), number(month)?, number(day)?)
                    .ok_or_else(|| format!("`{date}` is not a date"))?;
                Ok(days * 86_400 * NS_PER_S + clock_ns(time.trim())? - offset_ns)
            }
            TimePattern::SecondsOfDay { date_days } => {
                let ns =
                    decimal_seconds_ns(text.trim()).ok_or("expected seconds since midnight (`36000.25`)")?;
                if !(0..=86_401 * NS_PER_S).contains(&ns) {
                    return Err("seconds of the day run from 0 to 86 400".into());
                }
                Ok(date_days * 86_400 * NS_PER_S + ns - offset_ns)
            }
        }
    }

    fn format_text(self) -> &'static str {
        match self.pattern {
            TimePattern::Rfc3339 => TIME_FORMATS[0],
            TimePattern::DayMonthYear => "%d.%m.%Y %H:%M:%S",
            TimePattern::MonthDayYear => "%m/%d/%Y %H:%M:%S",
            TimePattern::SecondsOfDay { .. } => "seconds_of_day",
        }
    }
}

/// `UTC`, `Z`, `+hh:mm`, `-hh:mm` (or `+hh`) to seconds east of UTC.
fn parse_offset(text: &str) -> Option<i32> {
    let text = text.trim();
    if text.eq_ignore_ascii_case("utc") || text.eq_ignore_ascii_case("z") {
        return Some(0);
    }
    let sign = match text.as_bytes().first()? {
        b'+' => 1,
        b'-' => -1,
        _ => return None,
    };
    let (hours, minutes) = text[1..].split_once(':').unwrap_or((&text[1..], "00"));
    let digits = |s: &str, max: i32| {
        (s.len() == 2 && s.bytes().all(|b| b.is_ascii_digit()))
            .then(|| s.parse::<i32>().ok())
            .flatten()
            .filter(|v| *v <= max)
    };
    Some(sign * (digits(hours, 14)? * 3600 + digits(minutes, 59)? * 60))
}

/// `hh:mm:ss[.fff…]` to nanoseconds since midnight.
fn clock_ns(text: &str) -> Result<i64, String> {
    let bad = || format!("`{text}` is not hh:mm:ss");
    let mut parts = text.split(':');
    let (Some(h), Some(m), Some(s), None) = (parts.next(), parts.next(), parts.next(), parts.next()) else {
        return Err(bad());
    };
    let whole = |p: &str, max: i64| {
        (p.len() == 2 && p.bytes().all(|b| b.is_ascii_digit()))
            .then(|| p.parse::<i64>().ok())
            .flatten()
            .filter(|v| *v <= max)
    };
    let (h, m) = (whole(h, 23).ok_or_else(bad)?, whole(m, 59).ok_or_else(bad)?);
    let (s_whole, _) = s.split_once('.').unwrap_or((s, ""));
    whole(s_whole, 60).ok_or_else(bad)?;
    let seconds = decimal_seconds_ns(s).ok_or_else(bad)?;
    Ok((h * 3600 + m * 60) * NS_PER_S + seconds)
}

/// A non-negative decimal number of seconds to exact nanoseconds (up to 9 fraction
/// digits).
fn decimal_seconds_ns(text: &str) -> Option<i64> {
    let (whole, fraction) = text.split_once('.').unwrap_or((text, ""));
    if whole.is_empty() || whole.len() > 6 || !whole.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let fraction_ns = boresight_core::clock::fraction_ns(fraction)?;
    Some(whole.parse::<i64>().ok()? * NS_PER_S + fraction_ns)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rfc(text: &str) -> i64 {
        parse_rfc3339_ns(text).unwrap()
    }

    #[test]
    fn every_layout_gives_the_instant_rfc3339_gives() {
        let style = |format: &str, offset: &str, date: Option<&str>| {
            TimeStyle::of_profile(Some(format), Some(offset), date).unwrap()
        };
        let at = rfc("2026-05-01T10:00:00.25Z");
        assert_eq!(
            style("rfc3339", "+02:00", None).parse_ns("2026-05-01T12:00:00.25"),
            Ok(at)
        );
        assert_eq!(
            style("rfc3339", "+02:00", None).parse_ns("2026-05-01T10:00:00.25Z"),
            Ok(at),
            "a time's own offset wins"
        );
        assert_eq!(
            style("%d.%m.%Y %H:%M:%S", "+02:00", None).parse_ns("01.05.2026 12:00:00.25"),
            Ok(at)
        );
        assert_eq!(
            style("%d.%m.%Y %H:%M:%S", "UTC", None).parse_ns("01/05/2026 10:00:00.250"),
            Ok(at)
        );
        assert_eq!(
            style("%m/%d/%Y %H:%M:%S", "-05:00", None).parse_ns("05/01/2026 05:00:00.25"),
            Ok(at)
        );
        assert_eq!(
            style("seconds_of_day", "UTC", Some("2026-05-01")).parse_ns("36000.25"),
            Ok(at)
        );
        assert_eq!(
            style("seconds_of_day", "+05:30", Some("2026-05-01")).parse_ns("55800.25"),
            Ok(at)
        );
        let plain = TimeStyle::default();
        assert!(plain.is_plain());
        assert!(
            plain.parse_ns("2026-05-01T10:00:00.25").is_err(),
            "no offset is never UTC"
        );
        assert!(
            style("%d.%m.%Y %H:%M:%S", "UTC", None)
                .parse_ns("31.02.2026 10:00:00")
                .is_err()
        );
        assert!(
            style("%d.%m.%Y %H:%M:%S", "UTC", None)
                .parse_ns("01.05.2026 10:00")
                .is_err()
        );
        assert!(
            style("seconds_of_day", "UTC", Some("2026-05-01"))
                .parse_ns("-3")
                .is_err()
        );
    }

    #[test]
    fn a_decimal_comma_file_may_write_the_seconds_with_a_comma_and_only_there() {
        let style = |format: &str, date: Option<&str>| {
            TimeStyle::of_profile(Some(format), Some("+02:00"), date).unwrap()
        };
        let at = rfc("2018-05-30T15:40:50.11Z");
        let day_month = style("%d.%m.%Y %H:%M:%S", None);
        assert_eq!(day_month.parse_ns_in("30.05.2018 17:40:50,110", true), Ok(at));
        assert_eq!(day_month.parse_ns_in("30.05.2018 17:40:50.110", true), Ok(at));
        assert!(
            day_month.parse_ns_in("30.05.2018 17:40:50,110", false).is_err(),
            "a comma-separated file's decimal mark is the point"
        );
        for damaged in [
            "30,05.2018 17:40:50",
            "30.05.2018 17:40,50",
            "30.05.2018 17:40:50,",
            "30.05.2018 17:40:50,1,1",
        ] {
            assert!(day_month.parse_ns_in(damaged, true).is_err(), "{damaged}");
        }
        assert_eq!(
            style("%m/%d/%Y %H:%M:%S", None).parse_ns_in("05/30/2018 17:40:50,11", true),
            Ok(at)
        );
        assert_eq!(
            style("rfc3339", None).parse_ns_in("2018-05-30T17:40:50,11", true),
            Ok(at)
        );
        assert_eq!(
            TimeStyle::default().parse_ns_in("2018-05-30T15:40:50,11Z", true),
            Ok(at)
        );
        assert_eq!(
            style("seconds_of_day", Some("2018-05-30")).parse_ns_in("63650,11", true),
            Ok(at)
        );
    }

    #[test]
    fn a_profile_says_which_field_is_wrong() {
        let field =
            |f: Option<&str>, o: Option<&str>, d: Option<&str>| TimeStyle::of_profile(f, o, d).unwrap_err().0;
        assert_eq!(field(Some("%Y%m%d"), Some("UTC"), None), "time_format");
        assert_eq!(field(Some("seconds_of_day"), Some("UTC"), None), "time_format");
        assert_eq!(field(Some("%d.%m.%Y %H:%M:%S"), None, None), "utc_offset");
        assert_eq!(field(None, Some("CEST"), None), "utc_offset");
        assert_eq!(field(None, Some("+2:00"), None), "utc_offset");
        assert_eq!(field(None, None, Some("1.5.2026")), "date");
        assert_eq!(
            TimeStyle::of_profile(None, Some("-03:30"), None)
                .unwrap()
                .offset_s,
            Some(-12_600)
        );
    }
}
