//! NMEA 0183 ship navigation (issue: real trial data in): a log of sentences becomes
//! the attitude series and the ownship series, on the clock of method §11.1.
//!
//! Sentences read, and how their signs map to method §2 (heading clockwise from north,
//! bow up and starboard down positive):
//! - `HDT` (IEC 61162-1): true heading, degrees.
//! - `THS` (IEC 61162-1): true heading and a mode; mode `V` (not valid) is skipped.
//! - `PASHR` (Applanix POS MV / Ashtech attitude sentence): time, heading, `T`, roll,
//!   pitch, …. The POS MV interface document gives roll positive *port side up* and
//!   pitch positive *bow up*: port up is starboard down, so both are taken as they are.
//! - `PHTRO` (iXblue PHINS / Octans interface library): pitch with `M` (bow up) or `P`
//!   (bow down), roll with `T` (port up) or `B` (port down). `M` and `T` are positive.
//! - `GGA`: position; the ellipsoidal height is the altitude plus the geoid separation.
//!   Fix quality 0 (no fix) is skipped.
//! - `RMC`, `ZDA`: the date.
//!
//! Time comes from an RFC 3339 logger prefix on the line (`2026-05-01T10:00:00.25Z
//! $HEHDT,…`) when there is one. Otherwise it is the sentence's own time of day, dated
//! by the log's own `ZDA` or `RMC` sentences (the last one before it; the first one for
//! sentences before any), and by `--date` only in a log with none. A `--date` that
//! differs from the log's first date is reported, not used. A time of day more than
//! 12 h before the previous one is on the next day (midnight).
//!
//! Sentences without a time (`HDT`, `THS`, `PHTRO`, a `PASHR` or `GGA` with an empty
//! time field) are timed by interpolation between the timed sentences around them, in
//! output cycles: see `interpolate_untimed`. Those before the first timed sentence or
//! after the last are skipped and counted.
//!
//! A sentence with a bad checksum, a sentence of another kind and a line that is not a
//! sentence (a logger's banner, a comment) are skipped and counted; a file with no
//! sentence at all is a load error.

use boresight_core::clock::{NS_PER_S, days_from_civil, parse_rfc3339_ns};
use boresight_core::error::LoadError;
use boresight_core::trial::GeodeticPosition;

const NS_PER_DAY: i64 = 86_400 * NS_PER_S;

/// Lines looked at for a first sentence: a logger may write a banner or comments first.
const LINES_BEFORE_A_SENTENCE: usize = 16;

/// Whether `bytes` are an NMEA log: one of its first non-blank lines is a sentence
/// (`$` or `!`, an address and a comma), after an optional logger time stamp.
#[must_use]
pub(crate) fn looks_like_nmea(bytes: &[u8]) -> bool {
    bytes
        .split(|&b| b == b'\n')
        .map(<[u8]>::trim_ascii)
        .filter(|l| !l.is_empty())
        .take(LINES_BEFORE_A_SENTENCE)
        .any(|line| {
            let sentence = match line.iter().position(|&b| b == b' ') {
                Some(space) if !line.starts_with(b"$") && !line.starts_with(b"!") => {
                    line[space + 1..].trim_ascii_start()
                }
                _ => line,
            };
            let address = sentence.get(1..).unwrap_or_default();
            let letters = address.iter().take_while(|b| b.is_ascii_alphanumeric()).count();
            (sentence.starts_with(b"$") || sentence.starts_with(b"!"))
                && (2..=8).contains(&letters)
                && address.get(letters) == Some(&b',')
        })
}

/// What a log gives: attitude (heading, pitch, roll in degrees) and antenna positions,
/// each at a time in nanoseconds since 1970, with the line they came from.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct NmeaLog {
    pub attitude: Vec<(i64, [f64; 3], u64)>,
    pub positions: Vec<(i64, GeodeticPosition, u64)>,
    pub bad_checksums: usize,
    /// Sentences of other kinds, and ones without a fix or a valid mode.
    pub skipped: usize,
    /// Lines that are not NMEA sentences (a logger's banner, comments), skipped.
    pub not_nmea: usize,
    /// The first of them, to show the user.
    pub first_not_nmea: Option<u64>,
    /// Untimed sentences before the log's first time, or after its last, skipped: no
    /// time to interpolate from.
    pub untimed_skipped: usize,
    /// Untimed sentences given a time between their timed neighbours.
    pub interpolated: usize,
    /// `--date` said another day than the log's own first date: (the given date, the
    /// log's, the line of the log's dating sentence), days since 1970.
    pub date_conflict: Option<(i64, i64, u64)>,
    /// No roll or pitch sentence: the ship was taken as level.
    pub level_assumed: bool,
}

#[derive(Clone, Copy)]
enum Reading {
    Heading(f64),
    RollPitch { roll: f64, pitch: f64 },
    HeadingRollPitch { heading: f64, roll: f64, pitch: f64 },
    Position(GeodeticPosition),
}

/// One sentence as read, before its time is known.
struct Entry<'a> {
    line: u64,
    kind: &'a str,
    /// The logger's stamp, nanoseconds since 1970.
    stamp: Option<i64>,
    /// The sentence's own time of day, nanoseconds since midnight.
    time_of_day: Option<i64>,
    /// ZDA / RMC: the day, days since 1970.
    date: Option<i64>,
    reading: Option<Reading>,
    /// Nanoseconds since 1970, once known.
    time_ns: Option<i64>,
}

/// One sentence's reading at its time.
struct Timed {
    line: u64,
    time_ns: i64,
    reading: Reading,
}

/// Reads an NMEA log. `date_days` (days since 1970) dates the times of day of a log
/// with no ZDA or RMC sentence; a log's own dates always win.
///
/// # Errors
/// A field that does not parse, a logger stamp that is not RFC 3339, a time of day that
/// nothing dates, or a file with no NMEA sentence at all.
pub fn read_nmea(file: &str, text: &str, date_days: Option<i64>) -> Result<NmeaLog, LoadError> {
    let mut log = NmeaLog::default();
    let mut entries = read_entries(file, text, &mut log)?;
    if entries.is_empty()
        && let Some(line) = log.first_not_nmea
    {
        return Err(LoadError::at(
            file,
            line,
            1,
            "not an NMEA sentence (no `$` or `!`), and the file has none",
        ));
    }
    date_times_of_day(file, &mut entries, date_days, &mut log)?;
    let timed = interpolate_untimed(&entries, &mut log);
    assemble(&mut log, &timed);
    Ok(log)
}

/// Every sentence with a good checksum, in log order; other lines are counted.
fn read_entries<'a>(file: &str, text: &'a str, log: &mut NmeaLog) -> Result<Vec<Entry<'a>>, LoadError> {
    let mut entries = Vec::new();
    for (index, raw) in text.split('\n').enumerate() {
        let line = index as u64 + 1;
        let raw = raw.trim_matches(|c: char| c.is_ascii_whitespace());
        if raw.is_empty() {
            continue;
        }
        let Some((stamp, sentence)) = split_prefix(file, line, raw)? else {
            log.not_nmea += 1;
            log.first_not_nmea.get_or_insert(line);
            continue;
        };
        let Some(fields) = checked_fields(sentence) else {
            log.bad_checksums += 1;
            continue;
        };
        let at = |field: usize, what: &str| {
            LoadError::at(file, line, field + 1, format!("NMEA `{}`: {what}", fields[0]))
        };
        let kind = sentence_kind(fields[0]);
        let time_field = fields.get(1).copied().unwrap_or("");
        let time_of_day = match kind {
            // A GGA without a fix and a PASHR of some devices leave the time empty:
            // they are timed like the sentences that never have one.
            "GGA" | "PASHR" if time_field.is_empty() => None,
            "GGA" | "RMC" | "ZDA" | "PASHR" => {
                Some(time_of_day_ns(time_field).ok_or_else(|| at(1, "the time of day is not hhmmss[.ss]"))?)
            }
            _ => None,
        };
        let date = match kind {
            "ZDA" => Some(zda_date(&fields).ok_or_else(|| at(2, "the date is not day, month, year"))?),
            "RMC" => Some(rmc_date(&fields).ok_or_else(|| at(9, "the date is not ddmmyy"))?),
            _ => None,
        };
        let reading = match kind {
            "HDT" => Some(Reading::Heading(
                number(&fields, 1).ok_or_else(|| at(1, "no heading"))?,
            )),
            "THS" => {
                if fields.get(2).is_some_and(|m| *m == "V") {
                    None
                } else {
                    Some(Reading::Heading(
                        number(&fields, 1).ok_or_else(|| at(1, "no heading"))?,
                    ))
                }
            }
            "PASHR" => Some(Reading::HeadingRollPitch {
                heading: number(&fields, 2).ok_or_else(|| at(2, "no heading"))?,
                roll: number(&fields, 4).ok_or_else(|| at(4, "no roll"))?,
                pitch: number(&fields, 5).ok_or_else(|| at(5, "no pitch"))?,
            }),
            "PHTRO" => {
                let pitch = number(&fields, 1).ok_or_else(|| at(1, "no pitch"))?;
                let roll = number(&fields, 3).ok_or_else(|| at(3, "no roll"))?;
                let pitch_sign = match fields.get(2).copied() {
                    Some("M") => 1.0,
                    Some("P") => -1.0,
                    _ => return Err(at(2, "the pitch letter is not M (bow up) or P (bow down)")),
                };
                let roll_sign = match fields.get(4).copied() {
                    Some("T") => 1.0,
                    Some("B") => -1.0,
                    _ => return Err(at(4, "the roll letter is not T (port up) or B (port down)")),
                };
                Some(Reading::RollPitch {
                    roll: roll_sign * roll,
                    pitch: pitch_sign * pitch,
                })
            }
            "GGA" => gga_position(&fields)
                .map_err(|field| at(field, "the position does not parse"))?
                .map(Reading::Position),
            _ => None,
        };
        if reading.is_none() && !matches!(kind, "RMC" | "ZDA") {
            log.skipped += 1;
        }
        entries.push(Entry {
            line,
            kind,
            stamp,
            time_of_day,
            date,
            reading,
            time_ns: stamp,
        });
    }
    Ok(entries)
}

/// Dates every time of day. From the first ZDA or RMC on, each is dated by the last
/// date seen, a day later when it falls more than 12 h before the time before it
/// (midnight); before the first, by the first, a day earlier when more than 12 h after
/// the time after it. A log with no date sentence is dated by `date_days`.
fn date_times_of_day(
    file: &str,
    entries: &mut [Entry<'_>],
    date_days: Option<i64>,
    log: &mut NmeaLog,
) -> Result<(), LoadError> {
    const HALF_DAY: i64 = NS_PER_DAY / 2;
    let first_dated = entries.iter().position(|e| e.date.is_some());
    let (start, mut day, mut previous) = if let Some(first) = first_dated {
        let days = entries[first].date.unwrap_or_default();
        let time_of_day = entries[first].time_of_day.unwrap_or_default();
        if let Some(given) = date_days
            && given != days
        {
            log.date_conflict = Some((given, days, entries[first].line));
        }
        // Backwards from the first date.
        let (mut back_day, mut next) = (days, time_of_day);
        for entry in entries[..first].iter_mut().rev().filter(|e| e.stamp.is_none()) {
            if let Some(tod) = entry.time_of_day {
                if tod - next > HALF_DAY {
                    back_day -= 1;
                }
                next = tod;
                entry.time_ns = Some(back_day * NS_PER_DAY + tod);
            }
        }
        (first, days, time_of_day)
    } else {
        let first_undated = entries
            .iter()
            .find(|e| e.stamp.is_none() && e.time_of_day.is_some());
        let Some(first_undated) = first_undated else {
            return Ok(());
        };
        let Some(days) = date_days else {
            return Err(LoadError::at(
                file,
                first_undated.line,
                2,
                "NMEA time of day without a date: the log has no ZDA or RMC sentence; give the date with --date",
            ));
        };
        (0, days, first_undated.time_of_day.unwrap_or_default())
    };
    for entry in &mut entries[start..] {
        if entry.stamp.is_some() {
            continue;
        }
        let Some(tod) = entry.time_of_day else {
            continue;
        };
        if let Some(days) = entry.date {
            day = days;
        } else if previous - tod > HALF_DAY {
            day += 1;
        }
        previous = tod;
        entry.time_ns = Some(day * NS_PER_DAY + tod);
    }
    Ok(())
}

/// Times the sentences that carry none (HDT, THS, PHTRO, PASHR without a time) from
/// their timed neighbours. Between two timed sentences at t₀ < t₁, the untimed ones
/// form k output cycles (a cycle ends where a sentence kind comes again), and cycle j
/// (from 0) is at t₀ + j (t₁ − t₀)/k: the first cycle is taken to be written with the
/// timed sentence before it. Untimed sentences before the first time or after the last
/// are skipped and counted.
fn interpolate_untimed(entries: &[Entry<'_>], log: &mut NmeaLog) -> Vec<Timed> {
    let mut timed = Vec::with_capacity(entries.len());
    let mut before: Option<i64> = None;
    let mut index = 0;
    while index < entries.len() {
        let entry = &entries[index];
        if let Some(time_ns) = entry.time_ns {
            before = Some(time_ns);
            if let Some(reading) = entry.reading {
                timed.push(Timed {
                    line: entry.line,
                    time_ns,
                    reading,
                });
            }
            index += 1;
            continue;
        }
        let end = entries[index..]
            .iter()
            .position(|e| e.time_ns.is_some())
            .map_or(entries.len(), |offset| index + offset);
        let run = &entries[index..end];
        let after = entries.get(end).and_then(|e| e.time_ns);
        match (before, after) {
            (Some(t0), Some(t1)) => {
                let cycles = cycles_of(run);
                let count = cycles.last().map_or(1, |&c| c + 1) as i64;
                let step = (t1 - t0).max(0);
                for (entry, cycle) in run.iter().zip(cycles) {
                    if let Some(reading) = entry.reading {
                        log.interpolated += 1;
                        timed.push(Timed {
                            line: entry.line,
                            // In i128: a day in nanoseconds times a long run would overflow i64.
                            time_ns: t0 + (i128::from(step) * cycle as i128 / i128::from(count)) as i64,
                            reading,
                        });
                    }
                }
            }
            _ => log.untimed_skipped += run.iter().filter(|e| e.reading.is_some()).count(),
        }
        index = end;
    }
    timed
}

/// The output cycle of each sentence of an untimed run: a new one starts where a
/// sentence kind already in the current cycle comes again.
fn cycles_of(run: &[Entry<'_>]) -> Vec<usize> {
    let mut cycle = 0;
    let mut kinds: Vec<&str> = Vec::new();
    run.iter()
        .map(|entry| {
            if kinds.contains(&entry.kind) {
                cycle += 1;
                kinds.clear();
            }
            kinds.push(entry.kind);
            cycle
        })
        .collect()
}

/// The logger's RFC 3339 stamp before the sentence, if any; `None` for a line that
/// holds no sentence (a banner, a comment).
fn split_prefix<'a>(
    file: &str,
    line: u64,
    raw: &'a str,
) -> Result<Option<(Option<i64>, &'a str)>, LoadError> {
    if raw.starts_with('$') || raw.starts_with('!') {
        return Ok(Some((None, raw)));
    }
    let Some((stamp, rest)) = raw.split_once(char::is_whitespace) else {
        return Ok(None);
    };
    let rest = rest.trim_start();
    if !(rest.starts_with('$') || rest.starts_with('!')) {
        return Ok(None);
    }
    let ns = parse_rfc3339_ns(stamp).map_err(|why| {
        LoadError::at(
            file,
            line,
            1,
            format!("the logger time `{stamp}` is not an RFC 3339 time: {why}"),
        )
    })?;
    Ok(Some((Some(ns), rest)))
}

/// The NMEA checksum: the XOR of every byte between `$` and `*`.
fn checksum(data: &str) -> u8 {
    data.bytes().fold(0u8, |acc, b| acc ^ b)
}

/// `$BODY*hh`: a sentence with its checksum (for writing logs).
#[must_use]
pub fn sentence(body: &str) -> String {
    format!("${body}*{:02X}", checksum(body))
}

/// The sentence's fields (address first) when its checksum, if it has one, is right.
fn checked_fields(sentence: &str) -> Option<Vec<&str>> {
    let body = &sentence[1..];
    let (data, checksum_text) = match body.rsplit_once('*') {
        Some((data, stated)) => (data, Some(stated)),
        None => (body, None),
    };
    if let Some(stated) = checksum_text {
        let expected = u8::from_str_radix(stated.trim(), 16).ok()?;
        if checksum(data) != expected {
            return None;
        }
    }
    Some(data.split(',').collect())
}

/// `GPGGA` → `GGA`; proprietary sentences (`P…`) by their whole address.
fn sentence_kind(address: &str) -> &str {
    if address.starts_with('P') {
        address
    } else {
        address.get(2..).unwrap_or("")
    }
}

fn number(fields: &[&str], index: usize) -> Option<f64> {
    super::csv_rows::parse_plain_decimal(fields.get(index)?.trim()).filter(|v| v.is_finite())
}

/// `hhmmss[.ss…]` to nanoseconds since midnight.
fn time_of_day_ns(text: &str) -> Option<i64> {
    let (whole, fraction) = text.split_once('.').unwrap_or((text, ""));
    if whole.len() != 6 || !whole.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let field = |r: std::ops::Range<usize>| whole[r].parse::<i64>().ok();
    let (h, m, s) = (field(0..2)?, field(2..4)?, field(4..6)?);
    if h > 23 || m > 59 || s > 60 {
        return None;
    }
    let fraction_ns = boresight_core::clock::fraction_ns(fraction)?;
    Some(((h * 60 + m) * 60 + s) * NS_PER_S + fraction_ns)
}

fn zda_date(fields: &[&str]) -> Option<i64> {
    let day = fields.get(2)?.parse().ok()?;
    let month = fields.get(3)?.parse().ok()?;
    let year = fields.get(4)?.parse().ok()?;
    days_from_civil(year, month, day)
}

fn rmc_date(fields: &[&str]) -> Option<i64> {
    let text = fields.get(9)?;
    if text.len() != 6 {
        return None;
    }
    let day = text.get(0..2)?.parse().ok()?;
    let month = text.get(2..4)?.parse().ok()?;
    let yy: i64 = text.get(4..6)?.parse().ok()?;
    days_from_civil(if yy < 80 { 2000 + yy } else { 1900 + yy }, month, day)
}

/// `ddmm.mmmm` / `dddmm.mmmm` with a hemisphere letter to signed degrees.
fn degrees_minutes(
    text: &str,
    hemisphere: &str,
    positive: &str,
    negative: &str,
    degree_digits: usize,
) -> Option<f64> {
    if text.len() < degree_digits + 2 {
        return None;
    }
    // `get`: a byte that is not ASCII must not split a character (found by fuzzing).
    let degrees: f64 = super::csv_rows::parse_plain_decimal(text.get(..degree_digits)?)?;
    let minutes: f64 = super::csv_rows::parse_plain_decimal(text.get(degree_digits..)?)?;
    if minutes >= 60.0 {
        return None;
    }
    let value = degrees + minutes / 60.0;
    match hemisphere {
        h if h == positive => Some(value),
        h if h == negative => Some(-value),
        _ => None,
    }
}

/// The GGA position; `Ok(None)` without a fix; `Err(field)` for a field that does not parse.
fn gga_position(fields: &[&str]) -> Result<Option<GeodeticPosition>, usize> {
    let quality = fields.get(6).copied().unwrap_or("");
    if quality.is_empty() || quality == "0" || fields.get(2).is_none_or(|f| f.is_empty()) {
        return Ok(None);
    }
    let latitude_deg =
        degrees_minutes(fields[2], fields.get(3).copied().unwrap_or(""), "N", "S", 2).ok_or(2_usize)?;
    let longitude_deg = degrees_minutes(
        fields.get(4).copied().unwrap_or(""),
        fields.get(5).copied().unwrap_or(""),
        "E",
        "W",
        3,
    )
    .ok_or(4_usize)?;
    let altitude = number(fields, 9).ok_or(9_usize)?;
    let separation = number(fields, 11).ok_or(11_usize)?;
    Ok(Some(GeodeticPosition {
        latitude_deg,
        longitude_deg,
        height_m: altitude + separation,
    }))
}

/// Attitude rows at the roll/pitch times with the heading interpolated between heading
/// readings (the shorter way round); positions as they are.
fn assemble(log: &mut NmeaLog, readings: &[Timed]) {
    let mut headings: Vec<(i64, f64)> = Vec::new();
    let mut tilts: Vec<(i64, f64, f64, u64)> = Vec::new();
    for r in readings {
        match r.reading {
            Reading::Heading(h) => headings.push((r.time_ns, h)),
            Reading::RollPitch { roll, pitch } => tilts.push((r.time_ns, roll, pitch, r.line)),
            Reading::HeadingRollPitch { heading, roll, pitch } => {
                headings.push((r.time_ns, heading));
                tilts.push((r.time_ns, roll, pitch, r.line));
            }
            Reading::Position(p) => log.positions.push((r.time_ns, p, r.line)),
        }
    }
    headings.sort_by_key(|h| h.0);
    tilts.sort_by_key(|t| t.0);
    let heading_at = |t: i64| -> f64 {
        let i = headings.partition_point(|h| h.0 <= t);
        match (i.checked_sub(1).and_then(|k| headings.get(k)), headings.get(i)) {
            (Some(a), Some(b)) if b.0 > a.0 => {
                let w = (t - a.0) as f64 / (b.0 - a.0) as f64;
                let step = boresight_core::geometry::wrap_degrees_180(b.1 - a.1);
                (a.1 + step * w).rem_euclid(360.0)
            }
            (Some(a), _) => a.1,
            (None, Some(b)) => b.1,
            (None, None) => 0.0,
        }
    };
    if tilts.is_empty() {
        log.level_assumed = !headings.is_empty();
        let lines: Vec<u64> = readings
            .iter()
            .filter(|r| matches!(r.reading, Reading::Heading(_)))
            .map(|r| r.line)
            .collect();
        log.attitude = headings
            .iter()
            .zip(lines)
            .map(|(&(t, h), line)| (t, [h, 0.0, 0.0], line))
            .collect();
    } else {
        log.attitude = tilts
            .iter()
            .map(|&(t, roll, pitch, line)| (t, [heading_at(t), pitch, roll], line))
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ns(text: &str) -> i64 {
        parse_rfc3339_ns(text).unwrap()
    }

    #[test]
    fn a_published_checksum_is_accepted_and_a_wrong_one_skipped() {
        // The GGA example of the NMEA 0183 literature (gpsd's "NMEA revealed"):
        // $GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47
        let text = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\n\
                    $GPGGA,123520,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\n";
        let log = read_nmea("nav.log", text, days_from_civil(1994, 3, 23)).unwrap();
        assert_eq!(log.bad_checksums, 1);
        let (t, p, line) = log.positions[0];
        assert_eq!(line, 1);
        assert_eq!(t, ns("1994-03-23T12:35:19Z"));
        // 48° 07.038' N, 11° 31.000' E; 545.4 m above the geoid, which is 46.9 m above
        // the ellipsoid.
        assert!((p.latitude_deg - (48.0 + 7.038 / 60.0)).abs() < 1e-12);
        assert!((p.longitude_deg - (11.0 + 31.0 / 60.0)).abs() < 1e-12);
        assert!((p.height_m - 592.3).abs() < 1e-9);
    }

    #[test]
    fn proprietary_attitude_signs_map_to_bow_up_and_starboard_down() {
        let text = [
            sentence("GPZDA,100000.00,01,05,2026,00,00"),
            // PHTRO: pitch 2.5 bow down (P), roll 4.0 port up (T) = starboard down.
            format!("2026-05-01T10:00:01Z {}", sentence("PHTRO,2.50,P,4.00,T")),
            format!("2026-05-01T10:00:01Z {}", sentence("HEHDT,350.0,T")),
            format!("2026-05-01T10:00:03Z {}", sentence("HEHDT,10.0,T")),
            // PASHR: roll -1.5 (port down), pitch 0.8 (bow up), heading 20.
            sentence("PASHR,100002.00,20.00,T,-1.50,0.80,0.01,0.05,0.05,0.10,1,1"),
        ]
        .join("\n");
        let log = read_nmea("ins.log", &text, None).unwrap();
        assert_eq!(log.attitude.len(), 2);
        let (t1, [heading1, pitch1, roll1], _) = log.attitude[0];
        assert_eq!(t1, ns("2026-05-01T10:00:01Z"));
        assert_eq!((pitch1, roll1), (-2.5, 4.0));
        assert_eq!(heading1, 350.0);
        // At 10:00:02 the headings 350 (at :01), 20 (PASHR, :02) and 10 (:03) give 20.
        let (t2, [heading2, pitch2, roll2], _) = log.attitude[1];
        assert_eq!(t2, ns("2026-05-01T10:00:02Z"));
        assert_eq!((heading2, pitch2, roll2), (20.0, 0.8, -1.5));
    }

    #[test]
    fn time_of_day_is_dated_by_rmc_and_rolls_over_midnight() {
        let text = [
            // Before any date: dated by the RMC that follows.
            sentence("GPGGA,235959.50,4300.000,N,00554.000,E,1,08,0.9,10.0,M,50.0,M,,"),
            sentence("GPRMC,235959.80,A,4300.000,N,00554.000,E,12.0,45.0,300426,,,A"),
            sentence("GPGGA,000000.50,4300.001,N,00554.001,E,1,08,0.9,10.0,M,50.0,M,,"),
            sentence("GPGSV,3,1,11,03,03,111,00"),
        ]
        .join("\r\n");
        let log = read_nmea("gps.log", &text, None).unwrap();
        let times: Vec<i64> = log.positions.iter().map(|p| p.0).collect();
        assert_eq!(
            times,
            vec![ns("2026-04-30T23:59:59.5Z"), ns("2026-05-01T00:00:00.5Z")]
        );
        assert_eq!(log.skipped, 1, "the GSV sentence");
    }

    #[test]
    fn faults_name_the_line() {
        let gga = sentence("GPGGA,120000,4300.0,N,00554.0,E,1,8,1,1,M,1,M,,");
        let not_nmea = read_nmea("x.log", "hello world\n\nno sentence here\n", Some(0)).unwrap_err();
        assert!(not_nmea.to_string().starts_with("x.log:1:1: "), "{not_nmea}");
        let undated = read_nmea("x.log", &gga, None).unwrap_err();
        assert!(undated.to_string().contains("--date"), "{undated}");
        let bad_field = read_nmea("x.log", &sentence("PHTRO,1.0,X,2.0,T"), Some(0)).unwrap_err();
        assert!(bad_field.to_string().starts_with("x.log:1:3: "), "{bad_field}");
        let bad_stamp = read_nmea("x.log", &format!("2026-05-01T10:00Z {gga}"), Some(0)).unwrap_err();
        assert!(
            bad_stamp.to_string().starts_with("x.log:1:1: the logger time"),
            "{bad_stamp}"
        );
        assert!(looks_like_nmea(b"\n2026-05-01T10:00:00Z $HEHDT,1,T*00\n"));
        assert!(looks_like_nmea(
            b"PHINS logger 3.2 started\n# port COM3\n$GPZDA,1,2*00\n"
        ));
        assert!(!looks_like_nmea(b"time_s,range_m\n"));
        assert!(!looks_like_nmea(b"sensor,cost\nfcr,$5\n"));
    }

    #[test]
    fn a_character_beyond_ascii_in_a_field_is_a_fault_not_a_panic() {
        // Found by fuzzing: a no-break space inside a longitude, and inside a date.
        let gga = sentence("GPGGA,100002.00,4300.000,N,0\u{a0}0554.000,E,1,08,0.9,10.0,M,50.0,M,,");
        let err = read_nmea("x.log", &gga, Some(0)).unwrap_err();
        assert!(err.to_string().starts_with("x.log:1:5: "), "{err}");
        let rmc = sentence("GPRMC,100000.00,A,4300.000,N,00554.000,E,12.0,45.0,0\u{a0}426,,,A");
        assert!(read_nmea("x.log", &rmc, None).is_err());
    }

    #[test]
    fn banner_and_comment_lines_are_skipped_and_counted() {
        let text = [
            "PHINS data logger v3.2 - session started".to_owned(),
            "# port /dev/ttyS1 115200 8N1".to_owned(),
            sentence("GPZDA,100000.00,01,05,2026,00,00"),
            sentence("GPGGA,100000.00,4300.000,N,00554.000,E,1,08,0.9,10.0,M,50.0,M,,"),
            "-- logger paused --".to_owned(),
            sentence("GPGGA,100001.00,4300.001,N,00554.000,E,1,08,0.9,10.0,M,50.0,M,,"),
        ]
        .join("\n");
        let log = read_nmea("nav.log", &text, None).unwrap();
        assert_eq!((log.not_nmea, log.first_not_nmea), (3, Some(1)));
        assert_eq!(log.positions.len(), 2);
        assert_eq!(log.positions[1].0, ns("2026-05-01T10:00:01Z"));
    }

    /// A PHINS writes pitch/roll and heading at 20 Hz without a time, between 1 Hz
    /// ZDA and GGA. The same motion as time-stamped PASHR gives the same attitude.
    #[test]
    fn untimed_phtro_and_hdt_at_20_hz_match_the_same_attitude_as_pashr() {
        let motion = |k: i64| {
            let t = k as f64 / 20.0;
            (
                (350.0 + 2.0 * t).rem_euclid(360.0),
                3.0 * (t / 1.7).sin(),
                -6.0 * (t / 2.3).cos(),
            )
        };
        let (mut phins, mut pashr) = (Vec::new(), Vec::new());
        for second in 0..6 {
            let zda = sentence(&format!("GPZDA,1000{second:02}.00,01,05,2026,00,00"));
            let gga = sentence(&format!(
                "GPGGA,1000{second:02}.00,4300.000,N,00554.000,E,1,08,0.9,10.0,M,50.0,M,,"
            ));
            phins.extend([zda.clone(), gga.clone()]);
            pashr.extend([zda, gga]);
            for tick in 0..20 {
                let k = second * 20 + tick;
                let (heading, pitch, roll) = motion(k);
                let (pitch_letter, roll_letter) = (
                    if pitch >= 0.0 { 'M' } else { 'P' },
                    if roll >= 0.0 { 'T' } else { 'B' },
                );
                phins.push(sentence(&format!(
                    "PHTRO,{:.3},{pitch_letter},{:.3},{roll_letter}",
                    pitch.abs(),
                    roll.abs()
                )));
                phins.push(sentence(&format!("HEHDT,{heading:.3},T")));
                let centis = tick * 5;
                pashr.push(sentence(&format!(
                    "PASHR,1000{second:02}.{centis:02},{heading:.3},T,{roll:.3},{pitch:.3},0.00,0.01,0.01,0.02,1,1"
                )));
            }
        }
        let from_phins = read_nmea("phins.log", &phins.join("\r\n"), None).unwrap();
        let from_pashr = read_nmea("pashr.log", &pashr.join("\r\n"), None).unwrap();
        // The last second's 20 cycles have no timed sentence after them.
        assert_eq!(from_phins.untimed_skipped, 40);
        assert_eq!(from_phins.interpolated, 5 * 40);
        let pashr_first_five: Vec<(i64, [f64; 3])> =
            from_pashr.attitude.iter().take(100).map(|a| (a.0, a.1)).collect();
        let phins_rows: Vec<(i64, [f64; 3])> = from_phins.attitude.iter().map(|a| (a.0, a.1)).collect();
        assert_eq!(phins_rows.len(), 100);
        for (phins, pashr) in phins_rows.iter().zip(&pashr_first_five) {
            assert_eq!(phins.0, pashr.0, "the same time");
            for (a, b) in phins.1.iter().zip(pashr.1) {
                assert!((a - b).abs() < 1e-9, "{phins:?} against {pashr:?}");
            }
        }
    }

    #[test]
    fn untimed_sentences_before_the_first_time_are_skipped_and_counted() {
        let text = [
            sentence("PHTRO,1.0,M,2.0,T"),
            sentence("HEHDT,10.0,T"),
            sentence("GPZDA,100000.00,01,05,2026,00,00"),
            sentence("PHTRO,1.5,M,2.5,T"),
            sentence("GPZDA,100001.00,01,05,2026,00,00"),
        ]
        .join("\n");
        let log = read_nmea("ins.log", &text, None).unwrap();
        assert_eq!(log.untimed_skipped, 2);
        assert_eq!(log.attitude.len(), 1);
        assert_eq!(log.attitude[0].0, ns("2026-05-01T10:00:00Z"));
        assert_eq!(log.attitude[0].1[1], 1.5);
    }

    #[test]
    fn the_logs_own_dates_win_over_a_contradicting_date_option() {
        let text = [
            sentence("GPGGA,235959.00,4300.000,N,00554.000,E,1,08,0.9,10.0,M,50.0,M,,"),
            sentence("GPZDA,000000.50,01,05,2026,00,00"),
            sentence("GPGGA,000001.00,4300.001,N,00554.000,E,1,08,0.9,10.0,M,50.0,M,,"),
        ]
        .join("\n");
        let own = read_nmea("nav.log", &text, None).unwrap();
        let times: Vec<i64> = own.positions.iter().map(|p| p.0).collect();
        // The fix before the first date is on the day before it (midnight).
        assert_eq!(
            times,
            vec![ns("2026-04-30T23:59:59Z"), ns("2026-05-01T00:00:01Z")]
        );
        assert_eq!(own.date_conflict, None);
        let right = read_nmea("nav.log", &text, days_from_civil(2026, 5, 1)).unwrap();
        assert_eq!(right, own);
        let wrong_date = days_from_civil(2026, 6, 12).unwrap();
        let wrong = read_nmea("nav.log", &text, Some(wrong_date)).unwrap();
        assert_eq!(wrong.positions, own.positions);
        assert_eq!(
            wrong.date_conflict,
            Some((wrong_date, days_from_civil(2026, 5, 1).unwrap(), 2))
        );
    }
}
