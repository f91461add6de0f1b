//! Names that match across sensors: a small CSV that renames sensors and targets on
//! load, so that a radar's track numbers join the trial's target names and its
//! `SAC-SIC` becomes the sensor named in the sensors file.
//!
//! ```csv
//! sensor,target,as_sensor,as_target
//! 25-201,3563,srch,T1
//! 25-201,*,srch,*
//! ```
//!
//! `target` `*` matches any target of the sensor; `as_target` `*` (or empty) keeps the
//! target. A rule for one target wins over a `*` rule of the same sensor; an empty
//! `as_sensor` keeps the sensor.

use std::collections::BTreeMap;
use std::path::Path;

use super::csv_rows::{CsvRows, spreadsheet_bytes};
use boresight_core::error::LoadError;

/// Matches any target, or keeps the target.
const ANY: &str = "*";

/// One rule and where it was written, to report rules that matched nothing.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Rule {
    as_sensor: Option<String>,
    as_target: Option<String>,
    line: u64,
}

/// The renaming rules of one mapping file.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Renames {
    file: String,
    /// (sensor, target or `*`) → rule.
    rules: BTreeMap<(String, String), Rule>,
}

impl Renames {
    /// Reads a mapping file.
    ///
    /// # Errors
    /// The file cannot be read, lacks a column, has an empty sensor or target, or gives
    /// the same (sensor, target) twice.
    pub fn from_path(path: &Path) -> Result<Self, LoadError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| LoadError::file(&name, format!("cannot read: {e}")))?;
        Self::from_bytes(&name, &bytes)
    }

    /// [`Renames::from_path`] on bytes already read.
    ///
    /// # Errors
    /// As [`Renames::from_path`].
    pub fn from_bytes(name: &str, bytes: &[u8]) -> Result<Self, LoadError> {
        let bytes = spreadsheet_bytes(name, bytes)?;
        let mut rows = CsvRows::new(name, &bytes[..]);
        let Some(header) = rows.next_row()? else {
            return Err(LoadError::at(name, 1, 1, "the rename file is empty"));
        };
        let header_line = header.line;
        let names: Vec<String> = header
            .fields()
            .iter()
            .map(|f| f.trim().to_ascii_lowercase())
            .collect();
        let column = |wanted: &str| {
            names.iter().position(|n| n == wanted).ok_or_else(|| {
                LoadError::at(
                    name,
                    header_line,
                    1,
                    format!("a rename file needs the columns sensor,target,as_sensor,as_target; `{wanted}` is missing"),
                )
            })
        };
        let [sensor, target, as_sensor, as_target] = [
            column("sensor")?,
            column("target")?,
            column("as_sensor")?,
            column("as_target")?,
        ];
        let mut renames = Renames {
            file: name.to_owned(),
            rules: BTreeMap::new(),
        };
        while let Some(row) = rows.next_row()? {
            let field = |i: usize| row.field(i).trim();
            if row.len() < names.len() {
                return Err(LoadError::at(
                    name,
                    row.line,
                    row.len() + 1,
                    format!("the row has {} fields; the header has {}", row.len(), names.len()),
                ));
            }
            for (index, what) in [(sensor, "sensor"), (target, "target")] {
                if field(index).is_empty() {
                    return Err(LoadError::at(
                        name,
                        row.line,
                        index + 1,
                        format!("column `{what}` is empty (`*` in target matches any target)"),
                    ));
                }
            }
            let keep = |text: &str| (!text.is_empty() && text != ANY).then(|| text.to_owned());
            let rule = Rule {
                as_sensor: keep(field(as_sensor)),
                as_target: keep(field(as_target)),
                line: row.line,
            };
            let key = (field(sensor).to_owned(), field(target).to_owned());
            if let Some(first) = renames.rules.get(&key) {
                return Err(LoadError::at(
                    name,
                    row.line,
                    1,
                    format!(
                        "sensor `{}`, target `{}` is renamed twice (first on line {})",
                        key.0, key.1, first.line
                    ),
                ));
            }
            renames.rules.insert(key, rule);
        }
        Ok(renames)
    }

    /// The names a (sensor, target) loads under; `None` when no rule matches.
    #[must_use]
    pub fn apply(&self, sensor: &str, target: &str) -> Option<(String, String)> {
        let rule = self
            .rules
            .get(&(sensor.to_owned(), target.to_owned()))
            .or_else(|| self.rules.get(&(sensor.to_owned(), ANY.to_owned())))?;
        Some((
            rule.as_sensor.clone().unwrap_or_else(|| sensor.to_owned()),
            rule.as_target.clone().unwrap_or_else(|| target.to_owned()),
        ))
    }

    /// Renames a (sensor, target) in place, when a rule matches.
    pub fn rename(&self, sensor: &mut String, target: &mut String) {
        if let Some((new_sensor, new_target)) = self.apply(sensor, target) {
            *sensor = new_sensor;
            *target = new_target;
        }
    }

    /// The file the rules came from.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The lines of the rules that match none of `names` (sensor, target pairs): a
    /// misspelt name would otherwise rename nothing unseen.
    #[must_use]
    pub fn unused(&self, names: &[(&str, &str)]) -> Vec<u64> {
        self.rules
            .iter()
            .filter(|((sensor, target), _)| {
                !names
                    .iter()
                    .any(|(s, t)| s == sensor && (target == ANY || t == target))
            })
            .map(|(_, rule)| rule.line)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rule_for_one_target_wins_over_the_sensor_wide_one() {
        let renames = Renames::from_bytes(
            "rename.csv",
            b"sensor,target,as_sensor,as_target\n25-201,*,srch,*\n25-201,3563,srch,T1\nfcr,7,,T2\n",
        )
        .unwrap();
        assert_eq!(
            renames.apply("25-201", "3563"),
            Some(("srch".into(), "T1".into()))
        );
        assert_eq!(renames.apply("25-201", "12"), Some(("srch".into(), "12".into())));
        assert_eq!(renames.apply("fcr", "7"), Some(("fcr".into(), "T2".into())));
        assert_eq!(renames.apply("fcr", "8"), None);
        assert_eq!(
            renames.unused(&[("25-201", "12"), ("25-201", "3563")]),
            vec![4],
            "fcr,7 matched nothing"
        );
    }

    #[test]
    fn bad_rename_files_name_the_place() {
        let error = Renames::from_bytes("r.csv", b"sensor,target,as_sensor\n").unwrap_err();
        assert!(error.to_string().starts_with("r.csv:1:1: "), "{error}");
        let error = Renames::from_bytes("r.csv", b"sensor,target,as_sensor,as_target\n,1,a,b\n").unwrap_err();
        assert!(error.to_string().starts_with("r.csv:2:1: "), "{error}");
        let error = Renames::from_bytes("r.csv", b"sensor,target,as_sensor,as_target\na,1,b,c\na,1,d,e\n")
            .unwrap_err();
        assert!(error.to_string().contains("twice (first on line 2)"), "{error}");
    }
}
