//! Results that compute but should not be signed as they are: checks made after the
//! fit and before anyone reads a verdict (the product's own, described in
//! `docs/method.md`, "Plausibility checks"). A sensor's clock off against the
//! reference's, every sensor's clock off by the same amount (the reference on another
//! clock), and a reference that every sensor disagrees with by far more than their
//! scatter. Each is a warning: the numbers are still shown.

use std::fmt;

use crate::error_model::{SensorErrorModel, Term};
use crate::quantity::Parameter;
use crate::report::Report;
use crate::stats::Verdict;

/// A time bias changes a verdict when it moves a parameter's mean residual by more than
/// this many of the table's standard errors of the bias …
pub(crate) const TIME_BIAS_SHIFT_SE: f64 = 2.0;
/// … or widens its scatter by at least this share of the sensor's own (the error
/// model's s_p): the table's precision is then at least 12 % too large.
pub(crate) const TIME_BIAS_SPREAD_SHARE: f64 = 0.5;
/// Two sensors' time biases are the same when they differ by at most this many of
/// their combined standard errors …
const SAME_TIME_BIAS_SE: f64 = 3.0;
/// … plus this share of their mean: at a bias of seconds the model's linear terms are
/// only approximate, and each sensor's geometry then bends its estimate differently.
const SAME_TIME_BIAS_SHARE: f64 = 0.1;
/// Biases of one sign are gross when every sensor's is more than this many of its
/// precisions (two sensors or more) …
const GROSS_BIAS_PRECISIONS: f64 = 10.0;
/// … or when every sensor's is beyond what any fielded radar or tracker is off by (m
/// for range, degrees for angles), however large its scatter: a reference in the wrong
/// unit or from the wrong file also scatters the residuals.
const GROSS_RANGE_M: f64 = 1000.0;
const GROSS_ANGLE_DEG: f64 = 5.0;

/// A reference window whose track comes this close to the zenith (degrees) is named:
/// near the zenith the azimuth of a target passing overhead turns at up to v/(r·cos φ)
/// rad/s, which a low-order polynomial over 40 points cannot follow.
pub const ZENITH_NOTICE_DEG: f64 = 10.0;

/// GPS time runs this far ahead of UTC (since 1 January 2017).
pub const GPS_MINUS_UTC_S: f64 = 18.0;

/// One implausible result.
#[derive(Debug, Clone, PartialEq)]
pub enum Implausible {
    /// A sensor's time stamps are off against the reference's by enough to move one of
    /// its verdicts.
    SensorTimeBias {
        sensor: String,
        tau_s: f64,
        half_width_s: f64,
        /// The parameters whose bias or precision it moves.
        moved: Vec<Parameter>,
        /// Robust statistics were on: gross errors are not what it is.
        robust: bool,
    },
    /// Every sensor shows the same time bias: the reference is on another clock.
    ReferenceClock {
        reference: String,
        truth: bool,
        /// (sensor, τ, 95 % half-width) for each sensor.
        sensors: Vec<(String, f64, f64)>,
    },
    /// A reference track that passes near the zenith: its azimuth turns faster than a
    /// polynomial over the window can follow, so those windows' fits and every
    /// sensor's azimuth residuals there are poor.
    NearZenith {
        reference: String,
        target: String,
        /// The window numbers that reach within [`ZENITH_NOTICE_DEG`] of the zenith.
        windows: Vec<usize>,
        peak_elevation_deg: f64,
        peak_azimuth_rate_deg_s: f64,
    },
    /// Every sensor disagrees with the reference in one direction by far more than its
    /// scatter, or by more than any sensor could (a wrong unit, column or file).
    GrossDisagreement {
        reference: String,
        parameter: Parameter,
        /// (sensor, bias, precision).
        sensors: Vec<(String, f64, f64)>,
    },
}

impl Implausible {
    /// The sensor a warning is about, when it is about one (shown beside its verdicts).
    #[must_use]
    pub fn sensor(&self) -> Option<&str> {
        match self {
            Implausible::SensorTimeBias { sensor, .. } => Some(sensor),
            _ => None,
        }
    }
}

/// An offset in seconds as a person reads it: "0.250 s" below 10 s (a clock's
/// latency), else as [`crate::clock::duration_text`] writes it ("17.1 s", "1 h 00 m").
#[must_use]
pub fn seconds_text(seconds: f64) -> String {
    let magnitude = seconds.abs();
    if magnitude < 10.0 {
        format!("{magnitude:.3} s")
    } else {
        crate::clock::duration_text(magnitude)
    }
}

impl fmt::Display for Implausible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Implausible::SensorTimeBias {
                sensor,
                tau_s,
                half_width_s,
                moved,
                robust,
            } => {
                let moved: Vec<&str> = moved.iter().map(|p| p.name()).collect();
                let direction = if *tau_s < 0.0 {
                    "early against"
                } else {
                    "late against"
                };
                let outliers = if *robust {
                    ""
                } else {
                    " (gross errors in either track can mimic a small one: robust statistics, --robust, leave them out)"
                };
                write!(
                    f,
                    "`{sensor}`: time bias {tau_s:.3} ± {half_width_s:.3} s (its time stamps run {} {direction} the reference's): the table's {} bias and precision include its effect; see the error model (--error-model, or the Error model view), and check the sensor's clock and latency{outliers}",
                    seconds_text(*tau_s),
                    moved.join(", ")
                )
            }
            Implausible::ReferenceClock {
                reference,
                truth,
                sensors,
            } => {
                let each: Vec<String> = sensors
                    .iter()
                    .map(|(s, tau, half)| format!("`{s}` {tau:.3} ± {half:.3} s"))
                    .collect();
                write!(
                    f,
                    "every sensor shows the same time bias against the reference `{reference}` ({}): the reference is likely on another clock than the sensors{}; every bias and precision in the table includes its effect. Correct the reference's times and analyse again",
                    each.join(", "),
                    if *truth {
                        " (a GNSS logger writing GPS time, which runs 18 s ahead of UTC since 2017, or a wrong UTC offset in its profile)"
                    } else {
                        " (a wrong UTC offset, or a clock not synchronised)"
                    }
                )
            }
            Implausible::NearZenith {
                target,
                windows,
                peak_elevation_deg,
                peak_azimuth_rate_deg_s,
                ..
            } => {
                let numbers: Vec<String> = windows.iter().map(usize::to_string).collect();
                write!(
                    f,
                    "`{target}` (peak elevation {peak_elevation_deg:.1}°, azimuth turning at up to {peak_azimuth_rate_deg_s:.0}°/s; window{} {})",
                    if windows.len() == 1 { "" } else { "s" },
                    numbers.join(", ")
                )
            }
            Implausible::GrossDisagreement {
                reference,
                parameter,
                sensors,
            } => {
                let unit = parameter.unit();
                let decimals = if *parameter == Parameter::Range { 1 } else { 4 };
                let each: Vec<String> = sensors
                    .iter()
                    .map(|(s, bias, precision)| {
                        format!(
                            "`{s}` bias {bias:.decimals$} {unit}, precision {precision:.decimals$} {unit}"
                        )
                    })
                    .collect();
                let who = if sensors.len() == 1 {
                    "the sensor disagrees"
                } else {
                    "every sensor disagrees"
                };
                let how = if sensors
                    .iter()
                    .all(|(_, bias, precision)| bias.abs() > GROSS_BIAS_PRECISIONS * precision)
                {
                    "in one direction, by far more than its own scatter"
                } else {
                    "in one direction, by more than any sensor is off"
                };
                write!(
                    f,
                    "{who} with the reference `{reference}` in {} {how} ({}): a wrong unit, a wrong column or a wrong file for the reference (or its ship position and heading)? Check it before reading these verdicts",
                    parameter.name(),
                    each.join("; ")
                )
            }
        }
    }
}

/// Every warning of the plausibility checks on `report` (docs/method.md, "Plausibility
/// checks"), as the user reads them: a ship under way without attitude, an unmounted
/// sensor beside mounted ones, a truth beyond the horizon, the implausible results, and
/// sensors whose times lie apart from the reference's. What `boresight validate` counts
/// on trials with none of these mistakes.
#[must_use]
pub fn plausibility_warnings(
    corrected: &crate::geometry::CorrectedTrial,
    report: &Report,
    models: &[SensorErrorModel],
) -> Vec<String> {
    use crate::checks::TrialWarning;
    let trial = &corrected.trial;
    let mut out: Vec<String> = crate::input_match::input_mismatches(trial)
        .iter()
        .filter(|m| m.needs_level_ship())
        .map(ToString::to_string)
        .collect();
    out.extend(
        crate::checks::trial_warnings(corrected)
            .iter()
            .filter(|w| {
                matches!(
                    w,
                    TrialWarning::UnmountedWithAttitude { .. } | TrialWarning::BeyondHorizon { .. }
                )
            })
            .map(ToString::to_string),
    );
    let truth = trial.truth_sensors.contains(&report.reference);
    out.extend(
        implausible_results(report, models, truth)
            .iter()
            .map(ToString::to_string),
    );
    out.extend(
        report
            .uncovered
            .iter()
            .map(|s| crate::checks::uncovered_reason(trial, s, &report.reference))
            .filter(|why| why.starts_with("its times lie")),
    );
    out
}

/// Every implausible result of `report`, with its sensors' error `models` (empty when
/// they were not computed: the time-bias checks then say nothing).
#[must_use]
pub fn implausible_results(
    report: &Report,
    models: &[SensorErrorModel],
    reference_is_truth: bool,
) -> Vec<Implausible> {
    let mut out = gross_disagreements(report);
    // Against a reference that far off, the error model's linear terms mean nothing;
    // and a reference fit that fails its own checks puts its errors into the model's
    // regressors (a fit that cannot follow a target's azimuth near the zenith looks
    // like a time bias), so that failure is what the user is told first. The
    // calibrated check (Anderson–Darling) judges it: the paper's K-S and chi-square
    // fail one clean trial in twenty by design.
    let fit_fails = match &report.truth_fit {
        Some(truth) => !truth.adequate,
        None => !report.calibrated_validity.valid,
    };
    if !out.is_empty() || fit_fails {
        return out;
    }
    let biased: Vec<(&SensorErrorModel, f64, f64)> = models
        .iter()
        .filter_map(|m| {
            let estimate = m.fit.as_ref()?.term(Term::TimeBias)?;
            let test = estimate.test?;
            (estimate.verdict == Verdict::Biased).then_some((
                m,
                estimate.value,
                test.ci95_high - estimate.value,
            ))
        })
        .collect();
    let estimated = models
        .iter()
        .filter(|m| m.fit.as_ref().and_then(|f| f.term(Term::TimeBias)).is_some())
        .count();
    if biased.len() >= 2 && biased.len() == estimated && all_same(&biased) {
        out.push(Implausible::ReferenceClock {
            reference: report.reference.clone(),
            truth: reference_is_truth,
            sensors: biased
                .iter()
                .map(|(m, tau, half)| (m.sensor.clone(), *tau, *half))
                .collect(),
        });
    } else {
        out.extend(
            biased
                .iter()
                .filter_map(|&(model, tau, half)| sensor_time_bias(report, model, tau, half)),
        );
    }
    out
}

/// [`Implausible::NearZenith`], one per reference target that comes within
/// [`ZENITH_NOTICE_DEG`] of the zenith in some window, in target order. The azimuth
/// rate is the largest between consecutive reference points of those windows (its
/// step wrapped into (−180°, 180°]).
#[must_use]
pub fn near_zenith(corrected: &crate::geometry::CorrectedTrial, report: &Report) -> Vec<Implausible> {
    let mut out: Vec<Implausible> = Vec::new();
    for w in &report.windows {
        let window = &w.window;
        let Some(series) = corrected.series_of(&report.reference, &window.target) else {
            continue;
        };
        let Some(points) = series.samples.get(window.first..=window.last) else {
            continue;
        };
        let peak = points
            .iter()
            .map(|p| p.elevation_rad.to_degrees())
            .filter(|e| e.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        if peak < 90.0 - ZENITH_NOTICE_DEG {
            continue;
        }
        let rate = points
            .windows(2)
            .filter(|pair| pair[1].time_s > pair[0].time_s)
            .map(|pair| {
                let step = crate::geometry::wrap_degrees_180(
                    (pair[1].azimuth_rad - pair[0].azimuth_rad).to_degrees(),
                );
                step.abs() / (pair[1].time_s - pair[0].time_s)
            })
            .fold(0.0, f64::max);
        let same_target = out.iter_mut().find_map(|i| match i {
            Implausible::NearZenith {
                target,
                windows,
                peak_elevation_deg,
                peak_azimuth_rate_deg_s,
                ..
            } if *target == window.target => Some((windows, peak_elevation_deg, peak_azimuth_rate_deg_s)),
            _ => None,
        });
        match same_target {
            Some((windows, elevation, azimuth_rate)) => {
                windows.push(window.number);
                *elevation = elevation.max(peak);
                *azimuth_rate = azimuth_rate.max(rate);
            }
            None => out.push(Implausible::NearZenith {
                reference: report.reference.clone(),
                target: window.target.clone(),
                windows: vec![window.number],
                peak_elevation_deg: peak,
                peak_azimuth_rate_deg_s: rate,
            }),
        }
    }
    out
}

/// The one warning for every [`Implausible::NearZenith`]: which targets, where, why
/// the fit fails there, and what to do. `None` when no target comes near the zenith.
#[must_use]
pub fn near_zenith_text(targets: &[Implausible]) -> Option<String> {
    let reference = targets.iter().find_map(|t| match t {
        Implausible::NearZenith { reference, .. } => Some(reference),
        _ => None,
    })?;
    let each: Vec<String> = targets.iter().map(ToString::to_string).collect();
    Some(format!(
        "{} target{} of the reference `{reference}` {} within {ZENITH_NOTICE_DEG}° of the zenith: {}. The azimuth turns there faster than a polynomial over a window can follow, so those windows' fits and every sensor's azimuth residuals in them are poor: leave those windows out (Manual windows), shorten the windows, or use robust statistics",
        targets.len(),
        if targets.len() == 1 { "" } else { "s" },
        if targets.len() == 1 { "passes" } else { "pass" },
        each.join("; ")
    ))
}

/// Whether every pair of time biases is the same (see [`SAME_TIME_BIAS_SE`]).
fn all_same(biased: &[(&SensorErrorModel, f64, f64)]) -> bool {
    let se = |m: &SensorErrorModel| {
        m.fit
            .as_ref()
            .and_then(|f| f.term(Term::TimeBias))
            .and_then(|e| e.test)
            .map_or(0.0, |t| t.std_error)
    };
    biased.iter().enumerate().all(|(i, &(a, tau_a, _))| {
        biased[i + 1..].iter().all(|&(b, tau_b, _)| {
            let tolerance =
                SAME_TIME_BIAS_SE * se(a).hypot(se(b)) + SAME_TIME_BIAS_SHARE * 0.5 * (tau_a + tau_b).abs();
            tau_a.signum() == tau_b.signum() && (tau_a - tau_b).abs() <= tolerance
        })
    })
}

/// The parameters whose verdict a sensor's time bias `tau` moves, if any.
fn sensor_time_bias(report: &Report, model: &SensorErrorModel, tau: f64, half: f64) -> Option<Implausible> {
    let fit = model.fit.as_ref()?;
    let stats = report.sensors.iter().find(|s| s.sensor == model.sensor)?;
    let calibrated = report.calibrated_of(&model.sensor);
    let moved: Vec<Parameter> = Parameter::ALL
        .into_iter()
        .filter(|&p| {
            let (Some(regressor), Some(own_sd), Some(summary)) = (
                fit.time_bias_regressors[p as usize],
                fit.sigma[p as usize],
                stats.param(p).summary,
            ) else {
                return false;
            };
            let se = calibrated
                .and_then(|c| c.param(p).test)
                .map_or(summary.std_error, |t| t.std_error);
            (tau * regressor.mean).abs() > TIME_BIAS_SHIFT_SE * se
                || (tau * regressor.sd).abs() >= TIME_BIAS_SPREAD_SHARE * own_sd
        })
        .collect();
    (!moved.is_empty()).then(|| Implausible::SensorTimeBias {
        sensor: model.sensor.clone(),
        tau_s: tau,
        half_width_s: half,
        moved,
        robust: report.settings.robust,
    })
}

/// Per parameter: every sensor's bias of one sign, and either beyond
/// [`GROSS_BIAS_PRECISIONS`] precisions for two sensors or more, or beyond what any
/// sensor could be off by ([`GROSS_RANGE_M`], [`GROSS_ANGLE_DEG`]).
fn gross_disagreements(report: &Report) -> Vec<Implausible> {
    let mut out = Vec::new();
    for p in Parameter::ALL {
        let sensors: Vec<(String, f64, f64)> = report
            .sensors
            .iter()
            .skip(1)
            .filter_map(|s| {
                s.param(p)
                    .summary
                    .map(|sum| (s.sensor.clone(), sum.bias, sum.precision))
            })
            .collect();
        if sensors.is_empty() {
            continue;
        }
        let absolute = match p {
            Parameter::Range => GROSS_RANGE_M,
            Parameter::Azimuth | Parameter::Elevation => GROSS_ANGLE_DEG,
        };
        let one_sign = sensors.iter().all(|s| s.1 > 0.0) || sensors.iter().all(|s| s.1 < 0.0);
        let far = sensors
            .iter()
            .all(|&(_, bias, precision)| bias.abs() > GROSS_BIAS_PRECISIONS * precision);
        let beyond_any = sensors.iter().all(|&(_, bias, _)| bias.abs() > absolute);
        if one_sign && ((far && sensors.len() >= 2) || beyond_any) {
            out.push(Implausible::GrossDisagreement {
                reference: report.reference.clone(),
                parameter: p,
                sensors,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trial::{Sample, Series, Trial};

    /// A target flying straight at 200 m/s and 3 km height over a point `offset_m` east
    /// of the ship, seen every 0.25 s by `sensor` with a small deterministic scatter (a
    /// noise-free track leaves the fit no residual to judge).
    fn overflight(sensor: &str, target: &str, offset_m: f64) -> Series {
        let samples = (0..400)
            .map(|i| {
                let t = 0.25 * f64::from(i);
                let north = -10_000.0 + 200.0 * t;
                let (r, azimuth, elevation) =
                    crate::geometry::polar_from_cartesian([offset_m, 3000.0, north]);
                let wiggle = (1.7 * f64::from(i)).sin();
                Sample {
                    time_s: t,
                    range_m: r + 2.0 * wiggle,
                    azimuth_rad: azimuth + 1e-5 * (2.3 * f64::from(i)).sin(),
                    elevation_rad: elevation + 1e-5 * wiggle,
                    range_rate_mps: f64::NAN,
                }
            })
            .collect();
        Series {
            sensor: sensor.into(),
            target: target.into(),
            samples,
        }
    }

    #[test]
    fn only_a_target_within_ten_degrees_of_the_zenith_is_named() {
        // 100 m east of overhead at 3 km: 88° peak elevation. 3 km east: 45°.
        let trial = Trial {
            // In (sensor, target) order, as the loader leaves a trial.
            series: vec![
                overflight("eo", "over", 100.0),
                overflight("fcr", "over", 100.0),
                overflight("fcr", "wide", 3000.0),
            ],
            ..Trial::default()
        };
        let corrected = crate::correct_trial(trial);
        let settings = crate::Settings {
            reference: Some("fcr".into()),
            ..crate::Settings::default()
        };
        let report = crate::analyze(&corrected, &settings).unwrap();
        let named = near_zenith(&corrected, &report);
        assert_eq!(named.len(), 1, "{named:?}");
        let Implausible::NearZenith {
            target,
            windows,
            peak_elevation_deg,
            peak_azimuth_rate_deg_s,
            ..
        } = &named[0]
        else {
            panic!("{named:?}");
        };
        assert_eq!(target, "over");
        assert!((88.0..88.2).contains(peak_elevation_deg), "{peak_elevation_deg}");
        // Overhead the azimuth turns at v/d = 200 m/s / 100 m = 2 rad/s = 115°/s; the
        // rate between points 0.25 s apart is a little less.
        assert!(
            (100.0..115.0).contains(peak_azimuth_rate_deg_s),
            "{peak_azimuth_rate_deg_s}"
        );
        // Above 80° for 2.6 s either side of t = 50 s (points 190–210): the windows of
        // points 160–199 and 200–239, numbers 5 and 6.
        assert_eq!(windows, &[5, 6]);
        let text = near_zenith_text(&named).unwrap();
        assert!(
            text.starts_with("1 target of the reference `fcr` passes within 10° of the zenith: `over`"),
            "{text}"
        );
    }

    #[test]
    fn offsets_read_as_a_person_writes_them() {
        assert_eq!(seconds_text(-0.2497), "0.250 s");
        assert_eq!(seconds_text(17.07), "17.1 s");
        assert_eq!(seconds_text(-3601.0), "1 h 00 m");
        assert_eq!(seconds_text(-3599.95), "1 h 00 m");
        assert_eq!(seconds_text(86_400.0), "24 h 00 m");
        assert_eq!(seconds_text(125.0), "2 m 05 s");
    }
}
