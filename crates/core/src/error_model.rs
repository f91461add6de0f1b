//! method §10.5–10.8: the extended error model of one sensor. Offsets in range,
//! azimuth, elevation and range rate, a range gain and a time bias, estimated jointly
//! by weighted least squares over all covered measurements, with the reference fit's
//! error propagated into their uncertainty.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::fit::{MAX_TERMS, NormalSystem, Whitener};
use crate::geometry::CorrectedTrial;
use crate::quantity::Parameter;
use crate::rangerate::{FitState, LeverArm, RateMode, dot, rho_hat};
use crate::report::Report;
use crate::residuals::SensorResiduals;
use crate::stats::Verdict;
use crate::stats::distributions::{t_quantile, t_two_sided_p};
use crate::window_analysis::WindowAnalysis;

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

/// The kinds of equation (method §10.5): the three positions and the range rate. A kind
/// also names the window's fitted quantity whose error an equation's residual carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EquationKind {
    Range,
    Azimuth,
    Elevation,
    RangeRate,
}

impl EquationKind {
    const ALL: [EquationKind; 4] = [
        EquationKind::Range,
        EquationKind::Azimuth,
        EquationKind::Elevation,
        EquationKind::RangeRate,
    ];

    /// Index into the per-kind arrays (s_p², w_p, σ²_w,p).
    fn index(self) -> usize {
        self as usize
    }

    /// The offset term every equation of this kind carries.
    fn offset(self) -> Term {
        match self {
            EquationKind::Range => Term::RangeOffset,
            EquationKind::Azimuth => Term::AzimuthOffset,
            EquationKind::Elevation => Term::ElevationOffset,
            EquationKind::RangeRate => Term::RangeRateOffset,
        }
    }
}

/// One equation ξ_i = x_iᵀβ + e_i (method §10.5). x_i is 1 at its kind's offset and
/// has at most two more entries, kept as these numbers. Equations are built from
/// their measurement's [`MeasurementTerms`] each time they are summed, never stored.
#[derive(Clone, Copy)]
struct Equation {
    kind: EquationKind,
    /// x_i at the range gain (range equations only) and at the time bias.
    x_gain: f64,
    x_tau: f64,
    xi: f64,
    /// v_i,j for ζ and τ (method §10.5).
    v_gain: f64,
    v_tau: f64,
    /// g_i,k: the derivative of the residual by the coefficients of one fitted quantity.
    g: FitDerivative,
}

impl Equation {
    fn x(&self) -> [f64; TERMS] {
        let mut x = [0.0; TERMS];
        x[self.kind.offset() as usize] = 1.0;
        x[GAIN] = self.x_gain;
        x[TAU] = self.x_tau;
        x
    }

    /// x_i's nonzero entries (term index, value) in term order: at most the offset,
    /// the gain and τ. Sums of products of x's entries skip the zero ones: each sum
    /// starts at +0 and never becomes −0, so a ±0 term leaves it unchanged, and with
    /// finite regressors the sums are the ones over every entry.
    fn nonzero(&self) -> ([(usize, f64); 3], usize) {
        let mut entries = [(0, 0.0); 3];
        let mut count = 0;
        for (j, v) in self.x().into_iter().enumerate() {
            if v != 0.0 {
                entries[count] = (j, v);
                count += 1;
            }
        }
        (entries, count)
    }
}

/// Each term's place among `kept` (term indices in order), `None` for the others.
fn places_of(kept: &[usize]) -> [Option<usize>; TERMS] {
    let mut places = [None; TERMS];
    for (a, &j) in kept.iter().enumerate() {
        places[j] = Some(a);
    }
    places
}

/// g_i of one equation, kept as these few numbers rather than as the vector (a trial
/// has millions of equations) and rebuilt from the window's fit where it is needed:
/// `scale`·φ(t)/`divisor`, or with φ'(t) for `slope`.
#[derive(Debug, Clone, Copy)]
struct FitDerivative {
    quantity: EquationKind,
    time_s: f64,
    slope: bool,
    scale: f64,
    divisor: f64,
}

impl FitDerivative {
    /// φ(t) of `quantity`'s fit.
    fn basis(quantity: EquationKind, time_s: f64) -> Self {
        FitDerivative {
            quantity,
            time_s,
            slope: false,
            scale: 1.0,
            divisor: 1.0,
        }
    }

    /// Whether [`Self::vector`] of both is the same numbers, whatever their quantity.
    fn same_vector(&self, other: &FitDerivative) -> bool {
        self.time_s.to_bits() == other.time_s.to_bits()
            && self.slope == other.slope
            && self.scale.to_bits() == other.scale.to_bits()
            && self.divisor.to_bits() == other.divisor.to_bits()
    }

    /// The vector (entries past L are 0, and only the first L + 1 are scaled).
    fn vector(&self, system: &NormalSystem) -> [f64; MAX_TERMS] {
        let mut vector = if self.slope {
            system.basis_slope(self.time_s)
        } else {
            system.basis(self.time_s)
        };
        for f in vector.iter_mut().take(system.order + 1) {
            *f = self.scale * *f / self.divisor;
        }
        vector
    }
}

/// The window facts the equations need.
struct WindowFacts<'a> {
    system: &'a NormalSystem,
    dof: f64,
    /// σ² of range, azimuth, elevation (m², deg²) and range rate ((m/s)², when fitted).
    variance: [f64; 4],
}

/// What one covered measurement's equations are made of (method §10.5). Its up to four
/// equations share their time, whitened norms and rates: kept once here, they take a
/// third of the memory the equations took, and the sums read them six times.
struct MeasurementTerms {
    time_s: f64,
    /// ξ of range, azimuth and elevation: NaN where the row did not measure it.
    xi: [f64; 3],
    /// r̂, the range gain's regressor (before its 10⁻⁶).
    range_m: f64,
    /// x at τ of the range, azimuth and elevation equations: −ρ̂, −θ̂', −φ̂' (deg/s).
    x_tau: [f64; 3],
    /// ψ = ‖G⁻¹φ(u)‖² and ‖G⁻¹φ'(u)‖²/h².
    psi: f64,
    psi_slope: f64,
}

/// The range-rate equation's own numbers of one measurement.
struct RateTerms {
    /// ξ_ṙ; NaN when the measurement has no range rate.
    xi: f64,
    /// u_s·e_r, how the fitted range or range rate enters the residual.
    along: f64,
    /// The fitted range rate's slope at the measurement (when the window fits one).
    slope: f64,
}

/// One covered window's equations of a sensor, with the facts of its fit.
struct WindowEquations<'a> {
    facts: WindowFacts<'a>,
    whitener: Whitener,
    terms: Vec<MeasurementTerms>,
    /// Aligned with `terms` when the sensor's residuals carry range rates, else empty.
    rates: Vec<RateTerms>,
    /// Whether the range-rate equations take part (method §10.5: not with fewer than
    /// three range rates or no spread in them).
    with_rates: bool,
    /// The window fits ρ̂ to the reference's range rates (else ρ̂ = dr̂/dt).
    window_fits_rates: bool,
    /// The analysis's rate mode is `Fitted` (the range equations' v_τ then uses ψ).
    fitted_rates: bool,
    /// Covered measurements, and those with a range rate.
    measurements: usize,
    range_rates: usize,
}

impl WindowEquations<'_> {
    /// Each equation in measurement order (range, azimuth, elevation, range rate), as
    /// they were once stored.
    fn for_each_equation(&self, mut visit: impl FnMut(&Equation)) {
        let variance = &self.facts.variance;
        let h = self.facts.system.scale.half_span_s;
        for (k, m) in self.terms.iter().enumerate() {
            let t = m.time_s;
            if !m.xi[0].is_nan() {
                visit(&Equation {
                    kind: EquationKind::Range,
                    x_gain: 1e-6 * m.range_m,
                    x_tau: m.x_tau[0],
                    xi: m.xi[0],
                    v_gain: 1e-12 * variance[0] * m.psi,
                    v_tau: if self.fitted_rates {
                        variance[3] * m.psi
                    } else {
                        variance[0] * m.psi_slope
                    },
                    g: FitDerivative::basis(EquationKind::Range, t),
                });
            }
            for kind in [EquationKind::Azimuth, EquationKind::Elevation] {
                let p = kind.index();
                if m.xi[p].is_nan() {
                    continue;
                }
                visit(&Equation {
                    kind,
                    x_gain: 0.0,
                    x_tau: m.x_tau[p],
                    xi: m.xi[p],
                    v_gain: 0.0,
                    v_tau: variance[p] * m.psi_slope,
                    g: FitDerivative::basis(kind, t),
                });
            }
            let Some(rate) = self.rates.get(k).filter(|r| self.with_rates && !r.xi.is_nan()) else {
                continue;
            };
            let (x_tau, g, v_tau) = if self.window_fits_rates {
                let g = FitDerivative {
                    scale: rate.along,
                    ..FitDerivative::basis(EquationKind::RangeRate, t)
                };
                (-rate.slope, g, variance[3] * m.psi_slope)
            } else {
                let g = FitDerivative {
                    slope: true,
                    scale: rate.along,
                    divisor: h,
                    ..FitDerivative::basis(EquationKind::Range, t)
                };
                (0.0, g, 0.0)
            };
            visit(&Equation {
                kind: EquationKind::RangeRate,
                x_gain: 0.0,
                x_tau,
                xi: rate.xi,
                v_gain: 0.0,
                v_tau,
                g,
            });
        }
    }
}

/// Windows summed per task: each task sums its windows' equations in order, and the
/// tasks' sums are added in window order, so a sum is the same on any number of cores.
const WINDOWS_PER_TASK: usize = 64;

/// Σ over all windows of `part`, a task's sums over its windows' equations.
fn summed<const N: usize>(
    windows: &[WindowEquations<'_>],
    part: impl Fn(&mut [f64; N], &Equation) + Sync,
) -> [f64; N] {
    let parts: Vec<[f64; N]> = windows
        .par_chunks(WINDOWS_PER_TASK)
        .map(|chunk| {
            let mut sums = [0.0; N];
            for w in chunk {
                w.for_each_equation(|e| part(&mut sums, e));
            }
            sums
        })
        .collect();
    let mut total = [0.0; N];
    for sums in &parts {
        for (t, v) in total.iter_mut().zip(sums) {
            *t += v;
        }
    }
    total
}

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
}

impl ModelFit {
    #[must_use]
    pub fn term(&self, term: Term) -> Option<&TermEstimate> {
        self.terms[term as usize].as_ref()
    }
}

/// What a measurement's equations are built from (method §10.5): the reference fit's
/// state at its time and the range-rate reference ρ̂ (fitted, or dr̂/dt).
struct Regressors {
    state: FitState,
    rho_hat: f64,
}

impl Regressors {
    fn at(w: &WindowAnalysis, time_s: f64) -> Self {
        Regressors {
            state: FitState::of(&w.fit, time_s),
            rho_hat: rho_hat(&w.fit, w.fitted_rate.as_ref(), time_s),
        }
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
    });
    model
}

/// method §10.5: the equations of one sensor's covered measurements in one window.
fn window_equations<'a>(
    corrected: &CorrectedTrial,
    sensor: &str,
    w: &'a WindowAnalysis,
    set: &SensorResiduals,
    fitted_rates: bool,
) -> WindowEquations<'a> {
    let system = &w.fit.system;
    let dof = w.calibration.dof as f64;
    let rate_variance = w.fitted_rate.as_ref().map_or(0.0, |f| f.rss / dof);
    let variance = [
        w.calibration.rss[0] / dof,
        w.calibration.rss[1] / dof,
        w.calibration.rss[2] / dof,
        rate_variance,
    ];
    let mut terms = Vec::with_capacity(set.len());
    let mut rates = Vec::with_capacity(set.range_rate_mps.len());
    let mut range_rates = 0;
    let h = system.scale.half_span_s;
    let whitener = system.whitener();
    for k in 0..set.len() {
        let t = set.time_s[k];
        // The fit's values the position equations use, each as `FitState` computes
        // it; the whole state only for a range rate.
        let fit = &w.fit;
        // method §12: a coordinate the row did not measure (NaN) has no equation.
        terms.push(MeasurementTerms {
            time_s: t,
            xi: [set.range_m[k], set.azimuth_deg[k], set.elevation_deg[k]],
            range_m: fit.range_m.value(t),
            x_tau: [
                -rho_hat(fit, w.fitted_rate.as_ref(), t),
                -fit.azimuth_rad.rate(t).to_degrees(),
                -fit.elevation_rad.rate(t).to_degrees(),
            ],
            psi: whitener.norm2_at(t),
            psi_slope: whitener.norm2_of(&system.basis_slope(t)) / (h * h),
        });
        let Some(&xi) = set.range_rate_mps.get(k) else {
            continue;
        };
        if xi.is_nan() {
            rates.push(RateTerms {
                xi,
                along: 0.0,
                slope: 0.0,
            });
            continue;
        }
        range_rates += 1;
        let state = FitState::of(fit, t);
        let arm = LeverArm::of(corrected, sensor, t);
        rates.push(RateTerms {
            xi,
            along: dot(state.line_of_sight_from(arm.offset), state.e_r()),
            slope: w.fitted_rate.as_ref().map_or(0.0, |f| f.polynomial.rate(t)),
        });
    }
    WindowEquations {
        facts: WindowFacts {
            system,
            dof,
            variance,
        },
        whitener,
        terms,
        rates,
        with_rates: true,
        window_fits_rates: w.fitted_rate.is_some(),
        fitted_rates,
        measurements: set.len(),
        range_rates,
    }
}

/// The kept terms' indices, in term order.
fn kept_indices(kept: [bool; TERMS]) -> Vec<usize> {
    (0..TERMS).filter(|&j| kept[j]).collect()
}

/// The sums of one weighting: N = Σ w x xᵀ and Σ w x ξ over all six terms (a set of
/// kept terms reads its rows and columns, the same sums), and E_τ, E_ζ of method §10.7.
/// One pass over the equations serves the identifiability rule and the solve.
struct WeightedSums {
    weights: [f64; 4],
    normal: [[f64; TERMS]; TERMS],
    rhs: [f64; TERMS],
    noise_tau: f64,
    noise_gain: f64,
}

impl WeightedSums {
    fn of(equations: &[WindowEquations<'_>], weights: &[f64; 4]) -> Self {
        const RHS: usize = TERMS * TERMS;
        const NOISE: usize = RHS + TERMS;
        let sums = summed::<{ NOISE + 2 }>(equations, |sums, e| {
            let w = weights[e.kind.index()];
            let (entries, count) = e.nonzero();
            let entries = &entries[..count];
            for &(a, xa) in entries {
                sums[RHS + a] += w * xa * e.xi;
                for &(b, xb) in entries {
                    sums[a * TERMS + b] += w * xa * xb;
                }
            }
            sums[NOISE] += w * e.v_tau;
            sums[NOISE + 1] += w * e.v_gain;
        });
        WeightedSums {
            weights: *weights,
            normal: std::array::from_fn(|a| std::array::from_fn(|b| sums[a * TERMS + b])),
            rhs: std::array::from_fn(|a| sums[RHS + a]),
            noise_tau: sums[NOISE],
            noise_gain: sums[NOISE + 1],
        }
    }

    /// N over the kept terms' indices.
    fn normal_of(&self, kept: &[usize]) -> DMatrix<f64> {
        DMatrix::from_fn(kept.len(), kept.len(), |a, b| self.normal[kept[a]][kept[b]])
    }

    /// β̂ over all six terms (0 for dropped ones); `None` when N does not factor.
    fn solve(&self, kept: [bool; TERMS]) -> Option<[f64; TERMS]> {
        let indices = kept_indices(kept);
        let rhs = DVector::from_fn(indices.len(), |a, _| self.rhs[indices[a]]);
        let solution = self.normal_of(&indices).cholesky()?.solve(&rhs);
        let mut beta = [0.0; TERMS];
        for (a, &j) in indices.iter().enumerate() {
            beta[j] = solution[a];
        }
        Some(beta)
    }
}

/// method §10.7: drops τ or ζ while the smaller ι is below 1. Returns the dropped terms
/// in order and the last ι computed for τ and ζ.
fn identify(sums: &WeightedSums, kept: &mut [bool; TERMS]) -> (Vec<DroppedTerm>, [Option<f64>; TERMS]) {
    let mut dropped = Vec::new();
    let mut idents = [None; TERMS];
    loop {
        let indices = kept_indices(*kept);
        let normal = sums.normal_of(&indices);
        let mut worst: Option<(usize, f64, bool)> = None;
        // ζ first, so that it wins a tie.
        for j in [GAIN, TAU] {
            if !kept[j] {
                continue;
            }
            let a = indices.iter().position(|&i| i == j).unwrap_or(0);
            let others: Vec<usize> = (0..indices.len()).filter(|&b| b != a).collect();
            let n_jj = normal[(a, a)];
            let explained = if others.is_empty() {
                0.0
            } else {
                let sub = normal.select_rows(&others).select_columns(&others);
                let column = DVector::from_iterator(others.len(), others.iter().map(|&b| normal[(b, a)]));
                explained_by(sub, &column)
            };
            let schur = n_jj - explained;
            let e_j = if j == TAU { sums.noise_tau } else { sums.noise_gain };
            let noise_bound = 10.0 * e_j >= 0.01 * n_jj;
            let limit = (10.0 * e_j).max(0.01 * n_jj);
            // A regressor that is 0 everywhere (an order-0 fit has no rates) and
            // carries no noise either: nothing to identify.
            let iota = if limit > 0.0 { schur / limit } else { 0.0 };
            idents[j] = Some(iota);
            if worst.is_none_or(|(_, w, _)| iota < w) {
                worst = Some((j, iota, noise_bound));
            }
        }
        match worst {
            Some((j, iota, noise_bound)) if !(iota >= 1.0) => {
                kept[j] = false;
                let term = Term::ALL[j];
                let kind = if noise_bound {
                    "within reference-fit noise"
                } else {
                    "collinear with the other terms"
                };
                dropped.push(DroppedTerm {
                    term,
                    why: format!("{} ({kind})", term.drop_reason()),
                });
            }
            _ => return (dropped, idents),
        }
    }
}

/// N_jK·N_KK⁻¹·N_Kj: the part of a term's weighted sum of squares the other terms
/// explain. When the other terms are themselves degenerate (a regressor that is 0
/// everywhere), N_KK is singular and the pseudo-inverse gives the same projection.
fn explained_by(others: DMatrix<f64>, column: &DVector<f64>) -> f64 {
    if let Some(c) = others.clone().cholesky() {
        return column.dot(&c.solve(column));
    }
    let scale = others.diagonal().iter().copied().fold(0.0, f64::max);
    others
        .pseudo_inverse(1e-12 * scale)
        .map_or(f64::NAN, |inverse| column.dot(&(inverse * column)))
}

/// n_p − k_p for each kind of equation; `None` for a kind without equations.
fn kind_dof(
    equations: &[WindowEquations<'_>],
    kept: [bool; TERMS],
    fitted_rates: bool,
) -> [Option<usize>; 4] {
    let count = |terms: &[usize]| terms.iter().filter(|&&j| kept[j]).count();
    let k = [
        count(&[Term::RangeOffset as usize, GAIN, TAU]),
        count(&[Term::AzimuthOffset as usize, TAU]),
        count(&[Term::ElevationOffset as usize, TAU]),
        count(&[RATE_OFFSET]) + usize::from(fitted_rates && kept[TAU]),
    ];
    let mut n = [0usize; 4];
    for w in equations {
        w.for_each_equation(|e| n[e.kind.index()] += 1);
    }
    [0, 1, 2, 3].map(|p| (n[p] > 0).then(|| n[p].saturating_sub(k[p])))
}

/// s_p² = Σ e²/(n_p − k_p); `None` when any is 0 or has no degrees of freedom.
fn residual_variances(
    equations: &[WindowEquations<'_>],
    beta: &[f64; TERMS],
    dof: &[Option<usize>; 4],
) -> Option<[f64; 4]> {
    let sums = squared_residuals_per_kind(equations, beta);
    let mut out = [0.0; 4];
    for p in 0..4 {
        let Some(dof) = dof[p] else {
            continue;
        };
        out[p] = sums[p] / dof as f64;
        if dof == 0 || !(out[p] > 0.0) {
            return None;
        }
    }
    Some(out)
}

fn squared_residuals_per_kind(equations: &[WindowEquations<'_>], beta: &[f64; TERMS]) -> [f64; 4] {
    summed(equations, |sums, e| {
        let fitted: f64 = e.x().iter().zip(beta).map(|(x, b)| x * b).sum();
        sums[e.kind.index()] += (e.xi - fitted).powi(2);
    })
}

/// method §10.8: V = N⁻¹(Σ O_p + Σ F_k,w)N⁻¹, SE, Satterthwaite ν, t, interval, verdict.
fn uncertainty(
    equations: &[WindowEquations<'_>],
    sums: &WeightedSums,
    s2: &[f64; 4],
    kept: [bool; TERMS],
    beta: &[f64; TERMS],
    dof: &[Option<usize>; 4],
) -> [Option<TermEstimate>; TERMS] {
    let indices = kept_indices(kept);
    let k = indices.len();
    let weights = &sums.weights;
    let Some(inverse) = sums.normal_of(&indices).cholesky().map(|c| c.inverse()) else {
        return [None; TERMS];
    };
    let inverse: [[f64; TERMS]; TERMS] =
        std::array::from_fn(|a| std::array::from_fn(|b| if a < k && b < k { inverse[(a, b)] } else { 0.0 }));
    // Only the diagonal of V and of each part of it are needed: the standard errors
    // and Satterthwaite's sum of squared parts. (N⁻¹ X N⁻¹)_aa = n_aᵀ X n_a, n_a the
    // a-th column of N⁻¹.
    let mut variance_diagonal = [0.0; TERMS];
    let mut satterthwaite = [0.0; TERMS];
    let mut add_part = |diagonal: [f64; TERMS], dof: f64| {
        for a in 0..k {
            variance_diagonal[a] += diagonal[a];
            satterthwaite[a] += diagonal[a] * diagonal[a] / dof;
        }
    };
    // Own noise, per kind: XᵀX of every kind in one pass over the equations, its
    // lower triangle summed (the same sums in the same order) and mirrored.
    let places = places_of(&indices);
    let xtx_of_kind = summed::<{ 4 * TERMS * TERMS }>(equations, |sums, e| {
        let xtx = &mut sums[e.kind.index() * TERMS * TERMS..][..TERMS * TERMS];
        let (entries, count) = e.nonzero();
        let entries = &entries[..count];
        for (i, &(ja, xa)) in entries.iter().enumerate() {
            let Some(a) = places[ja] else { continue };
            // Entries are in term order, so those up to i are the ones at or before a.
            for &(jb, xb) in &entries[..=i] {
                if let Some(b) = places[jb] {
                    xtx[a * TERMS + b] += xa * xb;
                }
            }
        }
    });
    for kind in EquationKind::ALL {
        let p = kind.index();
        let Some(kind_dof) = dof[p] else {
            continue;
        };
        let lower = &xtx_of_kind[p * TERMS * TERMS..][..TERMS * TERMS];
        let xtx: [[f64; TERMS]; TERMS] =
            std::array::from_fn(|a| std::array::from_fn(|b| lower[a.max(b) * TERMS + a.min(b)]));
        let factor = weights[p] * weights[p] * s2[p];
        let diagonal = std::array::from_fn(|a| {
            let column = &inverse.map(|row| row[a]);
            let quadratic: f64 = (0..k)
                .map(|b| column[b] * (0..k).map(|c| xtx[b][c] * column[c]).sum::<f64>())
                .sum();
            quadratic * factor
        });
        add_part(diagonal, kind_dof as f64);
    }
    // Reference-fit error, per window and fitted quantity: F = σ² M (AᵀA)⁻¹ Mᵀ =
    // σ² WᵀW with W = G⁻¹Mᵀ, so n_aᵀ F n_a = σ² ‖W n_a‖². Windows on every core, their
    // parts added in window order.
    let parts: Vec<Vec<[f64; TERMS]>> = equations
        .par_iter()
        .map(|w| window_fit_parts(w, weights, &indices, &inverse))
        .collect();
    for (w, window_parts) in equations.iter().zip(parts) {
        for diagonal in window_parts {
            add_part(diagonal, w.facts.dof);
        }
    }
    let mut out = [None; TERMS];
    for (a, &j) in indices.iter().enumerate() {
        let v = variance_diagonal[a];
        let value = beta[j];
        if !(v > 0.0) {
            out[j] = Some(TermEstimate {
                value,
                test: None,
                verdict: Verdict::Undetermined,
            });
            continue;
        }
        let denominator = satterthwaite[a];
        let dof = if denominator > 0.0 {
            v * v / denominator
        } else {
            f64::INFINITY
        };
        let std_error = v.sqrt();
        let t = value / std_error;
        let half_width = t_quantile(0.975, dof) * std_error;
        let verdict = Verdict::from_t(t, t_quantile(1.0 - 0.005, dof), t_quantile(1.0 - 0.0005, dof));
        out[j] = Some(TermEstimate {
            value,
            test: Some(TermTest {
                std_error,
                dof,
                ci95_low: value - half_width,
                ci95_high: value + half_width,
                t,
                p_value: t_two_sided_p(t, dof),
            }),
            verdict,
        });
    }
    out
}

/// The diagonal of one window's reference-fit parts of V, one per fitted quantity
/// with equations and noise (method §10.8).
fn window_fit_parts(
    w: &WindowEquations<'_>,
    weights: &[f64; 4],
    indices: &[usize],
    inverse: &[[f64; TERMS]; TERMS],
) -> Vec<[f64; TERMS]> {
    let k = indices.len();
    let window = &w.facts;
    let terms = window.system.order + 1;
    // M of every fitted quantity (k rows of L + 1) in one pass over the equations,
    // each entry summed in equation order as one pass per quantity would.
    let mut m_of = vec![0.0; EquationKind::ALL.len() * k * terms];
    let mut any = [false; EquationKind::ALL.len()];
    let places = places_of(indices);
    // A measurement's position equations share one g: built once for them.
    let mut built_for: Option<FitDerivative> = None;
    let mut g = [0.0; MAX_TERMS];
    w.for_each_equation(|e| {
        let quantity = e.g.quantity.index();
        any[quantity] = true;
        let m = &mut m_of[quantity * k * terms..][..k * terms];
        let wi = weights[e.kind.index()];
        if !built_for.is_some_and(|d| d.same_vector(&e.g)) {
            g = e.g.vector(window.system);
            built_for = Some(e.g);
        }
        let (entries, count) = e.nonzero();
        for &(j, xj) in &entries[..count] {
            let Some(a) = places[j] else { continue };
            for (entry, &gc) in m[a * terms..][..terms].iter_mut().zip(&g) {
                *entry += wi * xj * gc;
            }
        }
    });
    let mut parts = Vec::new();
    for quantity in EquationKind::ALL {
        let variance = window.variance[quantity.index()];
        if !any[quantity.index()] || variance == 0.0 {
            continue;
        }
        let m = &m_of[quantity.index() * k * terms..][..k * terms];
        let whitened: Vec<[f64; MAX_TERMS]> = m
            .chunks_exact(terms)
            .map(|row| w.whitener.whitened(row))
            .collect();
        parts.push(std::array::from_fn(|a| {
            if a >= k {
                return 0.0;
            }
            let norm2: f64 = (0..terms)
                .map(|c| {
                    let y: f64 = (0..k).map(|b| whitened[b][c] * inverse[b][a]).sum();
                    y * y
                })
                .sum();
            norm2 * variance
        }));
    }
    parts
}
