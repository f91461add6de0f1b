//! Input that loads and analyses but could give a wrong answer unseen. The product's
//! own checks (the method states no rule for them), warned about in the CLI summary and the
//! workbench: a file without a `target` column, merged tracks, lever arms without
//! attitude, sensors whose targets match none of the reference's.

use std::fmt;

use crate::geometry::{CorrectedTrial, cartesian_from_polar};
use crate::input_match::{InputMismatch, input_mismatches};
use crate::report::Report;
use crate::trial::{LoadNote, Sample, Series, Trial};

/// A step between consecutive rows of one series is a jump when the position moves by
/// more than this much …
pub(crate) const JUMP_MIN_M: f64 = 500.0;
/// … faster than this: no aircraft or missile a ship tracks moves at 3 km/s, while two
/// tracks merged into one series alternate between places kilometres apart.
pub(crate) const JUMP_SPEED_MPS: f64 = 3000.0;

/// Something the user must be told about a trial that loaded.
#[derive(Debug, Clone, PartialEq)]
pub enum TrialWarning {
    Load(LoadNote),
    /// Inputs that do not fit together (names, clocks): refused by the CLI unless
    /// allowed, shown in red by the workbench.
    Mismatch(InputMismatch),
    /// No attitude file but mounting positions: the ship is taken level, heading 0.
    LeverArmsWithoutAttitude {
        sensors: usize,
    },
    /// Measurements outside the attitude series' span: the nearest sample was used.
    OutsideAttitude {
        measurements: usize,
    },
    /// A (sensor, target) series that jumps between consecutive rows (two tracks merged
    /// into one?): the first jump and how many there are.
    MergedTrack {
        sensor: String,
        target: String,
        jumps: usize,
        time_s: f64,
        step_m: f64,
        dt_s: f64,
    },
}

impl fmt::Display for TrialWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrialWarning::Load(note) => write!(f, "{note}"),
            TrialWarning::Mismatch(mismatch) => write!(f, "{mismatch}"),
            TrialWarning::LeverArmsWithoutAttitude { sensors } => write!(
                f,
                "no attitude: level ship, heading 0; {sensors} sensor{} {} lever arms (load the ship's attitude file to correct for roll, pitch and heading)",
                if *sensors == 1 { "" } else { "s" },
                if *sensors == 1 { "has" } else { "have" }
            ),
            TrialWarning::OutsideAttitude { measurements } => write!(
                f,
                "{measurements} measurements lie outside the attitude series; the nearest attitude sample was used"
            ),
            TrialWarning::MergedTrack {
                sensor,
                target,
                jumps,
                time_s,
                step_m,
                dt_s,
            } => write!(
                f,
                "sensor `{sensor}` target `{target}` jumps {step_m:.0} m in {dt_s:.3} s at t = {time_s:.3} s ({jumps} jump{} of more than {JUMP_MIN_M} m at over {JUMP_SPEED_MPS} m/s between consecutive rows): two tracks merged into one? Give each track its own `target` id",
                if *jumps == 1 { "" } else { "s" }
            ),
        }
    }
}

/// Every warning about a corrected trial, in a stable order: mismatched inputs, load
/// notes, attitude, merged tracks.
#[must_use]
pub fn trial_warnings(corrected: &CorrectedTrial) -> Vec<TrialWarning> {
    let trial = &corrected.trial;
    let mut out: Vec<TrialWarning> = input_mismatches(trial)
        .into_iter()
        .map(TrialWarning::Mismatch)
        .collect();
    out.extend(trial.notes.iter().cloned().map(TrialWarning::Load));
    if corrected.outside_attitude > 0 {
        out.push(TrialWarning::OutsideAttitude {
            measurements: corrected.outside_attitude,
        });
    }
    if trial.attitude.is_empty() {
        let sensors = trial
            .sensors()
            .into_iter()
            .filter(|s| trial.mounts.get(*s).is_some_and(|m| m.iter().any(|v| *v != 0.0)))
            .count();
        if sensors > 0 {
            out.push(TrialWarning::LeverArmsWithoutAttitude { sensors });
        }
    }
    // Series are independent, and a day's recording has millions of steps to check.
    let merged: Vec<TrialWarning> = {
        use rayon::prelude::*;
        trial.series.par_iter().filter_map(merged_track).collect()
    };
    out.extend(merged);
    out
}

/// The jumps of one series (see [`JUMP_MIN_M`], [`JUMP_SPEED_MPS`]).
fn merged_track(series: &Series) -> Option<TrialWarning> {
    let mut first: Option<(f64, f64, f64)> = None;
    let mut jumps = 0;
    let position = |s: &Sample| cartesian_from_polar(s.range_m, s.azimuth_rad, s.elevation_rad);
    let mut b = series.samples.first().map(position).unwrap_or_default();
    for pair in series.samples.windows(2) {
        // Each position once: it is the next pair's start.
        let a = b;
        b = position(&pair[1]);
        let step_m = (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt();
        let dt_s = pair[1].time_s - pair[0].time_s;
        if step_m > JUMP_MIN_M && step_m > JUMP_SPEED_MPS * dt_s {
            jumps += 1;
            first.get_or_insert((pair[1].time_s, step_m, dt_s));
        }
    }
    let (time_s, step_m, dt_s) = first?;
    Some(TrialWarning::MergedTrack {
        sensor: series.sensor.clone(),
        target: series.target.clone(),
        jumps,
        time_s,
        step_m,
        dt_s,
    })
}

/// Why some sensors have no results row: their targets and the reference's, and that
/// ids must match. `None` when every sensor is covered.
#[must_use]
pub(crate) fn coverage_warning(trial: &Trial, report: &Report) -> Option<String> {
    if report.uncovered.is_empty() {
        return None;
    }
    let targets_of = |sensor: &str| -> String {
        let names: Vec<&str> = trial
            .series
            .iter()
            .filter(|s| s.sensor == sensor)
            .map(|s| s.target.as_str())
            .collect();
        format!("`{}`", names.join("`, `"))
    };
    let sensors: Vec<String> = report
        .uncovered
        .iter()
        .map(|s| format!("`{s}` (targets {})", targets_of(s)))
        .collect();
    Some(format!(
        "no window covers any measurement of {}; the reference `{}` has targets {}. A sensor is compared only on targets whose id matches a reference target and only inside the reference's windows; to join ids that name the same target, rename them on load (--rename, or Rename… in the workbench)",
        sensors.join(", "),
        report.reference,
        targets_of(&report.reference)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::within;
    use crate::trial::Sample;

    fn series(points: &[(f64, f64)]) -> Series {
        Series {
            sensor: "radar".into(),
            target: "1".into(),
            samples: points
                .iter()
                .map(|&(time_s, range_m)| Sample {
                    time_s,
                    range_m,
                    azimuth_rad: 0.5,
                    elevation_rad: 0.02,
                    range_rate_mps: f64::NAN,
                })
                .collect(),
        }
    }

    #[test]
    fn two_interleaved_tracks_jump_and_one_fast_track_does_not() {
        // Two targets 2.4 km apart in range, rows alternating every 0.5 s.
        let merged: Vec<(f64, f64)> = (0..20)
            .map(|i| {
                (
                    0.5 * f64::from(i),
                    if i % 2 == 0 { 10_000.0 } else { 12_400.0 } + 100.0 * f64::from(i),
                )
            })
            .collect();
        let Some(TrialWarning::MergedTrack {
            jumps,
            time_s,
            step_m,
            ..
        }) = merged_track(&series(&merged))
        else {
            panic!("merged track not found");
        };
        assert_eq!((jumps, time_s), (19, 0.5));
        assert!(within(step_m, 2500.0, 1e-6), "{step_m}");
        // 1 km/s closing with 30 m noise at 10 Hz: steps of about 100 m, no jump.
        let fast: Vec<(f64, f64)> = (0..200)
            .map(|i| {
                (
                    0.1 * f64::from(i),
                    30_000.0 - 100.0 * f64::from(i) + 30.0 * f64::from(i % 3) - 30.0,
                )
            })
            .collect();
        assert_eq!(merged_track(&series(&fast)), None);
    }
}
