//! method §7 (and §9's pooled table): the report of one analysis. Its windows pooled
//! into per-sensor statistics by both methods, fit validity, and the notes summaries
//! print.

use crate::calibrated::{
    AD_CRIT_01, CalibratedSensor, CalibrationInput, KnownMoments, calibrated_stats_with, window_interval,
};
use crate::geometry::CorrectedTrial;
use crate::pooled::{
    FitValidity, SensorSets, SensorStats, pooled_moments, pooled_stats, pooled_stats_with, sets_by_sensor,
};
use crate::quantity::Parameter;
use crate::rangerate::RateMode;
use crate::residuals::SensorResiduals;
use crate::robust::RobustSummary;
use crate::settings::Settings;
use crate::stats::ParamStats;
use crate::window::{SkippedWindow, reference_first};
use crate::window_analysis::WindowAnalysis;

/// The windows of one analysis, ready to pool: what method §3–§5 and §10.9 produced.
#[derive(Debug, Clone)]
pub struct AnalysedWindows {
    pub reference: String,
    pub windows: Vec<WindowAnalysis>,
    pub skipped: Vec<SkippedWindow>,
    pub rate_mode: RateMode,
    /// Reference points of the active windows without a range rate (§10.3).
    pub reference_missing_rates: usize,
    pub robust: Option<RobustSummary>,
}

/// Everything one analysis produced.
#[derive(Debug, Clone)]
pub struct Report {
    pub reference: String,
    pub settings: Settings,
    pub windows: Vec<WindowAnalysis>,
    pub skipped: Vec<SkippedWindow>,
    /// Pooled over all windows; reference first, then name order; covered sensors only.
    pub sensors: Vec<SensorStats>,
    /// Sensors whose measurements no window covers (no results row).
    pub uncovered: Vec<String>,
    pub validity: FitValidity,
    /// method §9, reference first then name order, like `sensors`.
    pub calibrated: Vec<CalibratedSensor>,
    pub calibrated_validity: CalibratedValidity,
    /// How range rates entered (method §10.3).
    pub rate_mode: RateMode,
    /// Reference points of the active windows without a range rate (§10.3).
    pub reference_missing_rates: usize,
    /// With robust statistics: what they excluded (method §10.9).
    pub robust: Option<RobustSummary>,
    /// method §11.3: when the reference is a truth sensor, whether its fit is adequate.
    /// It then replaces `validity` and `calibrated_validity` in what users are told.
    pub truth_fit: Option<TruthAdequacy>,
}

/// method §11.3: a truth reference's fit is adequate when, per parameter, the RMS of its
/// residuals is at most this share of the smallest precision of the other sensors.
pub(crate) const TRUTH_RMS_SHARE: f64 = 0.1;

/// Whether a truth reference's fit is adequate (method §11.3), and if not, why.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthAdequacy {
    pub adequate: bool,
    /// One line per parameter that fails, naming the RMS and the sensor.
    pub failures: Vec<String>,
}

impl TruthAdequacy {
    /// The rule over pooled statistics, reference first.
    #[must_use]
    pub fn of(reference: &SensorSets<'_>, sensors: &[SensorStats]) -> Self {
        let mut failures = Vec::new();
        for p in Parameter::ALL {
            let count = reference.values(p).count();
            if count == 0 {
                continue;
            }
            let rms = (reference.values(p).map(|v| v * v).sum::<f64>() / count as f64).sqrt();
            let finest = sensors
                .iter()
                .skip(1)
                .filter_map(|s| s.param(p).summary.map(|sum| (sum.precision, s.sensor.as_str())))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((precision, sensor)) = finest
                && rms > TRUTH_RMS_SHARE * precision
            {
                failures.push(format!(
                    "{}: the truth's residual RMS {rms:.4} {} is more than {TRUTH_RMS_SHARE} x the precision {precision:.4} {} of `{sensor}`; raise the order or shorten the window",
                    p.name(),
                    p.unit(),
                    p.unit()
                ));
            }
        }
        TruthAdequacy {
            adequate: failures.is_empty(),
            failures,
        }
    }
}

/// One window's calibrated bias of one sensor (method §9 on that window alone).
#[derive(Debug, Clone, PartialEq)]
pub struct WindowBias {
    pub t_start: f64,
    pub t_end: f64,
    /// (bias, 95 % low, 95 % high) for range (m), azimuth and elevation (deg).
    pub per_parameter: [Option<(f64, f64, f64)>; 3],
}

/// Whether the reference fit is sound by method §9 (Anderson–Darling), with the
/// lack-of-fit warnings beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibratedValidity {
    pub valid: bool,
    /// One line per parameter whose A*² exceeds the 1 % critical value.
    pub failures: Vec<String>,
    /// One line per parameter whose lack-of-fit test fails (a warning only).
    pub lack_of_fit: Vec<String>,
}

impl CalibratedValidity {
    #[must_use]
    pub fn of_reference(reference: Option<&CalibratedSensor>) -> Self {
        let Some(reference) = reference else {
            return CalibratedValidity {
                valid: false,
                failures: vec!["no reference residuals".into()],
                lack_of_fit: Vec::new(),
            };
        };
        let mut failures = Vec::new();
        let mut lack_of_fit = Vec::new();
        for p in Parameter::ALL {
            let row = reference.param(p);
            if let Some(ad) = row.anderson_darling.filter(|a| !a.pass) {
                failures.push(format!(
                    "Anderson-Darling fails for {}: A*2 = {:.3} > {AD_CRIT_01}",
                    p.name(),
                    ad.a2_star
                ));
            }
            if let Some(lof) = row.lack_of_fit.filter(|l| l.pass() == Some(false)) {
                lack_of_fit.push(format!(
                    "lack of fit for {}: p = {:.2e} < 0.01 (order L+2 fits the reference clearly better)",
                    p.name(),
                    lof.p_value().unwrap_or(f64::NAN)
                ));
            }
        }
        CalibratedValidity {
            valid: failures.is_empty(),
            failures,
            lack_of_fit,
        }
    }
}

impl Report {
    /// Pools the windows into the report (method §6 and §9 pooled over all windows).
    #[must_use]
    pub fn pool(corrected: &CorrectedTrial, settings: &Settings, analysed: AnalysedWindows) -> Self {
        let AnalysedWindows {
            reference,
            windows,
            skipped,
            rate_mode,
            reference_missing_rates,
            robust,
        } = analysed;
        let all_sensors = corrected.sensors();
        let names = reference_first(&reference, &all_sensors);
        let all_windows: Vec<&WindowAnalysis> = windows.iter().collect();
        let (pooled, uncovered) = sets_by_sensor(&all_windows, &names);
        let inputs: Vec<CalibrationInput<'_>> =
            windows.iter().map(WindowAnalysis::calibration_input).collect();
        // Both methods start from each sensor's moments: computed once for the two.
        let moments = pooled_moments(&pooled);
        let known: Vec<KnownMoments<'_>> = pooled
            .iter()
            .map(|sets| sets.sensor.as_str())
            .zip(moments.iter().copied())
            .collect();
        let (sensors, calibrated) = rayon::join(
            || pooled_stats_with(&pooled, rate_mode, &moments),
            || calibrated_stats_with(&inputs, &names, &known),
        );
        let truth_fit = corrected
            .trial
            .truth_sensors
            .contains(&reference)
            .then(|| pooled.first().map(|r| TruthAdequacy::of(r, &sensors)))
            .flatten();
        drop(pooled);
        Report {
            truth_fit,
            validity: FitValidity::of_reference(sensors.first()),
            calibrated_validity: CalibratedValidity::of_reference(calibrated.first()),
            reference,
            settings: settings.clone(),
            windows,
            skipped,
            sensors,
            uncovered,
            calibrated,
            rate_mode,
            reference_missing_rates,
            robust,
        }
    }

    /// One sensor's residuals pooled over the windows of `target` (all windows for
    /// `None`): what the residual, histogram and K-S views show.
    #[must_use]
    pub fn pooled_residuals(&self, sensor: &str, target: Option<&str>) -> SensorResiduals {
        SensorResiduals::pooled(
            sensor,
            self.windows
                .iter()
                .filter(|w| target.is_none_or(|t| t == w.window.target))
                .filter_map(|w| w.residuals_of(sensor)),
        )
    }

    /// Each window's own calibrated bias of `sensor` with its 95 % interval (method §9 on
    /// that window alone), for the windows of `target` (all for `None`) that cover it:
    /// a drifting bias shows as windows whose intervals disagree.
    #[must_use]
    pub fn window_biases(&self, sensor: &str, target: Option<&str>) -> Vec<WindowBias> {
        use rayon::prelude::*;
        self.windows
            .par_iter()
            .filter(|w| target.is_none_or(|t| t == w.window.target))
            .filter_map(|w| {
                Some(WindowBias {
                    t_start: w.window.t_start,
                    t_end: w.window.t_end,
                    per_parameter: window_interval(w.calibration_input(), sensor)?,
                })
            })
            .collect()
    }

    /// The calibrated (method §9) statistics of one sensor.
    #[must_use]
    pub fn calibrated_of(&self, sensor: &str) -> Option<&CalibratedSensor> {
        self.calibrated.iter().find(|c| c.sensor == sensor)
    }

    /// Statistics pooled per target (like the paper's Tables 1–2), targets in byte order.
    #[must_use]
    pub fn by_target(&self) -> Vec<(String, Vec<SensorStats>)> {
        // Every sensor covered for a target is among the pooled sensors, in their order.
        let names: Vec<&str> = self.sensors.iter().map(|s| s.sensor.as_str()).collect();
        let mut targets: Vec<&str> = self.windows.iter().map(|w| w.window.target.as_str()).collect();
        targets.dedup(); // windows are ordered by target
        targets
            .into_iter()
            .map(|target| {
                let windows: Vec<&WindowAnalysis> = self
                    .windows
                    .iter()
                    .filter(|w| w.window.target == target)
                    .collect();
                let (pooled, _) = sets_by_sensor(&windows, &names);
                (target.to_owned(), pooled_stats(&pooled, self.rate_mode))
            })
            .collect()
    }

    /// The pooled statistics of one sensor and parameter.
    #[must_use]
    pub fn stats(&self, sensor: &str, parameter: Parameter) -> Option<&ParamStats> {
        self.sensors
            .iter()
            .find(|s| s.sensor == sensor)
            .map(|s| s.param(parameter))
    }
}

impl Report {
    /// The smallest lack-of-fit p-value over range, azimuth and elevation; `None` when
    /// no window allows the L + 2 refit.
    #[must_use]
    pub fn lack_of_fit_min_p(&self) -> Option<f64> {
        let reference = self.calibrated.first()?;
        Parameter::ALL
            .iter()
            .filter_map(|&p| reference.param(p).lack_of_fit.and_then(|l| l.p_value()))
            .reduce(f64::min)
    }

    /// The calibrated fit is valid and no parameter fails lack of fit (a parameter
    /// whose lack of fit cannot be tested does not fail it).
    #[must_use]
    pub fn calibrated_fit_sound(&self) -> bool {
        self.calibrated_validity.valid && self.calibrated_validity.lack_of_fit.is_empty()
    }
}

/// The recommended order among analysed `(order, report)` pairs: the smallest whose
/// calibrated fit is valid and passes lack of fit for all three parameters; if none
/// does, the one whose smallest lack-of-fit p-value is largest.
#[must_use]
pub fn recommended_order<'a>(reports: impl IntoIterator<Item = (usize, &'a Report)>) -> Option<usize> {
    let mut reports: Vec<(usize, &Report)> = reports.into_iter().collect();
    reports.sort_by_key(|(order, _)| *order);
    if let Some((order, _)) = reports.iter().find(|(_, r)| r.calibrated_fit_sound()) {
        return Some(*order);
    }
    // Ties go to the smaller order.
    let mut best: Option<(usize, f64)> = None;
    for (order, report) in &reports {
        let p = report.lack_of_fit_min_p().unwrap_or(0.0);
        if best.is_none_or(|(_, b)| p > b) {
            best = Some((*order, p));
        }
    }
    best.map(|(order, _)| order)
}

impl Report {
    /// How range rates entered (method §10.3–10.4), for summaries; `None` without them.
    #[must_use]
    pub fn range_rate_note(&self) -> Option<String> {
        match self.rate_mode {
            RateMode::Absent => None,
            RateMode::Fitted => {
                let validity = self.sensors.first().and_then(|r| r.range_rate.as_ref()).map_or(
                    "no reference range-rate residuals",
                    |r| {
                        if r.normality_passes() {
                            "valid (K-S and chi-square pass)"
                        } else {
                            "NOT valid (K-S or chi-square fails)"
                        }
                    },
                );
                Some(format!(
                    "range rates: the reference has them, rho fitted per window; range-rate fit {validity}"
                ))
            }
            RateMode::FromRange => Some(format!(
                "range rates: {} reference window points have none, so the range-rate reference is dr/dt of the range fit",
                self.reference_missing_rates
            )),
        }
    }

    /// What robust statistics excluded (method §10.9), in plain words; `None` when off.
    #[must_use]
    pub fn robust_note(&self) -> Option<String> {
        use std::fmt::Write as _;
        let robust = self.robust.as_ref()?;
        let counts: Vec<String> = robust
            .excluded
            .iter()
            .map(|(sensor, n)| format!("{n} of `{sensor}`"))
            .collect();
        let reference_points: usize = robust.reference_per_window.iter().map(|(_, n)| n).sum();
        if robust.excluded.iter().all(|(_, n)| *n == 0) && robust.dropped_windows.is_empty() {
            return Some(format!(
                "outliers: none found (none beyond {} of its sensor's residuals)",
                crate::robust::outlier_rule_text()
            ));
        }
        let mut note = format!(
            "outliers (beyond {} of their sensor's residuals) left out of every statistic: {} measurements",
            crate::robust::outlier_rule_text(),
            counts.join(", ")
        );
        if reference_points > 0 {
            let _ = write!(
                note,
                "; {reference_points} reference points were left out of the fits of {} windows",
                robust.reference_per_window.len()
            );
        }
        if !robust.dropped_windows.is_empty() {
            let numbers: Vec<String> = robust.dropped_windows.iter().map(ToString::to_string).collect();
            let _ = write!(
                note,
                "; windows {} were dropped (fewer than L + 2 points left)",
                numbers.join(", ")
            );
        }
        Some(note)
    }
}
