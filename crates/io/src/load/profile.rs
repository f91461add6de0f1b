//! method §11.4 import profiles: a small JSON file that maps a foreign file's own column
//! names to Boresight's (and may set its delimiter), so another tool's export loads
//! without a converter. A profile changes no number: the file gives the trial the same
//! data written with Boresight's names would give.
//!
//! ```json
//! {
//!   "name": "Acme radar export",
//!   "delimiter": "|",
//!   "columns": { "Zeit": "time_utc", "Entf_NM": "range_nmi", "Peilung": "azimuth_deg" }
//! }
//! ```
//!
//! A profile applies to the files its `files` names, or, without `files`, to a file
//! whose header has one of its own source columns (one that is not already a name
//! Boresight reads: `target` or `range_m` tell no export from another); then it must
//! have all of them. At most one profile applies to a file.
//!
//! It may also say what the file does not: the sensor and target of a file without
//! those columns (`"sensor": "fcr"`), how its clock times are written
//! (`"time_format": "%d.%m.%Y %H:%M:%S"`, `"utc_offset": "+02:00"`, and `"date"` for
//! seconds of the day: see [`TimeStyle`]), the lines of a preamble before its header
//! (`"skip_lines": 1`) and its text encoding (`"encoding": "windows-1252"`).

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::{Component, Path};

use super::columns::{ACCEPTED_COLUMNS, TimeFormat};
use super::csv_rows::{CsvRows, spreadsheet_bytes};
use super::header::{FileKind, detect_kind};
use super::text_encoding::TextEncoding;
use crate::time_style::TimeStyle;
use boresight_core::error::LoadError;

#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "ProfileFields")]
pub struct ImportProfile {
    /// Shown in messages.
    pub name: String,
    /// One character; otherwise the delimiter is detected (`,`, `;`, tab).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delimiter: Option<String>,
    /// The file's own column name → Boresight's column name (`time_utc`, `range_nmi`, …).
    pub columns: BTreeMap<String, String>,
    /// The sensor of every row of a file without a `sensor` column (else the file's
    /// name, or `truth` for a truth file).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensor: Option<String>,
    /// The target of every row of a file without a `target` column (else `1`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    /// How `time_utc` is written: `rfc3339` (the default), `%d.%m.%Y %H:%M:%S`,
    /// `%m/%d/%Y %H:%M:%S` or `seconds_of_day`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_format: Option<String>,
    /// The UTC offset of times written without one: `UTC`, `+02:00`, ….
    #[serde(skip_serializing_if = "Option::is_none")]
    pub utc_offset: Option<String>,
    /// The day of `seconds_of_day` times, YYYY-MM-DD.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub date: Option<String>,
    /// Physical lines before the header row (a vendor's preamble), not read.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skip_lines: Option<u64>,
    /// The file's text encoding (`windows-1252`, `latin-1`, …); else UTF-8.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub encoding: Option<String>,
    /// The files this profile is for: each a file's name (`pod-a.csv`) or the end of
    /// its path (`pod-a/track.csv`). Without it, files are matched by their columns.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub files: Vec<String>,
    /// Words for whoever fills the profile in; the loader does not read them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// `time_format`, `utc_offset` and `date`, checked.
    #[serde(skip)]
    pub time_style: TimeStyle,
    /// `encoding`, checked.
    #[serde(skip)]
    pub text_encoding: Option<TextEncoding>,
    /// The profile's file, when it was read from one: messages name it.
    #[serde(skip)]
    pub origin: Option<String>,
}

/// A profile as written, before it is checked: every way a profile is read (its own
/// file, a session, the workbench's settings) goes through [`ProfileFields::checked`].
#[derive(Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ProfileFields {
    #[serde(default)]
    name: String,
    #[serde(default)]
    delimiter: Option<String>,
    #[serde(default)]
    columns: BTreeMap<String, String>,
    #[serde(default)]
    sensor: Option<String>,
    #[serde(default)]
    target: Option<String>,
    #[serde(default)]
    time_format: Option<String>,
    #[serde(default)]
    utc_offset: Option<String>,
    #[serde(default)]
    date: Option<String>,
    #[serde(default)]
    skip_lines: Option<u64>,
    #[serde(default)]
    encoding: Option<String>,
    #[serde(default)]
    files: Vec<String>,
    #[serde(default)]
    note: Option<String>,
}

/// What is wrong with a profile: the message, and the text to find its line by.
struct Fault {
    near: String,
    message: String,
}

fn fault(near: &str, message: String) -> Fault {
    Fault {
        near: near.to_owned(),
        message,
    }
}

impl ProfileFields {
    /// The profile these fields give, every field checked.
    fn checked(self) -> Result<ImportProfile, Fault> {
        for (source, target) in &self.columns {
            if target.trim().is_empty() {
                return Err(fault(
                    source,
                    format!(
                        "`{source}` is not mapped yet: map it to one of Boresight's column names (docs/inputs.md), or delete its line"
                    ),
                ));
            }
            if !is_boresight_name(target) {
                return Err(fault(
                    target,
                    format!("`{source}` is mapped to `{target}`, which is not a column Boresight reads"),
                ));
            }
        }
        if let Some(d) = &self.delimiter
            && d.chars().count() != 1
        {
            return Err(fault(
                "delimiter",
                format!("the delimiter must be one character, not `{d}`"),
            ));
        }
        let time_style = TimeStyle::of_profile(
            self.time_format.as_deref(),
            self.utc_offset.as_deref(),
            self.date.as_deref(),
        )
        .map_err(|(field, why)| fault(field, format!("`{field}`: {why}")))?;
        for (field, value) in [("sensor", &self.sensor), ("target", &self.target)] {
            if value.as_deref().is_some_and(|v| v.trim().is_empty()) {
                return Err(fault(
                    field,
                    format!("`{field}` is empty: give a name, or leave the field out"),
                ));
            }
        }
        let text_encoding = self
            .encoding
            .as_deref()
            .map(TextEncoding::named)
            .transpose()
            .map_err(|why| fault("encoding", format!("`encoding`: {why}")))?;
        if self.files.iter().any(|f| f.trim().is_empty()) {
            return Err(fault(
                "files",
                "`files` has an empty name: give each file's name, or the end of its path".to_owned(),
            ));
        }
        Ok(ImportProfile {
            name: self.name,
            delimiter: self.delimiter,
            // Header names are matched without regard to case or surrounding space.
            columns: self
                .columns
                .into_iter()
                .map(|(k, v)| (k.trim().to_ascii_lowercase(), v.to_ascii_lowercase()))
                .collect(),
            sensor: self.sensor,
            target: self.target,
            time_format: self.time_format,
            utc_offset: self.utc_offset,
            date: self.date,
            skip_lines: self.skip_lines,
            encoding: self.encoding,
            files: self.files.into_iter().map(|f| f.trim().to_owned()).collect(),
            note: self.note,
            time_style,
            text_encoding,
            origin: None,
        })
    }
}

impl TryFrom<ProfileFields> for ImportProfile {
    type Error = String;

    fn try_from(fields: ProfileFields) -> Result<Self, String> {
        let name = if fields.name.trim().is_empty() {
            "unnamed".to_owned()
        } else {
            fields.name.clone()
        };
        fields
            .checked()
            .map_err(|f| format!("import profile `{name}`: {}", f.message))
    }
}

/// Whether `name` is one of the column names Boresight reads (in any case).
fn is_boresight_name(name: &str) -> bool {
    ACCEPTED_COLUMNS.contains(&name.trim().to_ascii_lowercase().as_str())
}

/// How a profile claims a file, for the message when two do.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Claim {
    /// Its `files` names the file.
    Named,
    /// The file's header has this column of the profile's own.
    Column(String),
}

/// How a file's text is read up to its header: what a profile may say of it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TextLayout {
    /// Taken when the header line has it; else detected.
    pub delimiter: Option<u8>,
    /// Physical lines before the header.
    pub skip_lines: u64,
    /// Else UTF-8.
    pub encoding: Option<TextEncoding>,
}

impl TextLayout {
    /// The bytes the CSV reader takes: UTF-16 and CR line ends as always, then this
    /// encoding decoded to UTF-8 (line ends, and so line numbers, unchanged).
    ///
    /// # Errors
    /// Bytes that are not text in the encoding.
    pub fn text<'a>(&self, name: &str, bytes: &'a [u8]) -> Result<Cow<'a, [u8]>, LoadError> {
        let bytes = spreadsheet_bytes(name, bytes)?;
        match (self.encoding, bytes) {
            (None, bytes) => Ok(bytes),
            (Some(encoding), Cow::Borrowed(bytes)) => encoding.decode(name, bytes),
            (Some(encoding), Cow::Owned(bytes)) => {
                Ok(Cow::Owned(encoding.decode(name, &bytes)?.into_owned()))
            }
        }
    }

    /// The rows of `text` (from [`TextLayout::text`]) as this layout reads them.
    pub(crate) fn rows<'a, R: std::io::BufRead>(&self, name: &'a str, text: R) -> CsvRows<'a, R> {
        CsvRows::new(name, text)
            .preferring(self.delimiter)
            .skipping(self.skip_lines)
    }
}

/// The most lines a preamble may have for [`detect_skip_lines`] to find the header
/// after it.
const MAX_PREAMBLE_LINES: u64 = 16;

/// The data rows [`detect_skip_lines`] looks at after a header candidate.
const ROWS_TO_AGREE: usize = 5;

/// The lines before a file's header row: the first line after which every row (up to
/// a few) has as many fields as it, with at least two fields. 0 when no line within
/// the first few is such a line (the file's own first row is then its header, as the
/// loader takes it).
///
/// # Errors
/// The bytes are not text in the layout's encoding.
pub fn detect_skip_lines(name: &str, bytes: &[u8], layout: TextLayout) -> Result<u64, LoadError> {
    let text = layout.text(name, bytes)?;
    let mut skip = 0;
    while skip <= MAX_PREAMBLE_LINES {
        let mut rows = TextLayout {
            skip_lines: skip,
            ..layout
        }
        .rows(name, &text[..]);
        let (header_line, width) = match rows.next_row() {
            Ok(Some(header)) => (header.line, header.len()),
            Ok(None) => return Ok(0),
            // A preamble may be anything: a line that cannot be a header is skipped.
            Err(e) => {
                skip = e.line().unwrap_or(skip + 1).max(skip + 1);
                continue;
            }
        };
        let mut agreeing = 0;
        while agreeing < ROWS_TO_AGREE {
            match rows.next_row() {
                Ok(Some(row)) if row.len() == width => agreeing += 1,
                Ok(None) => break,
                _ => {
                    agreeing = 0;
                    break;
                }
            }
        }
        if width >= 2 && agreeing > 0 {
            return Ok(header_line - 1);
        }
        skip = header_line;
    }
    Ok(0)
}

/// The encoding a file without a profile is most likely in: none (UTF-8) when its
/// bytes are UTF-8, else Windows-1252, the encoding of most Windows exports in Western
/// languages. A guess, for a skeleton to say and the user to check.
#[must_use]
pub fn guess_encoding(bytes: &[u8]) -> Option<TextEncoding> {
    let has_bom = bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]);
    if has_bom || std::str::from_utf8(bytes).is_ok() {
        return None;
    }
    TextEncoding::named("windows-1252").ok()
}

/// The first `lines` lines of `bytes` (all of it when it has fewer).
fn first_lines(bytes: &[u8], lines: u64) -> &[u8] {
    let end = memchr::memchr_iter(b'\n', bytes)
        .nth(usize::try_from(lines.saturating_sub(1)).unwrap_or(usize::MAX))
        .map_or(bytes.len(), |i| i + 1);
    &bytes[..end]
}

/// Lines after the preamble within which a header must start for a profile to claim
/// a file by its columns (comment and blank lines may come before it).
const HEADER_SEARCH_LINES: u64 = 64;

impl ImportProfile {
    /// Reads and checks a profile file.
    ///
    /// # Errors
    /// The file cannot be read, is not JSON of this shape, maps to a name Boresight does
    /// not know, gives a delimiter of more than one character, or names an encoding
    /// Boresight does not know.
    pub fn from_path(path: &Path) -> Result<Self, LoadError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| LoadError::file(&name, format!("cannot read profile: {e}")))?;
        let mut profile = Self::from_text(&name, &text)?;
        profile.origin = Some(name);
        Ok(profile)
    }

    /// [`ImportProfile::from_path`] on text already read.
    ///
    /// # Errors
    /// As [`ImportProfile::from_path`].
    pub fn from_text(name: &str, text: &str) -> Result<Self, LoadError> {
        let fields: ProfileFields = serde_json::from_str(text).map_err(|e| {
            LoadError::at(
                name,
                e.line() as u64,
                e.column().max(1),
                format!("not an import profile: {e}"),
            )
        })?;
        fields.checked().map_err(|Fault { near, message }| {
            let line = text
                .lines()
                .position(|l| l.contains(&format!("\"{near}\"")))
                .map_or(1, |i| i as u64 + 1);
            LoadError::at(name, line, 1, message)
        })
    }

    /// The name messages and reports show.
    #[must_use]
    pub fn shown_name(&self) -> String {
        if self.name.trim().is_empty() {
            "unnamed".to_owned()
        } else {
            self.name.clone()
        }
    }

    /// A profile that would apply to no file is an error where it is given on its own
    /// (bound to no file): it has no `files` and no column of a file's own.
    ///
    /// # Errors
    /// It would apply to no file.
    pub fn check_applies(&self) -> Result<(), LoadError> {
        if !self.files.is_empty() || self.columns.keys().any(|c| !is_boresight_name(c)) {
            return Ok(());
        }
        Err(LoadError::file(
            self.origin.as_deref().unwrap_or("import profile"),
            format!(
                "import profile `{}` would apply to no file: its `columns` has no name of a file's own (names Boresight already reads tell no export from another); name the files it is for in `files`, or bind it to one with --profile FILE=PROFILE",
                self.shown_name()
            ),
        ))
    }

    /// The name and, when known, the profile's file: `acme radar` (acme.json).
    fn named_in_messages(&self) -> String {
        match &self.origin {
            Some(origin) => format!("`{}` ({origin})", self.shown_name()),
            None => format!("`{}`", self.shown_name()),
        }
    }

    /// The delimiter byte, when the profile sets one.
    #[must_use]
    pub fn delimiter_byte(&self) -> Option<u8> {
        self.delimiter.as_ref().and_then(|d| d.bytes().next())
    }

    /// How this profile reads a file's text up to its header.
    #[must_use]
    pub fn layout(&self) -> TextLayout {
        TextLayout {
            delimiter: self.delimiter_byte(),
            skip_lines: self.skip_lines.unwrap_or(0),
            encoding: self.text_encoding,
        }
    }

    /// Whether `files` names the file at `path`: its name, or the end of its path,
    /// component by component (`./` aside).
    #[must_use]
    pub fn names_file(&self, path: &str) -> bool {
        let components = |p: &'_ str| -> Vec<String> {
            Path::new(p)
                .components()
                .filter(|c| !matches!(c, Component::CurDir))
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect()
        };
        let file = components(path);
        self.files.iter().any(|entry| {
            let entry = components(entry);
            !entry.is_empty() && file.ends_with(&entry)
        })
    }

    /// How this profile claims the file `name` (its text from [`TextLayout::text`]
    /// without an encoding, `start`), if it does.
    fn claim(&self, name: &str, start: &[u8]) -> Option<Claim> {
        if !self.files.is_empty() {
            return self.names_file(name).then_some(Claim::Named);
        }
        let layout = self.layout();
        let start = first_lines(start, layout.skip_lines + HEADER_SEARCH_LINES);
        let text = match layout.encoding {
            Some(encoding) => encoding.decode(name, start).ok()?,
            None => Cow::Borrowed(start),
        };
        let mut rows = layout.rows(name, &text[..]);
        let header = rows.next_row().ok()??;
        header
            .fields()
            .iter()
            .map(|f| f.to_ascii_lowercase())
            .find(|f| self.columns.contains_key(f) && !is_boresight_name(f))
            .map(Claim::Column)
    }

    /// Renames a (lower-cased) header through this profile.
    ///
    /// # Errors
    /// The header lacks one of the profile's columns.
    pub fn rename_header(&self, file: &str, line: u64, header: &mut [String]) -> Result<(), LoadError> {
        if let Some(missing) = self.columns.keys().find(|k| !header.contains(k)) {
            return Err(LoadError::at(
                file,
                line,
                1,
                format!(
                    "import profile `{}` names the column `{missing}`, which this file's header does not have",
                    self.shown_name()
                ),
            ));
        }
        for column in header.iter_mut() {
            if let Some(target) = self.columns.get(column.as_str()) {
                column.clone_from(target);
            }
        }
        Ok(())
    }

    /// The file kind as this profile reads it: its clock times in the profile's style.
    ///
    /// # Errors
    /// A time style for a file whose time is not `time_utc`, or a constant sensor or
    /// target for a file that has the column.
    pub fn shape(&self, file: &str, line: u64, kind: FileKind) -> Result<FileKind, LoadError> {
        let fault = |message: String| {
            LoadError::at(
                file,
                line,
                1,
                format!("import profile `{}`: {message}", self.name),
            )
        };
        if let Some(time) = kind.time()
            && !self.time_style.is_plain()
            && time.format != TimeFormat::Utc
        {
            return Err(fault(format!(
                "`time_format` and `utc_offset` are for a `time_utc` column, and this file's time is column {} read as seconds; map the time column to `time_utc`",
                time.index + 1
            )));
        }
        let (sensor_column, target_column) = match kind {
            FileKind::Tracks(c) => (c.sensor, c.target),
            FileKind::Truth(c) => (c.sensor, c.target),
            _ => (None, None),
        };
        for (field, constant, column) in [
            ("sensor", &self.sensor, sensor_column),
            ("target", &self.target, target_column),
        ] {
            if let (Some(constant), Some(column)) = (constant, column) {
                return Err(fault(format!(
                    "it names every row's {field} `{constant}`, but the file has a {field} column (column {}); leave one out",
                    column + 1
                )));
            }
        }
        Ok(kind.with_time_style(self.time_style))
    }
}

/// The one profile of `profiles` that applies to the file `name`, whose bytes (as
/// [`spreadsheet_bytes`] gives them, before any profile's encoding) are `text`.
///
/// # Errors
/// Two profiles apply: the message names both and how each claims the file.
pub(crate) fn profile_for<'p>(
    profiles: &'p [ImportProfile],
    name: &str,
    text: &[u8],
) -> Result<Option<&'p ImportProfile>, LoadError> {
    let mut claims = profiles
        .iter()
        .filter_map(|p| p.claim(name, text).map(|claim| (p, claim)));
    let Some((first, first_claim)) = claims.next() else {
        return Ok(None);
    };
    let Some((second, second_claim)) = claims.next() else {
        return Ok(Some(first));
    };
    let how = |claim: &Claim| match claim {
        Claim::Named => "names it in `files`".to_owned(),
        Claim::Column(column) => format!("has its column `{column}`"),
    };
    Err(LoadError::file(
        name,
        format!(
            "import profiles {} (which {}) and {} (which {}) both apply to this file; one profile per file: name the files each is for in its `files`, or bind one to this file with --profile FILE=PROFILE",
            first.named_in_messages(),
            how(&first_claim),
            second.named_in_messages(),
            how(&second_claim),
        ),
    ))
}

/// The first rows of a file the loader did not recognise, as the import dialog shows
/// them: its delimiter, its header and a few data rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Preview {
    pub delimiter: u8,
    /// The layout the rows were read with (its delimiter as given, maybe none).
    pub layout: TextLayout,
    /// The file's name, for a profile that must name it.
    pub file_name: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Preview {
    /// Reads up to `rows` data rows as `layout` says (else as the loader would).
    ///
    /// # Errors
    /// The bytes cannot be decoded or a row does not parse.
    pub fn of(name: &str, bytes: &[u8], layout: TextLayout, rows: usize) -> Result<Self, LoadError> {
        let text = layout.text(name, bytes)?;
        let mut reader = layout.rows(name, &text[..]);
        let header: Vec<String> = match reader.next_row()? {
            Some(row) => row.fields().iter().map(|f| (*f).to_owned()).collect(),
            None => Vec::new(),
        };
        let delimiter = reader.delimiter();
        let mut data = Vec::new();
        while data.len() < rows {
            match reader.next_row()? {
                Some(row) => data.push(row.fields().iter().map(|f| (*f).to_owned()).collect()),
                None => break,
            }
        }
        let file_name = Path::new(name)
            .file_name()
            .map_or_else(|| name.to_owned(), |n| n.to_string_lossy().into_owned());
        Ok(Preview {
            delimiter,
            layout,
            file_name,
            header,
            rows: data,
        })
    }

    /// The `files` a profile of this file's columns needs: its name when no column is
    /// the file's own (a profile of Boresight's names alone would claim every file that
    /// has them, so it is bound to this one).
    #[must_use]
    pub fn files_to_name(&self, columns: &BTreeMap<String, String>) -> Vec<String> {
        if columns.keys().any(|c| !is_boresight_name(c)) {
            Vec::new()
        } else {
            vec![self.file_name.clone()]
        }
    }
}

impl ImportProfile {
    /// What a file with `header` reads as through this profile: the kind's name, or
    /// what is still wrong (missing columns, one quantity twice).
    ///
    /// # Errors
    /// The message the loader would give.
    pub fn reads_header_as(&self, header: &[String]) -> Result<&'static str, String> {
        let mut names: Vec<String> = header.iter().map(|h| h.trim().to_ascii_lowercase()).collect();
        self.rename_header("file", 1, &mut names)
            .map_err(|e| e.to_string())?;
        // The dialog is the mapping: its message needs no pointer to a profile.
        let place = |e: LoadError| {
            let text = e.to_string();
            let text = text.trim_start_matches("file:1:1: ");
            text.split(". Map its columns with a profile")
                .next()
                .unwrap_or(text)
                .to_owned()
        };
        let kind = detect_kind("file", 1, &names).map_err(place)?;
        Ok(self.shape("file", 1, kind).map_err(place)?.name())
    }
}

/// What a skeleton profile tells whoever fills it in.
const SKELETON_NOTE: &str = "Map each of the file's columns to one of Boresight's column names (docs/inputs.md lists them: time_utc, range_m, range_nmi, azimuth_deg, azimuth_mil, ...) or delete its line; columns already named Boresight's way are filled in. Give sensor and target only for a file without those columns, utc_offset (UTC, +02:00, ...) for times written without an offset, time_format for times not in RFC 3339 (rfc3339, %d.%m.%Y %H:%M:%S, %m/%d/%Y %H:%M:%S, seconds_of_day with date), or delete those lines. skip_lines is the lines before the header, encoding the file's text encoding (windows-1252, latin-1, utf-8); files, the files the profile is for (without it, a profile is for every file with one of its own column names). This note is not read.";

/// A profile to fill in for the file whose first rows are `preview`: every header
/// column, mapped to itself where it already has a Boresight name and to nothing
/// otherwise, the delimiter when it is not a comma, the preamble and encoding the
/// preview was read with, the file's name when no column is its own, and the fields a
/// file cannot say, as JSON.
#[must_use]
pub fn skeleton_profile(name: &str, preview: &Preview) -> String {
    // Written by hand to keep the header's column order (a JSON map would sort it).
    let quoted = |text: &str| serde_json::to_string(text).unwrap_or_default();
    let mut identity = BTreeMap::new();
    let columns: Vec<String> = preview
        .header
        .iter()
        .map(|column| {
            let known = column.trim().to_ascii_lowercase();
            let mapped = if is_boresight_name(&known) {
                identity.insert(known.clone(), known.clone());
                known.as_str()
            } else {
                identity.insert(known.clone(), String::new());
                ""
            };
            format!("    {}: {}", quoted(column.trim()), quoted(mapped))
        })
        .collect();
    let mut fields = vec![format!("  \"name\": {}", quoted(name))];
    if preview.delimiter != b',' {
        fields.push(format!(
            "  \"delimiter\": {}",
            quoted(&char::from(preview.delimiter).to_string())
        ));
    }
    if preview.layout.skip_lines > 0 {
        fields.push(format!("  \"skip_lines\": {}", preview.layout.skip_lines));
    }
    if let Some(encoding) = preview.layout.encoding {
        fields.push(format!("  \"encoding\": {}", quoted(encoding.name())));
    }
    let files = preview.files_to_name(&identity);
    if !files.is_empty() {
        let files: Vec<String> = files.iter().map(|f| quoted(f)).collect();
        fields.push(format!("  \"files\": [{}]", files.join(", ")));
    }
    fields.push(format!("  \"columns\": {{\n{}\n  }}", columns.join(",\n")));
    for (field, value) in [
        ("sensor", name),
        ("target", "1"),
        ("utc_offset", ""),
        ("time_format", "rfc3339"),
        ("note", SKELETON_NOTE),
    ] {
        fields.push(format!("  {}: {}", quoted(field), quoted(value)));
    }
    format!("{{\n{}\n}}\n", fields.join(",\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_skeleton_names_every_column_and_loads_once_filled_in() {
        let preview = Preview::of(
            "pod.csv",
            b"Zeit;Breite;Laenge;alt_m\n01.05.2026 12:00:00;43,1;5,9;30\n",
            TextLayout::default(),
            1,
        )
        .unwrap();
        let skeleton = skeleton_profile("pod", &preview);
        let unfilled = ImportProfile::from_text("pod.json", &skeleton).unwrap_err();
        assert!(
            unfilled.to_string().contains("`Breite` is not mapped yet"),
            "{unfilled}"
        );
        let filled = skeleton
            .replace("\"Zeit\": \"\"", "\"Zeit\": \"time_utc\"")
            .replace("\"Breite\": \"\"", "\"Breite\": \"lat_deg\"")
            .replace("\"Laenge\": \"\"", "\"Laenge\": \"lon_deg\"")
            .replace("\"utc_offset\": \"\"", "\"utc_offset\": \"+02:00\"")
            .replace("\"rfc3339\"", "\"%d.%m.%Y %H:%M:%S\"");
        let profile = ImportProfile::from_text("pod.json", &filled).unwrap();
        assert_eq!(profile.delimiter_byte(), Some(b';'));
        assert_eq!(profile.columns.get("alt_m").map(String::as_str), Some("alt_m"));
        assert_eq!(profile.sensor.as_deref(), Some("pod"));
        assert_eq!(profile.time_style.offset_s, Some(7200));
        let bad_offset = ImportProfile::from_text(
            "p.json",
            "{\n\"columns\": {\"a\": \"time_utc\"},\n\"utc_offset\": \"CEST\"\n}",
        )
        .unwrap_err();
        assert!(
            bad_offset
                .to_string()
                .starts_with("p.json:3:1: `utc_offset`: `CEST` is not an offset"),
            "{bad_offset}"
        );
    }

    #[test]
    fn profiles_are_checked_and_rename_the_header() {
        let profile = ImportProfile::from_text(
            "p.json",
            r#"{"name": "acme", "delimiter": "|", "columns": {"Zeit": "time_utc", " Entf ": "range_nmi"}}"#,
        )
        .unwrap();
        assert_eq!(profile.delimiter_byte(), Some(b'|'));
        let mut header = vec!["zeit".to_owned(), "entf".to_owned(), "other".to_owned()];
        profile.rename_header("f.csv", 1, &mut header).unwrap();
        assert_eq!(header, ["time_utc", "range_nmi", "other"]);
        let mut partial = vec!["zeit".to_owned()];
        let err = profile.rename_header("f.csv", 3, &mut partial).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("f.csv:3:1: import profile `acme` names the column `entf`")
        );
        let unknown =
            ImportProfile::from_text("p.json", "{\n\"columns\": {\n\"a\": \"range_miles\"}}").unwrap_err();
        assert!(unknown.to_string().starts_with("p.json:3:1: "), "{unknown}");
        let broken = ImportProfile::from_text("p.json", "{\"columns\": [}").unwrap_err();
        let partial = ImportProfile {
            name: "draft".into(),
            columns: [("zeit".to_owned(), "time_utc".to_owned())].into_iter().collect(),
            ..ImportProfile::default()
        };
        let header = [
            "Zeit".to_owned(),
            "R".to_owned(),
            "Az".to_owned(),
            "El".to_owned(),
        ];
        assert!(
            partial
                .reads_header_as(&header)
                .unwrap_err()
                .contains("closest is tracks")
        );
        let mut full = partial.clone();
        full.columns.extend(
            [("r", "range_m"), ("az", "azimuth_deg"), ("el", "elevation_deg")]
                .map(|(a, b)| (a.to_owned(), b.to_owned())),
        );
        assert_eq!(full.reads_header_as(&header), Ok("tracks"));
        let preview = Preview::of("f.csv", b"Zeit;R\n1;2,5\n3;4\n5;6\n", TextLayout::default(), 2).unwrap();
        assert_eq!(preview.delimiter, b';');
        assert_eq!(preview.header, ["Zeit", "R"]);
        assert_eq!(preview.rows, [["1", "2,5"], ["3", "4"]]);
        assert!(broken.to_string().starts_with("p.json:1:"), "{broken}");
    }

    fn profile(text: &str) -> ImportProfile {
        ImportProfile::from_text("p.json", text).unwrap()
    }

    #[test]
    fn a_profile_claims_files_by_its_own_columns_or_its_files_and_never_by_ours() {
        let acme = profile(r#"{"name": "acme", "columns": {"Zeit": "time_utc", "Target": "target"}}"#);
        let ours = b"time_utc,target,range_m,azimuth_deg,elevation_deg\n";
        let theirs = b"Zeit,Target,range_m,azimuth_deg,elevation_deg\n";
        let claims = |p: &ImportProfile, name: &str, text: &[u8]| p.claim(name, text);
        assert_eq!(claims(&acme, "a.csv", ours), None, "`target` alone is ours");
        assert_eq!(claims(&acme, "a.csv", theirs), Some(Claim::Column("zeit".into())));
        let mut only_ours = profile(r#"{"name": "t", "columns": {"Target": "target"}}"#);
        only_ours.origin = Some("t.json".into());
        let err = only_ours.check_applies().unwrap_err().to_string();
        assert!(
            err.starts_with("t.json: import profile `t` would apply to no file"),
            "{err}"
        );
        assert!(acme.check_applies().is_ok());
        let pod_a = profile(r#"{"name": "pod A", "files": ["pod-a.csv", "b/track.csv"], "target": "A1"}"#);
        assert_eq!(claims(&pod_a, "/trial/pod-a.csv", ours), Some(Claim::Named));
        assert_eq!(claims(&pod_a, "./pod-a.csv", ours), Some(Claim::Named));
        assert_eq!(claims(&pod_a, "x/b/track.csv", ours), Some(Claim::Named));
        assert_eq!(claims(&pod_a, "x/c/track.csv", ours), None);
        assert_eq!(claims(&pod_a, "pod-a.csv.bak", ours), None);
        // Two claims on one file are an error naming both.
        let acme_too = ImportProfile {
            name: "acme too".into(),
            origin: Some("acme2.json".into()),
            ..acme.clone()
        };
        let profiles = [acme.clone(), pod_a.clone(), acme_too];
        assert_eq!(
            profile_for(&profiles[..2], "pod-a.csv", ours).unwrap(),
            Some(&pod_a)
        );
        assert_eq!(profile_for(&profiles[..2], "e.csv", theirs).unwrap(), Some(&acme));
        assert_eq!(profile_for(&profiles[..2], "e.csv", ours).unwrap(), None);
        let both = profile_for(&profiles, "e.csv", theirs).unwrap_err().to_string();
        assert!(
            both.starts_with("e.csv: import profiles `acme` (which has its column `zeit`) and `acme too` (acme2.json) (which has its column `zeit`) both apply to this file"),
            "{both}"
        );
    }

    #[test]
    fn a_profile_read_back_from_json_is_checked_as_its_file_was() {
        let written = profile(
            r#"{"name": "pod", "columns": {"Datum Zeit": "time_utc"}, "utc_offset": "+02:00", "time_format": "%d.%m.%Y %H:%M:%S", "skip_lines": 2, "encoding": "latin-1", "files": ["pod.csv"]}"#,
        );
        let json = serde_json::to_string(&written).unwrap();
        let read: ImportProfile = serde_json::from_str(&json).unwrap();
        assert_eq!(read, written, "{json}");
        assert_eq!(read.time_style.offset_s, Some(7200));
        assert_eq!(read.layout().skip_lines, 2);
        assert_eq!(read.text_encoding.map(TextEncoding::name), Some("windows-1252"));
        let bad = json.replace("latin-1", "klingon");
        let err = serde_json::from_str::<ImportProfile>(&bad)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("import profile `pod`: `encoding`: `klingon` is not an encoding"),
            "{err}"
        );
        let err = ImportProfile::from_text("p.json", "{\"files\": [\"a.csv\"],\n\"encoding\": \"klingon\"}")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("p.json:2:1: `encoding`: `klingon`"), "{err}");
    }

    #[test]
    fn a_preamble_is_found_where_the_field_count_becomes_stable() {
        let skip = |text: &[u8]| detect_skip_lines("f.csv", text, TextLayout::default()).unwrap();
        assert_eq!(skip(b"time_s,range_m\n1,2\n"), 0);
        assert_eq!(
            skip(b"ACME FCR export 30.05.2018\nZeit;R;Az\n1;2,5;3\n4;5;6\n"),
            1
        );
        assert_eq!(
            skip(b"Radar: FCR-1, operator: X\n\nZeit;R;Az\n1;2,5;3\n"),
            2,
            "a preamble with commas, then a blank line"
        );
        assert_eq!(skip(b"H\xF6he\nZeit;R\n1;2\n"), 1, "a preamble that is not UTF-8");
        assert_eq!(skip(b"just one line\n"), 0);
        let cp1252 = TextLayout {
            encoding: TextEncoding::named("windows-1252").ok(),
            ..TextLayout::default()
        };
        assert_eq!(
            detect_skip_lines(
                "f.csv",
                b"Exportiert am 30.05.2018\nZeit;H\xF6he_mil\n1;2\n",
                cp1252
            )
            .unwrap(),
            1
        );
        let preview = Preview::of(
            "dir/fcr.csv",
            b"Exportiert\nZeit;H\xF6he_mil\n1;2\n",
            TextLayout {
                skip_lines: 1,
                ..cp1252
            },
            1,
        )
        .unwrap();
        assert_eq!(preview.header, ["Zeit", "Höhe_mil"]);
        let skeleton = skeleton_profile("fcr", &preview);
        assert!(
            skeleton.contains("\"skip_lines\": 1,\n  \"encoding\": \"windows-1252\","),
            "{skeleton}"
        );
        assert!(!skeleton.contains("\"files\""), "{skeleton}");
        let ours = Preview::of(
            "dir/fcr.csv",
            b"time_utc;range_m\n1;2\n",
            TextLayout::default(),
            1,
        )
        .unwrap();
        assert!(
            skeleton_profile("fcr", &ours).contains("\"files\": [\"fcr.csv\"]"),
            "a profile of our names alone is bound to its file"
        );
    }
}
