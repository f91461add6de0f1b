//! Input that loads and analyses but could give a wrong answer unseen. The product's
//! own checks (the method states no rule for them), warned about in the CLI summary and the
//! workbench: a file without a `target` column, merged tracks, lever arms without
//! attitude, sensors whose targets match none of the reference's.

use std::fmt;

use crate::geometry::{CorrectedTrial, cartesian_from_polar};
use crate::input_match::{InputMismatch, input_mismatches};
use crate::report::Report;
use crate::trial::{LoadNote, Series, Trial};

/// A step between consecutive rows of one series is a jump when the position moves by
/// more than this much …
pub(crate) const JUMP_MIN_M: f64 = 500.0;
/// … faster than this: no aircraft or missile a ship tracks moves at 3 km/s, while two
/// tracks merged into one series alternate between places kilometres apart.
pub(crate) const JUMP_SPEED_MPS: f64 = 3000.0;

/// … and departs from the track's course (the straight line through the two rows
/// before) by more than this many times the track's own scatter: the median of that
/// departure over the track, or over every other row (where two interleaved tracks
/// each follow their own course), whichever is smaller, both as shares of the range. A
/// distant target's angle noise moves it hundreds of metres a row without being a jump.
pub const JUMP_SCATTERS: f64 = 10.0;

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
    /// Sensors without a mounting position while others have one, on a ship whose
    /// attitude is loaded: their rows are used as loaded, neither levelled nor moved
    /// to the reference point.
    UnmountedWithAttitude {
        unmounted: Vec<String>,
        mounted: Vec<String>,
        /// The largest |roll| and |pitch| of the attitude series, degrees.
        roll_deg: f64,
        pitch_deg: f64,
    },
    /// A truth target never nearer than the radar horizon for its height: no sensor on
    /// the ship could have seen it (a wrong truth or ownship file, swapped columns).
    BeyondHorizon {
        sensor: String,
        target: String,
        nearest_m: f64,
        horizon_m: f64,
        height_m: f64,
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
        /// The first jump's departure from the track's course, and the track's own
        /// scatter at that range (see [`JUMP_SCATTERS`]), m; `None` for a track too
        /// short to tell.
        scatter: Option<(f64, f64)>,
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
            TrialWarning::UnmountedWithAttitude {
                unmounted,
                mounted,
                roll_deg,
                pitch_deg,
            } => {
                let quoted = |names: &[String]| {
                    names
                        .iter()
                        .map(|n| format!("`{n}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                write!(
                    f,
                    "{} {} no mounting position while {} {} one, on a ship that rolls up to {roll_deg:.1}° and pitches up to {pitch_deg:.1}°: {} measurements are used as loaded, neither levelled nor moved to the reference point, so {} biases include the lever arm. Add {} row to the sensors file (all zeros if it already reports from the reference point, stabilised)",
                    quoted(unmounted),
                    if unmounted.len() == 1 { "has" } else { "have" },
                    quoted(mounted),
                    if mounted.len() == 1 { "has" } else { "have" },
                    if unmounted.len() == 1 { "its" } else { "their" },
                    if unmounted.len() == 1 { "its" } else { "their" },
                    if unmounted.len() == 1 { "its" } else { "their" },
                )
            }
            TrialWarning::BeyondHorizon {
                sensor,
                target,
                nearest_m,
                horizon_m,
                height_m,
            } => write!(
                f,
                "truth `{sensor}` target `{target}` is never nearer than {:.0} km to the ship, beyond the radar horizon ({:.0} km for a target at {height_m:.0} m): no sensor aboard could have seen it. A wrong truth or ownship file, latitude and longitude swapped, or a wrong unit?",
                nearest_m / 1000.0,
                horizon_m / 1000.0
            ),
            TrialWarning::MergedTrack {
                sensor,
                target,
                jumps,
                time_s,
                step_m,
                dt_s,
                scatter,
            } => {
                let beyond = scatter.map_or_else(String::new, |(off, scale)| {
                    format!(
                        ", {:.0} times the track's own scatter of {scale:.0} m",
                        off / scale.max(f64::MIN_POSITIVE)
                    )
                });
                write!(
                    f,
                    "sensor `{sensor}` target `{target}` jumps {step_m:.0} m in {dt_s:.3} s at t = {time_s:.3} s{beyond} ({jumps} jump{} of more than {JUMP_MIN_M} m at over {JUMP_SPEED_MPS} m/s between consecutive rows): two tracks merged into one? Give each track its own `target` id",
                    if *jumps == 1 { "" } else { "s" }
                )
            }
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
    out.extend(unmounted_with_attitude(trial));
    out.extend(beyond_horizon(corrected));
    // Series are independent, and a day's recording has millions of steps to check.
    let merged: Vec<TrialWarning> = {
        use rayon::prelude::*;
        trial.series.par_iter().filter_map(merged_track).collect()
    };
    out.extend(merged);
    out
}

/// [`TrialWarning::UnmountedWithAttitude`], unless the sensors file's names match no
/// sensor at all (that is the mounting-name mismatch, refused on its own).
fn unmounted_with_attitude(trial: &Trial) -> Option<TrialWarning> {
    if trial.attitude.is_empty() {
        return None;
    }
    let tracks = trial.tracks_sensors();
    if trial.mounts.keys().any(|name| !tracks.contains(&name.as_str())) {
        return None;
    }
    let unmounted: Vec<String> = trial.unmounted_sensors().into_iter().map(str::to_owned).collect();
    let mounted: Vec<String> = tracks
        .iter()
        .filter(|s| trial.mounts.contains_key(**s))
        .map(|s| (*s).to_owned())
        .collect();
    if unmounted.is_empty() || mounted.is_empty() {
        return None;
    }
    let largest = |angle: fn(&crate::trial::AttitudeSample) -> f64| {
        trial.attitude.iter().map(|a| angle(a).abs()).fold(0.0, f64::max)
    };
    Some(TrialWarning::UnmountedWithAttitude {
        unmounted,
        mounted,
        roll_deg: largest(|a| a.roll_deg),
        pitch_deg: largest(|a| a.pitch_deg),
    })
}

/// Earth's mean radius and the standard 4/3 factor of radio refraction: the radar
/// horizon of an antenna h metres high is √(2·k·R·h).
const EARTH_RADIUS_M: f64 = 6_371_000.0;
const REFRACTION_K: f64 = 4.0 / 3.0;
/// Taller than any ship's mast: the horizon is computed for an antenna this far above
/// the ownship antenna's own height, so that only the impossible is warned about.
const ANTENNA_ALLOWANCE_M: f64 = 100.0;

/// [`TrialWarning::BeyondHorizon`] for every truth series that stays beyond it.
fn beyond_horizon(corrected: &CorrectedTrial) -> Vec<TrialWarning> {
    let trial = &corrected.trial;
    let antenna_m = trial
        .ownship
        .iter()
        .map(|s| s.position.height_m)
        .fold(0.0, f64::max)
        + ANTENNA_ALLOWANCE_M;
    let horizon = |height_m: f64| (2.0 * REFRACTION_K * EARTH_RADIUS_M * height_m.max(0.0)).sqrt();
    trial
        .series
        .iter()
        .filter(|s| trial.truth_sensors.contains(&s.sensor))
        .filter_map(|series| {
            let nearest = series
                .samples
                .iter()
                .min_by(|a, b| a.range_m.total_cmp(&b.range_m))?;
            // The ship frame is the antenna's tangent plane: over a sphere, a point
            // `ground` along the plane and `up` above it stands this high above the sea.
            let ground = nearest.range_m * nearest.elevation_rad.cos();
            let up = nearest.range_m * nearest.elevation_rad.sin();
            let height_m =
                ground.hypot(EARTH_RADIUS_M + up) - EARTH_RADIUS_M + antenna_m - ANTENNA_ALLOWANCE_M;
            let horizon_m = horizon(antenna_m) + horizon(height_m);
            (nearest.range_m > horizon_m).then(|| TrialWarning::BeyondHorizon {
                sensor: series.sensor.clone(),
                target: series.target.clone(),
                nearest_m: nearest.range_m,
                horizon_m,
                height_m: height_m.max(0.0),
            })
        })
        .collect()
}

/// The jumps of one series (see [`JUMP_MIN_M`], [`JUMP_SPEED_MPS`], [`JUMP_SCATTERS`]).
fn merged_track(series: &Series) -> Option<TrialWarning> {
    let samples = &series.samples;
    let positions: Vec<[f64; 3]> = samples
        .iter()
        .map(|s| cartesian_from_polar(s.range_m, s.azimuth_rad, s.elevation_rad))
        .collect();
    let distance = |a: [f64; 3], b: [f64; 3]| (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt();
    // How far row `to` lies from the line through rows `before` and `from`, as a share
    // of its range: a sensor's angle noise moves a target by its range times the noise,
    // so one scale serves the whole track, near and far.
    let departure = |before: usize, from: usize, to: usize| {
        let (t0, t1, t2) = (samples[before].time_s, samples[from].time_s, samples[to].time_s);
        let ratio = if t1 > t0 { (t2 - t1) / (t1 - t0) } else { 1.0 };
        let (a, b) = (positions[before], positions[from]);
        let predicted = std::array::from_fn(|k| b[k] + (b[k] - a[k]) * ratio);
        distance(predicted, positions[to]) / samples[to].range_m.abs().max(1.0)
    };
    let n = positions.len();
    let mut each_row: Vec<f64> = (2..n).map(|i| departure(i - 2, i - 1, i)).collect();
    let mut every_other: Vec<f64> = (4..n).map(|i| departure(i - 4, i - 2, i)).collect();
    let scale = match (
        crate::stats::median(&mut each_row),
        crate::stats::median(&mut every_other),
    ) {
        (Some(a), Some(b)) => Some(a.min(b)),
        _ => None,
    };
    // The first jump's time, step and time step, and its scatter.
    let mut first: Option<(f64, f64, f64)> = None;
    let mut first_scatter: Option<(f64, f64)> = None;
    let mut jumps = 0;
    for i in 1..n {
        let step_m = distance(positions[i - 1], positions[i]);
        let dt_s = samples[i].time_s - samples[i - 1].time_s;
        if !(step_m > JUMP_MIN_M && step_m > JUMP_SPEED_MPS * dt_s) {
            continue;
        }
        let scatter = match scale {
            Some(scale) if i >= 2 => {
                let off = departure(i - 2, i - 1, i);
                if off <= JUMP_SCATTERS * scale {
                    continue;
                }
                // In metres at this row's range, for the message.
                let range = samples[i].range_m.abs().max(1.0);
                Some((off * range, scale * range))
            }
            _ => None,
        };
        jumps += 1;
        if first.is_none() {
            first = Some((samples[i].time_s, step_m, dt_s));
            first_scatter = scatter;
        }
    }
    let (time_s, step_m, dt_s) = first?;
    let scatter = first_scatter;
    Some(TrialWarning::MergedTrack {
        sensor: series.sensor.clone(),
        target: series.target.clone(),
        jumps,
        time_s,
        step_m,
        dt_s,
        scatter,
    })
}

/// A sensor's spans and the reference's, for the same target ids, lie apart: the
/// offset between them (the sensor's start less the reference's, seconds) and the
/// targets. `None` when no target id matches or the spans overlap.
fn time_offset(trial: &Trial, sensor: &str, reference: &str) -> Option<(f64, Vec<String>)> {
    let span = |series: &Series| Some((series.samples.first()?.time_s, series.samples.last()?.time_s));
    let mut offsets = Vec::new();
    let mut targets = Vec::new();
    for own in trial.series.iter().filter(|s| s.sensor == sensor) {
        let Some(theirs) = trial
            .series
            .iter()
            .find(|s| s.sensor == reference && s.target == own.target)
        else {
            continue;
        };
        let (Some(a), Some(b)) = (span(own), span(theirs)) else {
            continue;
        };
        if a.1 < b.0 || a.0 > b.1 {
            offsets.push(a.0 - b.0);
            targets.push(own.target.clone());
        }
    }
    let offset = crate::stats::median(&mut offsets)?;
    Some((offset, targets))
}

/// What an offset between clocks most likely is: whole hours are a UTC offset, whole
/// days a date, GPS − UTC a GNSS logger's clock.
fn offset_cause(offset_s: f64) -> &'static str {
    let magnitude = offset_s.abs();
    let near = |unit: f64, tolerance: f64| {
        let whole = (magnitude / unit).round();
        whole >= 1.0 && (magnitude - whole * unit).abs() <= tolerance
    };
    if near(86_400.0, 1800.0) {
        "a wrong date (--date, or the profile's `date`)?"
    } else if near(3600.0, 300.0) {
        "a wrong UTC offset (the profile's `utc_offset`) or time zone?"
    } else if (magnitude - crate::plausibility::GPS_MINUS_UTC_S).abs() <= 2.0 {
        "GPS time labelled UTC (GPS runs 18 s ahead since 2017)?"
    } else {
        "another clock, or another day's file?"
    }
}

/// Why `sensor` has no results row: its times lie apart from the reference's for the
/// same targets (with the offset and its likely cause), or its target ids match none of
/// the reference's.
#[must_use]
pub fn uncovered_reason(trial: &Trial, sensor: &str, reference: &str) -> String {
    if let Some((offset, targets)) = time_offset(trial, sensor, reference) {
        return format!(
            "its times lie {} {} the reference's for the same target{} (`{}`): {}",
            crate::plausibility::seconds_text(offset),
            if offset < 0.0 { "before" } else { "after" },
            if targets.len() == 1 { "" } else { "s" },
            targets.join("`, `"),
            offset_cause(offset)
        );
    }
    format!(
        "its targets {} match none of the reference's ({}): to join ids that name the same target, rename them on load (--rename, or Rename… in the workbench)",
        targets_of(trial, sensor),
        targets_of(trial, reference)
    )
}

fn targets_of(trial: &Trial, sensor: &str) -> String {
    let names: Vec<&str> = trial
        .series
        .iter()
        .filter(|s| s.sensor == sensor)
        .map(|s| s.target.as_str())
        .collect();
    format!("`{}`", names.join("`, `"))
}

/// Why some sensors have no results row, each with its reason ([`uncovered_reason`]).
/// `None` when every sensor is covered.
#[must_use]
pub(crate) fn coverage_warning(trial: &Trial, report: &Report) -> Option<String> {
    if report.uncovered.is_empty() {
        return None;
    }
    let sensors: Vec<String> = report
        .uncovered
        .iter()
        .map(|s| format!("`{s}`: {}", uncovered_reason(trial, s, &report.reference)))
        .collect();
    Some(format!(
        "no window of the reference `{}` covers any measurement of {} (a sensor is compared only on targets whose id matches a reference target, inside the reference's windows) — {}",
        report.reference,
        if sensors.len() == 1 {
            "one sensor"
        } else {
            "these sensors"
        },
        sensors.join("; ")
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

#[cfg(test)]
mod jump_scale_tests {
    use super::*;
    use crate::trial::Sample;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    /// A target flying away at 250 m/s from `range_m`, every 0.1 s, with 5 m of range
    /// noise and `angle_noise_deg` in azimuth and elevation (seeded).
    fn noisy_track(range_m: f64, angle_noise_deg: f64, rows: u32) -> Series {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let range_noise = Normal::new(0.0, 5.0).unwrap();
        let angle_noise = Normal::new(0.0, angle_noise_deg.to_radians()).unwrap();
        Series {
            sensor: "fcr".into(),
            target: "T1".into(),
            samples: (0..rows)
                .map(|i| {
                    let t = 0.1 * f64::from(i);
                    Sample {
                        time_s: t,
                        range_m: range_m + 250.0 * t + range_noise.sample(&mut rng),
                        azimuth_rad: 0.7 + angle_noise.sample(&mut rng),
                        elevation_rad: 0.05 + angle_noise.sample(&mut rng),
                        range_rate_mps: f64::NAN,
                    }
                })
                .collect(),
        }
    }

    #[test]
    fn angle_noise_at_a_hundred_kilometres_is_no_jump() {
        // 0.1° at 100 km is 175 m a row on each axis: steps beyond 500 m at 5 km/s occur,
        // and were warned about before the scatter was taken into account.
        let far = noisy_track(100_000.0, 0.1, 3000);
        let steps_over_500 = far
            .samples
            .windows(2)
            .filter(|p| {
                let a = cartesian_from_polar(p[0].range_m, p[0].azimuth_rad, p[0].elevation_rad);
                let b = cartesian_from_polar(p[1].range_m, p[1].azimuth_rad, p[1].elevation_rad);
                (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt() > JUMP_MIN_M
            })
            .count();
        assert!(steps_over_500 > 0, "the noise alone makes steps beyond 500 m");
        assert_eq!(merged_track(&far), None);
    }

    #[test]
    fn a_track_that_switches_to_another_target_jumps_beyond_its_scatter() {
        // From 20 km out with 0.05° of noise (30 m a row at 33 km), the track takes
        // another target's plots 3 km further from row 500 on.
        let mut switched = noisy_track(20_000.0, 0.05, 1000);
        for sample in &mut switched.samples[500..] {
            sample.range_m += 3000.0;
        }
        let Some(TrialWarning::MergedTrack {
            jumps,
            time_s,
            scatter: Some((off, scale)),
            ..
        }) = merged_track(&switched)
        else {
            panic!("the switch is not found");
        };
        // One jump: the rows after it follow their own course again.
        assert_eq!(jumps, 1);
        assert!((time_s - 50.0).abs() < 1e-9, "{time_s}");
        // The departure is the 3 km of the switch; the scatter that of the noise.
        assert!((off - 3000.0).abs() < 100.0, "{off}");
        assert!(off / scale > JUMP_SCATTERS, "{off} m against {scale} m");
    }
}
