//! One window on its own (method §4–§5, §9 inputs, §10.3 range-rate residuals): the
//! reference fit, every covered sensor's residuals, and what the window contributes to
//! the calibrated statistics. A changed window needs only this to be redone.

use crate::calibrated::{CalibratedSensor, CalibrationInput, WindowCalibration, calibrated_stats};
use crate::error::AnalysisError;
use crate::fit::{TimeScale, WindowFit};
use crate::geometry::{Completion, CorrectedTrial};
use crate::rangerate::{FittedRate, RateMode, range_rate_residuals};
use crate::residuals::{SensorResiduals, residuals_in_window, squared_residual_sums};
use crate::trial::Sample;
use crate::window::{Window, reference_first};

/// One window's fit, residuals and statistics.
#[derive(Debug, Clone)]
pub struct WindowAnalysis {
    pub window: Window,
    pub fit: WindowFit,
    /// Reference first, then the other covered sensors in name order.
    pub residuals: Vec<SensorResiduals>,
    /// What the window contributes to the calibrated statistics (method §9).
    pub calibration: WindowCalibration,
    /// How range rates entered the analysis this window belongs to (method §10.3).
    pub rate_mode: RateMode,
    /// ρ̂ fitted to the reference's rates, when `rate_mode` is [`RateMode::Fitted`].
    pub fitted_rate: Option<FittedRate>,
    /// With robust statistics: the covered measurements excluded (method §10.9), one set
    /// per sensor that has any, in `residuals`' order.
    pub excluded: Vec<SensorResiduals>,
}

impl WindowAnalysis {
    /// method §9 statistics within this window alone (a hand-picked window's own verdicts).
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

    /// The residuals of one sensor in this window, if it is covered.
    #[must_use]
    pub fn residuals_of(&self, sensor: &str) -> Option<&SensorResiduals> {
        self.residuals.iter().find(|r| r.sensor == sensor)
    }
}

/// Fits one window and computes its residuals. This is all the work a changed window
/// needs; the pooled statistics come from [`crate::Report::pool`].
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
/// fits (method §10.9), on the window's own time axis.
///
/// # Errors
/// The normal equations do not factor.
pub(crate) fn analyze_window_keeping(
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
    // Borrowed unless robust statistics leave points out (each window copied its
    // reference points before).
    let points: std::borrow::Cow<'_, [Sample]> = match keep {
        None => std::borrow::Cow::Borrowed(all_points),
        Some(keep) => all_points
            .iter()
            .zip(keep)
            .filter(|(_, k)| **k)
            .map(|(s, _)| *s)
            .collect(),
    };
    let scale = TimeScale::of_window(window.t_start, window.t_end);
    let (fit, higher) = WindowFit::with_refit(&points, scale, order).ok_or_else(fit_failed)?;
    let sensors = corrected.sensors();
    let mut residuals: Vec<SensorResiduals> = reference_first(reference, &sensors)
        .into_iter()
        .filter_map(|sensor| corrected.series_index(sensor, &window.target))
        .map(|index| {
            let series = &corrected.series()[index];
            // A series with every coordinate needs no completion: its rows are used
            // as corrected on load, without a scan for incomplete ones.
            let completion = corrected
                .has_incomplete_rows(index)
                .then(|| Completion::for_sensor(corrected, &series.sensor))
                .flatten();
            residuals_in_window(series, window, &fit, completion)
        })
        .filter(|r| !r.is_empty())
        .collect();
    // method §9 lack of fit: the same points refitted two orders higher.
    let refit_rss = higher.map(|higher| squared_residual_sums(&points, &higher));
    let fitted_rate = match rates {
        RateMode::Absent | RateMode::FromRange => None,
        RateMode::Fitted => Some(FittedRate::of(corrected, reference, &points, &fit).ok_or_else(fit_failed)?),
    };
    if rates != RateMode::Absent {
        for set in &mut residuals {
            if let Some(series) = corrected.series_of(&set.sensor, &window.target) {
                let covered = &series.samples[series.index_range(window.t_start, window.t_end)];
                set.range_rate_mps =
                    range_rate_residuals(corrected, &set.sensor, covered, &fit, fitted_rate.as_ref());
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
    let calibration = WindowCalibration::new(&fit, &residuals, refit_rss);
    Ok(WindowAnalysis {
        window: window.clone(),
        fit,
        residuals,
        calibration,
        rate_mode: rates,
        fitted_rate,
        excluded,
    })
}
