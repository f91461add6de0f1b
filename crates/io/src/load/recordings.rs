//! Recordings that are not CSV tables: ASTERIX (raw or pcap) and NMEA 0183 logs, each
//! turned into ordinary rows of the trial (method §11, §13).

use super::{
    AngleUnit, AsterixClock, AttitudeSample, FileTimes, LoadError, LoadNote, Origin, OwnshipSample, Sample,
    TimeFormat, TrialLoader,
};

impl TrialLoader {
    /// method §13: an ASTERIX recording, raw or in a pcap capture; its CAT048 plots
    /// become tracks rows of range and azimuth, on the clock.
    pub(super) fn add_asterix(&mut self, name: &str, bytes: &[u8]) -> Result<(), LoadError> {
        let date = self.date;
        let clock = self.asterix_clock.get_or_insert_with(|| AsterixClock::new(date));
        let (rows, counts) = clock.read(name, bytes)?;
        if let (Some(dated), Some(captured)) = (counts.dated_days, counts.capture_date_days)
            && dated != captured
        {
            self.notes.push(LoadNote::AsterixDateDisagrees {
                file: name.to_owned(),
                dated,
                captured,
            });
        }
        if let Some(progress) = &self.progress {
            progress.fetch_add(bytes.len() as u64, std::sync::atomic::Ordering::Relaxed);
        }
        let file = self.files.len();
        for row in rows {
            let origin = Origin::byte(file, row.offset, row.utc_ns);
            let sample = Sample {
                time_s: 0.0,
                range_m: row.range_m,
                azimuth_rad: AngleUnit::Degrees.to_radians(row.azimuth_deg),
                elevation_rad: f64::NAN,
                range_rate_mps: f64::NAN,
            };
            self.series
                .entry((row.sensor, row.target))
                .or_default()
                .push(sample, origin);
        }
        self.asterix_counts.push(counts);
        self.file_times.push(FileTimes {
            format: Some(TimeFormat::Utc),
            header_line: 1,
            column: 1,
        });
        self.files.push(name.to_owned());
        Ok(())
    }

    /// An NMEA 0183 log: its attitude and ownship rows, on the clock.
    pub(super) fn add_nmea(&mut self, name: &str, bytes: &[u8]) -> Result<(), LoadError> {
        let text = std::str::from_utf8(bytes).map_err(|e| {
            #[allow(clippy::naive_bytecount)]
            let line = bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count() as u64 + 1;
            LoadError::at(name, line, 1, "an NMEA log must be ASCII text")
        })?;
        let log = super::nmea::read_nmea(name, text, self.date)?;
        if log.attitude.is_empty() && log.positions.is_empty() {
            return Err(LoadError::at(
                name,
                1,
                1,
                "the NMEA log has no heading, attitude or position sentence Boresight reads",
            ));
        }
        let file = self.files.len();
        let origin = |line: u64, utc_ns: i64| Origin::text(file, line, 1, utc_ns);
        for (utc_ns, [heading_deg, pitch_deg, roll_deg], line) in log.attitude {
            let sample = AttitudeSample {
                time_s: 0.0,
                heading_deg,
                pitch_deg,
                roll_deg,
            };
            self.attitude.push((sample, origin(line, utc_ns)));
        }
        for (utc_ns, position, line) in log.positions {
            self.ownship.push((
                OwnshipSample {
                    time_s: 0.0,
                    position,
                },
                origin(line, utc_ns),
            ));
        }
        if log.bad_checksums + log.skipped + log.not_nmea + log.untimed_skipped > 0 {
            self.notes.push(LoadNote::NmeaSkipped {
                file: name.to_owned(),
                bad_checksums: log.bad_checksums,
                other: log.skipped,
                not_nmea: log.not_nmea,
                first_not_nmea: log.first_not_nmea,
                untimed: log.untimed_skipped,
            });
        }
        if log.interpolated > 0 {
            self.notes.push(LoadNote::NmeaInterpolated {
                file: name.to_owned(),
                sentences: log.interpolated,
            });
        }
        if let Some((given, own, line)) = log.date_conflict {
            self.notes.push(LoadNote::NmeaDateIgnored {
                file: name.to_owned(),
                given: boresight_core::clock::date_text(given),
                own: boresight_core::clock::date_text(own),
                line,
            });
        }
        if log.level_assumed {
            self.notes.push(LoadNote::NmeaLevel {
                file: name.to_owned(),
            });
        }
        self.file_times.push(FileTimes {
            format: Some(TimeFormat::Utc),
            header_line: 1,
            column: 1,
        });
        self.files.push(name.to_owned());
        Ok(())
    }
}
