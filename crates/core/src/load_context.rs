//! What the user told a load beside its files: the trial's name, the date given for
//! times of day, the import profiles and the renames. The summary and the report show
//! it with the mounting positions the trial used, so a table can be traced to exactly
//! what produced it.

use crate::clock::date_text;
use crate::trial::Trial;

#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LoadContext {
    /// The trial's name: given, a session's, or the first input's folder.
    pub trial: String,
    /// `--date` or the workbench's date field, days since 1970.
    pub date_days: Option<i64>,
    /// The import profiles' names.
    pub profiles: Vec<String>,
    /// The rename file.
    pub rename_file: Option<String>,
}

/// A mounting position as the summary writes it: `(0, 18, 25) m`.
fn position(m: &[f64; 3]) -> String {
    format!("({}, {}, {}) m", m[0], m[1], m[2])
}

impl LoadContext {
    /// (label, value) rows, in the order the summary and the report show them.
    #[must_use]
    pub fn rows(&self, trial: &Trial) -> Vec<(&'static str, String)> {
        let or_none = |items: Vec<String>| {
            if items.is_empty() {
                "none".to_owned()
            } else {
                items.join(", ")
            }
        };
        let mut mounts: Vec<String> = trial
            .mounts
            .iter()
            .map(|(sensor, m)| format!("{sensor} {}", position(m)))
            .collect();
        if let Some(antenna) = &trial.antenna_mount {
            mounts.push(format!("GNSS antenna {}", position(antenna)));
        }
        let unmounted = trial.unmounted_sensors();
        if !unmounted.is_empty() {
            mounts.push(format!("none for {} (used as loaded)", unmounted.join(", ")));
        }
        vec![
            ("trial", self.trial.clone()),
            (
                "date of times of day",
                self.date_days.map_or_else(|| "none given".to_owned(), date_text),
            ),
            (
                "import profiles",
                or_none(self.profiles.iter().map(|p| format!("`{p}`")).collect()),
            ),
            (
                "renames",
                self.rename_file.clone().unwrap_or_else(|| "none".to_owned()),
            ),
            ("mounting positions", or_none(mounts)),
        ]
    }
}
