//! method §6's K-S distance and chi-square counts of a large sample without sorting it:
//! the same numbers as `stats::ks_test` and `stats::chi2_test` give on the sorted sample,
//! and `ks_and_chi2`, which takes one way or the other by the sample's size.
//!
//! One pass puts each value in a bucket of a fixed z grid and keeps each bucket's
//! count, smallest and largest value. The counts give each bucket's ranks, and Φ at
//! its smallest and largest value bound every K-S gap inside it; the gaps at those two
//! values are real terms of D. A second pass gathers only the buckets whose bound
//! reaches the largest of those terms, which are sorted and evaluated. For a sample
//! anywhere near normal that is a few hundred values out of millions.

use crate::stats::chi_square::{Chi2Test, chi2_from_counts, chi2_test, equiprobable_edges};
use crate::stats::distributions::normal_cdf;
use crate::stats::ks::{KsTest, ks_of_distance, ks_test};
use crate::stats::sorted;

/// Below this many values a plain sort is as fast.
pub(crate) const BUCKETED_FROM: usize = 100_000;

/// Room for Φ as computed to step back by rounding where the true Φ rises.
const BOUND_MARGIN: f64 = 1e-12;

/// The grid spans |z| ≤ this; values beyond fall in the end buckets.
const GRID_HALF_WIDTH: f64 = 6.0;

/// The K-S distance D of `z` (any order) and the counts of `bin_edges`' bins (a value
/// on an edge counted in the upper bin), from two passes over the values.
#[must_use]
pub(crate) fn ks_distance_and_bins(z: &[f64], bin_edges: &[f64]) -> (f64, Vec<usize>) {
    let n = z.len();
    // Buckets of equal width in z: within one, Φ rises by at most φ(0)·width, well
    // below the K-S distance of order 1/√n a normal sample shows.
    let buckets = ((64.0 * (n as f64).sqrt()) as usize).max(1024);
    let grid = Grid::new(buckets);
    // A bucket is far narrower than a bin: the edges below a bucket's lowest value are
    // looked up once per bucket, and a value steps over at most the few edges inside
    // its bucket (a binary search per value was a tenth of the pooling).
    let first_bin: Vec<usize> = (0..buckets)
        .map(|b| bin_edges.partition_point(|&e| e <= grid.below(b)))
        .collect();
    let mut bins = vec![0usize; bin_edges.len() + 1];
    let mut spans = vec![Span::EMPTY; buckets];
    for &v in z {
        let b = grid.bucket_of(v);
        spans[b].add(v);
        let mut bin = first_bin[b];
        while bin_edges.get(bin).is_some_and(|&e| e <= v) {
            bin += 1;
        }
        bins[bin] += 1;
    }
    (ks_of_buckets(z, &spans, &grid), bins)
}

/// Equal-width buckets over [−6, 6] in z.
struct Grid {
    scale: f64,
    /// buckets − 1, as a float.
    last_bucket: f64,
}

impl Grid {
    /// `buckets` buckets (fewer than 2³²).
    fn new(buckets: usize) -> Self {
        Grid {
            scale: buckets as f64 / (2.0 * GRID_HALF_WIDTH),
            last_bucket: (buckets - 1) as f64,
        }
    }

    /// Rises with v (rounding keeps the order), so buckets hold consecutive ranks.
    fn bucket_of(&self, v: f64) -> usize {
        let x = (v + GRID_HALF_WIDTH) * self.scale;
        // Truncation is the floor of a value ≥ 0, without a libm call per value.
        // Clamped as a float first, it converts through u32: a few instructions,
        // where the saturating conversion to usize took fifteen (callgrind).
        if x >= 0.0 {
            x.min(self.last_bucket) as u32 as usize
        } else {
            // Below the grid, or NaN.
            0
        }
    }

    /// A value below every value of bucket `b`, with half a bucket to spare for the
    /// rounding in [`Self::bucket_of`].
    fn below(&self, b: usize) -> f64 {
        if b == 0 {
            f64::NEG_INFINITY
        } else {
            (b as f64 - 0.5) / self.scale - GRID_HALF_WIDTH
        }
    }
}

/// A bucket's count and extreme values.
#[derive(Debug, Clone, Copy)]
struct Span {
    count: usize,
    low: f64,
    high: f64,
}

impl Span {
    const EMPTY: Span = Span {
        count: 0,
        low: f64::INFINITY,
        high: f64::NEG_INFINITY,
    };

    fn add(&mut self, v: f64) {
        self.count += 1;
        self.low = self.low.min(v);
        self.high = self.high.max(v);
    }
}

/// The K-S gap at 0-based rank `i` with Φ = `cdf`: the expression `stats::ks_test` uses.
fn gap(i: usize, cdf: f64, n: f64) -> f64 {
    let i = i as f64 + 1.0;
    (i / n - cdf).max(cdf - (i - 1.0) / n)
}

fn ks_of_buckets(z: &[f64], spans: &[Span], grid: &Grid) -> f64 {
    let n = z.len() as f64;
    let mut first_rank = Vec::with_capacity(spans.len());
    let mut rank = 0;
    for span in spans {
        first_rank.push(rank);
        rank += span.count;
    }
    // Each bucket's bound, and the gaps at its smallest and largest value: those two
    // are terms of D (they sit at the bucket's first and last rank).
    let mut found: f64 = 0.0;
    let mut bounds = vec![f64::NEG_INFINITY; spans.len()];
    for (b, span) in spans.iter().enumerate().filter(|(_, s)| s.count > 0) {
        let (low, high) = (normal_cdf(span.low), normal_cdf(span.high));
        let (first, last) = (first_rank[b], first_rank[b] + span.count - 1);
        found = found.max(gap(first, low, n)).max(gap(last, high, n));
        bounds[b] = ((last + 1) as f64 / n - low).max(high - first as f64 / n);
    }
    let candidate = |b: usize| bounds[b] + BOUND_MARGIN >= found;
    // The candidates' values, bucket by bucket, in one buffer.
    let mut offsets = vec![usize::MAX; spans.len()];
    let mut size = 0;
    for b in (0..spans.len()).filter(|&b| candidate(b)) {
        offsets[b] = size;
        size += spans[b].count;
    }
    let mut gathered = vec![0.0; size];
    let mut filled = offsets.clone();
    for &v in z {
        let b = grid.bucket_of(v);
        if offsets[b] != usize::MAX {
            gathered[filled[b]] = v;
            filled[b] += 1;
        }
    }
    let mut d = found;
    for b in (0..spans.len()).filter(|&b| offsets[b] != usize::MAX) {
        let bucket = &mut gathered[offsets[b]..offsets[b] + spans[b].count];
        bucket.sort_unstable_by(f64::total_cmp);
        for (j, &v) in bucket.iter().enumerate() {
            d = d.max(gap(first_rank[b] + j, normal_cdf(v), n));
        }
    }
    d
}

/// K-S and chi-square of normalised values in any order: sorted when few, else from
/// buckets without a sort ([`ks_distance_and_bins`]), with the same numbers.
#[must_use]
pub(crate) fn ks_and_chi2(z: Vec<f64>) -> (KsTest, Option<Chi2Test>) {
    let n = z.len();
    if n < BUCKETED_FROM {
        let z = sorted(z);
        return (ks_test(&z), chi2_test(&z));
    }
    let edges = equiprobable_edges((n / 5).min(20));
    let (d, bins) = ks_distance_and_bins(&z, &edges);
    (ks_of_distance(d, n), Some(chi2_from_counts(&bins, n)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_rise_with_the_value_and_clamp_at_the_ends() {
        let grid = Grid::new(1200);
        let values = [-1e300, -7.0, -6.0, -0.01, 0.0, 0.004, 5.999, 6.0, 1e300];
        let buckets: Vec<usize> = values.iter().map(|&v| grid.bucket_of(v)).collect();
        assert_eq!(buckets, vec![0, 0, 0, 599, 600, 600, 1199, 1199, 1199]);
        for (&v, &b) in values.iter().zip(&buckets) {
            assert!(grid.below(b) < v, "{v} in bucket {b}");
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
            assert!(z.len() >= BUCKETED_FROM);
            let (ks, chi2) = ks_and_chi2(z.clone());
            let mut sorted_z = z;
            sorted_z.sort_unstable_by(f64::total_cmp);
            assert_eq!(ks.d.to_bits(), ks_test(&sorted_z).d.to_bits(), "{name}");
            assert_eq!(ks, ks_test(&sorted_z), "{name}");
            assert_eq!(chi2, chi2_test(&sorted_z), "{name}");
        }
    }
}
