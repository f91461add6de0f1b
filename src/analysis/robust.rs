//! SPEC §10.9: robust statistics. Outliers by the median and the median absolute
//! deviation (step 1), the reference's outliers out of its window fits (steps 2–4),
//! other sensors' outliers out of every statistic (step 5).

use rayon::prelude::*;

use crate::analysis::calibrated::WindowCalibration;
use crate::analysis::error::AnalysisError;
use crate::analysis::geometry::CorrectedTrial;
use crate::analysis::rangerate::RateMode;
use crate::analysis::residuals::SensorResiduals;
use crate::analysis::stats::{self, median};
use crate::analysis::window_analysis::{WindowAnalysis, analyze_window_keeping};

/// |ξ − med| > 5 × 1.4826 × MAD is an outlier.
const MAD_LIMIT: f64 = 5.0 * 1.4826;

/// The outlier rule of one pooled set of values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutlierRule {
    pub median: f64,
    pub limit: f64,
}

impl OutlierRule {
    /// The rule for `values` (NaN entries ignored); `None` when there are none or
    /// MAD = 0 (then nothing is an outlier).
    #[must_use]
    pub fn of(values: impl Iterator<Item = f64>) -> Option<Self> {
        let mut sorted: Vec<f64> = values.filter(|v| !v.is_nan()).collect();
        let median = median(&mut sorted)?;
        let mut deviations: Vec<f64> = sorted.iter().map(|v| (v - median).abs()).collect();
        let mad = stats::median(&mut deviations)?;
        (mad > 0.0).then_some(OutlierRule {
            median,
            limit: MAD_LIMIT * mad,
        })
    }

    /// NaN (a missing range rate) is never an outlier.
    #[must_use]
    pub fn is_outlier(&self, value: f64) -> bool {
        (value - self.median).abs() > self.limit
    }
}

/// What robust statistics removed (SPEC §10.9 reporting).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobustSummary {
    /// Covered measurements excluded, per sensor in results order (the reference first).
    pub excluded: Vec<(String, usize)>,
    /// The reference's points that left each window's fit: (window number, count).
    pub reference_per_window: Vec<(usize, usize)>,
    /// Windows left with fewer than L + 2 points, by number.
    pub dropped_windows: Vec<usize>,
}

impl RobustSummary {
    #[must_use]
    pub fn excluded_of(&self, sensor: &str) -> usize {
        self.excluded
            .iter()
            .find(|(s, _)| s == sensor)
            .map_or(0, |(_, n)| *n)
    }
}

/// Moves the measurements of `sensor` that `is_outlier` flags (by residual set index)
/// out of the window's statistics (step 5); returns how many.
fn exclude(
    window: &mut WindowAnalysis,
    sensor: &str,
    is_outlier: impl Fn(&SensorResiduals, usize) -> bool,
) -> usize {
    let Some(index) = window.residuals.iter().position(|r| r.sensor == sensor) else {
        return 0;
    };
    let set = &window.residuals[index];
    let (kept, dropped) = set.split(|i| !is_outlier(set, i));
    let count = dropped.len();
    if count == 0 {
        return 0;
    }
    if kept.is_empty() {
        window.residuals.remove(index);
    } else {
        window.residuals[index] = kept;
    }
    window.excluded.push(dropped);
    // The reference's points are unchanged, so is its lack-of-fit refit.
    let rss_plus = window.calibration.rss_plus;
    window.calibration = WindowCalibration::new(&window.fit, &window.residuals, None);
    window.calibration.rss_plus = rss_plus;
    count
}

/// The outlier rules of a pooled set of residual sets: range, azimuth, elevation and
/// range rate (step 1).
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

/// Steps 2–5 on a first analysis of the windows: the windows with the reference's
/// outliers refitted without them (or dropped), every other sensor's outliers moved
/// out of the statistics, and what was excluded.
///
/// # Errors
/// A refit whose normal equations do not factor.
pub fn robust_windows(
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
    let sensors = corrected.sensors();
    for sensor in sensors.into_iter().filter(|s| *s != reference) {
        let sets = windows.iter().filter_map(|w| w.residuals_of(sensor));
        let rules = outlier_rules(sets);
        let count: usize = windows
            .iter_mut()
            .map(|w| exclude(w, sensor, |set, i| is_outlier_in_any(&rules, set, i)))
            .sum();
        summary.excluded.push((sensor.to_owned(), count));
    }
    Ok((windows, summary))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_and_mad_follow_the_spec() {
        // Sorted 1 2 2.5 3 4 100: an even count, median (2.5 + 3)/2 = 2.75. Deviations
        // sorted 0.25 0.25 0.75 1.25 1.75 97.25: MAD (0.75 + 1.25)/2 = 1.
        let values = [1.0, 2.0, 3.0, 4.0, 100.0, 2.5];
        let rule = OutlierRule::of(values.into_iter()).unwrap();
        assert_eq!(rule.median, 2.75);
        assert!((rule.limit - 5.0 * 1.4826).abs() < 1e-12);
        assert!(rule.is_outlier(100.0));
        assert!(!rule.is_outlier(4.0));
        assert!(!rule.is_outlier(f64::NAN));
        assert_eq!(
            OutlierRule::of([1.0, 1.0, 1.0, 5.0].into_iter()),
            None,
            "MAD = 0: no outliers"
        );
        assert_eq!(OutlierRule::of([f64::NAN].into_iter()), None);
    }
}
