//! method §10.5–10.8: the extended error model of one sensor. Offsets in range,
//! azimuth, elevation and range rate, a range gain and a time bias, estimated jointly
//! by weighted least squares over all covered measurements, with the reference fit's
//! error propagated into their uncertainty. The terms and the results are here, with
//! the entry points; the equations (method §10.5), their weighted sums (§10.6), the
//! identifiability rule (§10.7) and the uncertainty (§10.8) have a file each.

mod equations;
mod identifiability;
mod uncertainty;
mod weighted_sums;

use rayon::prelude::*;

use crate::geometry::CorrectedTrial;
use crate::quantity::Parameter;
use crate::rangerate::RateMode;
use crate::report::Report;
use crate::residuals::SensorResiduals;
use crate::stats::Verdict;
use crate::window_analysis::WindowAnalysis;

use equations::{Regressors, WindowEquations, window_equations};
use identifiability::identify;
use uncertainty::uncertainty;
use weighted_sums::{WeightedSums, kind_dof, residual_variances, summed};

/// The model's terms, in method §10.10's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Term {
    RangeOffset,
    RangeGain,
    AzimuthOffset,
    ElevationOffset,
    RangeRateOffset,
    TimeBias,
}

impl Term {
    pub const ALL: [Term; 6] = [
        Term::RangeOffset,
        Term::RangeGain,
        Term::AzimuthOffset,
        Term::ElevationOffset,
        Term::RangeRateOffset,
        Term::TimeBias,
    ];

    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Term::RangeOffset => "range_offset",
            Term::RangeGain => "range_gain",
            Term::AzimuthOffset => "azimuth_offset",
            Term::ElevationOffset => "elevation_offset",
            Term::RangeRateOffset => "range_rate_offset",
            Term::TimeBias => "time_bias",
        }
    }

    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Term::RangeOffset => "m",
            Term::RangeGain => "ppm",
            Term::AzimuthOffset | Term::ElevationOffset => "deg",
            Term::RangeRateOffset => "m/s",
            Term::TimeBias => "s",
        }
    }

    /// Why the identifiability rule drops this term (method §10.7).
    fn drop_reason(self) -> &'static str {
        match self {
            Term::TimeBias => "rates nearly constant",
            _ => "range spread too small",
        }
    }
}

const TERMS: usize = 6;
const GAIN: usize = Term::RangeGain as usize;
const TAU: usize = Term::TimeBias as usize;
const RATE_OFFSET: usize = Term::RangeRateOffset as usize;

/// One term's estimate (method §10.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TermEstimate {
    pub value: f64,
    /// `None` when V_jj = 0: the SE, interval, t and p fields are empty.
    pub test: Option<TermTest>,
    pub verdict: Verdict,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TermTest {
    pub std_error: f64,
    /// Welch–Satterthwaite, real; infinite when its denominator is 0.
    pub dof: f64,
    pub ci95_low: f64,
    pub ci95_high: f64,
    pub t: f64,
    pub p_value: f64,
}

/// A term dropped by the identifiability rule, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct DroppedTerm {
    pub term: Term,
    /// "rates nearly constant (within reference-fit noise)" and the like.
    pub why: String,
}

/// The error model of one sensor (one row of the method §10.10 table).
#[derive(Debug, Clone, PartialEq)]
pub struct SensorErrorModel {
    pub sensor: String,
    pub n: usize,
    pub n_range_rate: usize,
    pub windows: usize,
    /// With robust statistics: the sensor's covered measurements excluded.
    pub excluded: Option<usize>,
    /// method §12: the parameters the sensor has no residual of, whose terms are absent
    /// (range: the offset and the gain).
    pub not_measured: Vec<Parameter>,
    /// `None` when the sensor is not estimated (too few measurements, a zero precision).
    pub fit: Option<ModelFit>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ModelFit {
    /// Per term; `None` for a dropped or absent term.
    pub terms: [Option<TermEstimate>; TERMS],
    /// s_p of pass 2: range m, azimuth deg, elevation deg, range rate m/s (if used).
    pub sigma: [Option<f64>; 4],
    pub time_bias_ident: Option<f64>,
    pub range_gain_ident: Option<f64>,
    pub dropped: Vec<DroppedTerm>,
    /// The time bias's regressor in each kind of equation (range, azimuth, elevation,
    /// range rate; `None` for a kind the sensor has no equation of): τ moves that
    /// kind's mean residual by τ × its mean and widens its scatter by τ × its standard
    /// deviation, which is how the plausibility checks tell whether τ changes a verdict.
    pub time_bias_regressors: [Option<RegressorMoments>; 4],
}

/// Mean and (population) standard deviation of one regressor over a kind's equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegressorMoments {
    pub mean: f64,
    pub sd: f64,
}

impl ModelFit {
    #[must_use]
    pub fn term(&self, term: Term) -> Option<&TermEstimate> {
        self.terms[term as usize].as_ref()
    }
}

/// One covered measurement of a sensor as its error model sees it, for plotting the
/// terms at work: the regressors of its range and azimuth equations and its residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegressorRow {
    /// r̂, the reference fit's range (the range gain's regressor), m.
    pub range_m: f64,
    /// ρ̂, the range-rate reference (the time bias's regressor in range), m/s.
    pub rho_hat_mps: f64,
    /// θ̂', the reference fit's azimuth rate (the time bias's regressor in azimuth), deg/s.
    pub azimuth_rate_deg_s: f64,
    pub range_residual_m: f64,
    pub azimuth_residual_deg: f64,
    /// Left out by robust statistics (method §10.9), so not in the model's equations.
    pub excluded: bool,
}

/// Every covered measurement of `sensor`, window by window, kept ones first.
#[must_use]
pub fn regressor_rows(report: &Report, sensor: &str) -> Vec<RegressorRow> {
    let mut rows = Vec::new();
    for excluded in [false, true] {
        for w in &report.windows {
            let sets = if excluded { &w.excluded } else { &w.residuals };
            for set in sets.iter().filter(|s| s.sensor == sensor) {
                rows.extend((0..set.len()).map(|i| {
                    let Regressors { state, rho_hat } = Regressors::at(w, set.time_s[i]);
                    RegressorRow {
                        range_m: state.range_m,
                        rho_hat_mps: rho_hat,
                        azimuth_rate_deg_s: state.azimuth_rate.to_degrees(),
                        range_residual_m: set.range_m[i],
                        azimuth_residual_deg: set.azimuth_deg[i],
                        excluded,
                    }
                }));
            }
        }
    }
    rows
}

/// [`ModelFit::time_bias_regressors`]: one pass over the equations, x_τ's count, sum
/// and sum of squares per kind.
fn time_bias_regressors(equations: &[WindowEquations<'_>]) -> [Option<RegressorMoments>; 4] {
    let sums = summed::<12>(equations, |sums, e| {
        let k = e.kind.index();
        sums[k] += 1.0;
        sums[4 + k] += e.x_tau;
        sums[8 + k] += e.x_tau * e.x_tau;
    });
    std::array::from_fn(|k| {
        let n = sums[k];
        (n > 0.0).then(|| {
            let mean = sums[4 + k] / n;
            RegressorMoments {
                mean,
                sd: (sums[8 + k] / n - mean * mean).max(0.0).sqrt(),
            }
        })
    })
}

/// The error model of every sensor other than the reference with results rows, in
/// name order.
#[must_use]
pub fn error_models(corrected: &CorrectedTrial, report: &Report) -> Vec<SensorErrorModel> {
    // Sensors are independent: one task each (and each sensor's windows split again,
    // as one sensor usually has most of the measurements).
    report.sensors[1.min(report.sensors.len())..]
        .par_iter()
        .map(|s| sensor_model(corrected, report, &s.sensor))
        .collect()
}

fn sensor_model(corrected: &CorrectedTrial, report: &Report, sensor: &str) -> SensorErrorModel {
    let fitted_rates = report.rate_mode == RateMode::Fitted;
    let covered: Vec<(&WindowAnalysis, &SensorResiduals)> = report
        .windows
        .iter()
        .filter_map(|w| {
            w.residuals
                .iter()
                .find(|r| r.sensor == sensor)
                .map(|set| (w, set))
        })
        .collect();
    // Windows are independent: their equations are built on every core, in order.
    let mut equations: Vec<WindowEquations<'_>> = covered
        .par_iter()
        .map(|&(w, set)| window_equations(corrected, sensor, w, set, fitted_rates))
        .collect();
    let windows = equations.len();
    let n = equations.iter().map(|w| w.measurements).sum();
    let n_range_rate = equations.iter().map(|w| w.range_rates).sum();
    let mut model = SensorErrorModel {
        sensor: sensor.to_owned(),
        n,
        n_range_rate,
        windows,
        excluded: report.robust.as_ref().map(|r| r.excluded_of(sensor)),
        not_measured: Vec::new(),
        fit: None,
    };
    let Some(stats) = report.sensors.iter().find(|s| s.sensor == sensor) else {
        return model;
    };
    model.not_measured = Parameter::ALL
        .into_iter()
        .filter(|&p| stats.param(p).n == 0)
        .collect();
    let measured = |p: Parameter| stats.param(p).n > 0;
    let precision = |p: Parameter| stats.param(p).summary.map_or(0.0, |s| s.precision);
    if n < 4
        || model.not_measured.len() == Parameter::ALL.len()
        || Parameter::ALL
            .iter()
            .any(|&p| measured(p) && !(precision(p) > 0.0))
    {
        return model;
    }
    let rate_precision = stats
        .range_rate
        .as_ref()
        .and_then(|r| r.summary)
        .map_or(0.0, |s| s.precision);
    let with_rates = n_range_rate >= 3 && rate_precision > 0.0;
    if !with_rates {
        for w in &mut equations {
            w.with_rates = false;
        }
    }
    let mut kept = [true; TERMS];
    kept[RATE_OFFSET] = with_rates;
    // A parameter the sensor never measured has no equations, so no offset (nor gain).
    for &p in &model.not_measured {
        match p {
            Parameter::Range => {
                kept[Term::RangeOffset as usize] = false;
                kept[GAIN] = false;
            }
            Parameter::Azimuth => kept[Term::AzimuthOffset as usize] = false,
            Parameter::Elevation => kept[Term::ElevationOffset as usize] = false,
        }
    }
    let pass1 = [
        precision(Parameter::Range),
        precision(Parameter::Azimuth),
        precision(Parameter::Elevation),
        rate_precision,
    ]
    .map(|sd| if sd > 0.0 { 1.0 / (sd * sd) } else { 0.0 });
    let first_sums = WeightedSums::of(&equations, &pass1);
    let (dropped, idents) = identify(&first_sums, &mut kept);
    let Some(first) = first_sums.solve(kept) else {
        return model;
    };
    // n_p − k_p per kind, k_p counting the kept terms that method §10.5 puts in p's
    // equations (τ in the range-rate ones only when the reference has range rate).
    let dof = kind_dof(&equations, kept, fitted_rates);
    let Some(s2) = residual_variances(&equations, &first, &dof) else {
        return model;
    };
    let pass2 = s2.map(|v| if v > 0.0 { 1.0 / v } else { 0.0 });
    let second_sums = WeightedSums::of(&equations, &pass2);
    let Some(beta) = second_sums.solve(kept) else {
        return model;
    };
    let Some(s2) = residual_variances(&equations, &beta, &dof) else {
        return model;
    };
    let terms = uncertainty(&equations, &second_sums, &s2, kept, &beta, &dof);
    model.fit = Some(ModelFit {
        terms,
        sigma: [0, 1, 2, 3].map(|p| {
            let used = if p < 3 {
                measured(Parameter::ALL[p])
            } else {
                with_rates
            };
            used.then(|| s2[p].sqrt())
        }),
        time_bias_ident: idents[TAU],
        range_gain_ident: idents[GAIN],
        dropped,
        time_bias_regressors: time_bias_regressors(&equations),
    });
    model
}
