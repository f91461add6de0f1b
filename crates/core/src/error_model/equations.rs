//! method §10.5: the error model's equations, one per measured coordinate of each
//! covered measurement, built from the reference fit of its window.

use crate::fit::{MAX_TERMS, NormalSystem, Whitener};
use crate::geometry::CorrectedTrial;
use crate::rangerate::{FitState, LeverArm, dot, rho_hat};
use crate::residuals::SensorResiduals;
use crate::window_analysis::WindowAnalysis;

use super::{GAIN, TAU, TERMS, Term};

/// The kinds of equation (method §10.5): the three positions and the range rate. A kind
/// also names the window's fitted quantity whose error an equation's residual carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum EquationKind {
    Range,
    Azimuth,
    Elevation,
    RangeRate,
}

impl EquationKind {
    pub(super) const ALL: [EquationKind; 4] = [
        EquationKind::Range,
        EquationKind::Azimuth,
        EquationKind::Elevation,
        EquationKind::RangeRate,
    ];

    /// Index into the per-kind arrays (s_p², w_p, σ²_w,p).
    pub(super) fn index(self) -> usize {
        self as usize
    }

    /// The offset term every equation of this kind carries.
    pub(super) fn offset(self) -> Term {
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
pub(super) struct Equation {
    pub(super) kind: EquationKind,
    /// x_i at the range gain (range equations only) and at the time bias.
    pub(super) x_gain: f64,
    pub(super) x_tau: f64,
    pub(super) xi: f64,
    /// v_i,j for ζ and τ (method §10.5).
    pub(super) v_gain: f64,
    pub(super) v_tau: f64,
    /// g_i,k: the derivative of the residual by the coefficients of one fitted quantity.
    pub(super) g: FitDerivative,
}

impl Equation {
    pub(super) fn x(&self) -> [f64; TERMS] {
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
    pub(super) fn nonzero(&self) -> ([(usize, f64); 3], usize) {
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

/// g_i of one equation, kept as these few numbers rather than as the vector (a trial
/// has millions of equations) and rebuilt from the window's fit where it is needed:
/// `scale`·φ(t)/`divisor`, or with φ'(t) for `slope`.
#[derive(Debug, Clone, Copy)]
pub(super) struct FitDerivative {
    pub(super) quantity: EquationKind,
    pub(super) time_s: f64,
    pub(super) slope: bool,
    pub(super) scale: f64,
    pub(super) divisor: f64,
}

impl FitDerivative {
    /// φ(t) of `quantity`'s fit.
    pub(super) fn basis(quantity: EquationKind, time_s: f64) -> Self {
        FitDerivative {
            quantity,
            time_s,
            slope: false,
            scale: 1.0,
            divisor: 1.0,
        }
    }

    /// Whether [`Self::vector`] of both is the same numbers, whatever their quantity.
    pub(super) fn same_vector(&self, other: &FitDerivative) -> bool {
        self.time_s.to_bits() == other.time_s.to_bits()
            && self.slope == other.slope
            && self.scale.to_bits() == other.scale.to_bits()
            && self.divisor.to_bits() == other.divisor.to_bits()
    }

    /// The vector (entries past L are 0, and only the first L + 1 are scaled).
    pub(super) fn vector(&self, system: &NormalSystem) -> [f64; MAX_TERMS] {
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
pub(super) struct WindowFacts<'a> {
    pub(super) system: &'a NormalSystem,
    pub(super) dof: f64,
    /// σ² of range, azimuth, elevation (m², deg²) and range rate ((m/s)², when fitted).
    pub(super) variance: [f64; 4],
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
pub(super) struct WindowEquations<'a> {
    pub(super) facts: WindowFacts<'a>,
    pub(super) whitener: Whitener,
    terms: Vec<MeasurementTerms>,
    /// Aligned with `terms` when the sensor's residuals carry range rates, else empty.
    rates: Vec<RateTerms>,
    /// Whether the range-rate equations take part (method §10.5: not with fewer than
    /// three range rates or no spread in them).
    pub(super) with_rates: bool,
    /// The window fits ρ̂ to the reference's range rates (else ρ̂ = dr̂/dt).
    window_fits_rates: bool,
    /// The analysis's rate mode is `Fitted` (the range equations' v_τ then uses ψ).
    fitted_rates: bool,
    /// Covered measurements, and those with a range rate.
    pub(super) measurements: usize,
    pub(super) range_rates: usize,
}

impl WindowEquations<'_> {
    /// Each equation in measurement order (range, azimuth, elevation, range rate), as
    /// they were once stored.
    pub(super) fn for_each_equation(&self, mut visit: impl FnMut(&Equation)) {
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

/// What a measurement's equations are built from (method §10.5): the reference fit's
/// state at its time and the range-rate reference ρ̂ (fitted, or dr̂/dt).
pub(super) struct Regressors {
    pub(super) state: FitState,
    pub(super) rho_hat: f64,
}

impl Regressors {
    pub(super) fn at(w: &WindowAnalysis, time_s: f64) -> Self {
        Regressors {
            state: FitState::of(&w.fit, time_s),
            rho_hat: rho_hat(&w.fit, w.fitted_rate.as_ref(), time_s),
        }
    }
}

/// method §10.5: the equations of one sensor's covered measurements in one window.
pub(super) fn window_equations<'a>(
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
