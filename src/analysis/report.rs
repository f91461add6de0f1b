//! The report of one analysis: windows, pooled statistics, fit validity (SPEC §6–§7).

use crate::analysis::analyze::{
    RateMode, SensorStats, Settings, WindowAnalysis, reference_first, stats_against_reference,
};
use crate::analysis::calibrated::{AD_CRIT_01, CalibratedSensor, CalibrationInput, calibrated_stats};
use crate::analysis::geometry::CorrectedTrial;
use crate::analysis::residuals::{Parameter, SensorResiduals};
use crate::analysis::robust::RobustSummary;
use crate::analysis::stats::ParamStats;
use crate::analysis::window::SkippedWindow;

/// Each named sensor's residuals pooled over `windows`, in the given order; the names
/// no window covers come back separately.
fn pool_by_sensor(windows: &[&WindowAnalysis], sensors: &[&str]) -> (Vec<SensorResiduals>, Vec<String>) {
    let mut pooled = Vec::new();
    let mut uncovered = Vec::new();
    for &sensor in sensors {
        let parts: Vec<&SensorResiduals> = windows
            .iter()
            .flat_map(|w| w.residuals.iter().filter(|r| r.sensor == sensor))
            .collect();
        if parts.is_empty() {
            uncovered.push(sensor.to_owned());
        } else {
            pooled.push(SensorResiduals::pooled(sensor, parts));
        }
    }
    (pooled, uncovered)
}

/// Whether the reference fit is sound (SPEC §6), and if not, why.
#[derive(Debug, Clone, PartialEq)]
pub struct FitValidity {
    pub valid: bool,
    /// One line per failed test, e.g. "K-S fails for azimuth: D = 0.12 > 0.08".
    pub failures: Vec<String>,
}

impl FitValidity {
    /// SPEC §6: the reference's residuals pass K-S and chi-square (where applicable)
    /// for range, azimuth and elevation.
    #[must_use]
    pub fn of_reference(reference: &SensorStats) -> Self {
        let mut failures = Vec::new();
        for p in Parameter::ALL {
            let stats = reference.param(p);
            if let Some(ks) = stats.ks.filter(|k| !k.pass) {
                failures.push(format!(
                    "K-S fails for {}: D = {:.4} > {:.4}",
                    p.name(),
                    ks.d,
                    ks.threshold
                ));
            }
            if let Some(chi2) = stats.chi2.filter(|c| !c.pass) {
                failures.push(format!(
                    "chi-square fails for {}: {:.2} >= {:.2} ({} dof)",
                    p.name(),
                    chi2.statistic,
                    chi2.threshold,
                    chi2.dof
                ));
            }
        }
        FitValidity {
            valid: failures.is_empty(),
            failures,
        }
    }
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
    /// Measurements corrected with the nearest attitude sample (outside its span).
    pub outside_attitude: usize,
    pub validity: FitValidity,
    /// SPEC §9, reference first then name order, like `sensors`.
    pub calibrated: Vec<CalibratedSensor>,
    pub calibrated_validity: CalibratedValidity,
    /// How range rates entered (SPEC §10.3).
    pub rate_mode: RateMode,
    /// Reference points of the active windows without a range rate (§10.3).
    pub reference_missing_rates: usize,
    /// With robust statistics: what they excluded (SPEC §10.9).
    pub robust: Option<RobustSummary>,
}

/// Whether the reference fit is sound by SPEC §9 (Anderson–Darling), with the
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
    /// Pools per-window results into the report (SPEC §6 pooled over all windows).
    #[must_use]
    pub fn from_windows(
        corrected: &CorrectedTrial,
        reference: &str,
        settings: &Settings,
        windows: Vec<WindowAnalysis>,
        skipped: Vec<SkippedWindow>,
    ) -> Self {
        let all_sensors = corrected.trial.sensors();
        let rate_mode = windows
            .first()
            .map_or(RateMode::Absent, WindowAnalysis::rate_mode);
        let all_windows: Vec<&WindowAnalysis> = windows.iter().collect();
        let names = reference_first(reference, &all_sensors);
        let (pooled, uncovered) = pool_by_sensor(&all_windows, &names);
        let inputs: Vec<CalibrationInput<'_>> =
            windows.iter().map(WindowAnalysis::calibration_input).collect();
        let (sensors, calibrated) = rayon::join(
            || stats_against_reference(&pooled, rate_mode),
            || calibrated_stats(&inputs, &names),
        );
        let calibrated_validity = CalibratedValidity::of_reference(calibrated.first());
        let validity = sensors.first().map_or(
            FitValidity {
                valid: false,
                failures: vec!["no reference residuals".into()],
            },
            FitValidity::of_reference,
        );
        Report {
            reference: reference.to_owned(),
            settings: settings.clone(),
            windows,
            skipped,
            sensors,
            uncovered,
            outside_attitude: corrected.outside_attitude,
            validity,
            calibrated,
            calibrated_validity,
            rate_mode,
            reference_missing_rates: 0,
            robust: None,
        }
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
                let (pooled, _) = pool_by_sensor(&windows, &names);
                (
                    target.to_owned(),
                    stats_against_reference(&pooled, self.rate_mode),
                )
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

/// The orders the sweep considers when recommending one.
pub const RECOMMENDABLE_ORDERS: std::ops::RangeInclusive<usize> = 1..=12;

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
    /// How range rates entered (SPEC §10.3–10.4), for summaries; `None` without them.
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

    /// What robust statistics excluded (SPEC §10.9), for summaries; `None` when off.
    #[must_use]
    pub fn robust_note(&self) -> Option<String> {
        let robust = self.robust.as_ref()?;
        let counts: Vec<String> = robust
            .excluded
            .iter()
            .map(|(sensor, n)| format!("{sensor} {n}"))
            .collect();
        let dropped = if robust.dropped_windows.is_empty() {
            String::new()
        } else {
            let numbers: Vec<String> = robust.dropped_windows.iter().map(ToString::to_string).collect();
            format!(
                "; windows dropped (fewer than L + 2 points left): {}",
                numbers.join(", ")
            )
        };
        Some(format!(
            "robust: outliers excluded per sensor: {}; reference points out of {} window fits{dropped}",
            counts.join(", "),
            robust.reference_per_window.len()
        ))
    }
}
