//! The pure analysis: corrected trial + settings -> report (SPEC §3–§6).

use std::collections::HashMap;

use rayon::prelude::*;

use crate::analysis::calibrated::{CalibratedSensor, CalibrationInput, WindowCalibration, calibrated_stats};
use crate::analysis::error::AnalysisError;
use crate::analysis::fit::TimeScale;
use crate::analysis::geometry::CorrectedTrial;
use crate::analysis::io::export::RowKind;
use crate::analysis::rangerate::{RateReference, range_rate_residuals};
use crate::analysis::report::Report;
use crate::analysis::residuals::{Parameter, SensorResiduals, WindowFit, residuals_in_window, residuals_of};
use crate::analysis::robust::{OutlierRule, RobustSummary};
use crate::analysis::stats::{Comparison, ParamStats, param_stats, param_stats_against};
use crate::analysis::trial::Sample;
use crate::analysis::window::{ManualSpan, Window, WindowPlan, manual_window, number_windows, tile_series};

/// How reference windows are chosen (SPEC §3).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum WindowMode {
    /// Tile every reference series, cut at gaps.
    #[default]
    Tiled,
    /// Only the user's spans.
    Manual(Vec<ManualSpan>),
}

/// What the user chose. Defaults follow SPEC §3–§4 (W = 40, L = 7).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Settings {
    /// `None`: the sensor with the most measurements.
    pub reference: Option<String>,
    pub order: usize,
    pub window_len: usize,
    pub windows: WindowMode,
    /// SPEC §10.9 robust statistics (outlier exclusion), off by default.
    pub robust: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            reference: None,
            order: 7,
            window_len: 40,
            windows: WindowMode::Tiled,
            robust: false,
        }
    }
}

/// SPEC §6 statistics of one sensor, for range, azimuth and elevation.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorStats {
    pub sensor: String,
    pub params: [ParamStats; 3],
    /// SPEC §10.4: present when the sensor has at least one covered range rate.
    pub range_rate: Option<ParamStats>,
}

impl SensorStats {
    #[must_use]
    pub fn param(&self, parameter: Parameter) -> &ParamStats {
        &self.params[parameter as usize]
    }

    /// The sensor's results rows in SPEC order: range, azimuth, elevation, then the
    /// range rate when it has one (§10.4).
    #[must_use]
    pub fn rows(&self) -> Vec<(RowKind, &ParamStats)> {
        let mut rows: Vec<(RowKind, &ParamStats)> = Parameter::ALL
            .iter()
            .map(|&p| (RowKind::Position(p), self.param(p)))
            .collect();
        if let Some(rate) = &self.range_rate {
            rows.push((RowKind::RangeRate, rate));
        }
        rows
    }
}

/// How range rates enter an analysis (SPEC §10.3), decided over all active windows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RateMode {
    /// No measurement of the trial carries a range rate.
    Absent,
    /// Some do, but not every reference point of every active window: ρ̂ = dr̂/dt.
    FromRange,
    /// The reference has range rate: ρ̂ is fitted to the reference's own rates.
    Fitted,
}

/// Statistics for residual sets ordered reference first; the first is the reference.
/// `rates` says how range-rate rows are tested (SPEC §10.4).
#[must_use]
pub fn stats_against_reference(residuals: &[SensorResiduals], rates: RateMode) -> Vec<SensorStats> {
    let Some(reference) = residuals.first() else {
        return Vec::new();
    };
    // One task per (sensor, parameter): the reference's series dominate, so splitting
    // by sensor alone would leave one core with most of the sorting.
    let stats: Vec<ParamStats> = (0..residuals.len() * 3)
        .into_par_iter()
        .map(|task| {
            let (i, p) = (task / 3, Parameter::ALL[task % 3]);
            let against = (i > 0).then(|| reference.values(p));
            param_stats(residuals[i].values(p), against)
        })
        .collect();
    let reference_rates = reference.range_rates();
    residuals
        .iter()
        .zip(stats.chunks_exact(3))
        .enumerate()
        .map(|(i, (r, chunk))| SensorStats {
            sensor: r.sensor.clone(),
            params: [chunk[0].clone(), chunk[1].clone(), chunk[2].clone()],
            range_rate: range_rate_stats(r, i == 0, &reference_rates, rates),
        })
        .collect()
}

fn range_rate_stats(
    set: &SensorResiduals,
    is_reference: bool,
    reference_rates: &[f64],
    rates: RateMode,
) -> Option<ParamStats> {
    let values = set.range_rates();
    if values.is_empty() {
        return None;
    }
    let against = if is_reference {
        Comparison::Reference
    } else if rates == RateMode::Fitted {
        Comparison::TwoSample(reference_rates)
    } else {
        Comparison::OneSample
    };
    Some(param_stats_against(&values, against))
}

/// One window's fit, residuals and statistics.
#[derive(Debug, Clone)]
pub struct WindowAnalysis {
    pub window: Window,
    pub fit: WindowFit,
    /// Reference first, then the other covered sensors in name order.
    pub residuals: Vec<SensorResiduals>,
    /// What the window contributes to the calibrated statistics (SPEC §9).
    pub calibration: WindowCalibration,
    /// ρ̂ of SPEC §10.3; `None` when the trial has no range rates.
    pub rate_reference: Option<RateReference>,
    /// With robust statistics: the covered measurements excluded (SPEC §10.9), one set
    /// per sensor that has any, in `residuals`' order.
    pub excluded: Vec<SensorResiduals>,
}

impl WindowAnalysis {
    /// SPEC §6 statistics within this window, against the reference's residuals in it.
    /// Computed on demand: the pooled table does not need them, and they would cost a
    /// full re-analysis a third of its time.
    #[must_use]
    pub fn stats(&self) -> Vec<SensorStats> {
        stats_against_reference(&self.residuals, self.rate_mode())
    }

    #[must_use]
    pub fn rate_mode(&self) -> RateMode {
        match self.rate_reference {
            None => RateMode::Absent,
            Some(RateReference::FromRange) => RateMode::FromRange,
            Some(RateReference::Fitted { .. }) => RateMode::Fitted,
        }
    }

    /// SPEC §9 statistics within this window alone (a hand-picked window's own verdicts).
    #[must_use]
    pub fn calibrated_stats(&self) -> Vec<CalibratedSensor> {
        let names: Vec<&str> = self.residuals.iter().map(|r| r.sensor.as_str()).collect();
        calibrated_stats(&[self.calibration_input()], &names)
    }

    #[must_use]
    pub fn calibration_input(&self) -> CalibrationInput<'_> {
        CalibrationInput {
            calibration: &self.calibration,
            residuals: &self.residuals,
        }
    }
}

/// Sensor names with the reference first, the rest in byte-wise order.
#[must_use]
pub fn reference_first<'a>(reference: &'a str, sensors: &[&'a str]) -> Vec<&'a str> {
    let mut out = vec![reference];
    out.extend(sensors.iter().copied().filter(|s| *s != reference));
    out
}

/// The reference sensor the settings name, or the SPEC §3 default.
///
/// # Errors
/// An unknown name, or an empty trial.
pub fn choose_reference(corrected: &CorrectedTrial, settings: &Settings) -> Result<String, AnalysisError> {
    let trial = &corrected.trial;
    match &settings.reference {
        Some(name) => {
            if trial.measurement_count(name) == 0 {
                Err(AnalysisError::UnknownReference {
                    name: name.clone(),
                    known: trial.sensors().join(", "),
                })
            } else {
                Ok(name.clone())
            }
        }
        None => trial
            .default_reference()
            .map(str::to_owned)
            .ok_or(AnalysisError::EmptyTrial),
    }
}

fn check_settings(settings: &Settings) -> Result<(), AnalysisError> {
    if settings.window_len == 0 {
        return Err(AnalysisError::InvalidSetting(
            "window length must be at least 1".into(),
        ));
    }
    if settings.order > 20 {
        return Err(AnalysisError::InvalidSetting(format!(
            "polynomial order {} is too high (at most 20)",
            settings.order
        )));
    }
    Ok(())
}

/// SPEC §3: the windows in use, numbered, and the skipped ones.
///
/// # Errors
/// Unknown reference or target, a manual window too small, or no usable window.
pub fn plan_windows(
    corrected: &CorrectedTrial,
    reference: &str,
    settings: &Settings,
) -> Result<WindowPlan, AnalysisError> {
    check_settings(settings)?;
    let mut plan = WindowPlan::default();
    match &settings.windows {
        WindowMode::Tiled => {
            for series in corrected.series().iter().filter(|s| s.sensor == reference) {
                let tiled = tile_series(series, settings.window_len, settings.order);
                plan.windows.extend(tiled.windows);
                plan.skipped.extend(tiled.skipped);
            }
        }
        WindowMode::Manual(spans) => {
            for span in spans {
                let series = corrected.series_of(reference, &span.target).ok_or_else(|| {
                    AnalysisError::UnknownTarget {
                        reference: reference.to_owned(),
                        target: span.target.clone(),
                    }
                })?;
                plan.windows.push(manual_window(series, span, settings.order)?);
            }
        }
    }
    if plan.windows.is_empty() {
        let why = match (&settings.windows, plan.skipped.first()) {
            (WindowMode::Manual(_), _) => {
                "no manual window given: add one (type its span, or drag across the track plot)".to_owned()
            }
            (WindowMode::Tiled, Some(first)) => format!(
                "all {} candidate windows were skipped (first: target `{}`, {})",
                plan.skipped.len(),
                first.target,
                first.reason
            ),
            (WindowMode::Tiled, None) => format!("reference `{reference}` has no measurements"),
        };
        return Err(AnalysisError::NoUsableWindow { why });
    }
    number_windows(&mut plan.windows);
    Ok(plan)
}

/// Fits one window and computes its residuals. This is all the work
/// a changed window needs; the pooled statistics come from [`Report::from_windows`].
///
/// # Errors
/// The normal equations do not factor.
pub fn analyze_window(
    corrected: &CorrectedTrial,
    reference: &str,
    window: &Window,
    order: usize,
    rates: RateMode,
) -> Result<WindowAnalysis, AnalysisError> {
    analyze_window_keeping(corrected, reference, window, order, rates, None)
}

/// [`analyze_window`] with the reference's points `keep` rejects left out of the
/// fits (SPEC §10.9), on the window's own time axis.
fn analyze_window_keeping(
    corrected: &CorrectedTrial,
    reference: &str,
    window: &Window,
    order: usize,
    rates: RateMode,
    keep: Option<&[bool]>,
) -> Result<WindowAnalysis, AnalysisError> {
    let fit_failed = || AnalysisError::FitFailed {
        window: window.number,
        target: window.target.clone(),
        parameter: "range, azimuth and elevation",
    };
    let reference_series = corrected
        .series_of(reference, &window.target)
        .ok_or_else(fit_failed)?;
    let all_points = &reference_series.samples[window.first..=window.last];
    let points: Vec<Sample> = match keep {
        None => all_points.to_vec(),
        Some(keep) => all_points
            .iter()
            .zip(keep)
            .filter(|(_, k)| **k)
            .map(|(s, _)| *s)
            .collect(),
    };
    let scale = TimeScale::of_window(window.t_start, window.t_end);
    let fit = WindowFit::from_points(&points, scale, order).ok_or_else(fit_failed)?;
    let sensors = corrected.trial.sensors();
    let mut residuals: Vec<SensorResiduals> = reference_first(reference, &sensors)
        .into_iter()
        .filter_map(|sensor| corrected.series_of(sensor, &window.target))
        .map(|series| residuals_in_window(series, window, &fit))
        .filter(|r| !r.is_empty())
        .collect();
    // SPEC §9 lack of fit: the same points refitted two orders higher.
    let refit = (points.len() >= order + 4)
        .then(|| WindowFit::from_points(&points, scale, order + 2))
        .flatten()
        .map(|higher| residuals_of(reference, &points, &higher));
    let rate_reference = match rates {
        RateMode::Absent => None,
        RateMode::FromRange => Some(RateReference::FromRange),
        RateMode::Fitted => {
            Some(RateReference::fitted(corrected, reference, &points, &fit).ok_or_else(fit_failed)?)
        }
    };
    if let Some(rate_reference) = &rate_reference {
        for set in &mut residuals {
            if let Some(series) = corrected.series_of(&set.sensor, &window.target) {
                let covered = &series.samples[series.index_range(window.t_start, window.t_end)];
                set.range_rate_mps =
                    range_rate_residuals(corrected, &set.sensor, covered, &fit, rate_reference);
            }
        }
    }
    let mut excluded = Vec::new();
    if let (Some(keep), Some(first)) = (keep, residuals.first_mut()) {
        // The reference's covered measurements are exactly the window's points.
        let (kept, dropped) = first.split(|i| keep[i]);
        *first = kept;
        if !dropped.is_empty() {
            excluded.push(dropped);
        }
    }
    let calibration = WindowCalibration::new(&fit, &residuals, refit.as_ref());
    Ok(WindowAnalysis {
        window: window.clone(),
        fit,
        residuals,
        calibration,
        rate_reference,
        excluded,
    })
}

impl WindowAnalysis {
    /// Moves the measurements of `sensor` that `is_outlier` flags (by residual set
    /// index) out of the statistics (SPEC §10.9 step 5).
    fn exclude(&mut self, sensor: &str, is_outlier: impl Fn(&SensorResiduals, usize) -> bool) -> usize {
        let Some(index) = self.residuals.iter().position(|r| r.sensor == sensor) else {
            return 0;
        };
        let set = &self.residuals[index];
        let (kept, dropped) = set.split(|i| !is_outlier(set, i));
        let count = dropped.len();
        if count == 0 {
            return 0;
        }
        if kept.is_empty() {
            self.residuals.remove(index);
        } else {
            self.residuals[index] = kept;
        }
        self.excluded.push(dropped);
        // The reference's points are unchanged, so is its lack-of-fit refit.
        let rss_plus = self.calibration.rss_plus;
        self.calibration = WindowCalibration::new(&self.fit, &self.residuals, None);
        self.calibration.rss_plus = rss_plus;
        count
    }
}

/// The outlier rules of a pooled set of residual sets: range, azimuth, elevation and
/// range rate (SPEC §10.9 step 1).
fn outlier_rules<'a>(sets: impl Iterator<Item = &'a SensorResiduals> + Clone) -> [Option<OutlierRule>; 4] {
    [
        OutlierRule::of(sets.clone().flat_map(|s| s.range_m.iter().copied())),
        OutlierRule::of(sets.clone().flat_map(|s| s.azimuth_deg.iter().copied())),
        OutlierRule::of(sets.clone().flat_map(|s| s.elevation_deg.iter().copied())),
        OutlierRule::of(sets.flat_map(|s| s.range_rate_mps.iter().copied())),
    ]
}

fn is_outlier_in_any(rules: &[Option<OutlierRule>; 4], set: &SensorResiduals, i: usize) -> bool {
    let values = [
        Some(set.range_m[i]),
        Some(set.azimuth_deg[i]),
        Some(set.elevation_deg[i]),
        set.range_rate_mps.get(i).copied(),
    ];
    rules
        .iter()
        .zip(values)
        .any(|(rule, value)| matches!((rule, value), (Some(rule), Some(v)) if rule.is_outlier(v)))
}

/// SPEC §10.9 steps 2–5 on a first analysis of the windows.
fn robust_windows(
    corrected: &CorrectedTrial,
    reference: &str,
    order: usize,
    rates: RateMode,
    first: Vec<WindowAnalysis>,
) -> Result<(Vec<WindowAnalysis>, RobustSummary), AnalysisError> {
    let mut summary = RobustSummary::default();
    // The reference: its range rate counts only when it has range rate.
    let mut rules = outlier_rules(first.iter().filter_map(|w| w.residuals.first()));
    if rates != RateMode::Fitted {
        rules[3] = None;
    }
    // Per window: which reference points stay; windows with outliers are refitted, in
    // parallel like the first analysis.
    let keeps: Vec<Vec<bool>> = first
        .iter()
        .map(|w| {
            w.residuals.first().map_or_else(Vec::new, |set| {
                (0..set.len())
                    .map(|i| !is_outlier_in_any(&rules, set, i))
                    .collect()
            })
        })
        .collect();
    let mut reference_excluded = 0;
    for (w, keep) in first.iter().zip(&keeps) {
        let dropped = keep.iter().filter(|k| !**k).count();
        if dropped > 0 {
            summary.reference_per_window.push((w.window.number, dropped));
            reference_excluded += dropped;
            if keep.len() - dropped < order + 2 {
                summary.dropped_windows.push(w.window.number);
            }
        }
    }
    let mut windows: Vec<WindowAnalysis> = first
        .into_par_iter()
        .zip(keeps)
        .filter(|(w, _)| !summary.dropped_windows.contains(&w.window.number))
        .map(|(w, keep)| {
            if keep.iter().all(|k| *k) {
                Ok(w)
            } else {
                analyze_window_keeping(corrected, reference, &w.window, order, rates, Some(&keep))
            }
        })
        .collect::<Result<_, _>>()?;
    summary.excluded.push((reference.to_owned(), reference_excluded));
    let sensors = corrected.trial.sensors();
    for sensor in sensors.into_iter().filter(|s| *s != reference) {
        let sets = windows
            .iter()
            .flat_map(|w| w.residuals.iter().filter(|r| r.sensor == sensor));
        let rules = outlier_rules(sets);
        let count: usize = windows
            .iter_mut()
            .map(|w| w.exclude(sensor, |set, i| is_outlier_in_any(&rules, set, i)))
            .sum();
        summary.excluded.push((sensor.to_owned(), count));
    }
    Ok((windows, summary))
}

/// The whole analysis: windows, fits, residuals, pooled statistics, validity.
///
/// # Errors
/// See [`AnalysisError`]: unknown reference or target, bad settings, no usable
/// window, a manual window too small, a fit failure.
pub fn analyze(corrected: &CorrectedTrial, settings: &Settings) -> Result<Report, AnalysisError> {
    reanalyze(corrected, settings, None)
}

/// [`analyze`], reusing the windows of `previous` that are unchanged (same reference,
/// order, target and reference points), so editing one manual window fits only that
/// window; the pooled statistics are always recomputed.
///
/// # Errors
/// As [`analyze`].
pub fn reanalyze(
    corrected: &CorrectedTrial,
    settings: &Settings,
    previous: Option<&Report>,
) -> Result<Report, AnalysisError> {
    let reference = choose_reference(corrected, settings)?;
    let plan = plan_windows(corrected, &reference, settings)?;
    let (rates, reference_missing_rates) = rate_mode(corrected, &reference, &plan.windows);
    // Robust statistics decide each window's points from all windows: nothing is reused.
    let reusable: HashMap<(&str, usize, usize), &WindowAnalysis> = previous
        .filter(|p| {
            p.reference == reference
                && p.settings.order == settings.order
                && p.rate_mode == rates
                && !settings.robust
                && !p.settings.robust
        })
        .map(|p| {
            p.windows
                .iter()
                .map(|w| ((w.window.target.as_str(), w.window.first, w.window.last), w))
                .collect()
        })
        .unwrap_or_default();
    let windows = plan
        .windows
        .par_iter()
        .map(|w| match reusable.get(&(w.target.as_str(), w.first, w.last)) {
            Some(old) => Ok(WindowAnalysis {
                window: w.clone(),
                ..(*old).clone()
            }),
            None => analyze_window(corrected, &reference, w, settings.order, rates),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (windows, robust) = if settings.robust {
        let (windows, summary) = robust_windows(corrected, &reference, settings.order, rates, windows)?;
        (windows, Some(summary))
    } else {
        (windows, None)
    };
    let mut report = Report::from_windows(corrected, &reference, settings, windows, plan.skipped);
    report.reference_missing_rates = reference_missing_rates;
    report.robust = robust;
    Ok(report)
}

/// SPEC §10.3: the reference has range rate when every reference point of every active
/// window carries one. Also returns how many of those points lack one.
fn rate_mode(corrected: &CorrectedTrial, reference: &str, windows: &[Window]) -> (RateMode, usize) {
    if !corrected.has_range_rates {
        return (RateMode::Absent, 0);
    }
    let missing = windows
        .iter()
        .filter_map(|w| {
            let series = corrected.series_of(reference, &w.target)?;
            Some(
                series.samples[w.first..=w.last]
                    .iter()
                    .filter(|s| s.range_rate_mps.is_none())
                    .count(),
            )
        })
        .sum();
    let mode = if missing == 0 {
        RateMode::Fitted
    } else {
        RateMode::FromRange
    };
    (mode, missing)
}
