//! The distribution functions the statistics need, on top of statrs.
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

/// 1 − Φ(z) without cancellation.
#[must_use]
pub fn normal_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z / std::f64::consts::SQRT_2)
}

/// Φ⁻¹(p), polished against Φ.
#[must_use]
pub fn normal_quantile(p: f64) -> f64 {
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
pub fn t_quantile(p: f64, dof: f64) -> f64 {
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

fn t_quantile_uncached(p: f64, dof: f64) -> f64 {
    if dof.is_infinite() {
        return normal_quantile(p);
    }
    let Some(t) = students_t(dof) else {
        return f64::NAN;
    };
    polish(t.inverse_cdf(p), p, |x| t.cdf(x), |x| t.pdf(x))
}

/// Two-sided p-value 2·sf(|t|; ν), computed from the survival function so that
/// tiny p-values keep their relative precision.
#[must_use]
pub fn t_two_sided_p(t_stat: f64, dof: f64) -> f64 {
    if dof.is_infinite() {
        return 2.0 * normal_sf(t_stat.abs());
    }
    students_t(dof).map_or(f64::NAN, |t| 2.0 * t.sf(t_stat.abs()))
}

/// The chi-square quantile χ²_{p}(k).
#[must_use]
pub fn chi2_quantile(p: f64, dof: f64) -> f64 {
    let Ok(chi2) = ChiSquared::new(dof) else {
        return f64::NAN;
    };
    polish(chi2.inverse_cdf(p), p, |x| chi2.cdf(x), |x| chi2.pdf(x))
}

/// Survival function of χ²(k).
#[must_use]
pub fn chi2_sf(x: f64, dof: f64) -> f64 {
    ChiSquared::new(dof).map_or(f64::NAN, |c| c.sf(x))
}

/// A few Newton steps on `cdf(x) = p`; keeps the start when a step does not help.
fn polish(start: f64, p: f64, cdf: impl Fn(f64) -> f64, pdf: impl Fn(f64) -> f64) -> f64 {
    let mut x = start;
    let mut error = (cdf(x) - p).abs();
    for _ in 0..8 {
        let density = pdf(x);
        if !(density > 0.0) || error == 0.0 {
            break;
        }
        let next = x - (cdf(x) - p) / density;
        let next_error = (cdf(next) - p).abs();
        if !next.is_finite() || next_error >= error {
            break;
        }
        x = next;
        error = next_error;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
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
