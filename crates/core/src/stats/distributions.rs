//! The distribution functions the statistics need (method §6 and §9), on top of statrs.
//!
//! Quantiles are polished by Newton steps on the CDF: statrs has had inverse-CDF
//! accuracy bugs (statrs issue #156), while its incomplete beta and gamma CDFs are
//! accurate. Its normal CDF is not (2e-12 absolute error near Φ = 0.05, measured
//! against scipy), so Φ comes from libm's `erfc` (musl's, within an ulp or two).

use statrs::distribution::{ChiSquared, Continuous, ContinuousCDF, Normal, StudentsT};

fn standard_normal() -> Normal {
    Normal::standard()
}

/// Φ(z), the standard normal CDF.
#[must_use]
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// φ(z), the standard normal density.
#[must_use]
pub(crate) fn normal_pdf(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// 1 − Φ(z) without cancellation.
#[must_use]
pub(crate) fn normal_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z / std::f64::consts::SQRT_2)
}

/// Φ⁻¹(p), polished against Φ.
#[must_use]
pub(crate) fn normal_quantile(p: f64) -> f64 {
    let normal = standard_normal();
    polish(normal.inverse_cdf(p), p, normal_cdf, |x| normal.pdf(x))
}

fn students_t(dof: f64) -> Option<StudentsT> {
    StudentsT::new(0.0, 1.0, dof).ok()
}

/// The Student t quantile t_{p, ν} for real ν > 0 (ν = ∞ gives the normal quantile).
///
/// Memoised per thread: a tiled analysis asks for the same few (p, ν) pairs in every
/// window, and each costs several incomplete-beta evaluations.
#[must_use]
pub(crate) fn t_quantile(p: f64, dof: f64) -> f64 {
    thread_local! {
        static CACHE: std::cell::RefCell<std::collections::HashMap<(u64, u64), f64>> =
            std::cell::RefCell::new(std::collections::HashMap::new());
    }
    let key = (p.to_bits(), dof.to_bits());
    if let Some(hit) = CACHE.with(|c| c.borrow().get(&key).copied()) {
        return hit;
    }
    let value = t_quantile_uncached(p, dof);
    CACHE.with(|c| {
        let mut cache = c.borrow_mut();
        // Real-valued ν (Satterthwaite) rarely repeats: keep the cache bounded.
        if cache.len() > 100_000 {
            cache.clear();
        }
        cache.insert(key, value);
    });
    value
}

/// From here on the t quantile comes from its asymptotic expansion in ν: statrs'
/// incomplete beta loses accuracy there (1.4e-9 relative at ν = 1e7, against scipy).
const LARGE_DOF: f64 = 1e4;

/// Cornish–Fisher expansion of the t quantile in the normal quantile z (Abramowitz &
/// Stegun 26.7.5), to 1/ν⁴; for ν ≥ 1e4 and moderate z the next term is below 1e-16.
fn t_from_normal(z: f64, nu: f64) -> f64 {
    let z2 = z * z;
    let g1 = z * (z2 + 1.0) / 4.0;
    let g2 = z * ((5.0 * z2 + 16.0) * z2 + 3.0) / 96.0;
    let g3 = z * (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) / 384.0;
    let g4 = z * ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) / 92_160.0;
    z + (g1 + (g2 + (g3 + g4 / nu) / nu) / nu) / nu
}

/// d t / d z of [`t_from_normal`].
fn t_from_normal_slope(z: f64, nu: f64) -> f64 {
    let z2 = z * z;
    let d1 = (3.0 * z2 + 1.0) / 4.0;
    let d2 = ((25.0 * z2 + 48.0) * z2 + 3.0) / 96.0;
    let d3 = (((21.0 * z2 + 95.0) * z2 + 51.0) * z2 - 15.0) / 384.0;
    let d4 = ((((711.0 * z2 + 5432.0) * z2 + 7410.0) * z2 - 5760.0) * z2 - 945.0) / 92_160.0;
    1.0 + (d1 + (d2 + (d3 + d4 / nu) / nu) / nu) / nu
}

fn t_quantile_uncached(p: f64, dof: f64) -> f64 {
    if dof.is_infinite() {
        return normal_quantile(p);
    }
    if dof >= LARGE_DOF {
        return t_from_normal(normal_quantile(p), dof);
    }
    let Some(t) = students_t(dof) else {
        return f64::NAN;
    };
    polish(t.inverse_cdf(p), p, |x| t.cdf(x), |x| t.pdf(x))
}

/// Two-sided p-value 2·sf(|t|; ν), computed from the survival function so that
/// tiny p-values keep their relative precision.
#[must_use]
pub(crate) fn t_two_sided_p(t_stat: f64, dof: f64) -> f64 {
    if dof.is_infinite() {
        return 2.0 * normal_sf(t_stat.abs());
    }
    let t = t_stat.abs();
    // The expansion converges while z²/ν is small; beyond, the p-value is far below
    // anything a verdict depends on, and statrs' tail is used.
    if dof >= LARGE_DOF && t * t <= dof / 100.0 {
        let mut z = t;
        for _ in 0..8 {
            let step = (t_from_normal(z, dof) - t) / t_from_normal_slope(z, dof);
            z -= step;
            if step.abs() <= 1e-16 * z.abs().max(1.0) {
                break;
            }
        }
        return 2.0 * normal_sf(z);
    }
    students_t(dof).map_or(f64::NAN, |t| 2.0 * t.sf(t_stat.abs()))
}

/// The chi-square quantile χ²_{p}(k).
#[must_use]
pub(crate) fn chi2_quantile(p: f64, dof: f64) -> f64 {
    let Ok(chi2) = ChiSquared::new(dof) else {
        return f64::NAN;
    };
    polish(chi2.inverse_cdf(p), p, |x| chi2.cdf(x), |x| chi2.pdf(x))
}

/// Survival function of χ²(k).
#[must_use]
pub(crate) fn chi2_sf(x: f64, dof: f64) -> f64 {
    ChiSquared::new(dof).map_or(f64::NAN, |c| c.sf(x))
}

/// A few Newton steps on `cdf(x) = p`; keeps the start when a step does not help.
fn polish(start: f64, p: f64, cdf: impl Fn(f64) -> f64, pdf: impl Fn(f64) -> f64) -> f64 {
    let mut x = start;
    // cdf(x) − p, kept from the step that reached x: each evaluation is an incomplete
    // beta function, most of a window's calibrated interval.
    let mut residual = cdf(x) - p;
    for _ in 0..8 {
        let density = pdf(x);
        if !(density > 0.0) || residual == 0.0 {
            break;
        }
        let next = x - residual / density;
        let next_residual = cdf(next) - p;
        if !next.is_finite() || next_residual.abs() >= residual.abs() {
            break;
        }
        x = next;
        residual = next_residual;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::rel;

    #[test]
    fn t_at_real_satterthwaite_dof_matches_scipy() {
        // scipy 1.17: t.ppf(0.975, ν), t.ppf(0.9995, ν), 2 * t.sf(2.5, ν)
        let cases = [
            (
                3.7,
                2.867_520_707_191_189_5,
                9.474_240_137_124_664,
                0.071_822_022_911_826_78,
            ),
            (
                37.4,
                2.025_461_233_228_306_4,
                3.570_421_066_889_964_3,
                0.016_928_517_015_682_206,
            ),
            (
                1234.5,
                1.961_887_483_331_345_3,
                3.298_425_422_868_435_3,
                0.012_548_260_402_852_937,
            ),
        ];
        for (nu, q975, q9995, p) in cases {
            assert!(rel(t_quantile(0.975, nu), q975) < 1e-12, "ν = {nu}");
            assert!(rel(t_quantile(0.9995, nu), q9995) < 1e-12, "ν = {nu}");
            assert!(rel(t_two_sided_p(2.5, nu), p) < 1e-11, "ν = {nu}");
        }
    }

    #[test]
    fn chi2_survival_at_lack_of_fit_dof_matches_scipy() {
        // scipy: chi2.sf(52.3, 48), chi2.sf(30300, 30000)
        assert!(rel(chi2_sf(52.3, 48.0), 0.310_645_003_256_93) < 1e-11);
        assert!(rel(chi2_sf(30_300.0, 30_000.0), 0.110_588_300_360_016_31) < 1e-9);
    }

    #[test]
    fn t_quantiles_match_scipy() {
        // scipy.stats.t.ppf(q, df), scipy 1.x
        let cases = [
            (0.975, 1.0, 12.706_204_736_174_694),
            (0.975, 10.0, 2.228_138_851_986_274),
            (0.995, 38.0, 2.711_557_601_913_082_5),
            (0.9995, 38.0, 3.565_678_071_580_273),
            (0.9995, 5.0, 6.868_826_625_881_276),
            (0.995, 2.5, 7.163_728_138_948_783),
            (0.975, 1000.0, 1.962_339_080_826_408_3),
        ];
        for (q, df, expected) in cases {
            let got = t_quantile(q, df);
            assert!(
                rel(got, expected) < 1e-11,
                "t.ppf({q}, {df}) = {got}, scipy {expected}"
            );
        }
    }

    #[test]
    fn t_quantiles_and_p_values_stay_accurate_at_huge_degrees_of_freedom() {
        // scipy.stats.t.ppf(q, df) for q = 0.9995, 0.995, 0.975, then
        // 2 * scipy.stats.t.sf(3.0, df) and 2 * scipy.stats.t.sf(12.0, df).
        // Pooled tests over a million residuals reach such ν.
        let cases = [
            (
                1e4,
                [
                    3.291_499_965_941_635_5,
                    2.576_321_046_668_528_2,
                    1.960_201_239_890_626,
                ],
                [0.002_706_448_189_997_666, 5.979_779_607_811_25e-33],
            ),
            (
                1e5,
                [
                    3.290_624_031_411_913_7,
                    2.575_878_469_908_375,
                    1.959_987_707_534_609_5,
                ],
                [0.002_700_460_884_064_723_4, 3.744_505_811_956_419e-33],
            ),
            (
                906_284.0,
                [
                    3.290_537_467_375_488_6,
                    2.575_834_728_512_098_6,
                    1.959_966_602_123_884_8,
                ],
                [0.002_699_869_415_770_696, 3.573_626_408_370_204_6e-33],
            ),
            (
                1e7,
                [
                    3.290_527_704_465_253_2,
                    2.575_829_795_203_748_8,
                    1.959_964_221_767_205,
                ],
                [0.002_699_802_711_037_163_5, 3.554_832_050_934_646e-33],
            ),
            (
                1e8,
                [
                    3.290_526_828_789_235,
                    2.575_829_352_714_377_4,
                    1.959_964_008_262_766_3,
                ],
                [0.002_699_796_728_037_493_5, 3.553_150_964_269_021e-33],
            ),
        ];
        for (df, quantiles, p_values) in cases {
            for (q, expected) in [0.9995, 0.995, 0.975].into_iter().zip(quantiles) {
                let got = t_quantile_uncached(q, df);
                assert!(
                    rel(got, expected) < 1e-12,
                    "t.ppf({q}, {df}) = {got}, scipy {expected}"
                );
            }
            for (t, expected) in [3.0, 12.0].into_iter().zip(p_values) {
                let got = t_two_sided_p(t, df);
                assert!(
                    rel(got, expected) < 1e-10,
                    "p({t}, {df}) = {got}, scipy {expected}"
                );
            }
        }
    }

    #[test]
    fn t_p_values_match_scipy() {
        // 2 * scipy.stats.t.sf(abs(t), df)
        let cases = [
            (2.0, 10.0, 0.073_388_034_770_740_37),
            (-3.5, 40.0, 0.001_157_706_614_757_469_9),
            (40.0, 60.0, 5.755_480_486_627_385e-45),
        ];
        for (t, df, expected) in cases {
            let got = t_two_sided_p(t, df);
            assert!(
                rel(got, expected) < 1e-9,
                "p({t}, {df}) = {got}, scipy {expected}"
            );
        }
    }

    #[test]
    fn chi2_and_normal_quantiles_match_scipy() {
        // scipy.stats.chi2.ppf(0.99, df)
        for (df, expected) in [
            (1.0, 6.634_896_601_021_214_5),
            (5.0, 15.086_272_469_388_99),
            (17.0, 33.408_663_605_004_61),
        ] {
            let got = chi2_quantile(0.99, df);
            assert!(
                rel(got, expected) < 1e-11,
                "chi2.ppf(0.99, {df}) = {got}, scipy {expected}"
            );
        }
        // scipy.stats.norm.ppf(p)
        for (p, expected) in [
            (0.05, -1.644_853_626_951_472_9),
            (0.25, -0.674_489_750_196_081_7),
            (0.95, 1.644_853_626_951_472_2),
        ] {
            let got = normal_quantile(p);
            assert!(
                rel(got, expected) < 1e-13,
                "norm.ppf({p}) = {got}, scipy {expected}"
            );
        }
        assert_eq!(normal_quantile(0.5), 0.0);
        // scipy.stats.norm.cdf(x)
        for (x, expected) in [
            (-1.644_853_626_951_472_9, 0.05),
            (1.0, 0.841_344_746_068_542_9),
            (-6.0, 9.865_876_450_376_946e-10),
        ] {
            assert!(
                rel(normal_cdf(x), expected) < 1e-14,
                "cdf({x}) = {}",
                normal_cdf(x)
            );
        }
    }
}
