//! method §6's chi-square normality check (Eq. 16) with equiprobable bins, from sorted
//! normalised values or from the bins' counts.

use crate::stats::distributions::{chi2_quantile, normal_quantile};

/// Chi-square normality check with equiprobable bins (method §6, Eq. 16).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chi2Test {
    pub statistic: f64,
    pub dof: usize,
    pub threshold: f64,
    pub pass: bool,
}

thread_local! {
    /// Bin edges Φ⁻¹(j/k) for k = 0..=20 (empty below 4): the same in every window.
    static EDGES: Vec<Vec<f64>> = (0..=20usize)
        .map(|k| if k < 4 { Vec::new() } else { (1..k).map(|j| normal_quantile(j as f64 / k as f64)).collect() })
        .collect();
    /// χ²₀.₉₉(dof) for dof = 0..=17 (0 unused).
    static CHI2_THRESHOLDS: Vec<f64> = (0..=17usize).map(|dof| if dof == 0 { f64::NAN } else { chi2_quantile(0.99, dof as f64) }).collect();
}

pub(super) fn equiprobable_edges(k: usize) -> Vec<f64> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::tests::SAMPLE;
    use crate::stats::{normalised_sorted, summarize};
    use crate::test_support::within;

    #[test]
    fn chi2_bins_and_threshold() {
        let s = summarize(&SAMPLE).unwrap();
        let z = normalised_sorted(&SAMPLE, &s);
        let chi2 = chi2_test(&z).unwrap();
        // n = 24: k = 4 bins, edges norm.ppf([.25, .5, .75]); dof 1; chi2.ppf(0.99, 1).
        assert_eq!(chi2.dof, 1);
        assert!(within(chi2.threshold, 6.634_896_601_021_214_5, 1e-12));
        // Counts per bin computed by hand from z: see the python below.
        // np.histogram(z, [-inf, -0.6745, 0, 0.6745, inf]) -> [6, 5, 7, 6]; E = 6
        assert!(
            within(chi2.statistic, (0.0 + 1.0 + 1.0 + 0.0) / 6.0, 1e-12),
            "{}",
            chi2.statistic
        );
        assert!(chi2_test(&z[..19]).is_none());
    }
}
