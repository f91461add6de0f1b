//! Histograms of residuals with the fitted normal density, and the span a plot's axis
//! gives them (for the workbench's and the report's plots).

use crate::stats::distributions::normal_pdf;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::tests::SAMPLE;
    use crate::test_support::within;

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
            within(h.high(), max, 1e-12),
            "the largest value closes the last bin"
        );
        // At the mean, N · w · φ(0) / σ.
        let expected = 24.0 * h.bin_width / (2.0 * std::f64::consts::PI).sqrt() / 2.0;
        assert!(within(h.expected_count(1.0, 1.0, 2.0), expected, 1e-12));
        assert_eq!(Histogram::of(&[], 5), None);
    }
}
