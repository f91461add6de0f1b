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
//! A profile applies to a file whose header has at least one of its source columns;
//! then it must have all of them.
//!
//! It may also say what the file does not: the sensor and target of a file without
//! those columns (`"sensor": "fcr"`), and how its clock times are written
//! (`"time_format": "%d.%m.%Y %H:%M:%S"`, `"utc_offset": "+02:00"`, and `"date"` for
//! seconds of the day): see [`TimeStyle`].

use std::collections::BTreeMap;
use std::path::Path;

use super::columns::{ACCEPTED_COLUMNS, TimeFormat};
use super::csv_rows::{CsvRows, spreadsheet_bytes};
use super::header::{FileKind, detect_kind};
use crate::time_style::TimeStyle;
use boresight_core::error::LoadError;

#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImportProfile {
    /// Shown in messages.
    #[serde(default)]
    pub name: String,
    /// One character; otherwise the delimiter is detected (`,`, `;`, tab).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delimiter: Option<String>,
    /// The file's own column name → Boresight's column name (`time_utc`, `range_nmi`, …).
    pub columns: BTreeMap<String, String>,
    /// The sensor of every row of a file without a `sensor` column (else the file's
    /// name, or `truth` for a truth file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor: Option<String>,
    /// The target of every row of a file without a `target` column (else `1`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    /// How `time_utc` is written: `rfc3339` (the default), `%d.%m.%Y %H:%M:%S`,
    /// `%m/%d/%Y %H:%M:%S` or `seconds_of_day`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_format: Option<String>,
    /// The UTC offset of times written without one: `UTC`, `+02:00`, ….
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub utc_offset: Option<String>,
    /// The day of `seconds_of_day` times, YYYY-MM-DD.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub date: Option<String>,
    /// Words for whoever fills the profile in; the loader does not read them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

impl ImportProfile {
    /// How the profile's `time_utc` is written: `time_format`, `utc_offset` and `date`,
    /// read. Derived each time rather than kept beside them, so a profile that comes
    /// back from a session file or the workbench's settings reads its times as the one
    /// it was saved from did.
    ///
    /// # Errors
    /// The field that does not read, and why.
    pub fn time_style(&self) -> Result<TimeStyle, (&'static str, String)> {
        TimeStyle::of_profile(
            self.time_format.as_deref(),
            self.utc_offset.as_deref(),
            self.date.as_deref(),
        )
    }

    /// Reads and checks a profile file.
    ///
    /// # Errors
    /// The file cannot be read, is not JSON of this shape, maps to a name Boresight does
    /// not know, or gives a delimiter of more than one character.
    pub fn from_path(path: &Path) -> Result<Self, LoadError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| LoadError::file(&name, format!("cannot read profile: {e}")))?;
        Self::from_text(&name, &text)
    }

    /// [`ImportProfile::from_path`] on text already read.
    ///
    /// # Errors
    /// As [`ImportProfile::from_path`].
    pub fn from_text(name: &str, text: &str) -> Result<Self, LoadError> {
        let mut profile: ImportProfile = serde_json::from_str(text).map_err(|e| {
            LoadError::at(
                name,
                e.line() as u64,
                e.column().max(1),
                format!("not an import profile: {e}"),
            )
        })?;
        let line_of = |needle: &str| {
            text.lines()
                .position(|l| l.contains(&format!("\"{needle}\"")))
                .map_or(1, |i| i as u64 + 1)
        };
        for (source, target) in &profile.columns {
            if target.trim().is_empty() {
                return Err(LoadError::at(
                    name,
                    line_of(source),
                    1,
                    format!(
                        "`{source}` is not mapped yet: map it to one of Boresight's column names (docs/inputs.md), or delete its line"
                    ),
                ));
            }
            if !ACCEPTED_COLUMNS.contains(&target.to_ascii_lowercase().as_str()) {
                return Err(LoadError::at(
                    name,
                    line_of(target),
                    1,
                    format!("`{source}` is mapped to `{target}`, which is not a column Boresight reads"),
                ));
            }
        }
        if let Some(d) = &profile.delimiter
            && d.chars().count() != 1
        {
            return Err(LoadError::at(
                name,
                line_of("delimiter"),
                1,
                format!("the delimiter must be one character, not `{d}`"),
            ));
        }
        profile
            .time_style()
            .map_err(|(field, why)| LoadError::at(name, line_of(field), 1, format!("`{field}`: {why}")))?;
        for (field, value) in [("sensor", &profile.sensor), ("target", &profile.target)] {
            if value.as_deref().is_some_and(|v| v.trim().is_empty()) {
                return Err(LoadError::at(
                    name,
                    line_of(field),
                    1,
                    format!("`{field}` is empty: give a name, or leave the field out"),
                ));
            }
        }
        // Header names are matched without regard to case or surrounding space.
        profile.columns = profile
            .columns
            .into_iter()
            .map(|(k, v)| (k.trim().to_ascii_lowercase(), v.to_ascii_lowercase()))
            .collect();
        Ok(profile)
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

    /// The delimiter byte, when the profile sets one.
    #[must_use]
    pub fn delimiter_byte(&self) -> Option<u8> {
        self.delimiter.as_ref().and_then(|d| d.bytes().next())
    }

    /// Renames a (lower-cased) header through the first profile that applies to it,
    /// and returns that profile.
    ///
    /// # Errors
    /// A profile applies (the header has one of its columns) but lacks another.
    pub fn apply<'p>(
        profiles: &'p [ImportProfile],
        file: &str,
        line: u64,
        header: &mut [String],
    ) -> Result<Option<&'p ImportProfile>, LoadError> {
        let Some(profile) = profiles
            .iter()
            .find(|p| header.iter().any(|h| p.columns.contains_key(h)))
        else {
            return Ok(None);
        };
        if let Some(missing) = profile.columns.keys().find(|k| !header.contains(k)) {
            return Err(LoadError::at(
                file,
                line,
                1,
                format!(
                    "import profile `{}` names the column `{missing}`, which this file's header does not have",
                    profile.name
                ),
            ));
        }
        for column in header.iter_mut() {
            if let Some(target) = profile.columns.get(column.as_str()) {
                column.clone_from(target);
            }
        }
        Ok(Some(profile))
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
        let time_style = self
            .time_style()
            .map_err(|(field, why)| fault(format!("`{field}`: {why}")))?;
        if let Some(time) = kind.time()
            && !time_style.is_plain()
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
        Ok(kind.with_time_style(time_style))
    }
}

/// The first rows of a file the loader did not recognise, as the import dialog shows
/// them: its delimiter, its header and a few data rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Preview {
    pub delimiter: u8,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Preview {
    /// Reads up to `rows` data rows, with `delimiter` if given (else as the loader would).
    ///
    /// # Errors
    /// The bytes cannot be decoded or a row does not parse.
    pub fn of(name: &str, bytes: &[u8], delimiter: Option<u8>, rows: usize) -> Result<Self, LoadError> {
        let bytes = spreadsheet_bytes(name, bytes)?;
        let mut reader = CsvRows::new(name, &bytes[..]).preferring(delimiter);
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
        Ok(Preview {
            delimiter,
            header,
            rows: data,
        })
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
        ImportProfile::apply(std::slice::from_ref(self), "file", 1, &mut names).map_err(|e| e.to_string())?;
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
const SKELETON_NOTE: &str = "Map each of the file's columns to one of Boresight's column names (docs/inputs.md lists them: time_utc, range_m, range_nmi, azimuth_deg, azimuth_mil, ...) or delete its line; columns already named Boresight's way are filled in. Give sensor and target only for a file without those columns, utc_offset (UTC, +02:00, ...) for times written without an offset, time_format for times not in RFC 3339 (rfc3339, %d.%m.%Y %H:%M:%S, %m/%d/%Y %H:%M:%S, seconds_of_day with date), or delete those lines. This note is not read.";

/// A profile to fill in for the file whose first rows are `preview`: every header
/// column, mapped to itself where it already has a Boresight name and to nothing
/// otherwise, the delimiter when it is not a comma, and the fields a file cannot say,
/// as JSON.
#[must_use]
pub fn skeleton_profile(name: &str, preview: &Preview) -> String {
    // Written by hand to keep the header's column order (a JSON map would sort it).
    let quoted = |text: &str| serde_json::to_string(text).unwrap_or_default();
    let columns: Vec<String> = preview
        .header
        .iter()
        .map(|column| {
            let known = column.trim().to_ascii_lowercase();
            let mapped = if ACCEPTED_COLUMNS.contains(&known.as_str()) {
                known.as_str()
            } else {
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
            None,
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
        assert_eq!(profile.time_style().unwrap().offset_s, Some(7200));
        // Saved and read back as a session file or the workbench's settings do (plain
        // serde, not from_text): the same style.
        let again: ImportProfile = serde_json::from_str(&serde_json::to_string(&profile).unwrap()).unwrap();
        assert_eq!(again.time_style(), profile.time_style());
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
        ImportProfile::apply(std::slice::from_ref(&profile), "f.csv", 1, &mut header).unwrap();
        assert_eq!(header, ["time_utc", "range_nmi", "other"]);
        let mut partial = vec!["zeit".to_owned()];
        let err = ImportProfile::apply(&[profile], "f.csv", 3, &mut partial).unwrap_err();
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
        let preview = Preview::of("f.csv", b"Zeit;R\n1;2,5\n3;4\n5;6\n", None, 2).unwrap();
        assert_eq!(preview.delimiter, b';');
        assert_eq!(preview.header, ["Zeit", "R"]);
        assert_eq!(preview.rows, [["1", "2,5"], ["3", "4"]]);
        assert!(broken.to_string().starts_with("p.json:1:"), "{broken}");
    }
}
