//! Property tests: the loaders never panic, and errors point inside the file.

use boresight_io::load::TrialLoader;
use proptest::prelude::*;

const VALID: &str = "sensor,target,time_s,range_km,azimuth_deg,elevation_deg,range_rate_mps\n\
# a comment\n\
a,1,0.0,10.5,359.9,2.5,-3\n\
a,1,1.0,10.4,0.1,2.5,\n\
b,\"x,y\",0.5,12,45,-1,4.5\n";

/// Lines end in LF, or in CR alone in a file without LF (a spreadsheet's "CSV
/// (Macintosh)"); a UTF-16 file has at most as many lines as it has bytes.
fn physical_lines(bytes: &[u8]) -> u64 {
    let end = if bytes.contains(&b'\n') || !bytes.contains(&b'\r') {
        b'\n'
    } else {
        b'\r'
    };
    if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        return bytes.len() as u64;
    }
    bytes.split(|&b| b == end).count() as u64
}

fn check(bytes: &[u8]) -> Result<(), TestCaseError> {
    let mut loader = TrialLoader::default();
    match loader
        .add_bytes("fuzz.csv", "fuzz", bytes)
        .and_then(|()| loader.finish())
    {
        Ok(trial) => {
            for series in &trial.series {
                prop_assert!(series.samples.windows(2).all(|p| p[0].time_s < p[1].time_s));
                // method §12: a coordinate may be missing (NaN), but a row measures
                // something and what it measures is finite (a range also >= 0).
                for s in &series.samples {
                    let measured = [s.range_m, s.azimuth_rad, s.elevation_rad].map(|v| !v.is_nan());
                    prop_assert!(measured.iter().any(|&m| m), "a row measuring nothing loaded");
                    prop_assert!(s.range_m.is_nan() || (s.range_m >= 0.0 && s.range_m.is_finite()));
                    prop_assert!(s.azimuth_rad.is_nan() || s.azimuth_rad.is_finite());
                    prop_assert!(s.elevation_rad.is_nan() || s.elevation_rad.is_finite());
                }
            }
            for sensor in trial.sensors() {
                let complete = trial
                    .series
                    .iter()
                    .filter(|s| s.sensor == sensor)
                    .all(|s| s.samples.iter().all(boresight_core::trial::Sample::is_complete));
                prop_assert_eq!(complete, trial.coverage(sensor).is_none(), "{}", sensor);
            }
        }
        Err(e) => {
            if let Some(line) = e.line() {
                prop_assert!(
                    line >= 1 && line <= physical_lines(bytes).max(1),
                    "line {line} in {e}"
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check(&bytes)?;
    }

    #[test]
    fn mutated_valid_files_never_panic(
        edits in proptest::collection::vec((0usize..200, any::<u8>()), 1..6),
        cut in 0usize..200,
    ) {
        let mut bytes = VALID.as_bytes().to_vec();
        for (at, byte) in edits {
            let at = at % bytes.len();
            bytes[at] = byte;
        }
        bytes.truncate(cut.max(1).min(bytes.len()));
        check(&bytes)?;
    }
}

#[test]
fn the_valid_file_loads_with_units_converted() {
    let mut loader = TrialLoader::default();
    loader.add_bytes("v.csv", "v", VALID.as_bytes()).unwrap();
    let trial = loader.finish().unwrap();
    assert_eq!(trial.series.len(), 2);
    let a = &trial.series[0];
    assert_eq!((a.sensor.as_str(), a.target.as_str()), ("a", "1"));
    assert_eq!(a.samples[0].range_m, 10_500.0);
    assert_eq!(a.samples[0].range_rate(), Some(-3.0));
    assert_eq!(a.samples[1].range_rate(), None);
    assert!((a.samples[1].azimuth_rad - 0.1f64.to_radians()).abs() < 1e-15);
    assert_eq!(trial.series[1].target, "x,y");
}

#[test]
fn missing_sensor_and_target_columns_take_the_file_stem_and_target_1() {
    let mut loader = TrialLoader::default();
    let text = "TIME_S , Range_M,azimuth_rad,elevation_rad,comment\n2,100,0.5,0.1,late\n1,90,0.4,0.1,early\n";
    loader.add_bytes("radar7.csv", "radar7", text.as_bytes()).unwrap();
    let trial = loader.finish().unwrap();
    let s = &trial.series[0];
    assert_eq!((s.sensor.as_str(), s.target.as_str()), ("radar7", "1"));
    assert_eq!(
        s.samples.iter().map(|x| x.time_s).collect::<Vec<_>>(),
        vec![1.0, 2.0],
        "sorted by time"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The NMEA reader never panics, its errors point inside the input, and a log that
    /// reads without a date reads the same with one.
    #[test]
    fn arbitrary_nmea_never_panics(text in "((\\$[A-Z]{2,5}(,[0-9A-Z.\\-]{0,12}){0,12}(\\*[0-9A-F]{2})?|[a-z #]{0,12})\r?\n){0,8}") {
        let lines = text.split('\n').count() as u64;
        let read = |date| boresight_io::load::nmea::read_nmea("fuzz.nmea", &text, date);
        let (without, with) = (read(None), read(Some(20_574)));
        for result in [&without, &with] {
            if let Err(e) = result {
                prop_assert!(e.line().is_some_and(|l| l >= 1 && l <= lines), "{}", e);
            }
        }
        if let Ok(own) = &without {
            let dated = with.as_ref().map_err(ToString::to_string);
            prop_assert!(dated.is_ok(), "{:?}", dated);
            let dated = dated.unwrap();
            prop_assert_eq!(&own.attitude, &dated.attitude);
            prop_assert_eq!(&own.positions, &dated.positions);
        }
    }

    /// Logs of timed GGA/ZDA and untimed HDT/PHTRO, with banner lines anywhere: every
    /// untimed sentence is timed inside its neighbours' span or counted as skipped.
    #[test]
    fn untimed_sentences_land_between_their_timed_neighbours(
        kinds in proptest::collection::vec(0usize..5, 1..60),
    ) {
        use boresight_io::load::nmea::{read_nmea, sentence};
        let mut second = 0;
        let mut text = String::new();
        for kind in &kinds {
            let line = match kind {
                0 => {
                    second += 1;
                    sentence(&format!("GPZDA,10{:02}{:02}.00,01,05,2026,00,00", second / 60, second % 60))
                }
                1 => sentence("HEHDT,12.5,T"),
                2 => sentence("PHTRO,1.0,M,2.0,T"),
                3 => "a banner line".to_owned(),
                _ => sentence("GPGSV,3,1,11,03,03,111,00"),
            };
            text.push_str(&line);
            text.push('\n');
        }
        let untimed = kinds.iter().filter(|k| **k == 1 || **k == 2).count();
        match read_nmea("log.nmea", &text, None) {
            Ok(log) => {
                prop_assert_eq!(log.interpolated + log.untimed_skipped, untimed);
                let first = boresight_core::clock::parse_rfc3339_ns("2026-05-01T10:00:01Z").unwrap();
                let last = first + (second - 1) * 1_000_000_000;
                for (t, _, _) in &log.attitude {
                    prop_assert!(*t >= first && *t < last.max(first + 1), "{} outside {}..{}", t, first, last);
                }
            }
            Err(e) => prop_assert!(kinds.iter().all(|k| *k == 3), "{}", e),
        }
    }

    /// RFC 3339 times are read to the nanosecond an independent calendar gives (days
    /// from the civil date, then the clock, the fraction and the offset by hand).
    #[test]
    fn rfc3339_times_agree_with_an_independent_calendar(
        y in 1900i64..2200, mo in 1u32..13, d in 1u32..29, h in 0i64..24, mi in 0i64..60, s in 0i64..60,
        digits in "[0-9]{0,9}", zone in 0usize..3, oh in 0i64..14, om in 0i64..60,
    ) {
        let fraction = if digits.is_empty() { String::new() } else { format!(".{digits}") };
        let (offset, offset_s) = match zone {
            0 => ("Z".to_owned(), 0),
            1 => (format!("+{oh:02}:{om:02}"), oh * 3600 + om * 60),
            _ => (format!("-{oh:02}:{om:02}"), -(oh * 3600 + om * 60)),
        };
        let text = format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}{fraction}{offset}");
        let days = boresight_core::clock::days_from_civil(y, mo, d).unwrap();
        let fraction_ns: i64 = format!("{digits:0<9}").parse().unwrap();
        let expected = ((days * 86_400 + h * 3600 + mi * 60 + s - offset_s) * 1_000_000_000) + fraction_ns;
        prop_assert_eq!(boresight_core::clock::parse_rfc3339_ns(&text), Ok(expected));
    }
}
