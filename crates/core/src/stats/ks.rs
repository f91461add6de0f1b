//! method §6's Kolmogorov–Smirnov normality check (Eq. 15) of sorted normalised
//! values, and where its distance lies for the K-S plot.

use crate::stats::distributions::normal_cdf;

/// Kolmogorov–Smirnov normality check (method §6, Eq. 15).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KsTest {
    pub d: f64,
    pub threshold: f64,
    pub pass: bool,
}

pub(super) fn ks_of_distance(d: f64, n: usize) -> KsTest {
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
#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::tests::SAMPLE;
    use crate::stats::{normalised_sorted, summarize};
    use crate::test_support::within;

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
    fn ks_matches_scipy() {
        let s = summarize(&SAMPLE).unwrap();
        let z = normalised_sorted(&SAMPLE, &s);
        // scipy.stats.kstest((x - x.mean()) / x.std(ddof=1), "norm").statistic
        let ks = ks_test(&z);
        assert!(within(ks.d, 0.066_165_117_935_758_8, 1e-12), "{}", ks.d);
        assert!(within(ks.threshold, 1.36 / 23f64.sqrt(), 1e-15));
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
}
