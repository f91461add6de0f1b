//! Batch manifests: one trial per line, `trial,files` and optionally `reference`,
//! `order`, `window` and `session`. Files are `;`-separated; they and the session are
//! relative to the manifest's folder. An empty cell takes the default (or the
//! session's value).

use std::path::{Path, PathBuf};

use crate::load::csv_rows::{CsvRows, spreadsheet_bytes};
use boresight_core::error::LoadError;

/// One trial of a manifest.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ManifestTrial {
    /// The trial's id: its partition (`trial=<id>`) and its line in the summary.
    pub id: String,
    /// The manifest line it is on (for messages).
    pub line: u64,
    pub files: Vec<PathBuf>,
    pub reference: Option<String>,
    pub order: Option<usize>,
    pub window: Option<usize>,
    pub session: Option<PathBuf>,
}

const COLUMNS: [&str; 6] = ["trial", "files", "reference", "order", "window", "session"];

/// Characters a trial id may not hold: it names a folder, and `=` and `/` would
/// break its Hive partition.
fn id_problem(id: &str) -> Option<&'static str> {
    if id.is_empty() {
        Some("the trial id is empty")
    } else if id == "." || id == ".." {
        Some("the trial id cannot be `.` or `..`")
    } else if id
        .chars()
        .any(|c| matches!(c, '/' | '\\' | '=' | ':' | '*' | '?' | '"' | '<' | '>' | '|') || c.is_control())
    {
        Some("the trial id names a folder: it cannot hold / \\ = : * ? \" < > | or control characters")
    } else {
        None
    }
}

/// Reads a manifest file.
///
/// # Errors
/// The file cannot be read; a missing `trial` or `files` column, an unknown column, a
/// bad id, a repeated id, a trial without files or session, or an order or window that
/// is not a whole number (`FILE:LINE:COLUMN`).
pub fn read_manifest(path: &Path) -> Result<Vec<ManifestTrial>, LoadError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| LoadError::file(&name, format!("cannot read: {e}")))?;
    // A manifest in the working folder has no parent: its paths stay as written.
    let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse_manifest(&name, &bytes, &folder)
}

/// [`read_manifest`] on bytes already read; paths are taken relative to `folder`.
///
/// # Errors
/// As [`read_manifest`].
pub(crate) fn parse_manifest(
    name: &str,
    bytes: &[u8],
    folder: &Path,
) -> Result<Vec<ManifestTrial>, LoadError> {
    let bytes = spreadsheet_bytes(name, bytes)?;
    let mut rows = CsvRows::new(name, &bytes[..]);
    let Some(header) = rows.next_row()? else {
        return Err(LoadError::at(
            name,
            1,
            1,
            "the manifest is empty: it needs the header trial,files",
        ));
    };
    let header_line = header.line;
    let names: Vec<String> = header
        .fields()
        .iter()
        .map(|f| f.trim().to_ascii_lowercase())
        .collect();
    if let Some((i, unknown)) = names
        .iter()
        .enumerate()
        .find(|(_, n)| !COLUMNS.contains(&n.as_str()))
    {
        return Err(LoadError::at(
            name,
            header_line,
            i + 1,
            format!(
                "unknown manifest column `{unknown}` (known: {})",
                COLUMNS.join(", ")
            ),
        ));
    }
    let position = |wanted: &str| names.iter().position(|n| n == wanted);
    let (Some(trial_at), Some(files_at)) = (position("trial"), position("files")) else {
        return Err(LoadError::at(
            name,
            header_line,
            1,
            "a manifest needs the columns trial,files",
        ));
    };
    let optional = [
        position("reference"),
        position("order"),
        position("window"),
        position("session"),
    ];
    let mut trials: Vec<ManifestTrial> = Vec::new();
    while let Some(row) = rows.next_row()? {
        if row.len() < names.len() {
            return Err(LoadError::at(
                name,
                row.line,
                row.len() + 1,
                format!("the row has {} fields; the header has {}", row.len(), names.len()),
            ));
        }
        let cell = |at: Option<usize>| at.map(|i| row.field(i).trim()).filter(|t| !t.is_empty());
        let id = row.field(trial_at).trim().to_owned();
        if let Some(problem) = id_problem(&id) {
            return Err(LoadError::at(name, row.line, trial_at + 1, problem));
        }
        if let Some(first) = trials.iter().find(|t| t.id == id) {
            return Err(LoadError::at(
                name,
                row.line,
                trial_at + 1,
                format!("trial `{id}` is listed twice (first on line {})", first.line),
            ));
        }
        let whole = |at: Option<usize>, what: &str| -> Result<Option<usize>, LoadError> {
            cell(at)
                .map(|text| {
                    text.parse::<usize>().map_err(|_| {
                        LoadError::at(
                            name,
                            row.line,
                            at.unwrap_or(0) + 1,
                            format!("{what} `{text}` is not a whole number"),
                        )
                    })
                })
                .transpose()
        };
        let files: Vec<PathBuf> = row
            .field(files_at)
            .split(';')
            .map(str::trim)
            .filter(|f| !f.is_empty())
            .map(|f| folder.join(f))
            .collect();
        let session = cell(optional[3]).map(|s| folder.join(s));
        if files.is_empty() && session.is_none() {
            return Err(LoadError::at(
                name,
                row.line,
                files_at + 1,
                format!("trial `{id}` has no files (`;`-separated) and no session"),
            ));
        }
        trials.push(ManifestTrial {
            id,
            line: row.line,
            files,
            reference: cell(optional[0]).map(str::to_owned),
            order: whole(optional[1], "order")?,
            window: whole(optional[2], "window")?,
            session,
        });
    }
    Ok(trials)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<ManifestTrial>, LoadError> {
        parse_manifest("m.csv", text.as_bytes(), Path::new("/trials"))
    }

    #[test]
    fn trials_read_with_their_files_relative_to_the_manifest() {
        let trials =
            parse("trial,files,order,reference\nsea-1,a/fcr.csv; a/eo.csv,5,\nsea-2,b.csv,,eo\n").unwrap();
        assert_eq!(trials.len(), 2);
        assert_eq!(
            trials[0].files,
            [
                PathBuf::from("/trials/a/fcr.csv"),
                PathBuf::from("/trials/a/eo.csv")
            ]
        );
        assert_eq!((trials[0].order, trials[0].reference.as_deref()), (Some(5), None));
        assert_eq!(
            (trials[1].order, trials[1].reference.as_deref()),
            (None, Some("eo"))
        );
    }

    #[test]
    fn damage_names_its_line_and_column() {
        let at = |text: &str| parse(text).unwrap_err().to_string();
        assert!(at("trial\nx\n").starts_with("m.csv:1:1:"), "{}", at("trial\nx\n"));
        assert!(at("trial,files,colour\n").starts_with("m.csv:1:3:"));
        assert!(at("trial,files,order\na,x.csv,seven\n").starts_with("m.csv:2:3:"));
        assert!(at("trial,files\na,x.csv\na,y.csv\n").contains("listed twice (first on line 2)"));
        assert!(at("trial,files\na/b,x.csv\n").starts_with("m.csv:2:1:"));
        assert!(at("trial,files\na,\n").starts_with("m.csv:2:2:"));
        assert!(at("trial,files,window\na,x.csv\n").starts_with("m.csv:2:3:"));
    }
}
