//! method §10.9: robust statistics. Outliers by the median and the median absolute
//! deviation (step 1), the reference's outliers out of its window fits by their
//! studentized residuals (steps 2–4), other sensors' outliers out of every statistic
//! (step 5).

use rayon::prelude::*;

use crate::calibrated::WindowCalibration;
use crate::error::AnalysisError;
use crate::geometry::CorrectedTrial;
use crate::quantity::Parameter;
use crate::rangerate::RateMode;
use crate::residuals::SensorResiduals;
use crate::stats::{self, median};
use crate::window_analysis::{WindowAnalysis, analyze_window_keeping};

/// How many standard deviations from the median make an outlier …
pub(crate) const OUTLIER_SIGMAS: f64 = 5.0;
/// … with σ estimated as this many MADs (the normal distribution's σ/MAD).
pub(crate) const SIGMA_PER_MAD: f64 = 1.4826;
/// |ξ − med| > 5 × 1.4826 × MAD is an outlier (method §10.9).
const MAD_LIMIT: f64 = OUTLIER_SIGMAS * SIGMA_PER_MAD;

/// The rule in words, from its constants: "5 x 1.4826 x MAD".
#[must_use]
pub(crate) fn outlier_rule_text() -> String {
    format!("{OUTLIER_SIGMAS} x {SIGMA_PER_MAD} x MAD")
}

/// The outlier rule of one pooled set of values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct OutlierRule {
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

/// What robust statistics removed (method §10.9 reporting).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobustSummary {
    /// Covered measurements excluded, per sensor in results order (the reference first).
    pub excluded: Vec<(String, usize)>,
    /// The reference's points that left each window's fit: (window number, count).
    pub reference_per_window: Vec<(usize, usize)>,
    /// Windows left with fewer than L + 2 points, by number.
    pub dropped_windows: Vec<usize>,
    /// Every measurement excluded, with its score and the parameter that gave it: the
    /// reference's in the order they left, then each other sensor's in time order.
    pub exclusions: Vec<Exclusion>,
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
fn outlier_rules(sets: &[&SensorResiduals]) -> [Option<OutlierRule>; 4] {
    fn column(set: &SensorResiduals, i: usize) -> &[f64] {
        match Parameter::ALL.get(i) {
            Some(&p) => set.column(p),
            None => &set.range_rate_mps,
        }
    }
    // Each rule gathers its own column and takes two medians of it: on every core.
    let rules: Vec<Option<OutlierRule>> = (0..4)
        .into_par_iter()
        .map(|i| OutlierRule::of(sets.iter().flat_map(|s| column(s, i).iter().copied())))
        .collect();
    [rules[0], rules[1], rules[2], rules[3]]
}

fn is_outlier_in_any(rules: &[Option<OutlierRule>; 4], set: &SensorResiduals, i: usize) -> bool {
    let values = values_of(set, i);
    rules
        .iter()
        .zip(values)
        .any(|(rule, value)| matches!((rule, value), (Some(rule), Some(v)) if rule.is_outlier(v)))
}

/// How the reference's outliers leave its window fits (method §10.9 steps 2 and 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReferenceRule {
    /// The rule in force: points are scored by their studentized residuals
    /// η = ξ/√(1 − ℓ), whose variance is σ² at every point of a window; the
    /// worst-scoring point leaves and the window is refitted, until no score is above 1.
    #[default]
    Studentized,
    /// The second rule, kept for the validation study's comparison: the same, scoring
    /// the raw residuals ξ. Their variance σ²(1 − ℓ) is smallest at a window's ends, so
    /// the fit follows an error there and a neighbour leaves instead.
    RawOneAtATime,
    /// The first rule, kept for the same comparison: every point flagged (by its raw
    /// residual) after the first fit leaves at once. One large outlier pulls its
    /// window's fit, so its neighbours are flagged with it.
    AllAtOnce,
}

impl ReferenceRule {
    fn studentized(self) -> bool {
        self == ReferenceRule::Studentized
    }
}

/// A point whose 1 − ℓ is at most this has no studentized residual: the fit passes
/// through it whatever its value, so its residual says nothing about it.
pub(crate) const LEVERAGE_GAP_MIN: f64 = 1e-12;

/// One measurement robust statistics excluded, and why (shown on hover).
#[derive(Debug, Clone, PartialEq)]
pub struct Exclusion {
    pub sensor: String,
    pub target: String,
    pub window: usize,
    pub time_s: f64,
    /// max_p |ξ_p − med_p| / c_p over the parameters with c_p > 0; above 1.
    pub score: f64,
    /// The parameter that gave the score: range, azimuth, elevation or range_rate.
    pub parameter: &'static str,
}

const PARAMETER_NAMES: [&str; 4] = ["range", "azimuth", "elevation", "range_rate"];

/// The values of measurement `i` of `set`: range, azimuth, elevation and range rate
/// (`None` without range rate).
fn values_of(set: &SensorResiduals, i: usize) -> [Option<f64>; 4] {
    [
        Some(set.range_m[i]),
        Some(set.azimuth_deg[i]),
        Some(set.elevation_deg[i]),
        set.range_rate_mps.get(i).copied(),
    ]
}

/// The values the reference's point `i` is scored by: its studentized residuals
/// ξ/√(1 − ℓ) with `leverages` of the current fit, or the raw ξ for the earlier rules;
/// `None` when 1 − ℓ ≤ [`LEVERAGE_GAP_MIN`] (neither pooled nor scored).
fn reference_values(
    set: &SensorResiduals,
    leverages: &[f64],
    i: usize,
    studentized: bool,
) -> Option<[Option<f64>; 4]> {
    let values = values_of(set, i);
    if !studentized {
        return Some(values);
    }
    let gap = 1.0 - leverages.get(i).copied()?;
    (gap > LEVERAGE_GAP_MIN).then(|| {
        let scale = gap.sqrt().recip();
        values.map(|v| v.map(|v| v * scale))
    })
}

/// The score of `values` and the parameter that gives it (the first of range,
/// azimuth, elevation, range rate on a tie); `None` when no rule applies.
fn score(rules: &[Option<OutlierRule>; 4], values: [Option<f64>; 4]) -> Option<(f64, &'static str)> {
    let mut best: Option<(f64, &'static str)> = None;
    for ((rule, value), name) in rules.iter().zip(values).zip(PARAMETER_NAMES) {
        if let (Some(rule), Some(v)) = (rule, value)
            && !v.is_nan()
        {
            let s = (v - rule.median).abs() / rule.limit;
            if best.is_none_or(|(b, _)| s > b) {
                best = Some((s, name));
            }
        }
    }
    best
}

/// Step 2: the reference's rules from the first-pass values of every window (its
/// studentized residuals, or the raw ones for the earlier rules).
fn reference_rules(first: &[WindowAnalysis], studentized: bool) -> [Option<OutlierRule>; 4] {
    let mut pools: [Vec<f64>; 4] = Default::default();
    for window in first {
        let Some(set) = window.residuals.first() else {
            continue;
        };
        for i in 0..set.len() {
            if let Some(values) = reference_values(set, &window.calibration.leverages, i, studentized) {
                for (pool, value) in pools.iter_mut().zip(values) {
                    pool.extend(value);
                }
            }
        }
    }
    let rules: Vec<Option<OutlierRule>> = pools
        .into_par_iter()
        .map(|pool| OutlierRule::of(pool.into_iter()))
        .collect();
    [rules[0], rules[1], rules[2], rules[3]]
}

/// How one window's reference came out of step 3.
struct RefittedWindow {
    /// `None`: dropped, too few points were left.
    analysis: Option<WindowAnalysis>,
    number: usize,
    exclusions: Vec<Exclusion>,
}

/// Step 3: the worst-scoring reference point leaves the fit (the earliest on a tie) and
/// the window is analysed again, until no score is above 1; a window that would keep
/// fewer than L + 2 points is dropped. Scores are of the studentized residuals of the
/// current fit, or of the raw ones for the second rule.
fn one_at_a_time(
    corrected: &CorrectedTrial,
    reference: &str,
    (order, rates): (usize, RateMode),
    rules: &[Option<OutlierRule>; 4],
    first: WindowAnalysis,
    studentized: bool,
) -> Result<RefittedWindow, AnalysisError> {
    let number = first.window.number;
    let points = first.window.last - first.window.first + 1;
    let mut keep = vec![true; points];
    let mut exclusions = Vec::new();
    let mut current = first;
    while let Some(set) = current.residuals.first() {
        // The reference's residual set holds exactly the kept points, in time order.
        let mut worst: Option<(usize, f64, &'static str)> = None;
        let leverages = &current.calibration.leverages;
        for i in 0..set.len() {
            if let Some((s, parameter)) =
                reference_values(set, leverages, i, studentized).and_then(|values| score(rules, values))
                && worst.is_none_or(|(_, w, _)| s > w)
            {
                worst = Some((i, s, parameter));
            }
        }
        let Some((kept_index, worst_score, parameter)) = worst.filter(|(_, s, _)| *s > 1.0) else {
            break;
        };
        let Some(index) = keep
            .iter()
            .enumerate()
            .filter(|(_, k)| **k)
            .map(|(i, _)| i)
            .nth(kept_index)
        else {
            break;
        };
        if set.len() - 1 < order + 2 {
            return Ok(RefittedWindow {
                analysis: None,
                number,
                exclusions,
            });
        }
        exclusions.push(Exclusion {
            sensor: reference.to_owned(),
            target: current.window.target.clone(),
            window: number,
            time_s: set.time_s[kept_index],
            score: worst_score,
            parameter,
        });
        keep[index] = false;
        current = analyze_window_keeping(corrected, reference, &current.window, order, rates, Some(&keep))?;
    }
    Ok(RefittedWindow {
        analysis: Some(current),
        number,
        exclusions,
    })
}

/// The first step 3: every point flagged after the first fit leaves at once.
fn all_at_once(
    corrected: &CorrectedTrial,
    reference: &str,
    (order, rates): (usize, RateMode),
    rules: &[Option<OutlierRule>; 4],
    first: WindowAnalysis,
) -> Result<RefittedWindow, AnalysisError> {
    let number = first.window.number;
    let Some(set) = first.residuals.first() else {
        return Ok(RefittedWindow {
            analysis: Some(first),
            number,
            exclusions: Vec::new(),
        });
    };
    let mut exclusions = Vec::new();
    let keep: Vec<bool> = (0..set.len())
        .map(|i| match score(rules, values_of(set, i)) {
            Some((s, parameter)) if s > 1.0 => {
                exclusions.push(Exclusion {
                    sensor: reference.to_owned(),
                    target: first.window.target.clone(),
                    window: number,
                    time_s: set.time_s[i],
                    score: s,
                    parameter,
                });
                false
            }
            _ => true,
        })
        .collect();
    let analysis = if exclusions.is_empty() {
        Some(first)
    } else if keep.len() - exclusions.len() < order + 2 {
        None
    } else {
        Some(analyze_window_keeping(
            corrected,
            reference,
            &first.window,
            order,
            rates,
            Some(&keep),
        )?)
    };
    Ok(RefittedWindow {
        analysis,
        number,
        exclusions,
    })
}

/// Steps 2–5 on a first analysis of the windows: the windows with the reference's
/// outliers refitted without them (or dropped), every other sensor's outliers moved
/// out of the statistics, and what was excluded.
///
/// # Errors
/// A refit whose normal equations do not factor.
pub(crate) fn robust_windows(
    corrected: &CorrectedTrial,
    reference: &str,
    order: usize,
    rates: RateMode,
    first: Vec<WindowAnalysis>,
    rule: ReferenceRule,
) -> Result<(Vec<WindowAnalysis>, RobustSummary), AnalysisError> {
    let mut summary = RobustSummary::default();
    // Step 2: the reference's scale, from the first pass, fixed from here on. Its range
    // rate counts only when it has range rate.
    let mut rules = reference_rules(&first, rule.studentized());
    if rates != RateMode::Fitted {
        rules[3] = None;
    }
    let fitting = (order, rates);
    let refitted: Vec<RefittedWindow> = first
        .into_par_iter()
        .map(|w| match rule {
            ReferenceRule::Studentized | ReferenceRule::RawOneAtATime => {
                one_at_a_time(corrected, reference, fitting, &rules, w, rule.studentized())
            }
            ReferenceRule::AllAtOnce => all_at_once(corrected, reference, fitting, &rules, w),
        })
        .collect::<Result<_, _>>()?;
    let mut windows = Vec::with_capacity(refitted.len());
    let mut reference_excluded = 0;
    for window in refitted {
        if !window.exclusions.is_empty() {
            summary
                .reference_per_window
                .push((window.number, window.exclusions.len()));
            reference_excluded += window.exclusions.len();
        }
        summary.exclusions.extend(window.exclusions);
        match window.analysis {
            Some(analysis) => windows.push(analysis),
            None => summary.dropped_windows.push(window.number),
        }
    }
    summary.excluded.push((reference.to_owned(), reference_excluded));
    // Step 5: every other sensor by its own residuals from the final fits.
    let sensors = corrected.sensors();
    for sensor in sensors.into_iter().filter(|s| *s != reference) {
        let sets: Vec<&SensorResiduals> = windows.iter().filter_map(|w| w.residuals_of(sensor)).collect();
        let rules = outlier_rules(&sets);
        let mut count = 0;
        for w in &mut windows {
            let number = w.window.number;
            if let Some(set) = w.residuals_of(sensor) {
                for i in 0..set.len() {
                    // Step 1's rule decides (as `exclude` below); the score is what the
                    // workbench shows.
                    if is_outlier_in_any(&rules, set, i)
                        && let Some((s, parameter)) = score(&rules, values_of(set, i))
                    {
                        summary.exclusions.push(Exclusion {
                            sensor: sensor.to_owned(),
                            target: w.window.target.clone(),
                            window: number,
                            time_s: set.time_s[i],
                            score: s,
                            parameter,
                        });
                    }
                }
            }
            count += exclude(w, sensor, |set, i| is_outlier_in_any(&rules, set, i));
        }
        summary.excluded.push((sensor.to_owned(), count));
    }
    Ok((windows, summary))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::within;

    #[test]
    fn a_point_the_fit_passes_through_is_neither_pooled_nor_scored() {
        let set = SensorResiduals {
            sensor: "fcr".into(),
            time_s: vec![0.0, 1.0, 2.0],
            range_m: vec![3.0, 1e6, 2.0],
            azimuth_deg: vec![0.1, 0.2, 0.3],
            elevation_deg: vec![0.0, 0.0, 0.0],
            range_rate_mps: Vec::new(),
        };
        // Leverage 0.75: η = ξ / √0.25 = 2ξ. Leverage 1 − 1e-13: no η at all, however
        // large its residual.
        let leverages = [0.75, 1.0 - 1e-13, 0.0];
        let eta = reference_values(&set, &leverages, 0, true).unwrap();
        assert!(within(eta[0].unwrap(), 6.0, 1e-12) && within(eta[1].unwrap(), 0.2, 1e-12));
        assert_eq!(eta[3], None, "no range rate");
        assert_eq!(reference_values(&set, &leverages, 1, true), None);
        assert_eq!(reference_values(&set, &leverages, 2, true).unwrap()[0], Some(2.0));
        // The earlier rules score the raw residual of every point.
        assert_eq!(
            reference_values(&set, &leverages, 1, false).unwrap()[0],
            Some(1e6)
        );
        assert_eq!(
            reference_values(&set, &[], 1, true),
            None,
            "no leverage known: not scored"
        );
    }

    #[test]
    fn median_and_mad_follow_the_spec() {
        // Sorted 1 2 2.5 3 4 100: an even count, median (2.5 + 3)/2 = 2.75. Deviations
        // sorted 0.25 0.25 0.75 1.25 1.75 97.25: MAD (0.75 + 1.25)/2 = 1.
        let values = [1.0, 2.0, 3.0, 4.0, 100.0, 2.5];
        let rule = OutlierRule::of(values.into_iter()).unwrap();
        assert_eq!(rule.median, 2.75);
        assert!(within(rule.limit, 5.0 * 1.4826, 1e-12));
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
