//! Acceptance against tolerances: is each sensor within its alignment and precision
//! tolerance, with a stated confidence? The t verdicts say whether a bias is zero; a
//! trial is asked whether it is small enough. Both questions are answered from the
//! calibrated table, whose intervals are the validated ones (docs/method.md,
//! "Acceptance against tolerances").
//!
//! - Bias: two one-sided tests at 5 % each on the calibrated bias: *within* when the
//!   90 % interval b ± t₀.₉₅·SE lies inside (−δ, δ); *exceeds* when |b| − t₀.₉₇₅·SE > δ;
//!   otherwise *not shown* (the trial cannot tell).
//! - Precision: the chi-square interval of σ at 95 %: *within* when its upper end is at
//!   most π, *exceeds* when its lower end is above π, otherwise *not shown*.

use crate::calibrated::CalibratedParam;
use crate::checks::uncovered_reason;
use crate::quantity::RowKind;
use crate::report::Report;
use crate::stats::distributions::{chi2_quantile, t_quantile};
use crate::trial::Trial;

/// What a tolerance test shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tolerance {
    Within,
    Exceeds,
    NotShown,
}

impl Tolerance {
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Tolerance::Within => "within",
            Tolerance::Exceeds => "exceeds",
            Tolerance::NotShown => "not shown",
        }
    }
}

/// The limits of one (sensor, parameter) in the results' units (m, deg, m/s).
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    /// `None` for `*`: every sensor that is not the reference.
    pub sensor: Option<String>,
    pub kind: RowKind,
    pub bias: Option<f64>,
    pub precision: Option<f64>,
    /// The unit the limits were written in, and how many results units one of it is
    /// (for showing them as written: ±0.5 mrad, not ±0.0286 deg).
    pub unit: String,
    pub scale: f64,
    /// Where it was written, for messages.
    pub line: u64,
}

/// A limits file, checked.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Limits {
    pub file: String,
    pub rows: Vec<Limit>,
}

impl Limits {
    /// The limit of `sensor`'s `kind`: its own row, else the `*` row (never for the
    /// reference).
    #[must_use]
    pub fn of(&self, sensor: &str, kind: RowKind, reference: &str) -> Option<&Limit> {
        let named = self
            .rows
            .iter()
            .find(|l| l.kind == kind && l.sensor.as_deref() == Some(sensor));
        named.or_else(|| {
            (sensor != reference)
                .then(|| self.rows.iter().find(|l| l.kind == kind && l.sensor.is_none()))
                .flatten()
        })
    }

    /// Named sensors the trial does not have (a warning, not an error).
    #[must_use]
    pub fn sensors_not_in(&self, sensors: &[&str]) -> Vec<String> {
        let mut missing: Vec<String> = self
            .rows
            .iter()
            .filter_map(|l| l.sensor.clone())
            .filter(|s| !sensors.contains(&s.as_str()))
            .collect();
        missing.sort();
        missing.dedup();
        missing
    }
}

/// One row of the acceptance table.
#[derive(Debug, Clone, PartialEq)]
pub struct AcceptanceRow {
    pub sensor: String,
    pub kind: RowKind,
    pub n: usize,
    pub bias: Option<f64>,
    pub bias_limit: Option<f64>,
    /// The 90 % interval of the bias (two one-sided tests at 5 %).
    pub bias_90: Option<(f64, f64)>,
    pub bias_verdict: Option<Tolerance>,
    pub precision: Option<f64>,
    pub precision_limit: Option<f64>,
    /// The 95 % chi-square interval of the precision.
    pub precision_95: Option<(f64, f64)>,
    pub precision_verdict: Option<Tolerance>,
    /// The errors look correlated: the precision verdict assumes they are not.
    pub correlated: bool,
    /// The limits' own unit and its size in results units.
    pub limit_unit: String,
    pub limit_scale: f64,
}

/// The bias's 90 % interval and verdict against δ.
#[must_use]
pub fn bias_verdict(bias: f64, std_error: f64, dof: f64, limit: f64) -> ((f64, f64), Tolerance) {
    let (t95, t975) = (t_quantile(0.95, dof), t_quantile(0.975, dof));
    let interval = (bias - t95 * std_error, bias + t95 * std_error);
    let verdict = if -limit < interval.0 && interval.1 < limit {
        Tolerance::Within
    } else if bias.abs() - t975 * std_error > limit {
        Tolerance::Exceeds
    } else {
        Tolerance::NotShown
    };
    (interval, verdict)
}

/// The 95 % chi-square interval of σ from a precision of n residuals (n ≥ 2).
#[must_use]
pub fn precision_interval(precision: f64, n: usize) -> (f64, f64) {
    let dof = (n - 1) as f64;
    (
        precision * (dof / chi2_quantile(0.95, dof)).sqrt(),
        precision * (dof / chi2_quantile(0.05, dof)).sqrt(),
    )
}

/// The precision's 95 % interval from n residuals and verdict against π.
#[must_use]
pub fn precision_verdict(precision: f64, n: usize, limit: f64) -> ((f64, f64), Tolerance) {
    let (lower, upper) = precision_interval(precision, n);
    let verdict = if upper <= limit {
        Tolerance::Within
    } else if lower > limit {
        Tolerance::Exceeds
    } else {
        Tolerance::NotShown
    };
    ((lower, upper), verdict)
}

fn row_of(sensor: &str, kind: RowKind, calibrated: Option<&CalibratedParam>, limit: &Limit) -> AcceptanceRow {
    let test = calibrated.and_then(|c| c.test);
    let bias = calibrated.and_then(|c| c.bias);
    let (bias_90, bias_verdict) = match (bias, test, limit.bias) {
        (Some(b), Some(t), Some(delta)) if t.std_error.is_finite() && t.dof > 0.0 => {
            let (interval, verdict) = bias_verdict(b, t.std_error, t.dof, delta);
            (Some(interval), Some(verdict))
        }
        _ => (None, None),
    };
    let n = calibrated.map_or(0, |c| c.n);
    let precision = calibrated.and_then(|c| c.precision_cal);
    let (precision_95, precision_verdict) = match (precision, limit.precision) {
        (Some(sigma), Some(pi)) if n >= 2 && test.is_some() => {
            let (interval, verdict) = precision_verdict(sigma, n, pi);
            (Some(interval), Some(verdict))
        }
        _ => (None, None),
    };
    AcceptanceRow {
        sensor: sensor.to_owned(),
        kind,
        n,
        bias,
        bias_limit: limit.bias,
        bias_90,
        bias_verdict,
        precision,
        precision_limit: limit.precision,
        precision_95,
        precision_verdict,
        correlated: calibrated.is_some_and(CalibratedParam::looks_correlated),
        limit_unit: limit.unit.clone(),
        limit_scale: limit.scale,
    }
}

/// The sensors the limits ask about (by name, or every sensor but the reference through
/// a `*` row) that have no results row, each with why: the page to sign lists them as
/// not assessed rather than leaving them off.
#[must_use]
pub fn not_assessed(trial: &Trial, report: &Report, limits: &Limits) -> Vec<(String, String)> {
    let mut asked: Vec<String> = limits.rows.iter().filter_map(|l| l.sensor.clone()).collect();
    if limits.rows.iter().any(|l| l.sensor.is_none()) {
        asked.extend(trial.sensors().into_iter().map(str::to_owned));
    }
    asked.sort();
    asked.dedup();
    let present = trial.sensors();
    asked
        .into_iter()
        .filter(|s| *s != report.reference && !report.sensors.iter().any(|r| r.sensor == *s))
        .map(|sensor| {
            let why = if present.contains(&sensor.as_str()) {
                uncovered_reason(trial, &sensor, &report.reference)
            } else {
                "no input file has this sensor".to_owned()
            };
            (sensor, why)
        })
        .collect()
}

/// One row per (sensor, parameter) of the results that has a limit, in results order.
#[must_use]
pub fn acceptance(report: &Report, limits: &Limits) -> Vec<AcceptanceRow> {
    let mut rows = Vec::new();
    for sensor in &report.sensors {
        let calibrated = report.calibrated.iter().find(|c| c.sensor == sensor.sensor);
        for (kind, _) in sensor.rows() {
            let Some(limit) = limits.of(&sensor.sensor, kind, &report.reference) else {
                continue;
            };
            let param = match kind {
                RowKind::Position(p) => calibrated.map(|c| c.param(p)),
                RowKind::RangeRate => None,
            };
            rows.push(row_of(&sensor.sensor, kind, param, limit));
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::within;

    #[test]
    fn the_bias_is_within_exceeds_or_not_shown_by_its_intervals() {
        // ν large: t₀.₉₅ ≈ 1.645, t₀.₉₇₅ ≈ 1.960.
        let dof = 1e6;
        let ((low, high), within) = bias_verdict(6.17, 0.14, dof, 20.0);
        assert_eq!(within, Tolerance::Within);
        assert!(
            (low - (6.17 - 1.644_854 * 0.14)).abs() < 1e-5 && (high - (6.17 + 1.644_854 * 0.14)).abs() < 1e-5
        );
        // |b| − 1.96·SE = 6.17 − 0.274 > 5.
        assert_eq!(bias_verdict(6.17, 0.14, dof, 5.0).1, Tolerance::Exceeds);
        assert_eq!(bias_verdict(-6.17, 0.14, dof, 5.0).1, Tolerance::Exceeds);
        // 6.17 + 0.23 > 6.3 (not within), 6.17 − 0.27 < 6.3 (not exceeding).
        assert_eq!(bias_verdict(6.17, 0.14, dof, 6.3).1, Tolerance::NotShown);
        // Few degrees of freedom widen both intervals: t₀.₉₅(3) = 2.353, t₀.₉₇₅(3) = 3.182.
        assert_eq!(bias_verdict(1.0, 1.0, 3.0, 3.4).1, Tolerance::Within);
        assert_eq!(bias_verdict(1.0, 1.0, 3.0, 3.3).1, Tolerance::NotShown);
        assert_eq!(bias_verdict(10.0, 1.0, 3.0, 6.7).1, Tolerance::Exceeds);
        assert_eq!(bias_verdict(10.0, 1.0, 3.0, 6.9).1, Tolerance::NotShown);
    }

    #[test]
    fn the_precision_is_judged_by_its_chi_square_interval() {
        // n = 101: χ²₀.₀₅(100) = 77.929, χ²₀.₉₅(100) = 124.342 (tables).
        let ((lower, upper), _) = precision_verdict(2.0, 101, 10.0);
        assert!(within(upper, 2.0 * (100.0_f64 / 77.929).sqrt(), 1e-3), "{upper}");
        assert!(within(lower, 2.0 * (100.0_f64 / 124.342).sqrt(), 1e-3), "{lower}");
        assert_eq!(precision_verdict(2.0, 101, 2.3).1, Tolerance::Within);
        assert_eq!(precision_verdict(2.0, 101, 1.7).1, Tolerance::Exceeds);
        assert_eq!(precision_verdict(2.0, 101, 2.0).1, Tolerance::NotShown);
    }
}
