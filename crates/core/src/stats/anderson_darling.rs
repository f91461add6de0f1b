//! method §9: the Anderson–Darling test of the reference's studentized residuals
//! against the normal distribution, with its p-value, accurate far into the tails.

use rayon::prelude::*;

use crate::stats::compensated_sum::NeumaierSum;
use crate::stats::tail_logs::TailLogs;
use crate::stats::{mean_and_sd, sorted};

/// Anderson–Darling critical values of A*² (method §9): 5 % and 1 %.
pub const AD_CRIT_05: f64 = 0.752;
pub const AD_CRIT_01: f64 = 1.035;
/// From this many values Anderson–Darling sorts and evaluates on every core.
const AD_PARALLEL_FROM: usize = 200_000;
/// Terms computed in parallel before they are summed in order: a few hundred
/// kilobytes, where all of them would be as large as the values.
const AD_BLOCK: usize = 1 << 16;
/// Terms one core computes in a row, reusing the expansion of the values before.
const AD_CHUNK: usize = 1 << 12;
/// Below this many studentized residuals the Anderson–Darling test is not applied.
const AD_MIN_POINTS: usize = 8;

/// Anderson–Darling on the reference's studentized residuals (method §9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AndersonDarling {
    pub a2: f64,
    pub a2_star: f64,
    pub p_value: f64,
    pub pass: bool,
}

/// method §9: A² of the standardised values against N(0, 1), with compensated sums.
/// `None` when n < 8 or the values do not vary. The values are standardised and
/// sorted in place: the reference's residuals of a day are hundreds of megabytes.
#[must_use]
pub fn anderson_darling(mut values: Vec<f64>) -> Option<AndersonDarling> {
    let n = values.len();
    if n < AD_MIN_POINTS {
        return None;
    }
    let (mean, sd) = mean_and_sd(&values)?;
    if !(sd > 0.0) || !sd.is_finite() {
        return None;
    }
    // Σᵢ (2i+1)·(ln Φ(z₍ᵢ₎) + ln(1 − Φ(z₍ₙ₋₁₋ᵢ₎))) regrouped by value: each z₍ⱼ₎
    // carries both its logarithms, from one expansion (`tail_logs.rs`).
    let term = |logs: &mut TailLogs, z: f64, j: usize| {
        let (lower, upper) = logs.at(z);
        (2 * j + 1) as f64 * lower + (2 * (n - j) - 1) as f64 * upper
    };
    let mut sum = NeumaierSum::default();
    if n < AD_PARALLEL_FROM {
        for v in &mut values {
            *v = (*v - mean) / sd;
        }
        let z = sorted(values);
        let mut logs = TailLogs::default();
        for (j, &value) in z.iter().enumerate() {
            sum.add(term(&mut logs, value, j));
        }
    } else {
        // The reference's residuals of a whole trial, and only three such tasks: use
        // every core inside each, a block of terms at a time, then sum in the same
        // order as above.
        values.par_iter_mut().for_each(|v| *v = (*v - mean) / sd);
        let z = sorted(values);
        let mut block = vec![0.0; AD_BLOCK.min(n)];
        for start in (0..n).step_by(AD_BLOCK) {
            let block = &mut block[..(n - start).min(AD_BLOCK)];
            // Each value's logarithms depend on the value alone, so how the block is
            // cut among the cores does not change a bit.
            block.par_chunks_mut(AD_CHUNK).enumerate().for_each(|(c, chunk)| {
                let mut logs = TailLogs::default();
                for (k, t) in chunk.iter_mut().enumerate() {
                    let j = start + c * AD_CHUNK + k;
                    *t = term(&mut logs, z[j], j);
                }
            });
            for &t in block.iter() {
                sum.add(t);
            }
        }
    }
    let nf = n as f64;
    let a2 = -nf - sum.total() / nf;
    let a2_star = a2 * (1.0 + 0.75 / nf + 2.25 / (nf * nf));
    Some(AndersonDarling {
        a2,
        a2_star,
        p_value: anderson_darling_p(a2_star),
        pass: a2_star <= AD_CRIT_01,
    })
}

/// method §9's piecewise p-value of A*² (D'Agostino & Stephens).
#[must_use]
pub(crate) fn anderson_darling_p(a: f64) -> f64 {
    if a >= 153.467 {
        0.0
    } else if a >= 0.6 {
        (1.2937 - 5.709 * a + 0.0186 * a * a).exp()
    } else if a >= 0.34 {
        (0.9177 - 4.279 * a - 1.38 * a * a).exp()
    } else if a >= 0.2 {
        1.0 - (-8.318 + 42.796 * a - 59.938 * a * a).exp()
    } else {
        1.0 - (-13.436 + 101.14 * a - 223.73 * a * a).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{close, within};

    const SAMPLE: [f64; 12] = [
        0.31, -1.2, 0.77, 2.05, -0.4, 0.12, -0.93, 1.4, 0.05, -0.61, 0.88, -1.7,
    ];

    #[test]
    fn anderson_darling_matches_scipy() {
        // scipy 1.17: scipy.stats.anderson(SAMPLE, 'norm').statistic (ddof=1 standardising)
        let ad = anderson_darling(SAMPLE.to_vec()).unwrap();
        assert!(close(ad.a2, 0.105_044_334_617_437_23, 1e-12), "{}", ad.a2);
        assert!(close(
            ad.a2_star,
            ad.a2 * (1.0 + 0.75 / 12.0 + 2.25 / 144.0),
            1e-15
        ));
        assert!(ad.pass);
    }

    #[test]
    fn anderson_darling_on_every_core_gives_the_sequential_bits() {
        let values: Vec<f64> = (0..AD_PARALLEL_FROM + 17)
            .map(|i| (f64::from(i as u32) * 0.618_033_988_75).fract() - 0.5 + 1e-3 * (i % 7) as f64)
            .collect();
        let parallel = anderson_darling(values.clone()).unwrap();
        // The same sum, in order, one value at a time.
        let (mean, sd) = mean_and_sd(&values).unwrap();
        let z = sorted(values.iter().map(|v| (v - mean) / sd).collect());
        let n = z.len();
        let mut sum = NeumaierSum::default();
        let mut logs = TailLogs::default();
        for (j, &value) in z.iter().enumerate() {
            let (lower, upper) = logs.at(value);
            sum.add((2 * j + 1) as f64 * lower + (2 * (n - j) - 1) as f64 * upper);
        }
        let a2 = -(n as f64) - sum.total() / n as f64;
        assert_eq!(parallel.a2.to_bits(), a2.to_bits());
    }

    #[test]
    fn anderson_darling_from_expansions_is_the_direct_sum_within_rounding() {
        use rand::SeedableRng;
        use rand_distr::Distribution;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let normal = rand_distr::Normal::new(0.0, 1.0).unwrap();
        let samples: [Vec<f64>; 3] = [
            (0..300_000).map(|_| normal.sample(&mut rng)).collect(),
            // Heavy tails: some standardised values far beyond the expansions' end.
            (0..50_000)
                .map(|i| normal.sample(&mut rng) * if i % 997 == 0 { 40.0 } else { 1.0 })
                .collect(),
            SAMPLE.to_vec(),
        ];
        for values in samples {
            let (mean, sd) = mean_and_sd(&values).unwrap();
            let z = sorted(values.iter().map(|v| (v - mean) / sd).collect());
            let n = z.len();
            let (mut direct, mut magnitude) = (NeumaierSum::default(), 0.0);
            for (j, &value) in z.iter().enumerate() {
                let (lower, upper) = crate::stats::tail_logs::ln_normal_cdf_and_sf(value);
                direct.add((2 * j + 1) as f64 * lower + (2 * (n - j) - 1) as f64 * upper);
                magnitude += lower.abs() + upper.abs();
            }
            let direct_a2 = -(n as f64) - direct.total() / n as f64;
            // Each logarithm within 8 units in the last place of the direct one, each
            // weighted by at most 2n, the sum divided by n.
            let bound = 16.0 * f64::EPSILON * magnitude;
            let got = anderson_darling(values).unwrap().a2;
            assert!(
                (got - direct_a2).abs() <= bound,
                "{n}: {got} against {direct_a2} (bound {bound:e})"
            );
        }
    }

    #[test]
    fn anderson_darling_is_not_applicable_below_eight_points_or_without_spread() {
        assert_eq!(anderson_darling(SAMPLE[..7].to_vec()), None);
        assert!(anderson_darling(SAMPLE[..8].to_vec()).is_some());
        assert_eq!(anderson_darling(vec![2.5; 20]), None);
    }

    #[test]
    fn anderson_darling_p_at_scipys_critical_values_is_their_significance_level() {
        // scipy 1.17.1 (numpy 2.4.6), the normal case with mean and variance estimated:
        //   r = scipy.stats.anderson(numpy.random.default_rng(0).normal(size=10**6), 'norm')
        //   r.critical_values    -> [0.561, 0.631, 0.752, 0.873, 1.035]
        //   r.significance_level -> [15.0, 10.0, 5.0, 2.5, 1.0]
        // Stephens' table of A² (1 + 0.75/n + 2.25/n²) at n = 10⁶, where scipy's size
        // correction (1 + 4/n − 25/n²) and A*²'s are both below 10⁻⁵. The p-value
        // formula of D'Agostino & Stephens fits that table to 2.0 % of the level (at
        // 15 %; ≤ 1.3 % at the others), and the values' three decimals move p by at most
        // 0.3 %: within 2.5 %.
        let n = 1e6;
        let star = 1.0 + 0.75 / n + 2.25 / (n * n);
        for (critical, level) in [
            (0.561, 0.15),
            (0.631, 0.10),
            (0.752, 0.05),
            (0.873, 0.025),
            (1.035, 0.01),
        ] {
            let p = anderson_darling_p(critical * star);
            assert!(close(p, level, 0.025), "p({critical}) = {p}, not {level}");
        }
        assert!(close(anderson_darling_p(AD_CRIT_05), 0.05, 0.025));
        assert!(close(anderson_darling_p(AD_CRIT_01), 0.01, 0.025));
        // Past 153.467 the formula would rise again: the p-value is 0 there.
        assert_eq!(anderson_darling_p(153.467), 0.0);
    }

    #[test]
    fn anderson_darling_p_below_the_critical_values_is_the_simulated_tail() {
        // P(A*² > a) for n = 100 normal values standardised with ddof = 1, from 2·10⁶
        // samples, scipy 1.17.1 and numpy 2.4.6 (the statistic checked against
        // scipy.stats.anderson(x, 'norm').statistic on a sample):
        //   rng = numpy.random.default_rng(20261224); n = 100; i = numpy.arange(1, n + 1)
        //   20 times: x = numpy.sort(rng.standard_normal((100_000, n)), axis=1)
        //     z = (x - x.mean(axis=1, keepdims=True)) / x.std(axis=1, ddof=1, keepdims=True)
        //     a2 = -n - ((2*i - 1) / n * (log_ndtr(z) + log_ndtr(-z[:, ::-1]))).sum(axis=1)
        //     count a2 * (1 + 0.75/n + 2.25/n**2) > a   (log_ndtr: scipy.special)
        // Their standard error is below 0.0004; the formula, fitted to Stephens' tables,
        // lies within 0.027 of them (at a = 0.3, the middle of its third piece): within
        // 0.03.
        for (a, simulated) in [
            (0.1, 0.999_045_5),
            (0.15, 0.973_611_5),
            (0.2, 0.886_76),
            (0.25, 0.753_497),
            (0.3, 0.609_280_5),
            (0.4, 0.367_288_5),
            (0.5, 0.210_828_5),
        ] {
            let p = anderson_darling_p(a);
            assert!(within(p, simulated, 0.03), "p({a}) = {p}, simulated {simulated}");
        }
    }
}
