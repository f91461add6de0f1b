//! SPEC §10.9: robust statistics. Outliers by the median and the median absolute
//! deviation, the reference's outliers out of its fits, other sensors' outliers out of
//! every statistic.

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
        if sorted.is_empty() {
            return None;
        }
        sorted.sort_unstable_by(f64::total_cmp);
        let median = median_of_sorted(&sorted);
        let mut deviations: Vec<f64> = sorted.iter().map(|v| (v - median).abs()).collect();
        deviations.sort_unstable_by(f64::total_cmp);
        let mad = median_of_sorted(&deviations);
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

/// For an even count the mean of the two middle values.
fn median_of_sorted(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        f64::midpoint(sorted[n / 2 - 1], sorted[n / 2])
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
