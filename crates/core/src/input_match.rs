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
    /// An ownship series that shows the ship under way, and no attitude: every angle
    /// would be taken as if the ship pointed north. Refused unless the user says the
    /// ship was level and north-aligned (`--level-ship`).
    UnderWayWithoutAttitude { speed_mps: f64, course_deg: f64 },
}

/// A ship is under way when its median speed over ground exceeds this (2 knots): a GNSS
/// antenna's noise moves a moored ship by a few metres, well under 1 m/s over
/// [`UNDER_WAY_STEP_S`].
pub const UNDER_WAY_MPS: f64 = 1.0;
/// Speeds over ground are taken between positions at least this far apart in time.
pub const UNDER_WAY_STEP_S: f64 = 30.0;

impl InputMismatch {
    /// Whether `--level-ship` (rather than `--allow-unmounted`) accepts it.
    #[must_use]
    pub fn needs_level_ship(&self) -> bool {
        matches!(self, InputMismatch::UnderWayWithoutAttitude { .. })
    }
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
            InputMismatch::UnderWayWithoutAttitude {
                speed_mps,
                course_deg,
            } => write!(
                f,
                "the ownship moves at {speed_mps:.1} m/s ({:.1} kn) on {course_deg:03.0}° but no attitude file was given: every angle would be taken as if the ship pointed north and lay level. Load the ship's attitude (heading, pitch, roll: a gyro's HDT or PHTRO sentences, or an attitude CSV), or give --level-ship if it truly was level and north-aligned",
                speed_mps / KNOT_MPS
            ),
        }
    }
}

/// One knot in m/s.
const KNOT_MPS: f64 = 1852.0 / 3600.0;

/// The ownship's median speed over ground and its mean course (degrees from north),
/// from positions [`UNDER_WAY_STEP_S`] or more apart; `None` for a span too short to tell.
#[must_use]
pub fn ownship_motion(ownship: &[crate::trial::OwnshipSample]) -> Option<(f64, f64)> {
    const EARTH_RADIUS_M: f64 = 6_371_000.0;
    let mut speeds = Vec::new();
    let (mut east, mut north) = (0.0, 0.0);
    let mut from = ownship.first()?;
    for sample in &ownship[1..] {
        let dt = sample.time_s - from.time_s;
        if dt < UNDER_WAY_STEP_S {
            continue;
        }
        let (a, b) = (from.position, sample.position);
        let latitude = (0.5 * (a.latitude_deg + b.latitude_deg)).to_radians();
        let dn = (b.latitude_deg - a.latitude_deg).to_radians() * EARTH_RADIUS_M;
        let de = crate::geometry::wrap_degrees_180(b.longitude_deg - a.longitude_deg).to_radians()
            * EARTH_RADIUS_M
            * latitude.cos();
        speeds.push(de.hypot(dn) / dt);
        east += de;
        north += dn;
        from = sample;
    }
    let speed = crate::stats::median(&mut speeds)?;
    Some((speed, east.atan2(north).to_degrees().rem_euclid(360.0)))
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
    if trial.attitude.is_empty()
        && let Some((speed_mps, course_deg)) = ownship_motion(&trial.ownship)
        && speed_mps > UNDER_WAY_MPS
    {
        out.push(InputMismatch::UnderWayWithoutAttitude {
            speed_mps,
            course_deg,
        });
    }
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
