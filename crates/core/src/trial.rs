//! The loaded data of a trial: measurements per (sensor, target), mounting
//! positions and the ship's attitude series (method §1).

use std::collections::BTreeMap;

use crate::quantity::Parameter;

/// One measurement in SI units: metres, radians, seconds. A coordinate the sensor did
/// not measure in this row is NaN (method §12); the loader rejects NaN in the files, so
/// NaN means nothing else.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    pub time_s: f64,
    pub range_m: f64,
    pub azimuth_rad: f64,
    pub elevation_rad: f64,
    /// Doppler range rate from the sensor's centre (method §10.1); NaN when the row has
    /// none, like the coordinates (an `Option` would cost 8 bytes a row).
    pub range_rate_mps: f64,
}

/// NaN marks "not measured", so two rows that both lack a value agree on it.
impl PartialEq for Sample {
    fn eq(&self, other: &Self) -> bool {
        let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
        same(self.time_s, other.time_s)
            && same(self.range_m, other.range_m)
            && same(self.azimuth_rad, other.azimuth_rad)
            && same(self.elevation_rad, other.elevation_rad)
            && same(self.range_rate_mps, other.range_rate_mps)
    }
}

impl Sample {
    /// The measured range rate, `None` when the row has none.
    #[must_use]
    pub fn range_rate(&self) -> Option<f64> {
        (!self.range_rate_mps.is_nan()).then_some(self.range_rate_mps)
    }

    /// The measured coordinate of one parameter, `None` when the row lacks it.
    #[must_use]
    pub fn coordinate(&self, parameter: Parameter) -> Option<f64> {
        let value = match parameter {
            Parameter::Range => self.range_m,
            Parameter::Azimuth => self.azimuth_rad,
            Parameter::Elevation => self.elevation_rad,
        };
        (!value.is_nan()).then_some(value)
    }

    /// All three coordinates measured.
    #[must_use]
    pub fn is_complete(&self) -> bool {
        !(self.range_m.is_nan() || self.azimuth_rad.is_nan() || self.elevation_rad.is_nan())
    }
}

/// method §12: what a sensor with incomplete rows left unmeasured.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coverage {
    /// All of the sensor's rows.
    pub rows: usize,
    /// Rows without range, azimuth and elevation, in [`Parameter::ALL`]'s order.
    pub missing: [usize; 3],
    /// The first incomplete row in load order (files as given, then lines), `FILE:LINE`.
    pub first_incomplete: String,
}

impl Coverage {
    /// The rows without `parameter`.
    #[must_use]
    pub fn missing(&self, parameter: Parameter) -> usize {
        self.missing[parameter as usize]
    }

    /// Never measured: no row has it.
    #[must_use]
    pub fn never_measures(&self, parameter: Parameter) -> bool {
        self.missing(parameter) == self.rows
    }

    /// One phrase per parameter the sensor lacks somewhere, e.g. "elevation not
    /// measured" or "3 412 of 4 000 rows without range".
    #[must_use]
    pub fn lacking(&self) -> Vec<String> {
        Parameter::ALL
            .into_iter()
            .filter(|&p| self.missing(p) > 0)
            .map(|p| {
                if self.never_measures(p) {
                    format!("{} not measured", p.name())
                } else {
                    format!("{} of {} rows without {}", self.missing(p), self.rows, p.name())
                }
            })
            .collect()
    }

    /// What the sensor measures in at least one row, e.g. "range, azimuth".
    #[must_use]
    pub fn measured(&self) -> Vec<Parameter> {
        Parameter::ALL
            .into_iter()
            .filter(|&p| !self.never_measures(p))
            .collect()
    }
}

/// All measurements of one sensor on one target, sorted by time (times distinct).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub sensor: String,
    pub target: String,
    pub samples: Vec<Sample>,
}

impl Series {
    /// The index range of samples with `t0 <= time <= t1`.
    #[must_use]
    pub fn index_range(&self, t0: f64, t1: f64) -> std::ops::Range<usize> {
        let start = self.samples.partition_point(|s| s.time_s < t0);
        let end = self.samples.partition_point(|s| s.time_s <= t1);
        start..end.max(start)
    }
}

/// A sensor's centre in the body frame (x starboard, y up, z bow), metres.
pub(crate) type MountBody = [f64; 3];

/// One attitude sample, angles in degrees as in the file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeSample {
    pub time_s: f64,
    pub heading_deg: f64,
    pub pitch_deg: f64,
    pub roll_deg: f64,
}

/// Everything loaded: measurements, optional mounting positions, optional attitude.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trial {
    /// Names of the files that made the trial, in load order.
    pub files: Vec<String>,
    /// Sorted by (sensor, target), byte-wise.
    pub series: Vec<Series>,
    pub mounts: BTreeMap<String, MountBody>,
    /// Sorted by time; empty when no attitude file was loaded.
    pub attitude: Vec<AttitudeSample>,
    /// What loading noticed that the user must be told (the file still loaded).
    pub notes: Vec<LoadNote>,
    /// method §11.1: the whole second (since 1970, UTC) every `time_s` counts from, when
    /// the files carry absolute times.
    pub epoch_unix_s: Option<i64>,
    /// Sensors made from truth files (method §11.2), in name order.
    pub truth_sensors: Vec<String>,
    /// The ship's GNSS antenna, sorted by time (method §11.2); empty without an ownship file.
    pub ownship: Vec<OwnshipSample>,
    /// The antenna's body position (the sensors file's `gnss` row).
    pub antenna_mount: Option<MountBody>,
    /// method §12: the sensors with at least one incomplete row; the others measure all
    /// three coordinates in every row.
    pub partial: BTreeMap<String, Coverage>,
    /// method §13: per ASTERIX file, in load order, what it held and what was left out.
    pub asterix: Vec<FileCounts>,
}

/// One ownship row: where the ship's GNSS antenna was.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OwnshipSample {
    pub time_s: f64,
    pub position: GeodeticPosition,
}

/// A point on or above the WGS-84 ellipsoid (method §11.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeodeticPosition {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    /// Above the ellipsoid (not above sea level).
    pub height_m: f64,
}

/// Something a file's loading noticed that could change the answer unseen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LoadNote {
    /// A tracks file without a `target` column: every row is target 1. `ignored` are
    /// the header columns the loader did not use (a track id under another name?).
    NoTargetColumn { file: String, ignored: Vec<String> },
    /// Lines of only empty fields (a spreadsheet leaves them at the end), skipped.
    EmptyRowsSkipped { file: String, rows: usize },
    /// Truth rows outside the ownship's time span, left out (the ship's position is not
    /// extrapolated).
    TruthOutsideOwnship { rows: usize },
    /// Truth without a `gnss` row in the sensors file: the antenna is taken at the
    /// ship's reference point.
    NoGnssMount,
    /// NMEA lines left out: a bad checksum, a kind (or a fix) Boresight does not use,
    /// a line that is no sentence, an untimed sentence with no time around it.
    NmeaSkipped {
        file: String,
        bad_checksums: usize,
        other: usize,
        not_nmea: usize,
        first_not_nmea: Option<u64>,
        untimed: usize,
    },
    /// NMEA sentences without a time, timed between their timed neighbours.
    NmeaInterpolated { file: String, sentences: usize },
    /// `--date` said another day than the log's own ZDA / RMC, which was used.
    NmeaDateIgnored {
        file: String,
        given: String,
        own: String,
        line: u64,
    },
    /// An NMEA log with headings but no roll or pitch: the ship is taken as level.
    NmeaLevel { file: String },
    /// Rename rules (by line) that matched no sensor or target: misspelt names?
    RenameUnused { file: String, lines: Vec<u64> },
    /// An ASTERIX capture dated by `--date` on another day than its packets' time
    /// stamps say it was captured (days since 1970).
    AsterixDateDisagrees { file: String, dated: i64, captured: i64 },
}

impl std::fmt::Display for LoadNote {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadNote::NoTargetColumn { file, ignored } if ignored.is_empty() => {
                write!(f, "{file}: no target column: every row is target 1")
            }
            LoadNote::NoTargetColumn { file, ignored } => write!(
                f,
                "{file}: no target column: every row is target 1; ignored columns: {} (name the track-id column `target` if one of them is)",
                ignored.join(", ")
            ),
            LoadNote::EmptyRowsSkipped { file, rows } => {
                write!(f, "{file}: skipped {rows} lines of only empty fields")
            }
            LoadNote::TruthOutsideOwnship { rows } => write!(
                f,
                "{rows} truth rows lie outside the ownship's time span and were left out (the ship's position is not extrapolated)"
            ),
            LoadNote::NmeaSkipped {
                file,
                bad_checksums,
                other,
                not_nmea,
                first_not_nmea,
                untimed,
            } => {
                let mut parts = Vec::new();
                if *bad_checksums > 0 {
                    parts.push(format!("{bad_checksums} NMEA sentences with a bad checksum"));
                }
                if *other > 0 {
                    parts.push(format!("{other} of other kinds (or without a fix)"));
                }
                if *untimed > 0 {
                    parts.push(format!(
                        "{untimed} without a time before the log's first time or after its last"
                    ));
                }
                if let Some(line) = first_not_nmea {
                    parts.push(format!(
                        "{not_nmea} lines that are not NMEA sentences (the first on line {line})"
                    ));
                }
                write!(f, "{file}: skipped {}", parts.join(", "))
            }
            LoadNote::NmeaInterpolated { file, sentences } => write!(
                f,
                "{file}: {sentences} sentences without a time (HDT, THS, PHTRO) timed between the timed sentences around them"
            ),
            LoadNote::NmeaDateIgnored {
                file,
                given,
                own,
                line,
            } => write!(
                f,
                "{file}: --date {given} differs from the log's own date {own} (line {line}); the log's dates were used"
            ),
            LoadNote::NmeaLevel { file } => write!(
                f,
                "{file}: headings but no roll or pitch sentence (PASHR, PHTRO): the ship is taken as level"
            ),
            LoadNote::RenameUnused { file, lines } => {
                let lines: Vec<String> = lines.iter().map(u64::to_string).collect();
                write!(
                    f,
                    "{file}: the rules on lines {} renamed nothing (no such sensor or target)",
                    lines.join(", ")
                )
            }
            LoadNote::NoGnssMount => write!(
                f,
                "no `gnss` row in the sensors file: the GNSS antenna is taken at the ship's reference point"
            ),
            LoadNote::AsterixDateDisagrees {
                file,
                dated,
                captured,
            } => write!(
                f,
                "{file}: its plots are dated {} by --date, but its packets were captured on {}: a wrong --date? (leave it out to date them by the capture)",
                crate::clock::date_text(*dated),
                crate::clock::date_text(*captured)
            ),
        }
    }
}

/// One target of a trial: how many measurements name it and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetSummary<'a> {
    pub target: &'a str,
    pub measurements: usize,
    pub t_start: f64,
    pub t_end: f64,
}

impl Trial {
    /// Sensors that measure (not truth), in byte-wise order: those a mounting position
    /// is for.
    #[must_use]
    pub fn tracks_sensors(&self) -> Vec<&str> {
        let mut names = self.sensors();
        names.retain(|s| !self.truth_sensors.iter().any(|t| t == s));
        names
    }

    /// Tracks sensors without a mounting position (used as loaded).
    #[must_use]
    pub fn unmounted_sensors(&self) -> Vec<&str> {
        let mut names = self.tracks_sensors();
        names.retain(|s| !self.mounts.contains_key(*s));
        names
    }

    /// Sensor names in byte-wise order.
    #[must_use]
    pub fn sensors(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.series.iter().map(|s| s.sensor.as_str()).collect();
        names.dedup();
        names
    }

    /// Target ids in byte-wise order.
    #[must_use]
    pub fn targets(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.series.iter().map(|s| s.target.as_str()).collect();
        names.sort_unstable();
        names.dedup();
        names
    }

    /// Each target with its measurement count over all sensors and its time span, in
    /// byte-wise order.
    #[must_use]
    pub fn target_summaries(&self) -> Vec<TargetSummary<'_>> {
        let mut out: Vec<TargetSummary<'_>> = self
            .targets()
            .into_iter()
            .map(|target| TargetSummary {
                target,
                measurements: 0,
                t_start: f64::INFINITY,
                t_end: f64::NEG_INFINITY,
            })
            .collect();
        for series in &self.series {
            let Ok(i) = out.binary_search_by(|t| t.target.cmp(series.target.as_str())) else {
                continue;
            };
            let (Some(first), Some(last)) = (series.samples.first(), series.samples.last()) else {
                continue;
            };
            let summary = &mut out[i];
            summary.measurements += series.samples.len();
            summary.t_start = summary.t_start.min(first.time_s);
            summary.t_end = summary.t_end.max(last.time_s);
        }
        out
    }

    /// A sensor's data rate: 1 / the median step between its consecutive measurements
    /// of a target; `None` with fewer than two or no positive step.
    #[must_use]
    pub fn data_rate_hz(&self, sensor: &str) -> Option<f64> {
        let mut steps: Vec<f64> = self
            .series
            .iter()
            .filter(|s| s.sensor == sensor)
            .flat_map(|s| s.samples.windows(2).map(|p| p[1].time_s - p[0].time_s))
            .collect();
        crate::stats::median(&mut steps)
            .filter(|s| *s > 0.0)
            .map(|s| 1.0 / s)
    }

    /// Number of measurements of one sensor over all targets.
    #[must_use]
    pub fn measurement_count(&self, sensor: &str) -> usize {
        self.series
            .iter()
            .filter(|s| s.sensor == sensor)
            .map(|s| s.samples.len())
            .sum()
    }

    /// What a sensor left unmeasured; `None` for a sensor whose rows are all complete.
    #[must_use]
    pub fn coverage(&self, sensor: &str) -> Option<&Coverage> {
        self.partial.get(sensor)
    }

    /// method §12: one line per partial sensor saying what it lacks and in how many rows,
    /// e.g. "srch: elevation not measured (2-D)", in name order.
    #[must_use]
    pub fn coverage_lines(&self) -> Vec<String> {
        self.partial
            .iter()
            .map(|(sensor, coverage)| {
                let two_d = coverage.never_measures(Parameter::Elevation)
                    && coverage.missing(Parameter::Range) == 0
                    && coverage.missing(Parameter::Azimuth) == 0;
                let kind = if two_d { " (2-D)" } else { "" };
                format!("{sensor}: {}{kind}", coverage.lacking().join("; "))
            })
            .collect()
    }

    /// Whether the sensor measured `parameter` in at least one row.
    #[must_use]
    pub fn measures(&self, sensor: &str, parameter: Parameter) -> bool {
        self.coverage(sensor).is_none_or(|c| !c.never_measures(parameter))
    }

    /// method §3, §11.3 and §12: the first truth sensor, else the complete sensor with the
    /// most measurements, ties broken by name order.
    #[must_use]
    pub fn default_reference(&self) -> Option<&str> {
        if let Some(truth) = self.truth_sensors.first() {
            return Some(truth);
        }
        let mut best: Option<(&str, usize)> = None;
        for name in self
            .sensors()
            .into_iter()
            .filter(|s| !self.partial.contains_key(*s))
        {
            let count = self.measurement_count(name);
            if best.is_none_or(|(_, c)| count > c) {
                best = Some((name, count));
            }
        }
        best.map(|(name, _)| name)
    }
}

/// What one file held (method §13's report).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FileCounts {
    pub file: String,
    /// CAT048 records decoded.
    pub records: usize,
    pub kept: usize,
    /// Repeats of a record already read (redundant feeds), left out.
    pub duplicates: usize,
    /// Records left out, by the reason ("no I048/040", ...).
    pub skipped: std::collections::BTreeMap<String, usize>,
    /// Blocks of other categories, by category.
    pub other_categories: std::collections::BTreeMap<u8, usize>,
    /// Capture packets that were not IPv4/UDP (or were fragments).
    pub other_packets: usize,
    /// The UTC date (days since 1970) a pcap capture's packet time stamps give its first
    /// plot; `None` for a raw recording.
    pub capture_date_days: Option<i64>,
    /// The date its times of day were put on (days since 1970).
    pub dated_days: Option<i64>,
    /// No date was given: the capture's packet time stamps gave it.
    pub dated_by_capture: bool,
}

impl std::fmt::Display for FileCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: ASTERIX: {} CAT048 records, {} kept, {} duplicates",
            self.file, self.records, self.kept, self.duplicates
        )?;
        let skipped: usize = self.skipped.values().sum();
        if skipped > 0 {
            let why: Vec<String> = self.skipped.iter().map(|(r, n)| format!("{n} {r}")).collect();
            write!(f, ", {skipped} skipped ({})", why.join(", "))?;
        }
        if !self.other_categories.is_empty() {
            let which: Vec<String> = self
                .other_categories
                .iter()
                .map(|(c, n)| format!("CAT{c:03}: {n}"))
                .collect();
            write!(f, "; blocks of other categories skipped ({})", which.join(", "))?;
        }
        if self.other_packets > 0 {
            write!(
                f,
                "; {} packets without ASTERIX over UDP/IPv4",
                self.other_packets
            )?;
        }
        if let (true, Some(dated)) = (self.dated_by_capture, self.dated_days) {
            write!(
                f,
                "; dated {} by its packet time stamps",
                crate::clock::date_text(dated)
            )?;
        }
        Ok(())
    }
}
