//! The trial loader: every input file of a trial, recognised by its header, read into
//! one trial (method §1).

use std::collections::BTreeMap;
use std::path::Path;

use crate::asterix::AsterixClock;
use crate::csv_rows::{CsvRows, RowReader, cannot_read, spreadsheet_bytes};
use crate::header::{
    AngleUnit, AttitudeColumns, FileKind, GeodeticColumns, SensorsColumns, TimeColumn, TimeFormat,
    TracksColumns,
};
use crate::profile::ImportProfile;
use crate::rename::Renames;
use crate::rows::{Origin, Place, Rows, Run};
use boresight_core::error::LoadError;
use boresight_core::geodesy::{GeodeticPosition, truth_measurement};
use boresight_core::geometry::attitude_at;
use boresight_core::quantity::Parameter;
use boresight_core::trial::{AttitudeSample, Coverage, LoadNote, OwnshipSample, Sample, Series, Trial};

pub use crate::csv_rows::parse_plain_decimal;
pub use crate::header::ACCEPTED_COLUMNS;

/// How one loaded file gives its times, for the all-or-none rule and the epoch.
#[derive(Debug, Clone, Copy)]
struct FileTimes {
    format: Option<TimeFormat>,
    header_line: u64,
    /// 1-based column of the time column.
    column: usize,
}

/// A truth row (method §11.2) before it is placed in the ship frame.
#[derive(Debug, Clone)]
struct TruthRow {
    sensor: String,
    target: String,
    time_s: f64,
    position: GeodeticPosition,
}

/// Builds a [`Trial`] from several files, merging them (method §1).
#[derive(Default)]
pub struct TrialLoader {
    /// Bytes consumed so far over all files, for a progress bar.
    progress: Option<std::sync::Arc<std::sync::atomic::AtomicU64>>,
    files: Vec<String>,
    series: BTreeMap<(String, String), Rows>,
    mounts: BTreeMap<String, ([f64; 3], Origin)>,
    attitude: Vec<(AttitudeSample, Origin)>,
    truth: Vec<(TruthRow, Origin)>,
    ownship: Vec<(OwnshipSample, Origin)>,
    /// Per loaded file, in `files`' order.
    file_times: Vec<FileTimes>,
    /// The file being read: its kind, until `finish_file` records it.
    current_kind: Option<FileKind>,
    /// (file, header line, latitude column) of the first truth file.
    first_truth_file: Option<(usize, u64, usize)>,
    notes: Vec<LoadNote>,
    /// method §11.4 import profiles tried on every file's header.
    profiles: Vec<ImportProfile>,
    /// Dates NMEA sentences and ASTERIX records, which only have a time of day (days
    /// since 1970).
    date: Option<i64>,
    /// method §13: the ASTERIX files' per-sensor dates and the records seen, over the
    /// whole load.
    asterix_clock: Option<AsterixClock>,
    asterix_counts: Vec<crate::asterix::FileCounts>,
    /// Sensor and target names changed on load.
    renames: Option<Renames>,
    /// The rows of the (sensor, target) being read, until another's row comes.
    current_run: Option<(SeriesKey, Run)>,
    /// Set by another thread to stop the load.
    cancel: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Bytes of a large file read at a time; 0 for [`BLOCK_BYTES`].
    block_bytes: usize,
}

/// Rows read between two looks at the cancel flag.
const ROWS_PER_CANCEL_CHECK: usize = 1 << 16;

/// (sensor, target).
type SeriesKey = (String, String);

/// Loads and merges the files at `paths`.
///
/// # Errors
/// The first file that cannot be read or breaks a method §1 rule.
pub fn load_paths<P: AsRef<Path>>(paths: &[P]) -> Result<Trial, LoadError> {
    load_paths_with(paths, LoadOptions::default())
}

/// What a load needs beside the files.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// method §11.4 import profiles, tried on every file's header.
    pub profiles: Vec<ImportProfile>,
    /// The date (days since 1970) of times of day: NMEA without a date, ASTERIX.
    pub date: Option<i64>,
    /// Sensor and target names changed on load.
    pub renames: Option<Renames>,
}

/// [`load_paths`] with profiles, a date and renames.
///
/// # Errors
/// As [`load_paths`], and a profile that names a column a file it applies to lacks.
pub fn load_paths_with<P: AsRef<Path>>(paths: &[P], options: LoadOptions) -> Result<Trial, LoadError> {
    let mut loader = TrialLoader::default();
    loader.use_profiles(options.profiles);
    loader.set_date(options.date);
    if let Some(renames) = options.renames {
        loader.use_renames(renames);
    }
    let mut seen: Vec<(std::path::PathBuf, &Path)> = Vec::new();
    for path in paths {
        let path = path.as_ref();
        // The same file under two spellings (./a.csv, a.csv) is still the same file.
        let key = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        if let Some((_, first)) = seen.iter().find(|(k, _)| *k == key) {
            return Err(LoadError::file(
                &path.display().to_string(),
                format!(
                    "is given twice (also as {}); give each file once",
                    first.display()
                ),
            ));
        }
        seen.push((key, path));
        loader.add_path(path)?;
    }
    loader.finish()
}

/// Files at least this large are parsed in parallel parts (they are in memory anyway).
const PARALLEL_MIN_BYTES: usize = 4 << 20;

/// Larger files are read and parsed this much at a time, so a file's bytes are never
/// all held at once (a large trial's reference file is hundreds of megabytes).
const BLOCK_BYTES: usize = 32 << 20;

/// Appends up to `block` more bytes of `file` to `buffer` (none at its end).
fn read_block(file: &mut std::fs::File, buffer: &mut Vec<u8>, block: usize) -> std::io::Result<()> {
    use std::io::Read;
    file.take(block as u64).read_to_end(buffer).map(|_| ())
}

/// What every part of one file's data lines is parsed with.
struct PartsOf<'a> {
    name: &'a str,
    names: &'a RowNames,
    kind: FileKind,
    header: &'a [String],
    delimiter: u8,
    file_index: usize,
}

/// Counts of data lines parsed in parts.
struct Parsed {
    data_rows: usize,
    empty_rows: usize,
    /// Lines the data spanned (its line ends).
    lines: u64,
}

/// The names a file's rows take where it has no `sensor` or `target` column: the
/// import profile's constants, else the file's stem (tracks), `truth` (truth) and `1`.
#[derive(Debug, Clone)]
struct RowNames {
    stem: String,
    sensor: Option<String>,
    target: Option<String>,
}

impl RowNames {
    fn tracks_sensor(&self) -> &str {
        self.sensor.as_deref().unwrap_or(&self.stem)
    }

    fn truth_sensor(&self) -> &str {
        self.sensor.as_deref().unwrap_or("truth")
    }

    fn target(&self) -> &str {
        self.target.as_deref().unwrap_or("1")
    }
}

/// The header row of a file: lower-cased names, its line, the file kind (with the
/// profile's time style) and the names of rows without a sensor or target column.
fn read_header<R: std::io::BufRead>(
    name: &str,
    stem: &str,
    rows: &mut CsvRows<'_, R>,
    profiles: &[ImportProfile],
) -> Result<(Vec<String>, u64, FileKind, RowNames), LoadError> {
    let Some(header_row) = rows.next_row()? else {
        return Err(LoadError::at(name, 1, 1, "file is empty (no header row)"));
    };
    let mut header: Vec<String> = header_row
        .fields()
        .iter()
        .map(|f| f.to_ascii_lowercase())
        .collect();
    let header_line = header_row.line;
    let profile = ImportProfile::apply(profiles, name, header_line, &mut header)?;
    let mut kind = crate::header::detect_kind(name, header_line, &header)?;
    let mut names = RowNames {
        stem: stem.to_owned(),
        sensor: None,
        target: None,
    };
    if let Some(profile) = profile {
        kind = profile.shape(name, header_line, kind)?;
        names.sensor.clone_from(&profile.sensor);
        names.target.clone_from(&profile.target);
    }
    Ok((header, header_line, kind, names))
}

/// The byte offset where 1-based line `line` starts (the file's length past the end).
fn line_start(bytes: &[u8], line: u64) -> usize {
    if line <= 1 {
        return 0;
    }
    let mut seen = 0;
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'\n' {
            seen += 1;
            if seen == line - 1 {
                return i + 1;
            }
        }
    }
    bytes.len()
}

/// About `parts` pieces of `bytes`, each ending just after a line end (the last one
/// wherever the bytes end).
fn split_at_line_ends(bytes: &[u8], parts: usize) -> Vec<&[u8]> {
    let target = bytes.len().div_ceil(parts.max(1)).max(1);
    let mut out = Vec::with_capacity(parts);
    let mut start = 0;
    while start < bytes.len() {
        let guess = (start + target).min(bytes.len());
        let end = bytes[guess..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| guess + i + 1);
        out.push(&bytes[start..end]);
        start = end;
    }
    out
}

/// Counts the bytes a loader consumes, so a GUI can show how far a big file is.
struct CountingReader<R> {
    inner: R,
    counter: Option<std::sync::Arc<std::sync::atomic::AtomicU64>>,
}

impl<R: std::io::Read> std::io::Read for CountingReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        self.inner.read(buf)
    }
}

impl<R: std::io::BufRead> std::io::BufRead for CountingReader<R> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        self.inner.fill_buf()
    }

    fn consume(&mut self, amount: usize) {
        if let Some(counter) = &self.counter {
            counter.fetch_add(amount as u64, std::sync::atomic::Ordering::Relaxed);
        }
        self.inner.consume(amount);
    }
}

impl TrialLoader {
    /// A loader that adds the bytes it reads to `counter`.
    #[must_use]
    pub fn with_progress(counter: std::sync::Arc<std::sync::atomic::AtomicU64>) -> Self {
        TrialLoader {
            progress: Some(counter),
            ..TrialLoader::default()
        }
    }

    /// The date (days since 1970) of sources that carry only a time of day: NMEA
    /// sentences and ASTERIX records (method §13).
    /// Stops the load with [`LoadError::Cancelled`] soon after `flag` is set: at the
    /// next file, or within a few tens of thousands of rows.
    pub fn cancel_on(&mut self, flag: std::sync::Arc<std::sync::atomic::AtomicBool>) {
        self.cancel = Some(flag);
    }

    /// [`LoadError::Cancelled`] once the cancel flag is set.
    ///
    /// # Errors
    /// The flag is set.
    pub fn check_cancelled(&self) -> Result<(), LoadError> {
        match &self.cancel {
            Some(flag) if flag.load(std::sync::atomic::Ordering::Relaxed) => Err(LoadError::Cancelled),
            _ => Ok(()),
        }
    }

    pub fn set_date(&mut self, days: Option<i64>) {
        self.date = days;
    }

    /// method §13: an ASTERIX recording, raw or in a pcap capture; its CAT048 plots
    /// become tracks rows of range and azimuth, on the clock.
    fn add_asterix(&mut self, name: &str, bytes: &[u8]) -> Result<(), LoadError> {
        let Some(date) = self.date else {
            return Err(LoadError::file(
                name,
                "is an ASTERIX recording, whose times are times of day: give their UTC date (--date YYYY-MM-DD, or the workbench's date field)",
            ));
        };
        let clock = self.asterix_clock.get_or_insert_with(|| AsterixClock::new(date));
        let (rows, counts) = clock.read(name, bytes)?;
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
    fn add_nmea(&mut self, name: &str, bytes: &[u8]) -> Result<(), LoadError> {
        let text = std::str::from_utf8(bytes).map_err(|e| {
            #[allow(clippy::naive_bytecount)]
            let line = bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count() as u64 + 1;
            LoadError::at(name, line, 1, "an NMEA log must be ASCII text")
        })?;
        let log = crate::nmea::read_nmea(name, text, self.date)?;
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

    /// Renames sensors and targets as the rules say, in every file (applied at
    /// [`TrialLoader::finish`], so the order of the files does not matter).
    pub fn use_renames(&mut self, renames: Renames) {
        self.renames = Some(renames);
    }

    /// Adds import profiles (method §11.4), tried on every file read after this.
    pub fn use_profiles(&mut self, profiles: Vec<ImportProfile>) {
        self.profiles.extend(profiles);
    }

    /// A profile's delimiter, used for a file whose first row has it.
    fn preferred_delimiter(&self) -> Option<u8> {
        self.profiles.iter().find_map(ImportProfile::delimiter_byte)
    }

    /// Reads one file from disk.
    ///
    /// # Errors
    /// The file cannot be read or breaks a method §1 rule.
    pub fn add_path(&mut self, path: &Path) -> Result<(), LoadError> {
        let name = path.display().to_string();
        if path.is_dir() {
            return Err(LoadError::file(&name, "is a directory, not a CSV file"));
        }
        let cannot_read = |e| cannot_read(&name, &e);
        let stem = path
            .file_stem()
            .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned());
        let mut file = std::fs::File::open(path).map_err(cannot_read)?;
        let mut bytes = Vec::new();
        read_block(&mut file, &mut bytes, self.block_bytes()).map_err(cannot_read)?;
        let whole = bytes.len() < self.block_bytes();
        if !whole && rayon::current_num_threads() >= 2 && Self::plain_csv_start(&name, &bytes) {
            return self.add_file_in_blocks(&name, &stem, bytes, &mut file);
        }
        if !whole {
            std::io::Read::read_to_end(&mut file, &mut bytes).map_err(cannot_read)?;
        }
        self.add_bytes(&name, &stem, &bytes)
    }

    /// Whether a file starting with `first` is a text tracks or attitude file that can
    /// be parsed a block at a time: not ASTERIX, not NMEA, not UTF-16, with line feeds
    /// (a file of carriage returns alone is converted as a whole).
    fn plain_csv_start(name: &str, first: &[u8]) -> bool {
        crate::asterix::recognise_named(name, first).is_none()
            && !crate::asterix::named_like_asterix(name)
            && !first.starts_with(&[0xFF, 0xFE])
            && !first.starts_with(&[0xFE, 0xFF])
            && first.contains(&b'\n')
            && !crate::nmea::looks_like_nmea(first)
    }

    /// A file too large to hold at once, read and parsed a block at a time:
    /// each block's complete lines in parallel parts, the rows exactly those of
    /// [`TrialLoader::add_reader`] (the errors too, the first in file order).
    fn add_file_in_blocks(
        &mut self,
        name: &str,
        stem: &str,
        mut buffer: Vec<u8>,
        file: &mut std::fs::File,
    ) -> Result<(), LoadError> {
        let file_index = self.files.len();
        let mut rows = CsvRows::new(name, &buffer[..]).preferring(self.preferred_delimiter());
        let (header, header_line, kind, names) = read_header(name, stem, &mut rows, &self.profiles)?;
        let delimiter = rows.delimiter();
        let mut empty_rows = rows.empty_rows();
        if matches!(kind, FileKind::Sensors(_)) {
            std::io::Read::read_to_end(file, &mut buffer).map_err(|e| cannot_read(name, &e))?;
            return self.add_reader(name, stem, &buffer[..]);
        }
        let context = PartsOf {
            name,
            names: &names,
            kind,
            header: &header,
            delimiter,
            file_index,
        };
        let data_start = line_start(&buffer, header_line + 1);
        self.count_progress(data_start);
        buffer.drain(..data_start);
        let (mut line, mut data_rows, mut at_end) = (header_line + 1, 0, false);
        loop {
            // Whole lines only, but for the file's last line.
            let complete = if at_end {
                buffer.len()
            } else {
                buffer
                    .iter()
                    .rposition(|&b| b == b'\n')
                    .map_or(0, |last| last + 1)
            };
            if complete > 0 {
                let parsed = self.parse_in_parts(&context, &buffer[..complete], line)?;
                data_rows += parsed.data_rows;
                empty_rows += parsed.empty_rows;
                line += parsed.lines;
                buffer.drain(..complete);
            }
            if at_end {
                break;
            }
            let before = buffer.len();
            read_block(file, &mut buffer, self.block_bytes()).map_err(|e| cannot_read(name, &e))?;
            at_end = buffer.len() == before;
        }
        self.note_file(name, kind, &header, &names, empty_rows);
        self.current_kind = Some(kind);
        self.finish_file(name, header_line, data_rows)
    }

    /// Reads files larger than `bytes` a block of that size at a time (the default is
    /// 32 MiB): less memory for smaller blocks, and tests see block ends fall anywhere.
    pub fn reading_blocks_of(&mut self, bytes: usize) {
        self.block_bytes = bytes.max(1);
    }

    fn block_bytes(&self) -> usize {
        if self.block_bytes == 0 {
            BLOCK_BYTES
        } else {
            self.block_bytes
        }
    }

    fn count_progress(&self, bytes: usize) {
        if let Some(counter) = &self.progress {
            counter.fetch_add(bytes as u64, std::sync::atomic::Ordering::Relaxed);
        }
    }

    /// Reads one file's contents. `name` is shown in errors; `stem` names the sensor
    /// of a tracks file without a `sensor` column.
    ///
    /// # Errors
    /// The contents break a method §1 rule.
    pub fn add_bytes(&mut self, name: &str, stem: &str, bytes: &[u8]) -> Result<(), LoadError> {
        self.check_cancelled()?;
        if crate::asterix::recognise_named(name, bytes).is_some() {
            return self.add_asterix(name, bytes);
        }
        if crate::asterix::named_like_asterix(name) {
            return Err(LoadError::AtByte {
                file: name.to_owned(),
                offset: 0,
                message: crate::asterix::why_not_asterix(bytes),
            });
        }
        let bytes = spreadsheet_bytes(name, bytes)?;
        if crate::nmea::looks_like_nmea(&bytes) {
            return self.add_nmea(name, &bytes);
        }
        if bytes.len() < PARALLEL_MIN_BYTES || rayon::current_num_threads() < 2 {
            return self.add_reader(name, stem, &bytes[..]);
        }
        self.add_bytes_in_parts(name, stem, &bytes)
    }

    /// Reads one file from a buffered reader, streaming: memory grows with the rows
    /// kept, not with the file.
    ///
    /// # Errors
    /// The input cannot be read or breaks a method §1 rule.
    pub fn add_reader<R: std::io::BufRead>(
        &mut self,
        name: &str,
        stem: &str,
        input: R,
    ) -> Result<(), LoadError> {
        let file_index = self.files.len();
        let input = CountingReader {
            inner: input,
            counter: self.progress.clone(),
        };
        let mut rows = CsvRows::new(name, input).preferring(self.preferred_delimiter());
        let (header, header_line, kind, names) = read_header(name, stem, &mut rows, &self.profiles)?;
        let data_rows = self.read_rows(&mut rows, name, kind, &header, &names, file_index)?;
        self.note_file(name, kind, &header, &names, rows.empty_rows());
        self.current_kind = Some(kind);
        self.finish_file(name, header_line, data_rows)
    }

    /// What the summary must say about a file that loaded: a tracks file without a
    /// `target` column (every row is target 1) and the columns it ignored; lines of only
    /// empty fields skipped.
    fn note_file(
        &mut self,
        name: &str,
        kind: FileKind,
        header: &[String],
        names: &RowNames,
        empty_rows: usize,
    ) {
        if let FileKind::Tracks(cols) = kind
            && cols.target.is_none()
            && names.target.is_none()
        {
            let used = [
                Some(cols.time.index),
                cols.range.map(|(i, _)| i),
                cols.azimuth.map(|(i, _)| i),
                cols.elevation.map(|(i, _)| i),
                cols.sensor,
                cols.range_rate,
            ];
            let ignored = header
                .iter()
                .enumerate()
                .filter(|(i, _)| !used.contains(&Some(*i)))
                .map(|(_, h)| h.clone())
                .collect();
            self.notes.push(LoadNote::NoTargetColumn {
                file: name.to_owned(),
                ignored,
            });
        }
        if empty_rows > 0 {
            self.notes.push(LoadNote::EmptyRowsSkipped {
                file: name.to_owned(),
                rows: empty_rows,
            });
        }
    }

    /// A large file held in memory: the data lines are cut into parts at line ends and
    /// parsed in parallel, then merged in file order, so rows, origins and the first
    /// error are exactly those of [`TrialLoader::add_reader`].
    fn add_bytes_in_parts(&mut self, name: &str, stem: &str, bytes: &[u8]) -> Result<(), LoadError> {
        let file_index = self.files.len();
        let mut rows = CsvRows::new(name, bytes).preferring(self.preferred_delimiter());
        let (header, header_line, kind, names) = read_header(name, stem, &mut rows, &self.profiles)?;
        // Sensors files are small and check duplicates against earlier rows as they go.
        if matches!(kind, FileKind::Sensors(_)) {
            return self.add_reader(name, stem, bytes);
        }
        let context = PartsOf {
            name,
            names: &names,
            kind,
            header: &header,
            delimiter: rows.delimiter(),
            file_index,
        };
        let data_start = line_start(bytes, header_line + 1);
        self.count_progress(data_start);
        let parsed = self.parse_in_parts(&context, &bytes[data_start..], header_line + 1)?;
        self.note_file(name, kind, &header, &names, rows.empty_rows() + parsed.empty_rows);
        self.current_kind = Some(kind);
        self.finish_file(name, header_line, parsed.data_rows)
    }

    /// Data lines starting at line `first_line` of a file, cut into parts at line
    /// ends, parsed in parallel and merged in file order.
    fn parse_in_parts(
        &mut self,
        of: &PartsOf<'_>,
        data: &[u8],
        first_line: u64,
    ) -> Result<Parsed, LoadError> {
        use rayon::prelude::*;
        let parts = split_at_line_ends(data, rayon::current_num_threads() * 4);
        let mut first_lines = Vec::with_capacity(parts.len());
        let mut line = first_line;
        for part in &parts {
            first_lines.push(line);
            // A SIMD search: counting byte by byte was 7 % of a load's instructions.
            line += memchr::memchr_iter(b'\n', part).count() as u64;
        }
        let loaded: Vec<Result<(TrialLoader, usize, usize), LoadError>> = parts
            .par_iter()
            .zip(&first_lines)
            .map(|(part, &first_line)| {
                let mut loader = TrialLoader {
                    cancel: self.cancel.clone(),
                    ..TrialLoader::default()
                };
                let mut rows = CsvRows::starting_at_line(of.name, *part, first_line, of.delimiter);
                let data_rows =
                    loader.read_rows(&mut rows, of.name, of.kind, of.header, of.names, of.file_index)?;
                self.count_progress(part.len());
                Ok((loader, data_rows, rows.empty_rows()))
            })
            .collect();
        let mut parsed = Parsed {
            data_rows: 0,
            empty_rows: 0,
            lines: line - first_line,
        };
        for part in loaded {
            let (loader, rows, empty) = part?;
            parsed.data_rows += rows;
            parsed.empty_rows += empty;
            for (key, rows) in loader.series {
                self.series.entry(key).or_default().append(rows);
            }
            self.attitude.extend(loader.attitude);
            self.truth.extend(loader.truth);
            self.ownship.extend(loader.ownship);
        }
        Ok(parsed)
    }

    /// Every data row of one file; returns how many there were.
    fn read_rows<R: std::io::BufRead>(
        &mut self,
        rows: &mut CsvRows<'_, R>,
        name: &str,
        kind: FileKind,
        header: &[String],
        names: &RowNames,
        file_index: usize,
    ) -> Result<usize, LoadError> {
        let mut data_rows = 0usize;
        while let Some(row) = rows.next_row()? {
            data_rows += 1;
            if data_rows.is_multiple_of(ROWS_PER_CANCEL_CHECK) {
                self.check_cancelled()?;
            }
            let reader = RowReader {
                file: name,
                row,
                header,
            };
            reader.check_width()?;
            match kind {
                FileKind::Tracks(cols) => self.add_track_row(&reader, cols, names, file_index)?,
                FileKind::Sensors(cols) => self.add_sensor_row(&reader, cols, file_index)?,
                FileKind::Attitude(cols) => self.add_attitude_row(&reader, cols, file_index)?,
                FileKind::Truth(cols) => self.add_truth_row(&reader, cols, names, file_index)?,
                FileKind::Ownship(cols) => self.add_ownship_row(&reader, cols, file_index)?,
            }
        }
        self.end_run();
        Ok(data_rows)
    }

    fn finish_file(&mut self, name: &str, header_line: u64, data_rows: usize) -> Result<(), LoadError> {
        if data_rows == 0 {
            return Err(LoadError::at(
                name,
                header_line,
                1,
                "file has a header but no data rows",
            ));
        }
        let kind = self.current_kind.take();
        let time = kind.and_then(FileKind::time);
        if let Some(FileKind::Truth(cols)) = kind
            && self.first_truth_file.is_none()
        {
            self.first_truth_file = Some((self.files.len(), header_line, cols.latitude + 1));
        }
        self.file_times.push(FileTimes {
            format: time.map(|t| t.format),
            header_line,
            column: time.map_or(1, |t| t.index + 1),
        });
        self.files.push(name.to_owned());
        Ok(())
    }

    /// A row's time: seconds for `time_s` and `time_unix_s`, nanoseconds for `time_utc`.
    fn time_of(reader: &RowReader<'_>, time: TimeColumn) -> Result<(f64, i64), LoadError> {
        match time.format {
            TimeFormat::Relative | TimeFormat::Unix => Ok((reader.number(time.index)?, 0)),
            TimeFormat::Utc => Ok((0.0, reader.utc_nanoseconds(time.index, time.style)?)),
        }
    }

    fn add_track_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: TracksColumns,
        names: &RowNames,
        file: usize,
    ) -> Result<(), LoadError> {
        let sensor = match cols.sensor {
            Some(i) => reader.text(i)?,
            None => names.tracks_sensor(),
        };
        let target = match cols.target {
            Some(i) => reader.text(i)?,
            None => names.target(),
        };
        let (time_s, utc_ns) = Self::time_of(reader, cols.time)?;
        // method §12: an absent column or an empty field is "not measured" (NaN).
        let mut range_m = f64::NAN;
        if let Some((index, unit)) = cols.range
            && let Some(range) = reader.optional_number(index)?
        {
            if range < 0.0 {
                return Err(reader.invalid(index, "is negative; a range must be >= 0"));
            }
            range_m = range * unit.metres();
            if range_m > crate::csv_rows::MAX_MAGNITUDE {
                return Err(reader.invalid(index, "is beyond 1e15 m, too large to be a measurement"));
            }
        }
        let mut azimuth_rad = f64::NAN;
        if let Some((index, unit)) = cols.azimuth
            && let Some(azimuth) = reader.optional_number(index)?
        {
            azimuth_rad = unit.to_radians(azimuth);
        }
        let mut elevation_rad = f64::NAN;
        if let Some((index, unit)) = cols.elevation
            && let Some(elevation) = reader.optional_number(index)?
        {
            // Checked in the file's own unit (after conversion for mils, which have no exact 90°).
            let beyond = match unit {
                AngleUnit::Degrees => elevation.abs() > 90.0,
                AngleUnit::Radians => elevation.abs() > std::f64::consts::FRAC_PI_2,
                AngleUnit::Mils => AngleUnit::Mils.to_radians(elevation).abs() > std::f64::consts::FRAC_PI_2,
            };
            if beyond {
                return Err(reader.invalid(index, "is beyond ±90°"));
            }
            elevation_rad = unit.to_radians(elevation);
        }
        if range_m.is_nan() && azimuth_rad.is_nan() && elevation_rad.is_nan() {
            let first = [
                cols.range.map(|c| c.0),
                cols.azimuth.map(|c| c.0),
                cols.elevation.map(|c| c.0),
            ]
            .into_iter()
            .flatten()
            .min()
            .unwrap_or(cols.time.index);
            return Err(reader.error(
                first,
                "the row measures nothing: range, azimuth and elevation are all empty".to_owned(),
            ));
        }
        let range_rate_mps = match cols.range_rate {
            Some(i) => reader.optional_number(i)?.unwrap_or(f64::NAN),
            None => f64::NAN,
        };
        let origin = Origin::text(file, reader.row.line, cols.time.index + 1, utc_ns);
        let sample = Sample {
            time_s,
            range_m,
            azimuth_rad,
            elevation_rad,
            range_rate_mps,
        };
        // Rows come in runs of one (sensor, target): the run being read is kept apart,
        // so a row costs no key allocation and no map search.
        match &mut self.current_run {
            Some(((s, t), run)) if s == sensor && t == target => run.push(sample, origin),
            _ => {
                self.end_run();
                self.current_run = Some((
                    (sensor.to_owned(), target.to_owned()),
                    Run::starting(sample, origin),
                ));
            }
        }
        Ok(())
    }

    /// Moves the run of rows being read into the series.
    fn end_run(&mut self) {
        if let Some((key, run)) = self.current_run.take() {
            self.series.entry(key).or_default().push_run(run);
        }
    }

    fn add_sensor_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: SensorsColumns,
        file: usize,
    ) -> Result<(), LoadError> {
        let sensor = reader.text(cols.sensor)?.to_owned();
        let position = [
            reader.number(cols.x)?,
            reader.number(cols.y)?,
            reader.number(cols.z)?,
        ];
        let origin = Origin::text(file, reader.row.line, cols.sensor + 1, 0);
        if let Some((_, first)) = self.mounts.get(&sensor) {
            return Err(LoadError::at(
                reader.file,
                reader.row.line,
                cols.sensor + 1,
                format!(
                    "sensor `{sensor}` is given twice in sensors files (first at {})",
                    describe(&self.files, *first, reader.file)
                ),
            ));
        }
        self.mounts.insert(sensor, (position, origin));
        Ok(())
    }

    fn add_attitude_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: AttitudeColumns,
        file: usize,
    ) -> Result<(), LoadError> {
        let (time_s, utc_ns) = Self::time_of(reader, cols.time)?;
        let degrees = |(index, unit): (usize, AngleUnit)| -> Result<f64, LoadError> {
            let value = reader.number(index)?;
            Ok(match unit {
                AngleUnit::Degrees => value,
                AngleUnit::Radians => value.to_degrees(),
                AngleUnit::Mils => value * 360.0 / 6400.0,
            })
        };
        let sample = AttitudeSample {
            time_s,
            heading_deg: degrees(cols.heading)?,
            pitch_deg: degrees(cols.pitch)?,
            roll_deg: degrees(cols.roll)?,
        };
        let origin = Origin::text(file, reader.row.line, cols.time.index + 1, utc_ns);
        self.attitude.push((sample, origin));
        Ok(())
    }

    /// Latitude, longitude and ellipsoidal height of a geodetic row (method §11.2).
    fn position_of(reader: &RowReader<'_>, cols: GeodeticColumns) -> Result<GeodeticPosition, LoadError> {
        let latitude_deg = reader.number(cols.latitude)?;
        if !(-90.0..=90.0).contains(&latitude_deg) {
            return Err(reader.invalid(cols.latitude, "is not a latitude (it must lie in [-90°, 90°])"));
        }
        let longitude_deg = reader.number(cols.longitude)?;
        if !(-180.0..=360.0).contains(&longitude_deg) {
            return Err(reader.invalid(
                cols.longitude,
                "is not a longitude (it must lie in [-180°, 360°])",
            ));
        }
        let (height, unit) = cols.height;
        Ok(GeodeticPosition {
            latitude_deg,
            longitude_deg,
            height_m: reader.number(height)? * unit.metres(),
        })
    }

    fn add_truth_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: GeodeticColumns,
        names: &RowNames,
        file: usize,
    ) -> Result<(), LoadError> {
        let sensor = match cols.sensor {
            Some(i) => reader.text(i)?.to_owned(),
            None => names.truth_sensor().to_owned(),
        };
        let target = match cols.target {
            Some(i) => reader.text(i)?.to_owned(),
            None => names.target().to_owned(),
        };
        let (time_s, utc_ns) = Self::time_of(reader, cols.time)?;
        let position = Self::position_of(reader, cols)?;
        let origin = Origin::text(file, reader.row.line, cols.time.index + 1, utc_ns);
        self.truth.push((
            TruthRow {
                sensor,
                target,
                time_s,
                position,
            },
            origin,
        ));
        Ok(())
    }

    fn add_ownship_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: GeodeticColumns,
        file: usize,
    ) -> Result<(), LoadError> {
        let (time_s, utc_ns) = Self::time_of(reader, cols.time)?;
        let position = Self::position_of(reader, cols)?;
        let origin = Origin::text(file, reader.row.line, cols.time.index + 1, utc_ns);
        self.ownship.push((OwnshipSample { time_s, position }, origin));
        Ok(())
    }

    /// Places times on the trial's clock (method §11.1), the truth in the ship frame
    /// (§11.3), sorts, checks duplicates across files and returns the trial.
    ///
    /// # Errors
    /// Relative times beside absolute ones; truth without ownship; a truth sensor named
    /// like a tracks sensor; the same (sensor, target, time), attitude time or ownship
    /// time twice.
    pub fn finish(self) -> Result<Trial, LoadError> {
        let TrialLoader {
            progress: _,
            files,
            series: mut raw_series,
            mut mounts,
            mut attitude,
            mut truth,
            mut ownship,
            file_times,
            current_kind: _,
            first_truth_file,
            mut notes,
            profiles: _,
            date: _,
            asterix_clock: _,
            asterix_counts,
            renames,
            current_run,
            cancel: _,
            block_bytes: _,
        } = self;
        debug_assert!(current_run.is_none(), "every read ends its run");
        if let Some(renames) = &renames {
            rename_all(renames, &mut raw_series, &mut truth, &mut notes);
        }
        let epoch = clock_epoch(&files, &file_times, &raw_series, &truth)?;
        if let Some(epoch) = epoch {
            let on_clock = |time_s: &mut f64, origin: &Origin| match file_times
                .get(origin.file)
                .and_then(|t| t.format)
            {
                // Exact integer nanoseconds from the epoch, then one rounding.
                Some(TimeFormat::Utc) => *time_s = (origin.utc_ns - epoch * 1_000_000_000) as f64 / 1e9,
                Some(TimeFormat::Unix) => *time_s -= epoch as f64,
                _ => {}
            };
            for rows in raw_series.values_mut() {
                rows.each_mut(|sample, origin| on_clock(&mut sample.time_s, origin));
            }
            for (sample, origin) in &mut attitude {
                on_clock(&mut sample.time_s, origin);
            }
            for (row, origin) in &mut truth {
                on_clock(&mut row.time_s, origin);
            }
            for (sample, origin) in &mut ownship {
                on_clock(&mut sample.time_s, origin);
            }
        }
        let error_at = |origin: Origin, message: String| error_at(&files, origin, message);
        let duplicate = |first: Origin, second: Origin, what: String| {
            error_at(
                second,
                format!("{what} appears twice (first at {})", describe(&files, first, "?")),
            )
        };
        // One time twice in a sorted time series is an error naming both places.
        let no_repeated_time = |times: &mut dyn Iterator<Item = (f64, Origin)>, what: &str| {
            let mut previous: Option<(f64, Origin)> = None;
            for (time, origin) in times {
                if let Some((before, first)) = previous
                    && before == time
                {
                    return Err(duplicate(first, origin, format!("{what} time_s {time}")));
                }
                previous = Some((time, origin));
            }
            Ok(())
        };
        attitude.sort_by(|a, b| a.0.time_s.total_cmp(&b.0.time_s));
        no_repeated_time(&mut attitude.iter().map(|(a, o)| (a.time_s, *o)), "attitude")?;
        let attitude = without_origins(&attitude);
        ownship.sort_by(|a, b| a.0.time_s.total_cmp(&b.0.time_s));
        no_repeated_time(
            &mut ownship.iter().map(|(o, origin)| (o.time_s, *origin)),
            "ownship",
        )?;
        let ownship = without_origins(&ownship);
        let antenna_mount = mounts.remove(GNSS_MOUNT).map(|(m, _)| m);
        let mut truth_sensors: Vec<String> = Vec::new();
        if let Some((file, line, column)) = first_truth_file {
            if ownship.is_empty() {
                return Err(error_at(
                    Origin::text(file, line, column, 0),
                    "truth positions need the ship's own position: load an ownship file".into(),
                ));
            }
            check_truth_names(&files, &truth, &raw_series)?;
            if antenna_mount.is_none() {
                notes.push(LoadNote::NoGnssMount);
            }
            check_truth_on_the_ship_clock(&files, &truth, &ownship, epoch)?;
            let mut outside = 0;
            for (row, origin) in truth {
                let (attitude_now, _) = attitude_at(&attitude, row.time_s);
                let mount = antenna_mount.unwrap_or([0.0; 3]);
                let Some(measured) =
                    truth_measurement(&ownship, row.time_s, row.position, attitude_now, mount)
                else {
                    outside += 1;
                    continue;
                };
                if !truth_sensors.contains(&row.sensor) {
                    truth_sensors.push(row.sensor.clone());
                }
                raw_series
                    .entry((row.sensor, row.target))
                    .or_default()
                    .push(measured, origin);
            }
            if outside > 0 {
                notes.push(LoadNote::TruthOutsideOwnship { rows: outside });
            }
            truth_sensors.sort();
        }
        let partial = coverage_of(&files, &raw_series);
        let mut series = Vec::with_capacity(raw_series.len());
        for ((sensor, target), rows) in raw_series {
            let samples = rows.into_sorted().map_err(|(first, second, time_s)| {
                duplicate(
                    first,
                    second,
                    format!("measurement of sensor `{sensor}`, target `{target}` at time_s {time_s}"),
                )
            })?;
            series.push(Series {
                sensor,
                target,
                samples,
            });
        }
        Ok(Trial {
            files,
            series,
            mounts: mounts.into_iter().map(|(k, (v, _))| (k, v)).collect(),
            attitude,
            notes,
            epoch_unix_s: epoch,
            truth_sensors,
            ownship,
            antenna_mount,
            partial,
            asterix: asterix_counts,
        })
    }
}

/// A truth sensor with more than half its rows outside the ownship span is on another
/// clock: a load error naming both spans, at its first row outside.
fn check_truth_on_the_ship_clock(
    files: &[String],
    truth: &[(TruthRow, Origin)],
    ownship: &[OwnshipSample],
    epoch: Option<i64>,
) -> Result<(), LoadError> {
    let (Some(first), Some(last)) = (ownship.first(), ownship.last()) else {
        return Ok(());
    };
    let ownship_span = (first.time_s, last.time_s);
    let mut sensors: Vec<&str> = truth.iter().map(|(row, _)| row.sensor.as_str()).collect();
    sensors.sort_unstable();
    sensors.dedup();
    for sensor in sensors {
        let rows: Vec<&(TruthRow, Origin)> = truth.iter().filter(|(row, _)| row.sensor == sensor).collect();
        let is_outside = |t: f64| t < ownship_span.0 || t > ownship_span.1;
        let outside: Vec<&&(TruthRow, Origin)> =
            rows.iter().filter(|(row, _)| is_outside(row.time_s)).collect();
        let times = rows.iter().map(|(row, _)| row.time_s);
        let truth_span = (
            times.clone().fold(f64::INFINITY, f64::min),
            times.fold(f64::NEG_INFINITY, f64::max),
        );
        let off = crate::truth_span::TruthOffClock {
            sensor,
            outside: outside.len(),
            rows: rows.len(),
            truth_span,
            ownship_span,
        };
        if off.loses_most()
            && let Some((_, origin)) = outside.first()
        {
            return Err(error_at(files, *origin, off.message(epoch)));
        }
    }
    Ok(())
}

/// The values alone, in a buffer of their own size (collecting in place would keep the
/// larger buffer of the pairs for the whole session).
fn without_origins<T: Copy>(pairs: &[(T, Origin)]) -> Vec<T> {
    let mut values = Vec::with_capacity(pairs.len());
    values.extend(pairs.iter().map(|(value, _)| *value));
    values
}

/// Moves every series and truth row to its new names; series that meet under one name
/// are merged (a clash of times is then found like any other).
fn rename_all(
    renames: &Renames,
    series: &mut BTreeMap<(String, String), Rows>,
    truth: &mut [(TruthRow, Origin)],
    notes: &mut Vec<LoadNote>,
) {
    let names: Vec<(String, String)> = series
        .keys()
        .cloned()
        .chain(truth.iter().map(|(t, _)| (t.sensor.clone(), t.target.clone())))
        .collect();
    let names: Vec<(&str, &str)> = names.iter().map(|(s, t)| (s.as_str(), t.as_str())).collect();
    let unused = renames.unused(&names);
    if !unused.is_empty() {
        notes.push(LoadNote::RenameUnused {
            file: renames.file().to_owned(),
            lines: unused,
        });
    }
    for ((sensor, target), samples) in std::mem::take(series) {
        let key = renames.apply(&sensor, &target).unwrap_or((sensor, target));
        series.entry(key).or_default().append(samples);
    }
    for (row, _) in truth {
        renames.rename(&mut row.sensor, &mut row.target);
    }
}

/// method §12: for each sensor with an incomplete row, how many rows lack each
/// coordinate and where its first incomplete row is in load order.
fn coverage_of(files: &[String], series: &BTreeMap<(String, String), Rows>) -> BTreeMap<String, Coverage> {
    let mut out: BTreeMap<String, (Coverage, Origin)> = BTreeMap::new();
    let mut rows: BTreeMap<&str, usize> = BTreeMap::new();
    for ((sensor, _), samples) in series {
        *rows.entry(sensor.as_str()).or_default() += samples.len();
        for (sample, origin) in samples.iter().filter(|(s, _)| !s.is_complete()) {
            let (coverage, first) = out.entry(sensor.clone()).or_insert_with(|| {
                (
                    Coverage {
                        rows: 0,
                        missing: [0; 3],
                        first_incomplete: String::new(),
                    },
                    origin,
                )
            });
            for (missing, p) in coverage.missing.iter_mut().zip(Parameter::ALL) {
                *missing += usize::from(sample.coordinate(p).is_none());
            }
            let place = |o: &Origin| (o.file, o.place);
            if place(&origin) < place(first) {
                *first = origin;
            }
        }
    }
    out.into_iter()
        .map(|(sensor, (mut coverage, first))| {
            coverage.rows = rows[sensor.as_str()];
            let file = files.get(first.file).map_or("?", String::as_str);
            coverage.first_incomplete = match first.place {
                Place::Byte(offset) => format!("{file}:@{offset}"),
                Place::Text { line, .. } => format!("{file}:{line}"),
            };
            (sensor, coverage)
        })
        .collect()
}

/// The sensors-file row that gives the GNSS antenna's body position (method §11.2).
pub const GNSS_MOUNT: &str = "gnss";

/// A truth sensor may not share a tracks sensor's name: the error is at the later file.
fn check_truth_names(
    files: &[String],
    truth: &[(TruthRow, Origin)],
    series: &BTreeMap<(String, String), Rows>,
) -> Result<(), LoadError> {
    let mut first_tracks_row: BTreeMap<&str, Origin> = BTreeMap::new();
    for ((sensor, _), samples) in series {
        if let Some((_, origin)) = samples.first() {
            first_tracks_row.entry(sensor.as_str()).or_insert(origin);
        }
    }
    for (row, origin) in truth {
        let Some(tracks_origin) = first_tracks_row.get(row.sensor.as_str()) else {
            continue;
        };
        let (later, earlier) = if tracks_origin.file > origin.file {
            (*tracks_origin, *origin)
        } else {
            (*origin, *tracks_origin)
        };
        return Err(error_at(
            files,
            later,
            format!(
                "sensor `{}` is both a truth sensor and a tracks sensor (also at {}); give the truth its own sensor name",
                row.sensor,
                describe(files, earlier, "?")
            ),
        ));
    }
    Ok(())
}

/// method §11.1: with absolute times, every file with times must have them, and the epoch
/// is the earliest tracks or truth time, truncated to the whole second.
fn clock_epoch(
    files: &[String],
    file_times: &[FileTimes],
    series: &BTreeMap<(String, String), Rows>,
    truth: &[(TruthRow, Origin)],
) -> Result<Option<i64>, LoadError> {
    if !file_times
        .iter()
        .any(|t| t.format.is_some_and(TimeFormat::is_absolute))
    {
        return Ok(None);
    }
    if let Some((index, relative)) = file_times
        .iter()
        .enumerate()
        .find(|(_, t)| t.format == Some(TimeFormat::Relative))
    {
        return Err(LoadError::at(
            files.get(index).map_or("?", String::as_str),
            relative.header_line,
            relative.column,
            "`time_s` beside absolute times in other files: relative times cannot be placed on the clock; give this file `time_utc` or `time_unix_s`",
        ));
    }
    let whole_second = |time_s: f64, origin: &Origin| -> i64 {
        match file_times.get(origin.file).and_then(|t| t.format) {
            Some(TimeFormat::Utc) => origin.utc_ns.div_euclid(1_000_000_000),
            _ => time_s.floor() as i64,
        }
    };
    let earliest = series
        .values()
        .flat_map(Rows::iter)
        .map(|(s, o)| whole_second(s.time_s, &o))
        .chain(truth.iter().map(|(r, o)| whole_second(r.time_s, o)))
        .min();
    Ok(Some(earliest.unwrap_or(0)))
}

/// `file:line:column` of an origin; `current` names the file being read (not yet in `files`).
/// A load error at a row's place: `FILE:LINE:COLUMN` or `FILE:@OFFSET`.
fn error_at(files: &[String], origin: Origin, message: String) -> LoadError {
    let file = files.get(origin.file).map_or("?", String::as_str);
    match origin.place {
        Place::Byte(offset) => LoadError::AtByte {
            file: file.to_owned(),
            offset,
            message,
        },
        Place::Text { line, column } => LoadError::at(file, line, column as usize, message),
    }
}

fn describe(files: &[String], origin: Origin, current: &str) -> String {
    let file = files.get(origin.file).map_or(current, String::as_str);
    match origin.place {
        Place::Byte(offset) => format!("{file}:@{offset}"),
        Place::Text { line, column } => format!("{file}:{line}:{column}"),
    }
}
