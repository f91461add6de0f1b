//! The NMEA reader on arbitrary text, with and without a date: errors point inside the
//! input, and a log that reads without `--date` reads the same with one (its own dates,
//! or none needed, win).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let lines = text.split('\n').count() as u64;
    let read = |date| boresight_io::load::nmea::read_nmea("fuzz.nmea", text, date);
    let (without, with) = (read(None), read(Some(20_574)));
    for result in [&without, &with] {
        if let Err(e) = result {
            assert!(e.line().is_some_and(|l| l >= 1 && l <= lines), "{e}");
        }
    }
    if let Ok(own) = &without {
        let dated = with.expect("a log that needs no date reads with one");
        assert_eq!(own.attitude, dated.attitude);
        assert_eq!(own.positions, dated.positions);
    }
});
