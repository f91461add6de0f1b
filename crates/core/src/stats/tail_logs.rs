//! ln Φ(z) and ln(1 − Φ(z)) of many values (method §9's Anderson–Darling sum needs
//! both for every studentized residual of the reference): each from a Taylor
//! expansion at the nearest point of a grid 1/1024 apart, whose coefficients come from
//! one evaluation of the tail probability there. Sorted values share their grid
//! points, so a trial's millions of values cost a few thousand evaluations and a short
//! polynomial each, where a tail probability and two logarithms per value were most
//! of the time of pooling a trial's residuals.
//!
//! A value's result depends on that value alone, never on which values came before.

use crate::stats::distributions::{normal_cdf, normal_pdf, normal_sf};

/// Grid points per unit of z.
const GRID_PER_UNIT: f64 = 1024.0;

/// Beyond this |z| the logarithms are evaluated directly (the expansion's recurrence
/// would divide by a probability near underflow; such values are rare).
const EXPANDED_UP_TO: f64 = 28.0;

/// ln Φ and ln(1 − Φ) near one grid point c, as polynomials in z − c.
#[derive(Debug, Clone, Copy)]
struct Expansion {
    point: i32,
    lower: [f64; 6],
    upper: [f64; 6],
}

impl Expansion {
    /// At grid point `point` / [`GRID_PER_UNIT`] (|c| < [`EXPANDED_UP_TO`]).
    fn at(point: i32) -> Self {
        let c = f64::from(point) / GRID_PER_UNIT;
        let (ln_lower, ln_upper) = ln_normal_cdf_and_sf(c);
        let density = normal_pdf(c);
        // ln(1 − Φ(z)) is ln Φ(−z): the same series at −c, odd terms negated.
        let lower = ln_cdf_series(c, ln_lower, density / normal_cdf(c));
        let mirrored = ln_cdf_series(-c, ln_upper, density / normal_sf(c));
        let upper = [
            mirrored[0],
            -mirrored[1],
            mirrored[2],
            -mirrored[3],
            mirrored[4],
            -mirrored[5],
        ];
        Expansion { point, lower, upper }
    }

    fn eval(&self, x: f64) -> (f64, f64) {
        let horner = |k: &[f64; 6]| k[0] + x * (k[1] + x * (k[2] + x * (k[3] + x * (k[4] + x * k[5]))));
        (horner(&self.lower), horner(&self.upper))
    }
}

/// The Taylor coefficients of g = ln Φ at `c` to the fifth power, given g(c) and
/// r = φ(c)/Φ(c) = g′(c). From r′ = −r(c + r), each derivative follows from those
/// before. Within half a grid step the truncation is below 1e-20 where g is of order
/// one; where g ≈ −Q(c) is tiny (c large) it is about (c/2048)⁶/720 of g, below
/// 1e-14 of a value under 1e-170 at the expansions' end.
fn ln_cdf_series(c: f64, g: f64, r: f64) -> [f64; 6] {
    let r1 = -r * (c + r);
    let r2 = -r1 * c - r - 2.0 * r * r1;
    let r3 = -r2 * c - 2.0 * r1 - 2.0 * r1 * r1 - 2.0 * r * r2;
    let r4 = -r3 * c - 3.0 * r2 - 6.0 * r1 * r2 - 2.0 * r * r3;
    [g, r, r1 / 2.0, r2 / 6.0, r3 / 24.0, r4 / 120.0]
}

/// The logarithms of values mostly in order, keeping the last grid point's expansion.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct TailLogs {
    last: Option<Expansion>,
}

impl TailLogs {
    /// (ln Φ(z), ln(1 − Φ(z))).
    pub fn at(&mut self, z: f64) -> (f64, f64) {
        if !(z.abs() < EXPANDED_UP_TO) {
            return ln_normal_cdf_and_sf(z);
        }
        // Half away from zero, by truncation: `f64::round` is a library call here.
        let scaled = z * GRID_PER_UNIT;
        let point = (scaled + 0.5_f64.copysign(scaled)) as i32;
        let expansion = match self.last {
            Some(e) if e.point == point => e,
            _ => *self.last.insert(Expansion::at(point)),
        };
        expansion.eval(z - f64::from(point) / GRID_PER_UNIT)
    }
}

/// (ln Φ(z), ln(1 − Φ(z))) from one evaluation of the smaller tail, each accurate
/// where its probability is tiny.
pub(crate) fn ln_normal_cdf_and_sf(z: f64) -> (f64, f64) {
    let tail = normal_sf(z.abs());
    let ln_tail = if z.abs() < 30.0 {
        tail.ln()
    } else {
        ln_normal_cdf(-z.abs())
    };
    let ln_rest = (-tail).ln_1p();
    if z < 0.0 {
        (ln_tail, ln_rest)
    } else {
        (ln_rest, ln_tail)
    }
}

/// ln Φ(z), accurate far into the lower tail where Φ itself underflows.
fn ln_normal_cdf(z: f64) -> f64 {
    if z > -30.0 {
        return normal_cdf(z).ln();
    }
    // Mills-ratio asymptotic series: Φ(z) = φ(z)/|z| · (1 − 1/z² + 3/z⁴ − 15/z⁶ + …).
    let z2 = z * z;
    let series = 1.0 - 1.0 / z2 + 3.0 / (z2 * z2) - 15.0 / (z2 * z2 * z2) + 105.0 / (z2 * z2 * z2 * z2);
    -0.5 * z2 - (-z).ln() - 0.5 * (2.0 * std::f64::consts::PI).ln() + series.ln()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::close;

    #[test]
    fn expansions_give_the_direct_logarithms_within_rounding() {
        // Every 1/7919 across both tails, past the expansions' end, and grid points
        // and half-way values themselves.
        let mut values: Vec<f64> = (-240_000..=240_000).map(|i| f64::from(i) / 7919.0).collect();
        values.extend([
            0.0,
            -0.0,
            0.5 / GRID_PER_UNIT,
            -27.9995,
            27.9995,
            1.0 + 0.5 / GRID_PER_UNIT,
        ]);
        let mut logs = TailLogs::default();
        for z in values {
            let (lower, upper) = logs.at(z);
            let (direct_lower, direct_upper) = ln_normal_cdf_and_sf(z);
            // A few units in the last place of each, as the direct evaluation has,
            // plus the series' truncation on the tiny side, ln Φ(|z|) ≈ −Q(|z|):
            // Q(|z| + x)/Q(|z|) ≈ e^(−|z|x), cut after x⁵, leaves (|z|x)⁶/720.
            // And Q's own conditioning: a rounding of z moves Q by z² of it relative,
            // in the direct evaluation at z as in the expansion's at its grid point.
            let truncation = ((z.abs() + 1.0) * 0.5 / GRID_PER_UNIT).powi(6) / 720.0;
            let conditioning = 2.0 * z * z * f64::EPSILON;
            for (got, want) in [(lower, direct_lower), (upper, direct_upper)] {
                let tolerance = 8.0 * f64::EPSILON + conditioning + 2.0 * truncation;
                assert!(
                    (got - want).abs() <= tolerance * want.abs().max(f64::MIN_POSITIVE),
                    "{z}: {got} against {want}"
                );
            }
            assert_eq!(
                TailLogs::default().at(z),
                (lower, upper),
                "{z}: depends on the values before"
            );
        }
    }

    #[test]
    fn ln_normal_cdf_stays_accurate_where_the_cdf_underflows() {
        // scipy.special.log_ndtr(-40.0), log_ndtr(-31.0)
        assert!(close(ln_normal_cdf(-40.0), -804.608_442_013_753_9, 1e-13));
        assert!(close(ln_normal_cdf(-31.0), -484.853_963_627_179_4, 1e-13));
        assert!(close(ln_normal_cdf(-29.0), normal_cdf(-29.0).ln(), 1e-13));
    }

    #[test]
    fn both_logarithms_from_one_tail_match_each_on_its_own() {
        // scipy 1.17: scipy.special.log_ndtr at ±2 and ±5; the side near zero is where
        // ln(Φ) of a rounded Φ would lose digits.
        for (z, lower, upper) in [
            (2.0, -0.023_012_909_328_963_476, -3.783_184_333_682_031_7),
            (5.0, -2.866_516_129_637_629_4e-7, -15.064_998_393_988_727),
        ] {
            let (got_lower, got_upper) = ln_normal_cdf_and_sf(z);
            assert!(close(got_lower, lower, 1e-14), "{z}: {got_lower}");
            assert!(close(got_upper, upper, 1e-14), "{z}: {got_upper}");
            assert_eq!(ln_normal_cdf_and_sf(-z), (got_upper, got_lower));
        }
        for z in [-45.0, -31.0, -8.5, -0.3, 0.0, 0.7, 29.5, 40.0] {
            let (lower, upper) = ln_normal_cdf_and_sf(z);
            let (tail, rest) = if z < 0.0 { (lower, upper) } else { (upper, lower) };
            assert!(close(tail, ln_normal_cdf(-f64::abs(z)), 1e-13), "{z}: {tail}");
            // The larger side: within rounding of ln Φ, never a tail's size away.
            assert!(
                (rest - normal_cdf(f64::abs(z)).ln()).abs() <= 1e-15,
                "{z}: {rest}"
            );
        }
    }
}
