//! Inputs that load but do not fit together, so the numbers would be wrong with no
//! error: a sensors-file row under another name than the tracks' sensor (that sensor
//! is left uncorrected), and attitude or ownship recordings that cover none of the
//! tracks' times (another clock, another day). The CLI refuses them unless told
//! `--allow-unmounted`; the workbench shows them in red above the results.

use std::fmt;

use crate::clock::span_text;
use crate::trial::Trial;

#[derive(Debug, Clone, PartialEq)]
pub enum InputMismatch {
    /// Mounting positions whose names no tracks sensor has, while tracks sensors have
    /// none: the same sensors under other names?
    Mounts {
        unmatched: Vec<String>,
        unmounted: Vec<String>,
    },
    /// A navigation series (`attitude` or `ownship`) that overlaps none of the tracks.
    NavigationOutside {
        what: &'static str,
        span: (f64, f64),
        tracks: (f64, f64),
        epoch_unix_s: Option<i64>,
    },
}

fn names(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl fmt::Display for InputMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputMismatch::Mounts { unmatched, unmounted } => {
                let (position, matches) = if unmatched.len() == 1 {
                    ("mounting position", "matches")
                } else {
                    ("mounting positions", "match")
                };
                let has = if unmounted.len() == 1 { "has" } else { "have" };
                write!(
                    f,
                    "{position} for {} {matches} no sensor; {} {has} none — a rename? (correct the sensors file's names, or rename the tracks' sensors on load: --rename, or Rename… in the workbench; uncorrected, their biases are wrong)",
                    names(unmatched),
                    names(unmounted)
                )
            }
            InputMismatch::NavigationOutside {
                what,
                span,
                tracks,
                epoch_unix_s,
            } => write!(
                f,
                "the {what} series ({}) covers none of the tracks' times ({}): another clock or another day? Every measurement would use its nearest sample",
                span_text(*epoch_unix_s, *span),
                span_text(*epoch_unix_s, *tracks)
            ),
        }
    }
}

/// Every mismatch of `trial`'s inputs, mounting positions first.
#[must_use]
pub fn input_mismatches(trial: &Trial) -> Vec<InputMismatch> {
    let mut out = Vec::new();
    let tracks_sensors = trial.tracks_sensors();
    let unmatched: Vec<String> = trial
        .mounts
        .keys()
        .filter(|name| !tracks_sensors.contains(&name.as_str()))
        .cloned()
        .collect();
    let unmounted: Vec<String> = trial.unmounted_sensors().into_iter().map(str::to_owned).collect();
    if !unmatched.is_empty() && !unmounted.is_empty() {
        out.push(InputMismatch::Mounts { unmatched, unmounted });
    }
    let tracks = trial
        .series
        .iter()
        .filter(|s| tracks_sensors.contains(&s.sensor.as_str()))
        .filter_map(|s| Some((s.samples.first()?.time_s, s.samples.last()?.time_s)))
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)));
    let Some(tracks) = tracks else {
        return out;
    };
    let navigation = [
        (
            "attitude",
            trial
                .attitude
                .first()
                .zip(trial.attitude.last())
                .map(|(a, b)| (a.time_s, b.time_s)),
        ),
        (
            "ownship",
            trial
                .ownship
                .first()
                .zip(trial.ownship.last())
                .map(|(a, b)| (a.time_s, b.time_s)),
        ),
    ];
    for (what, span) in navigation {
        if let Some(span) = span
            && (span.1 < tracks.0 || span.0 > tracks.1)
        {
            out.push(InputMismatch::NavigationOutside {
                what,
                span,
                tracks,
                epoch_unix_s: trial.epoch_unix_s,
            });
        }
    }
    out
}
