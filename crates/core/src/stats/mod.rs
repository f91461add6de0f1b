//! Bias, precision, K-S, chi-square and the two-sample t-test (method §6), with the
//! distributions, the large-sample normality checks, Anderson–Darling (method §9) and
//! compensated sums beside them.

pub mod anderson_darling;
pub(crate) mod compensated_sum;
pub mod distributions;
pub mod normality;
mod tail_logs;

use crate::stats::distributions::{
    chi2_quantile, normal_cdf, normal_pdf, normal_quantile, t_quantile, t_two_sided_p,
};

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

/// Kolmogorov–Smirnov normality check (method §6, Eq. 15).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KsTest {
    pub d: f64,
    pub threshold: f64,
    pub pass: bool,
}

/// Chi-square normality check with equiprobable bins (method §6, Eq. 16).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chi2Test {
    pub statistic: f64,
    pub dof: usize,
    pub threshold: f64,
    pub pass: bool,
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

/// K-S and chi-square of normalised values in any order: sorted when few, else from
/// buckets without a sort (`normality.rs`), with the same numbers.
#[must_use]
pub(crate) fn ks_and_chi2(z: Vec<f64>) -> (KsTest, Option<Chi2Test>) {
    let n = z.len();
    if n < crate::stats::normality::BUCKETED_FROM {
        let z = sorted(z);
        return (ks_test(&z), chi2_test(&z));
    }
    let edges = equiprobable_edges((n / 5).min(20));
    let (d, bins) = crate::stats::normality::ks_distance_and_bins(&z, &edges);
    (ks_of_distance(d, n), Some(chi2_from_counts(&bins, n)))
}

fn ks_of_distance(d: f64, n: usize) -> KsTest {
    let threshold = 1.36 / (n as f64 - 1.0).sqrt();
    KsTest {
        d,
        threshold,
        pass: d <= threshold,
    }
}

/// method §6: D = max_i max(i/n − Φ(z_(i)), Φ(z_(i)) − (i−1)/n), threshold 1.36/√(n−1).
#[must_use]
pub fn ks_test(sorted_z: &[f64]) -> KsTest {
    let n = sorted_z.len() as f64;
    let gap = |i: usize, cdf: f64| {
        let i = i as f64 + 1.0;
        (i / n - cdf).max(cdf - (i - 1.0) / n)
    };
    // Φ rises with z, so across a block of sorted values the gap is bounded by Φ at
    // the block's ends. A block whose bound stays below the largest gap so far cannot
    // hold D and is skipped: D is the same number, from a fraction of the Φ evaluations.
    let mut d: f64 = 0.0;
    for start in (0..sorted_z.len()).step_by(KS_BLOCK) {
        let end = (start + KS_BLOCK).min(sorted_z.len()) - 1;
        let (low, high) = (normal_cdf(sorted_z[start]), normal_cdf(sorted_z[end]));
        let bound = ((end + 1) as f64 / n - low).max(high - start as f64 / n);
        if bound + KS_BOUND_MARGIN < d {
            continue;
        }
        for (i, &z) in sorted_z.iter().enumerate().take(end + 1).skip(start) {
            d = d.max(gap(i, normal_cdf(z)));
        }
    }
    ks_of_distance(d, sorted_z.len())
}

/// Values per block of [`ks_test`]'s bound.
const KS_BLOCK: usize = 64;
/// Room for Φ as computed to step back by rounding where the true Φ rises.
const KS_BOUND_MARGIN: f64 = 1e-12;

/// Where the K-S distance lies (for the K-S plot): at `z`, the empirical CDF `edf`
/// against Φ(z) = `cdf`; `d` = |edf − cdf| is the D of [`ks_test`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KsGap {
    pub d: f64,
    pub z: f64,
    pub edf: f64,
    pub cdf: f64,
}

/// The largest gap between the empirical CDF of `sorted_z` (both sides of each step)
/// and Φ, the first one where several are equal; `None` for no values.
#[must_use]
pub fn ks_gap(sorted_z: &[f64]) -> Option<KsGap> {
    let n = sorted_z.len() as f64;
    let mut worst: Option<KsGap> = None;
    for (i, &z) in sorted_z.iter().enumerate() {
        let cdf = normal_cdf(z);
        for edf in [i as f64 / n, (i as f64 + 1.0) / n] {
            let d = (edf - cdf).abs();
            if worst.is_none_or(|w| d > w.d) {
                worst = Some(KsGap { d, z, edf, cdf });
            }
        }
    }
    worst
}

/// Counts of `values` in `bins` equal bins from the smallest to the largest value
/// (the largest in the last bin), for histograms.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    pub low: f64,
    pub bin_width: f64,
    pub counts: Vec<usize>,
}

/// Share of the values a plot's axis leaves out at each end: a handful of wild
/// values then no longer squeeze the bulk of a million into a line.
const PLOT_TAIL_SHARE: f64 = 0.001;

/// The span a plot's axis gives `values`: from the 0.1 % to the 99.9 % quantile, widened
/// to hold `also` (zero, the bias) and padded by a tenth. `None` for no finite value.
#[must_use]
pub fn plot_range(values: &[f64], also: &[f64]) -> Option<(f64, f64)> {
    let mut finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() {
        return None;
    }
    let n = finite.len();
    let lo_rank = ((n as f64 - 1.0) * PLOT_TAIL_SHARE).floor() as usize;
    let hi_rank = ((n as f64 - 1.0) * (1.0 - PLOT_TAIL_SHARE)).ceil() as usize;
    let (_, &mut lo, _) = finite.select_nth_unstable_by(lo_rank, f64::total_cmp);
    let (_, &mut hi, _) = finite.select_nth_unstable_by(hi_rank.min(n - 1), f64::total_cmp);
    let (lo, hi) = also
        .iter()
        .filter(|v| v.is_finite())
        .fold((lo, hi), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let pad = ((hi - lo) * 0.1).max(hi.abs().max(lo.abs()).max(1e-9) * 1e-3);
    Some((lo - pad, hi + pad))
}

impl Histogram {
    /// The histogram a plot draws: √n bins (5 to 40) over the plot's axis span (see
    /// [`plot_range`]), and how many values lie beyond it.
    #[must_use]
    pub fn for_plot(values: &[f64]) -> Option<(Self, usize)> {
        let bins = ((values.len() as f64).sqrt().ceil() as usize).clamp(5, 40);
        plot_range(values, &[0.0]).and_then(|range| Histogram::over(values, bins, range))
    }

    /// `None` for no values or no bins.
    #[must_use]
    pub fn of(values: &[f64], bins: usize) -> Option<Self> {
        if values.is_empty() || bins == 0 {
            return None;
        }
        let (low, high) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let bin_width = ((high - low) / bins as f64).max(f64::MIN_POSITIVE);
        let mut counts = vec![0usize; bins];
        for v in values {
            counts[(((v - low) / bin_width) as usize).min(bins - 1)] += 1;
        }
        Some(Histogram {
            low,
            bin_width,
            counts,
        })
    }

    /// `bins` equal bins over [low, high] (a plot's axis range), and how many values
    /// fell outside it and are in no bin. `None` for no bins or an empty range.
    #[must_use]
    pub fn over(values: &[f64], bins: usize, (low, high): (f64, f64)) -> Option<(Self, usize)> {
        if bins == 0 || !(high > low) {
            return None;
        }
        let bin_width = (high - low) / bins as f64;
        let mut counts = vec![0usize; bins];
        let mut outside = 0;
        for &v in values {
            if v >= low && v <= high {
                counts[(((v - low) / bin_width) as usize).min(bins - 1)] += 1;
            } else {
                outside += 1;
            }
        }
        Some((
            Histogram {
                low,
                bin_width,
                counts,
            },
            outside,
        ))
    }

    /// The right edge of the last bin.
    #[must_use]
    pub fn high(&self) -> f64 {
        self.low + self.bin_width * self.counts.len() as f64
    }

    /// The count a normal N(mean, sd²) of the same total predicts per bin at `x`: the
    /// fitted density scaled to the histogram.
    #[must_use]
    pub fn expected_count(&self, x: f64, mean: f64, sd: f64) -> f64 {
        let total: usize = self.counts.iter().sum();
        total as f64 * self.bin_width * normal_pdf((x - mean) / sd) / sd
    }
}

thread_local! {
    /// Bin edges Φ⁻¹(j/k) for k = 0..=20 (empty below 4): the same in every window.
    static EDGES: Vec<Vec<f64>> = (0..=20usize)
        .map(|k| if k < 4 { Vec::new() } else { (1..k).map(|j| normal_quantile(j as f64 / k as f64)).collect() })
        .collect();
    /// χ²₀.₉₉(dof) for dof = 0..=17 (0 unused).
    static CHI2_THRESHOLDS: Vec<f64> = (0..=17usize).map(|dof| if dof == 0 { f64::NAN } else { chi2_quantile(0.99, dof as f64) }).collect();
}

fn equiprobable_edges(k: usize) -> Vec<f64> {
    EDGES.with(|e| e[k].clone())
}

/// method §6: k = min(20, ⌊n/5⌋) equiprobable bins; `None` below n = 20.
#[must_use]
pub(crate) fn chi2_test(sorted_z: &[f64]) -> Option<Chi2Test> {
    let n = sorted_z.len();
    if n < 20 {
        return None;
    }
    let k = (n / 5).min(20);
    let edges = equiprobable_edges(k);
    // The values are sorted, so each bin is a run: its end is where the next edge starts.
    // A value equal to an edge falls in the upper bin.
    let mut observed = Vec::with_capacity(k);
    let mut start = 0;
    for &edge in &edges {
        let end = start + sorted_z[start..].partition_point(|&z| z < edge);
        observed.push(end - start);
        start = end;
    }
    observed.push(n - start);
    Some(chi2_from_counts(&observed, n))
}

/// The statistic of [`chi2_test`] from its bins' counts (k = their number) over n values.
#[must_use]
pub(crate) fn chi2_from_counts(observed: &[usize], n: usize) -> Chi2Test {
    let k = observed.len();
    let expected = n as f64 / k as f64;
    let statistic = observed
        .iter()
        .map(|&o| (o as f64 - expected).powi(2) / expected)
        .sum();
    let dof = k - 3;
    let threshold = CHI2_THRESHOLDS.with(|t| t[dof]);
    Chi2Test {
        statistic,
        dof,
        threshold,
        pass: statistic < threshold,
    }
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

/// Every method §6 statistic of one (sensor, parameter). `reference` is `None` for the
/// reference sensor itself.
#[cfg(test)]
fn param_stats(values: &[f64], reference: Option<&[f64]>) -> ParamStats {
    let against = reference.map_or(Against::Reference, |r| {
        Against::TwoSample(Moments::of(r.iter().copied()))
    });
    param_stats_of(values.to_vec(), against)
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
pub(crate) fn param_stats_of(mut values: Vec<f64>, against: Against) -> ParamStats {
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
    param_stats_from(n, own, summary, normality, against)
}

/// [`param_stats_of`] of `values` (at most `at_most` of them) whose moments `own` are
/// known (shared with the calibrated statistics): they are read once, normalised as
/// they are gathered for K-S and chi-square.
#[must_use]
pub(crate) fn param_stats_with(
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
    param_stats_from(n, own, summary, normality, against)
}

fn param_stats_from(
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
    use proptest::strategy::Strategy as _;

    #[test]
    fn the_blocked_ks_distance_is_the_distance_over_every_value() {
        use rand::SeedableRng;
        use rand_distr::Distribution;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for (n, shape) in [
            (10, 1.0),
            (65, 1.0),
            (1000, 1.0),
            (20_000, 1.0),
            (20_000, 1.3),
            (5000, 0.5),
        ] {
            let normal = rand_distr::Normal::new(0.0, shape).unwrap();
            let mut z: Vec<f64> = (0..n).map(|_| normal.sample(&mut rng)).collect();
            z.sort_unstable_by(f64::total_cmp);
            let nf = z.len() as f64;
            let every = z
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    let cdf = normal_cdf(v);
                    let i = i as f64 + 1.0;
                    (i / nf - cdf).max(cdf - (i - 1.0) / nf)
                })
                .fold(0.0, f64::max);
            assert_eq!(ks_test(&z).d.to_bits(), every.to_bits(), "n = {n}, sd = {shape}");
        }
    }

    #[test]
    fn bucketed_tests_give_the_sorted_tests_numbers() {
        use rand::SeedableRng;
        use rand_distr::Distribution;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let normal = rand_distr::Normal::new(0.0, 1.0).unwrap();
        let samples: Vec<(&str, Vec<f64>)> = vec![
            ("normal", (0..300_000).map(|_| normal.sample(&mut rng)).collect()),
            (
                "too wide",
                (0..150_000).map(|_| 1.4 * normal.sample(&mut rng)).collect(),
            ),
            (
                "two humps",
                (0..200_000)
                    .map(|i| normal.sample(&mut rng) * 0.4 + if i % 2 == 0 { 1.0 } else { -1.0 })
                    .collect(),
            ),
            // Coarsely rounded: long runs of equal values, some on bucket edges.
            (
                "rounded",
                (0..120_000)
                    .map(|_| (normal.sample(&mut rng) * 20.0).round() / 20.0)
                    .collect(),
            ),
        ];
        for (name, z) in samples {
            assert!(z.len() >= crate::stats::normality::BUCKETED_FROM);
            let (ks, chi2) = ks_and_chi2(z.clone());
            let mut sorted_z = z;
            sorted_z.sort_unstable_by(f64::total_cmp);
            assert_eq!(ks.d.to_bits(), ks_test(&sorted_z).d.to_bits(), "{name}");
            assert_eq!(ks, ks_test(&sorted_z), "{name}");
            assert_eq!(chi2, chi2_test(&sorted_z), "{name}");
        }
    }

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

    const SAMPLE: [f64; 24] = [
        0.3, -1.2, 0.8, 2.1, -0.4, 0.0, 1.5, -2.2, 0.9, -0.7, 0.2, 1.1, -1.6, 0.6, -0.1, 0.4, -0.9, 1.8,
        -0.3, 0.7, -1.1, 0.5, 1.3, -0.5,
    ];

    #[test]
    fn summary_matches_numpy() {
        // numpy: x.mean(), x.std(ddof=1); scipy.stats.t.ppf(0.975, 23)
        let s = summarize(&SAMPLE).unwrap();
        assert!((s.bias - 0.133_333_333_333_333_36).abs() < 1e-15);
        assert!((s.precision - 1.084_943_062_688_251).abs() < 1e-14);
        let half = 2.068_657_610_419_048_6 * 1.084_943_062_688_251 / 24f64.sqrt();
        assert!((s.ci95_high - (s.bias + half)).abs() < 1e-12);
    }

    #[test]
    fn ks_matches_scipy() {
        let s = summarize(&SAMPLE).unwrap();
        let z = normalised_sorted(&SAMPLE, &s);
        // scipy.stats.kstest((x - x.mean()) / x.std(ddof=1), "norm").statistic
        let ks = ks_test(&z);
        assert!((ks.d - 0.066_165_117_935_758_8).abs() < 1e-12, "{}", ks.d);
        assert!((ks.threshold - 1.36 / 23f64.sqrt()).abs() < 1e-15);
        assert!(ks.pass);
    }

    #[test]
    fn the_ks_gap_is_the_ks_distance_and_lies_on_the_empirical_cdf() {
        let s = summarize(&SAMPLE).unwrap();
        let z = normalised_sorted(&SAMPLE, &s);
        let gap = ks_gap(&z).unwrap();
        assert_eq!(gap.d, ks_test(&z).d);
        assert_eq!(gap.cdf, normal_cdf(gap.z));
        let i = z.iter().position(|&v| v == gap.z).unwrap() as f64;
        let n = z.len() as f64;
        assert!(gap.edf == i / n || gap.edf == (i + 1.0) / n, "{gap:?}");
        assert_eq!(ks_gap(&[]), None);
    }

    #[test]
    fn the_range_leaves_a_few_wild_values_out_and_keeps_zero() {
        // 10 000 values in [5, 6] and 5 wild ones at 1000: the axis spans the bulk.
        let mut values: Vec<f64> = (0..10_000).map(|i| 5.0 + f64::from(i) / 10_000.0).collect();
        values.extend([1000.0; 5]);
        let (lo, hi) = plot_range(&values, &[0.0]).expect("values");
        assert!(lo < 0.0 && lo > -1.0, "{lo}");
        assert!(hi > 6.0 && hi < 7.0, "{hi}");
        assert_eq!(plot_range(&[f64::NAN], &[]), None);
    }

    #[test]
    fn histogram_counts_every_value_and_scales_the_density_to_the_counts() {
        let h = Histogram::of(&SAMPLE, 6).unwrap();
        assert_eq!(h.counts.iter().sum::<usize>(), SAMPLE.len());
        let max = SAMPLE.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (h.high() - max).abs() < 1e-12,
            "the largest value closes the last bin"
        );
        // At the mean, N · w · φ(0) / σ.
        let expected = 24.0 * h.bin_width / (2.0 * std::f64::consts::PI).sqrt() / 2.0;
        assert!((h.expected_count(1.0, 1.0, 2.0) - expected).abs() < 1e-12);
        assert_eq!(Histogram::of(&[], 5), None);
    }

    #[test]
    fn chi2_bins_and_threshold() {
        let s = summarize(&SAMPLE).unwrap();
        let z = normalised_sorted(&SAMPLE, &s);
        let chi2 = chi2_test(&z).unwrap();
        // n = 24: k = 4 bins, edges norm.ppf([.25, .5, .75]); dof 1; chi2.ppf(0.99, 1).
        assert_eq!(chi2.dof, 1);
        assert!((chi2.threshold - 6.634_896_601_021_214_5).abs() < 1e-12);
        // Counts per bin computed by hand from z: see the python below.
        // np.histogram(z, [-inf, -0.6745, 0, 0.6745, inf]) -> [6, 5, 7, 6]; E = 6
        assert!(
            (chi2.statistic - (0.0 + 1.0 + 1.0 + 0.0) / 6.0).abs() < 1e-12,
            "{}",
            chi2.statistic
        );
        assert!(chi2_test(&z[..19]).is_none());
    }

    #[test]
    fn t_test_matches_scipy() {
        let other: Vec<f64> = SAMPLE.iter().map(|v| v * 1.5 + 0.9).collect();
        // scipy.stats.ttest_ind(other, x, equal_var=True)
        let t = t_test(&other, &SAMPLE).unwrap();
        assert_eq!(t.dof, 46);
        assert!((t.t - 2.421_217_121_483_428).abs() < 1e-9, "{}", t.t);
        assert!(
            (t.p_value - 0.019_471_347_451_795_025).abs() < 1e-12,
            "{}",
            t.p_value
        );
        // scipy.stats.t.ppf(0.995, 46) = 2.6870134922422158, t.ppf(0.9995, 46) = 3.5149572054818425
        assert!((t.crit_01 - 2.687_013_492_242_215_8).abs() < 1e-11);
        assert!((t.crit_001 - 3.514_957_205_481_842_5).abs() < 1e-11);
        assert_eq!(Verdict::from_t(t.t, t.crit_01, t.crit_001), Verdict::Unbiased);
        assert_eq!(Verdict::from_t(3.0, t.crit_01, t.crit_001), Verdict::Undetermined);
        assert_eq!(Verdict::from_t(-3.6, t.crit_01, t.crit_001), Verdict::Biased);
    }

    #[test]
    fn degenerate_inputs() {
        let one = param_stats(&[1.0], Some(&SAMPLE));
        assert_eq!(one.n, 1);
        assert!(one.summary.is_none() && one.t_test.is_none());
        assert_eq!(one.verdict, Verdict::Undetermined);
        let constant = param_stats(&[2.0; 30], Some(&[2.0; 30]));
        assert_eq!(constant.summary.unwrap().precision, 0.0);
        assert!(constant.ks.is_none() && constant.chi2.is_none() && constant.t_test.is_none());
        assert_eq!(constant.verdict, Verdict::Undetermined);
    }
}
