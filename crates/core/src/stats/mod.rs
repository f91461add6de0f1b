//! Bias, precision, the two-sample t-test and the verdicts of method §6, with every
//! statistic of one (sensor, parameter) gathered. K-S, chi-square, the large-sample
//! normality checks, histograms, the distributions, Anderson–Darling (method §9) and
//! compensated sums are beside them.

pub mod anderson_darling;
mod chi_square;
pub(crate) mod compensated_sum;
pub mod distributions;
mod histogram;
mod ks;
pub mod normality;
mod tail_logs;

pub use chi_square::Chi2Test;
pub use histogram::{Histogram, plot_range};
pub use ks::{KsGap, KsTest, ks_gap, ks_test};
pub(crate) use normality::ks_and_chi2;

use crate::stats::distributions::{t_quantile, t_two_sided_p};

/// The per-parameter verdict of method §6 / §7.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Reference,
    Biased,
    Unbiased,
    Undetermined,
}

impl Verdict {
    /// Every verdict's text, as tables write it.
    pub const ALL_TEXT: [&'static str; 4] = ["reference", "biased", "unbiased", "undetermined"];

    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Reference => "reference",
            Verdict::Biased => "biased",
            Verdict::Unbiased => "unbiased",
            Verdict::Undetermined => "undetermined",
        }
    }

    /// method §6: |t| > T₁ biased; |t| ≤ T₂ unbiased; otherwise undetermined.
    #[must_use]
    pub fn from_t(t: f64, crit_01: f64, crit_001: f64) -> Self {
        if t.abs() > crit_001 {
            Verdict::Biased
        } else if t.abs() <= crit_01 {
            Verdict::Unbiased
        } else {
            Verdict::Undetermined
        }
    }
}

/// Mean, sample standard deviation and the bias interval (method §6, Eq. 12–13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub bias: f64,
    pub precision: f64,
    pub std_error: f64,
    pub ci95_low: f64,
    pub ci95_high: f64,
}

/// Two-sample pooled Student t against the reference (method §6, Eq. 17).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TTest {
    pub t: f64,
    pub dof: usize,
    pub crit_01: f64,
    pub crit_001: f64,
    pub p_value: f64,
}

/// All method §6 statistics of one (sensor, parameter).
#[derive(Debug, Clone, PartialEq)]
pub struct ParamStats {
    pub n: usize,
    /// `None` when n < 2.
    pub summary: Option<Summary>,
    /// `None` when n < 2 or σ = 0.
    pub ks: Option<KsTest>,
    /// `None` when not applicable (n < 20) or σ = 0.
    pub chi2: Option<Chi2Test>,
    /// `None` for the reference, when n < 2 or when the pooled variance is 0.
    pub t_test: Option<TTest>,
    pub verdict: Verdict,
}

impl ParamStats {
    /// K-S and chi-square pass where applicable.
    #[must_use]
    pub fn normality_passes(&self) -> bool {
        self.ks.is_none_or(|k| k.pass) && self.chi2.is_none_or(|c| c.pass)
    }
}

/// `values` in ascending [`f64::total_cmp`] order. Sorted as integers: each value's
/// bits mapped to a key whose unsigned order is that order, which sorts a quarter
/// faster than comparing floats, in the same buffer (the collects are in place).
#[must_use]
pub fn sorted(values: Vec<f64>) -> Vec<f64> {
    const SIGN: u64 = 1 << 63;
    let mut keys: Vec<u64> = values
        .into_iter()
        .map(|v| {
            let bits = v.to_bits();
            if bits & SIGN == 0 { bits | SIGN } else { !bits }
        })
        .collect();
    keys.sort_unstable();
    keys.into_iter()
        .map(|key| f64::from_bits(if key & SIGN == 0 { !key } else { key & !SIGN }))
        .collect()
}

/// The median of `values` (for an even count the mean of the two middle ones), which
/// it reorders. Found by selection, not by sorting: the same order statistics, so the
/// same bits, in linear time (robust statistics take two medians of every sensor's
/// residuals, and sorting them was a third of that analysis).
#[must_use]
pub fn median(values: &mut [f64]) -> Option<f64> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let (below, &mut upper, _) = values.select_nth_unstable_by(n / 2, f64::total_cmp);
    if n % 2 == 1 {
        return Some(upper);
    }
    // The values below the upper middle one are the smaller half: their largest is the
    // lower middle one.
    let lower = below.iter().copied().max_by(f64::total_cmp)?;
    Some(f64::midpoint(lower, upper))
}

/// Sample mean and standard deviation (divisor n − 1); `None` when n < 2.
#[must_use]
pub fn mean_and_sd(values: &[f64]) -> Option<(f64, f64)> {
    Moments::of(values.iter().copied()).map(|m| (m.mean, m.sd))
}

/// n, mean and sample standard deviation: all a two-sample t-test needs of the
/// reference's side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments {
    pub n: usize,
    pub mean: f64,
    pub sd: f64,
}

impl Moments {
    /// [`mean_and_sd`] of values met in order, e.g. spread over windows: the same
    /// sums in the same order, so the same bits as over one slice. `None` when n < 2.
    #[must_use]
    pub fn of(values: impl Iterator<Item = f64> + Clone) -> Option<Self> {
        // Counted while summing: one pass fewer over values spread across windows.
        let (n, sum) = values
            .clone()
            .fold((0usize, -0.0), |(n, sum), v| (n + 1, sum + v));
        if n < 2 {
            return None;
        }
        let mean = sum / n as f64;
        let ss: f64 = values.map(|v| (v - mean) * (v - mean)).sum();
        Some(Moments {
            n,
            mean,
            sd: (ss / (n - 1) as f64).sqrt(),
        })
    }
}

/// method §6: bias, precision, standard error and 95 % interval.
#[must_use]
pub fn summarize(values: &[f64]) -> Option<Summary> {
    Moments::of(values.iter().copied()).map(Summary::of_moments)
}

impl Summary {
    /// [`summarize`] of values whose moments are known.
    #[must_use]
    pub fn of_moments(moments: Moments) -> Self {
        let Moments {
            n,
            mean: bias,
            sd: precision,
        } = moments;
        let n = n as f64;
        let std_error = precision / n.sqrt();
        let half_width = t_quantile(0.975, n - 1.0) * std_error;
        Summary {
            bias,
            precision,
            std_error,
            ci95_low: bias - half_width,
            ci95_high: bias + half_width,
        }
    }
}

/// method §6 (Eq. 14): z = (ξ − ξ̄)/σ sorted ascending.
#[must_use]
pub fn normalised_sorted(values: &[f64], summary: &Summary) -> Vec<f64> {
    sorted(
        values
            .iter()
            .map(|v| (v - summary.bias) / summary.precision)
            .collect(),
    )
}

/// method §6 (Eq. 17): sensor 1 against the reference (sensor 2). `None` when either
/// has fewer than 2 values or the pooled variance is 0.
#[must_use]
pub fn t_test(sensor: &[f64], reference: &[f64]) -> Option<TTest> {
    t_test_of_moments(
        Moments::of(sensor.iter().copied())?,
        Moments::of(reference.iter().copied())?,
    )
}

/// [`t_test`] from the two sides' moments.
#[must_use]
pub(crate) fn t_test_of_moments(sensor: Moments, reference: Moments) -> Option<TTest> {
    let (mean1, sd1, mean2, sd2) = (sensor.mean, sensor.sd, reference.mean, reference.sd);
    let (n1, n2) = (sensor.n as f64, reference.n as f64);
    let dof = sensor.n + reference.n - 2;
    let pooled = ((n1 - 1.0) * sd1 * sd1 + (n2 - 1.0) * sd2 * sd2) / dof as f64;
    let variance = pooled * (1.0 / n1 + 1.0 / n2);
    if !(variance > 0.0) {
        return None;
    }
    let t = (mean1 - mean2) / variance.sqrt();
    let nu = dof as f64;
    Some(TTest {
        t,
        dof,
        crit_01: t_quantile(1.0 - 0.005, nu),
        crit_001: t_quantile(1.0 - 0.0005, nu),
        p_value: t_two_sided_p(t, nu),
    })
}

fn one_sample_t_test_of(moments: Moments) -> Option<TTest> {
    let Moments { n, mean, sd } = moments;
    if !(sd > 0.0) {
        return None;
    }
    let dof = n - 1;
    let nu = dof as f64;
    let t = mean / (sd / (n as f64).sqrt());
    Some(TTest {
        t,
        dof,
        crit_01: t_quantile(1.0 - 0.005, nu),
        crit_001: t_quantile(1.0 - 0.0005, nu),
        p_value: t_two_sided_p(t, nu),
    })
}

/// Every method §6 statistic of one (sensor, parameter) from slices of its values and
/// of the reference's. `reference` is `None` for the reference sensor itself.
#[cfg(test)]
fn param_stats_of_slices(values: &[f64], reference: Option<&[f64]>) -> ParamStats {
    let against = reference.map_or(Against::Reference, |r| {
        Against::TwoSample(Moments::of(r.iter().copied()))
    });
    param_stats_of_values(values.to_vec(), against)
}

/// What a row's t-test compares against: nothing (the reference's own row), the
/// reference's moments (`None` when it has fewer than 2 values), or zero (method §10.4
/// without a range-rate reference).
#[derive(Debug, Clone, Copy)]
pub enum Against {
    Reference,
    TwoSample(Option<Moments>),
    OneSample,
}

/// The method §6 statistics of values it may reorder: they are normalised and sorted
/// in place for K-S and chi-square, so a million residuals need no second copy.
#[must_use]
pub(crate) fn param_stats_of_values(mut values: Vec<f64>, against: Against) -> ParamStats {
    let n = values.len();
    let own = Moments::of(values.iter().copied());
    let summary = own.map(Summary::of_moments);
    let normality = match &summary {
        Some(s) if s.precision > 0.0 => {
            for v in &mut values {
                *v = (*v - s.bias) / s.precision;
            }
            Some(ks_and_chi2(values))
        }
        _ => None,
    };
    param_stats_of_parts(n, own, summary, normality, against)
}

/// [`param_stats_of_values`] of `values` (at most `at_most` of them) whose moments `own` are
/// known (shared with the calibrated statistics): they are read once, normalised as
/// they are gathered for K-S and chi-square.
#[must_use]
pub(crate) fn param_stats_with_moments(
    values: impl Iterator<Item = f64>,
    at_most: usize,
    own: Option<Moments>,
    against: Against,
) -> ParamStats {
    let summary = own.map(Summary::of_moments);
    let (n, normality) = match (own, &summary) {
        // Fewer than two values: no moments, and the count is all there is to say.
        (None, _) | (_, None) => (values.count(), None),
        (Some(moments), Some(s)) if s.precision > 0.0 => {
            let mut z = Vec::with_capacity(at_most);
            // Internal iteration: values spread over windows are a flattened filter,
            // which `extend` would step through one `next` at a time.
            values.for_each(|v| z.push((v - s.bias) / s.precision));
            (moments.n, Some(ks_and_chi2(z)))
        }
        (Some(moments), Some(_)) => (moments.n, None),
    };
    param_stats_of_parts(n, own, summary, normality, against)
}

/// A parameter's statistics from its parts: the count, its moments and summary, its
/// K-S and chi-square, and what its t-test compares against.
fn param_stats_of_parts(
    n: usize,
    own: Option<Moments>,
    summary: Option<Summary>,
    normality: Option<(KsTest, Option<Chi2Test>)>,
    against: Against,
) -> ParamStats {
    let (ks, chi2) = normality.map_or((None, None), |(ks, chi2)| (Some(ks), chi2));
    let test = match against {
        Against::Reference => None,
        Against::TwoSample(reference) => Some(own.zip(reference).and_then(|(o, r)| t_test_of_moments(o, r))),
        Against::OneSample => Some(own.and_then(one_sample_t_test_of)),
    };
    let (t_test, verdict) = match test {
        None => (None, Verdict::Reference),
        Some(Some(t)) => (Some(t), Verdict::from_t(t.t, t.crit_01, t.crit_001)),
        Some(None) => (None, Verdict::Undetermined),
    };
    ParamStats {
        n,
        summary,
        ks,
        chi2,
        t_test,
        verdict,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::within;
    use proptest::strategy::Strategy as _;

    #[test]
    fn integer_keys_sort_like_total_cmp() {
        let mut values = vec![
            3.5,
            -0.0,
            0.0,
            -2.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            1e300,
            -1e300,
            5e-324,
            -5e-324,
            2.0,
        ];
        for i in 0..1000 {
            values.push((f64::from(i) * 0.7).sin() * 1e3);
        }
        let mut expected = values.clone();
        expected.sort_unstable_by(f64::total_cmp);
        let got = sorted(values);
        assert!(got.iter().zip(&expected).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(got.len(), expected.len());
    }

    #[test]
    fn median_even_and_odd() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&mut [7.0]), Some(7.0));
        assert_eq!(median(&mut []), None);
    }

    /// The median as defined: the middle of the sorted values, or the mean of the two.
    fn median_of_sorted(sorted: &[f64]) -> Option<f64> {
        let n = sorted.len();
        match n {
            0 => None,
            _ if n % 2 == 1 => Some(sorted[n / 2]),
            _ => Some(f64::midpoint(sorted[n / 2 - 1], sorted[n / 2])),
        }
    }

    proptest::proptest! {
        /// Selection finds the middle of the sorted values, ties, signed zeros and
        /// infinities included, to the bit.
        #[test]
        fn median_by_selection_is_the_middle_of_the_sorted_values(
            mut values in proptest::collection::vec(
                proptest::prop_oneof![
                    (-4i32..4).prop_map(f64::from),
                    proptest::num::f64::NORMAL,
                    proptest::strategy::Just(-0.0),
                    proptest::strategy::Just(f64::INFINITY),
                    proptest::strategy::Just(f64::NEG_INFINITY),
                ],
                1..200,
            )
        ) {
            let mut sorted_values = values.clone();
            sorted_values.sort_unstable_by(f64::total_cmp);
            let expected = median_of_sorted(&sorted_values).map(f64::to_bits);
            proptest::prop_assert_eq!(median(&mut values).map(f64::to_bits), expected);
        }
    }

    pub(crate) const SAMPLE: [f64; 24] = [
        0.3, -1.2, 0.8, 2.1, -0.4, 0.0, 1.5, -2.2, 0.9, -0.7, 0.2, 1.1, -1.6, 0.6, -0.1, 0.4, -0.9, 1.8,
        -0.3, 0.7, -1.1, 0.5, 1.3, -0.5,
    ];

    #[test]
    fn summary_matches_numpy() {
        // numpy: x.mean(), x.std(ddof=1); scipy.stats.t.ppf(0.975, 23)
        let s = summarize(&SAMPLE).unwrap();
        assert!(within(s.bias, 0.133_333_333_333_333_36, 1e-15));
        assert!(within(s.precision, 1.084_943_062_688_251, 1e-14));
        let half = 2.068_657_610_419_048_6 * 1.084_943_062_688_251 / 24f64.sqrt();
        assert!(within(s.ci95_high, s.bias + half, 1e-12));
    }

    #[test]
    fn t_test_matches_scipy() {
        let other: Vec<f64> = SAMPLE.iter().map(|v| v * 1.5 + 0.9).collect();
        // scipy.stats.ttest_ind(other, x, equal_var=True)
        let t = t_test(&other, &SAMPLE).unwrap();
        assert_eq!(t.dof, 46);
        assert!(within(t.t, 2.421_217_121_483_428, 1e-9), "{}", t.t);
        assert!(
            within(t.p_value, 0.019_471_347_451_795_025, 1e-12),
            "{}",
            t.p_value
        );
        // scipy.stats.t.ppf(0.995, 46) = 2.6870134922422158, t.ppf(0.9995, 46) = 3.5149572054818425
        assert!(within(t.crit_01, 2.687_013_492_242_215_8, 1e-11));
        assert!(within(t.crit_001, 3.514_957_205_481_842_5, 1e-11));
        assert_eq!(Verdict::from_t(t.t, t.crit_01, t.crit_001), Verdict::Unbiased);
        assert_eq!(Verdict::from_t(3.0, t.crit_01, t.crit_001), Verdict::Undetermined);
        assert_eq!(Verdict::from_t(-3.6, t.crit_01, t.crit_001), Verdict::Biased);
    }

    #[test]
    fn degenerate_inputs() {
        let one = param_stats_of_slices(&[1.0], Some(&SAMPLE));
        assert_eq!(one.n, 1);
        assert!(one.summary.is_none() && one.t_test.is_none());
        assert_eq!(one.verdict, Verdict::Undetermined);
        let constant = param_stats_of_slices(&[2.0; 30], Some(&[2.0; 30]));
        assert_eq!(constant.summary.unwrap().precision, 0.0);
        assert!(constant.ks.is_none() && constant.chi2.is_none() && constant.t_test.is_none());
        assert_eq!(constant.verdict, Verdict::Undetermined);
    }
}
