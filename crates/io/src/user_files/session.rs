//! Session files (`.boresight.json`): an analysis to hand on or reopen. The input
//! files (relative to the session file, each with its SHA-256), every analysis setting
//! with the manual windows, the import profiles, the renames file, the date of times of
//! day, and the view state the workbench keeps.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::input_hash::KnownHashes;
use crate::load::profile::ImportProfile;
use boresight_core::error::LoadError;
use boresight_core::settings::Method;
use boresight_core::settings::Settings;

/// The schema this Boresight writes; it reads this one and every older one.
pub const SCHEMA_VERSION: u32 = 1;

/// One file a session refers to, as the session file names it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SessionInput {
    /// Relative to the session file's folder (or absolute when on another drive).
    pub path: String,
    pub sha256: String,
}

/// Everything a session file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SessionFile {
    pub schema_version: u32,
    pub inputs: Vec<SessionInput>,
    pub settings: Settings,
    /// The method shown first: "paper" or "calibrated".
    pub method: Method,
    #[serde(default)]
    pub profiles: Vec<ImportProfile>,
    /// The renames CSV, when one was used.
    #[serde(default)]
    pub renames: Option<SessionInput>,
    /// The limits CSV of acceptance against tolerances, when one was used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<SessionInput>,
    /// The date of times of day (ASTERIX, NMEA without a date): days since 1970,
    /// written as YYYY-MM-DD.
    #[serde(default, with = "date_text")]
    pub date: Option<i64>,
    /// The workbench's view (tab, angle unit, filters); free-form for other readers.
    #[serde(default)]
    pub view: serde_json::Value,
}

/// What became of one input since the session was saved.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum InputState {
    /// Present with the same contents.
    Same,
    /// Not at its path any more.
    Missing,
    /// Present, but its SHA-256 differs.
    Changed,
}

/// An input resolved against the session file's folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ResolvedInput {
    pub path: PathBuf,
    pub state: InputState,
}

impl SessionInput {
    /// `path` as the session names it: relative to `folder` when it lies below it or
    /// beside it, else absolute.
    ///
    /// Its hash is read from `known` when the file has not changed since it was hashed.
    ///
    /// # Errors
    /// The file cannot be read (for its hash).
    pub fn of(path: &Path, folder: &Path, known: &KnownHashes) -> std::io::Result<Self> {
        let absolute = std::path::absolute(path)?;
        let folder = std::path::absolute(folder)?;
        Ok(SessionInput {
            path: relative_to(&absolute, &folder).display().to_string(),
            sha256: known.of_file(path)?,
        })
    }

    /// Where the file is now and whether it is the one saved (hashed through `known`).
    #[must_use]
    pub fn resolve(&self, folder: &Path, known: &KnownHashes) -> ResolvedInput {
        let path = folder.join(&self.path);
        let state = match known.of_file(&path) {
            Err(_) => InputState::Missing,
            Ok(sha) if sha == self.sha256 => InputState::Same,
            Ok(_) => InputState::Changed,
        };
        ResolvedInput { path, state }
    }
}

/// `path` relative to `folder` through `..` where they share a root.
fn relative_to(path: &Path, folder: &Path) -> PathBuf {
    let (mut p, mut f) = (path.components().peekable(), folder.components().peekable());
    if p.peek() != f.peek() {
        return path.to_path_buf();
    }
    while p.peek().is_some() && p.peek() == f.peek() {
        p.next();
        f.next();
    }
    let mut out: PathBuf = f.map(|_| std::path::Component::ParentDir).collect();
    out.extend(p);
    out
}

/// The folder a session file's relative paths start from.
#[must_use]
pub fn session_folder(session_path: &Path) -> PathBuf {
    match session_path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A session's name: its file name without `.boresight.json` (or `.json`).
#[must_use]
pub fn session_name(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let lower = name.to_ascii_lowercase();
    let cut = [".boresight.json", ".json"]
        .iter()
        .find(|suffix| lower.ends_with(*suffix))
        .map_or(0, |suffix| suffix.len());
    name[..name.len() - cut].to_owned()
}

/// What a session file is made of, with every path as the caller has it; the session
/// file names them relative to where it is written.
#[derive(Debug, Clone, Default)]
pub struct SessionParts {
    pub inputs: Vec<PathBuf>,
    pub settings: Settings,
    pub method: Method,
    pub profiles: Vec<ImportProfile>,
    pub renames: Option<PathBuf>,
    pub limits: Option<PathBuf>,
    pub date: Option<i64>,
    /// The workbench's view; `Null` from the command line.
    pub view: serde_json::Value,
}

/// A file a session names could not be read for its hash.
#[derive(Debug)]
pub struct UnreadableInput {
    pub path: PathBuf,
    pub error: std::io::Error,
}

impl SessionFile {
    /// The session file of `parts` to be written at `session_path`: each file named
    /// relative to it and hashed (through `known`). `hashed` is called after each file, with how many of
    /// how many are done, so a caller on a thread can show progress (a day's recordings
    /// take seconds to hash).
    ///
    /// # Errors
    /// A file cannot be read.
    pub fn of(
        session_path: &Path,
        parts: SessionParts,
        known: &KnownHashes,
        mut hashed: impl FnMut(usize, usize),
    ) -> Result<Self, UnreadableInput> {
        let folder = session_folder(session_path);
        let total =
            parts.inputs.len() + usize::from(parts.renames.is_some()) + usize::from(parts.limits.is_some());
        let mut done = 0;
        let mut input = |path: &Path| {
            let named = SessionInput::of(path, &folder, known).map_err(|error| UnreadableInput {
                path: path.to_path_buf(),
                error,
            });
            done += 1;
            hashed(done, total);
            named
        };
        Ok(SessionFile {
            schema_version: SCHEMA_VERSION,
            inputs: parts.inputs.iter().map(|p| input(p)).collect::<Result<_, _>>()?,
            renames: parts.renames.as_deref().map(&mut input).transpose()?,
            limits: parts.limits.as_deref().map(&mut input).transpose()?,
            settings: parts.settings,
            method: parts.method,
            profiles: parts.profiles,
            date: parts.date,
            view: parts.view,
        })
    }

    /// Reads a session file, migrating older schemas.
    ///
    /// # Errors
    /// The file cannot be read; broken JSON or a wrong field (`FILE:LINE:COLUMN`); a
    /// schema newer than this Boresight reads.
    pub fn read(path: &Path) -> Result<Self, LoadError> {
        let name = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| LoadError::file(&name, format!("cannot read: {e}")))?;
        Self::parse(&name, &text)
    }

    /// [`SessionFile::read`] on text already read; `name` is shown in errors.
    ///
    /// # Errors
    /// As [`SessionFile::read`].
    pub fn parse(name: &str, text: &str) -> Result<Self, LoadError> {
        let at =
            |e: &serde_json::Error| LoadError::at(name, e.line() as u64, e.column().max(1), e.to_string());
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| at(&e))?;
        let version = value.get("schema_version").and_then(serde_json::Value::as_u64);
        match version {
            None => {
                return Err(LoadError::at(
                    name,
                    1,
                    1,
                    "not a Boresight session: no `schema_version`",
                ));
            }
            Some(v) if v > u64::from(SCHEMA_VERSION) => {
                return Err(LoadError::at(
                    name,
                    1,
                    1,
                    format!(
                        "the session was saved by a newer Boresight (schema {v}); this one reads schemas up to {SCHEMA_VERSION}: update Boresight"
                    ),
                ));
            }
            Some(_) => {}
        }
        // Schema 1 is the first: older schemas would be migrated here, field by field.
        serde_json::from_str(text).map_err(|e| at(&e))
    }

    /// The session as JSON (pretty, one field per line).
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default() + "\n"
    }
}

/// Dates as the user types them, so a damaged one is reported where it stands.
mod date_text {
    use serde::{Deserialize, Deserializer, Serializer};

    #[allow(clippy::ref_option)] // serde's `with` passes the field by reference
    pub fn serialize<S: Serializer>(days: &Option<i64>, s: S) -> Result<S::Ok, S::Error> {
        match days {
            Some(days) => {
                let text = boresight_core::clock::epoch_text(days * 86_400);
                s.serialize_some(text.get(..10).unwrap_or(&text))
            }
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<i64>, D::Error> {
        Option::<String>::deserialize(d)?
            .map(|text| boresight_core::clock::parse_date_days(&text).map_err(serde::de::Error::custom))
            .transpose()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_session_is_named_after_its_file() {
        assert_eq!(
            session_name(Path::new("/a/sea-trial-3.boresight.json")),
            "sea-trial-3"
        );
        assert_eq!(session_name(Path::new("b.JSON")), "b");
        assert_eq!(session_name(Path::new("c")), "c");
    }

    #[test]
    fn paths_are_kept_relative_to_the_session_folder() {
        let rel = |p: &str, f: &str| relative_to(Path::new(p), Path::new(f)).display().to_string();
        assert_eq!(rel("/trials/a/fcr.csv", "/trials/a"), "fcr.csv");
        assert_eq!(rel("/trials/b/fcr.csv", "/trials/a"), "../b/fcr.csv");
        assert_eq!(rel("/trials/a/in/x.csv", "/trials/a"), "in/x.csv");
    }

    #[test]
    fn damage_names_the_line_and_column_and_a_newer_schema_is_refused() {
        let err =
            SessionFile::parse("s.json", "{\n  \"schema_version\": 1,\n  \"inputs\": [1,\n}").unwrap_err();
        assert!(err.to_string().starts_with("s.json:4:1:"), "{err}");
        let err = SessionFile::parse("s.json", "{\"schema_version\": 7}").unwrap_err();
        assert!(err.to_string().contains("newer Boresight (schema 7)"), "{err}");
        let err = SessionFile::parse("s.json", "{\"inputs\": []}").unwrap_err();
        assert!(err.to_string().contains("no `schema_version`"), "{err}");
        let err = SessionFile::parse("s.json", "{\"schema_version\": 1, \"inputs\": []}").unwrap_err();
        assert!(err.to_string().contains("missing field"), "{err}");
        let text = "{\"schema_version\": 1, \"inputs\": [], \"settings\": {}, \"method\": \"paper\",\n \"date\": \"2026-13-01\"}";
        let err = SessionFile::parse("s.json", text).unwrap_err();
        assert!(err.to_string().starts_with("s.json:2:"), "{err}");
    }

    #[test]
    fn a_session_reads_back_as_written() {
        let session = SessionFile {
            schema_version: SCHEMA_VERSION,
            inputs: vec![SessionInput {
                path: "fcr.csv".into(),
                sha256: "ab".into(),
            }],
            settings: Settings {
                windows: boresight_core::settings::WindowMode::Manual(vec![
                    boresight_core::settings::ManualSpan {
                        target: "T:1".into(),
                        t0: 0.1 + 0.2,
                        t1: 1e-7,
                    },
                ]),
                ..Settings::default()
            },
            method: Method::Paper,
            profiles: Vec::new(),
            renames: None,
            limits: Some(SessionInput {
                path: "limits.csv".into(),
                sha256: "cd".into(),
            }),
            date: Some(boresight_core::clock::parse_date_days("2026-05-01").unwrap()),
            view: serde_json::json!({"view": "Tracks"}),
        };
        assert_eq!(SessionFile::parse("s", &session.to_json()).unwrap(), session);
    }
}
