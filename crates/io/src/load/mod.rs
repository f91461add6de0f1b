//! The trial loader: every input file of a trial, recognised by its header, read into
//! one trial (method §1). The CSV rows with their physical lines are in `csv_rows.rs`,
//! the kind and units from the header in `header.rs` (every column name the loader
//! reads, once, in `columns.rs`), the rows gathered per series in
//! `rows.rs`, the file kinds' rows in `kinds.rs`, recordings that are not tables in
//! `recordings.rs` (NMEA in `nmea.rs`; ASTERIX in `crate::asterix`), and the trial's
//! assembly in `finish.rs` (a truth on another clock: `truth_span.rs`). What a load is
//! told about its files: import profiles (`profile.rs`) and renames (`rename.rs`).

pub mod columns;
pub(crate) mod csv_rows;
mod file_bytes;
mod finish;
mod header;
mod kinds;
pub mod nmea;
pub mod profile;
mod recordings;
pub mod rename;
mod rows;
pub mod text_encoding;
mod truth_span;

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::Path;

use crate::asterix::AsterixClock;
use boresight_core::error::LoadError;
use boresight_core::geodesy::{GeodeticPosition, truth_measurement};
use boresight_core::geometry::attitude_at;
use boresight_core::quantity::Parameter;
use boresight_core::trial::{AttitudeSample, Coverage, LoadNote, OwnshipSample, Sample, Series, Trial};
use columns::{AngleUnit, TimeFormat};
use csv_rows::{CsvRows, RowReader, cannot_read, spreadsheet_bytes};
use file_bytes::FileBytes;
use header::{AttitudeColumns, FileKind, GeodeticColumns, SensorsColumns, TimeColumn, TracksColumns};
use profile::ImportProfile;
use rename::Renames;
use rows::{Origin, Place, Rows, Run};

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

/// Files at least this large are parsed in parallel parts (they are mapped anyway): a
/// trial's attitude and navigation files of a few megabytes were parsed on one core
/// while the other waited.
const PARALLEL_MIN_BYTES: usize = 256 << 10;

/// Larger files are parsed this much at a time, and each block's pages handed back
/// once parsed, so a file's bytes never all count against the process's memory (a
/// large trial's reference file is hundreds of megabytes).
const BLOCK_BYTES: usize = 32 << 20;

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
    profile: Option<&ImportProfile>,
) -> Result<(Vec<String>, u64, FileKind, RowNames), LoadError> {
    let Some(header_row) = rows.next_row()? else {
        let skip = profile.map_or(0, |p| p.layout().skip_lines);
        if skip > 0 {
            return Err(LoadError::file(
                name,
                format!(
                    "import profile `{}` skips {skip} lines before the header, and the file has no header after them",
                    profile.map(ImportProfile::shown_name).unwrap_or_default()
                ),
            ));
        }
        return Err(LoadError::at(name, 1, 1, "file is empty (no header row)"));
    };
    let mut header: Vec<String> = header_row
        .fields()
        .iter()
        .map(|f| f.to_ascii_lowercase())
        .collect();
    let header_line = header_row.line;
    if let Some(profile) = profile {
        profile.rename_header(name, header_line, &mut header)?;
    }
    let mut kind = header::detect_kind(name, header_line, &header)?;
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

    /// Renames sensors and targets as the rules say, in every file (applied at
    /// [`TrialLoader::finish`], so the order of the files does not matter).
    pub fn use_renames(&mut self, renames: Renames) {
        self.renames = Some(renames);
    }

    /// Adds import profiles (method §11.4), tried on every file read after this.
    pub fn use_profiles(&mut self, profiles: Vec<ImportProfile>) {
        self.profiles.extend(profiles);
    }

    /// The profile that applies to the file `name` whose text (before a profile's
    /// encoding) starts with `text`.
    fn profile_for(&self, name: &str, text: &[u8]) -> Result<Option<ImportProfile>, LoadError> {
        profile::profile_for(&self.profiles, name, text).map(Option::<&ImportProfile>::cloned)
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
        let contents = FileBytes::of(&mut file).map_err(cannot_read)?;
        let bytes = contents.bytes();
        let block = self.block_bytes();
        if bytes.len() > block
            && rayon::current_num_threads() >= 2
            && Self::plain_csv_start(&name, &bytes[..block])
        {
            let profile = self.profile_for(&name, bytes)?;
            // A file in another encoding is decoded whole first: such exports are small.
            if profile.as_ref().is_none_or(|p| p.text_encoding.is_none()) {
                return self.add_file_in_blocks(&name, &stem, &contents, profile.as_ref());
            }
        }
        self.add_bytes(&name, &stem, bytes)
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
            && !nmea::looks_like_nmea(first)
    }

    /// A large file parsed a block at a time: each block's complete lines in parallel
    /// parts, the rows exactly those of [`TrialLoader::add_reader`] (the errors too,
    /// the first in file order). A block's pages are handed back once parsed.
    fn add_file_in_blocks(
        &mut self,
        name: &str,
        stem: &str,
        contents: &FileBytes,
        profile: Option<&ImportProfile>,
    ) -> Result<(), LoadError> {
        let bytes = contents.bytes();
        let file_index = self.files.len();
        let mut rows = profile
            .map(ImportProfile::layout)
            .unwrap_or_default()
            .rows(name, bytes);
        let (header, header_line, kind, names) = read_header(name, stem, &mut rows, profile)?;
        let delimiter = rows.delimiter();
        let mut empty_rows = rows.empty_rows();
        if matches!(kind, FileKind::Sensors(_)) {
            return self.add_reader_as(name, stem, bytes, profile);
        }
        let context = PartsOf {
            name,
            names: &names,
            kind,
            header: &header,
            delimiter,
            file_index,
        };
        let mut start = line_start(bytes, header_line + 1);
        self.count_progress(start);
        let (mut line, mut data_rows) = (header_line + 1, 0);
        while start < bytes.len() {
            // Whole lines only, but for the file's last line; a line longer than a
            // block makes its block longer.
            let block_end = (start + self.block_bytes()).min(bytes.len());
            let end = if block_end == bytes.len() {
                block_end
            } else {
                memchr::memrchr(b'\n', &bytes[start..block_end])
                    .or_else(|| memchr::memchr(b'\n', &bytes[block_end..]).map(|i| i + block_end - start))
                    .map_or(bytes.len(), |i| start + i + 1)
            };
            let parsed = self.parse_in_parts(&context, &bytes[start..end], line)?;
            data_rows += parsed.data_rows;
            empty_rows += parsed.empty_rows;
            line += parsed.lines;
            contents.done_with(start..end);
            start = end;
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
        if nmea::looks_like_nmea(&bytes) {
            return self.add_nmea(name, &bytes);
        }
        let profile = self.profile_for(name, &bytes)?;
        let bytes = match profile.as_ref().and_then(|p| p.text_encoding) {
            Some(encoding) => Cow::Owned(encoding.decode(name, &bytes)?.into_owned()),
            None => bytes,
        };
        if bytes.len() < PARALLEL_MIN_BYTES || rayon::current_num_threads() < 2 {
            return self.add_reader_as(name, stem, &bytes[..], profile.as_ref());
        }
        self.add_bytes_in_parts(name, stem, &bytes, profile.as_ref())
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
        mut input: R,
    ) -> Result<(), LoadError> {
        // The profile is chosen on what the reader holds at first: a header comes
        // within its buffer.
        let start = input.fill_buf().map_err(|e| cannot_read(name, &e))?.to_vec();
        let profile = self.profile_for(name, &start)?;
        if profile.as_ref().is_some_and(|p| p.text_encoding.is_some()) {
            let mut bytes = Vec::new();
            input.read_to_end(&mut bytes).map_err(|e| cannot_read(name, &e))?;
            return self.add_bytes(name, stem, &bytes);
        }
        self.add_reader_as(name, stem, input, profile.as_ref())
    }

    /// [`TrialLoader::add_reader`] through the profile already chosen for the file.
    fn add_reader_as<R: std::io::BufRead>(
        &mut self,
        name: &str,
        stem: &str,
        input: R,
        profile: Option<&ImportProfile>,
    ) -> Result<(), LoadError> {
        let file_index = self.files.len();
        let input = CountingReader {
            inner: input,
            counter: self.progress.clone(),
        };
        let mut rows = profile
            .map(ImportProfile::layout)
            .unwrap_or_default()
            .rows(name, input);
        let (header, header_line, kind, names) = read_header(name, stem, &mut rows, profile)?;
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
    fn add_bytes_in_parts(
        &mut self,
        name: &str,
        stem: &str,
        bytes: &[u8],
        profile: Option<&ImportProfile>,
    ) -> Result<(), LoadError> {
        let file_index = self.files.len();
        let mut rows = profile
            .map(ImportProfile::layout)
            .unwrap_or_default()
            .rows(name, bytes);
        let (header, header_line, kind, names) = read_header(name, stem, &mut rows, profile)?;
        // Sensors files are small and check duplicates against earlier rows as they go.
        if matches!(kind, FileKind::Sensors(_)) {
            return self.add_reader_as(name, stem, bytes, profile);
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
}
