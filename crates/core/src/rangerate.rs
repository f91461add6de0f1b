//! method §10.3: the range-rate reference of a window and every sensor's range-rate
//! residuals against it. Range rates are measured from each sensor's own centre, so
//! the lever arm's motion (§10.2) enters here rather than in §2's position correction.

use crate::fit::{Polynomial, WindowFit};
use crate::geometry::{Attitude, CorrectedTrial, Vec3, attitude_at, offset_in_inertial};
use crate::motion::{attitude_rate_at, offset_rate};
use crate::trial::Sample;
use crate::window::Window;

/// The reference fit's state at one instant (method §10.3): position and rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FitState {
    pub range_m: f64,
    pub azimuth_rad: f64,
    pub elevation_rad: f64,
    /// dr̂/dt, m/s.
    pub range_rate: f64,
    /// θ̇, φ̇ in rad/s.
    pub azimuth_rate: f64,
    pub elevation_rate: f64,
}

impl FitState {
    #[must_use]
    pub fn of(fit: &WindowFit, time_s: f64) -> Self {
        FitState {
            range_m: fit.range_m.value(time_s),
            azimuth_rad: fit.azimuth_rad.value(time_s),
            elevation_rad: fit.elevation_rad.value(time_s),
            range_rate: fit.range_m.rate(time_s),
            azimuth_rate: fit.azimuth_rad.rate(time_s),
            elevation_rate: fit.elevation_rad.rate(time_s),
        }
    }

    /// e_r, the unit vector along the line of sight from the reference point.
    #[must_use]
    pub fn e_r(&self) -> Vec3 {
        let (sa, ca) = self.azimuth_rad.sin_cos();
        let (se, ce) = self.elevation_rad.sin_cos();
        [ce * sa, se, ce * ca]
    }

    /// V⊥ = r̂·cos φ̂·θ̇·e_θ + r̂·φ̇·e_φ: the target's velocity across the line of sight.
    #[must_use]
    pub fn v_perp(&self) -> Vec3 {
        let (sa, ca) = self.azimuth_rad.sin_cos();
        let (se, ce) = self.elevation_rad.sin_cos();
        let e_theta = [ca, 0.0, -sa];
        let e_phi = [-se * sa, ce, -se * ca];
        let across = self.range_m * ce * self.azimuth_rate;
        let up = self.range_m * self.elevation_rate;
        [0, 1, 2].map(|k| across * e_theta[k] + up * e_phi[k])
    }

    /// u_s = (P̂ − o_s)/|P̂ − o_s|: the line of sight from the sensor's centre.
    #[must_use]
    pub fn line_of_sight_from(&self, offset: Vec3) -> Vec3 {
        let e_r = self.e_r();
        let d = [0, 1, 2].map(|k| self.range_m * e_r[k] - offset[k]);
        let norm = dot(d, d).sqrt();
        d.map(|x| x / norm)
    }
}

#[must_use]
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Where a sensor's centre is and how it moves at one instant (§2, §10.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LeverArm {
    pub offset: Vec3,
    pub velocity: Vec3,
}

impl LeverArm {
    /// o_s(t) and ȯ_s(t); both 0 for a sensor without a mounting position.
    #[must_use]
    pub fn of(corrected: &CorrectedTrial, sensor: &str, time_s: f64) -> Self {
        let Some(&mount) = corrected.trial.mounts.get(sensor) else {
            return LeverArm {
                offset: [0.0; 3],
                velocity: [0.0; 3],
            };
        };
        let attitude: Attitude = attitude_at(&corrected.trial.attitude, time_s).0;
        let rate = attitude_rate_at(&corrected.trial.attitude, time_s);
        LeverArm {
            offset: offset_in_inertial(mount, attitude),
            velocity: offset_rate(mount, attitude, rate),
        }
    }
}

/// ρ_i = (ṙ_i + u_R·ȯ_R − u_R·V⊥) / (u_R·e_r): the reference's range rate referred to
/// the ship's reference point.
#[must_use]
pub(crate) fn rate_at_reference_point(measured: f64, state: &FitState, arm: &LeverArm) -> f64 {
    let u = state.line_of_sight_from(arm.offset);
    (measured + dot(u, arm.velocity) - dot(u, state.v_perp())) / dot(u, state.e_r())
}

/// ρ̂_s(t) = u_s·(ρ̂(t)·e_r + V⊥ − ȯ_s(t)): the range rate sensor s should see.
#[must_use]
pub(crate) fn predicted_rate(state: &FitState, rho_hat: f64, arm: &LeverArm) -> f64 {
    let u = state.line_of_sight_from(arm.offset);
    let e_r = state.e_r();
    let v_perp = state.v_perp();
    dot(
        u,
        [0, 1, 2].map(|k| rho_hat * e_r[k] + v_perp[k] - arm.velocity[k]),
    )
}

/// How range rates enter an analysis (method §10.3), decided over all active windows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RateMode {
    /// No measurement of the trial carries a range rate.
    Absent,
    /// Some do, but not every reference point of every active window: ρ̂ = dr̂/dt.
    FromRange,
    /// The reference has range rate: ρ̂ is fitted to the reference's own rates.
    Fitted,
}

/// method §10.3: the reference has range rate when every reference point of every active
/// window carries one. Also returns how many of those points lack one.
#[must_use]
pub fn rate_mode(corrected: &CorrectedTrial, reference: &str, windows: &[Window]) -> (RateMode, usize) {
    if !corrected.has_range_rates {
        return (RateMode::Absent, 0);
    }
    let missing = windows
        .iter()
        .filter_map(|w| {
            let series = corrected.series_of(reference, &w.target)?;
            Some(
                series.samples[w.first..=w.last]
                    .iter()
                    .filter(|s| s.range_rate().is_none())
                    .count(),
            )
        })
        .sum();
    let mode = if missing == 0 {
        RateMode::Fitted
    } else {
        RateMode::FromRange
    };
    (mode, missing)
}

/// ρ̂ of one window when the reference has range rate: a polynomial fitted to the
/// reference's rates at the reference point (method §10.3).
#[derive(Debug, Clone, PartialEq)]
pub struct FittedRate {
    pub polynomial: Polynomial,
    /// RSS_ρ,w of the ρ_i against ρ̂, (m/s)².
    pub rss: f64,
}

impl FittedRate {
    /// Fits ρ̂ to the reference's points of the window; `None` unless all carry a range rate.
    #[must_use]
    pub fn of(
        corrected: &CorrectedTrial,
        reference: &str,
        points: &[Sample],
        fit: &WindowFit,
    ) -> Option<Self> {
        let rho: Vec<f64> = points
            .iter()
            .map(|s| {
                let measured = s.range_rate()?;
                let state = FitState::of(fit, s.time_s);
                Some(rate_at_reference_point(
                    measured,
                    &state,
                    &LeverArm::of(corrected, reference, s.time_s),
                ))
            })
            .collect::<Option<_>>()?;
        let times: Vec<f64> = points.iter().map(|s| s.time_s).collect();
        let polynomial = fit.system.fit(&times, &rho);
        let rss = points
            .iter()
            .zip(&rho)
            .map(|(s, r)| (r - polynomial.value(s.time_s)).powi(2))
            .sum();
        Some(FittedRate { polynomial, rss })
    }
}

/// ρ̂(t): the fitted rate when there is one, else dr̂/dt of the range fit.
#[must_use]
pub(crate) fn rho_hat(fit: &WindowFit, fitted: Option<&FittedRate>, time_s: f64) -> f64 {
    fitted.map_or_else(|| fit.range_m.rate(time_s), |f| f.polynomial.value(time_s))
}

/// ξ_ṙ = ṙ_s − ρ̂_s(t) for each sample that carries a range rate; NaN for the others.
#[must_use]
pub(crate) fn range_rate_residuals(
    corrected: &CorrectedTrial,
    sensor: &str,
    covered: &[Sample],
    fit: &WindowFit,
    fitted: Option<&FittedRate>,
) -> Vec<f64> {
    covered
        .iter()
        .map(|s| {
            s.range_rate().map_or(f64::NAN, |measured| {
                let state = FitState::of(fit, s.time_s);
                let arm = LeverArm::of(corrected, sensor, s.time_s);
                measured - predicted_rate(&state, rho_hat(fit, fitted, s.time_s), &arm)
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::within;

    fn state() -> FitState {
        FitState {
            range_m: 12_000.0,
            azimuth_rad: 0.6,
            elevation_rad: 0.05,
            range_rate: -150.0,
            azimuth_rate: 0.004,
            elevation_rate: -0.0002,
        }
    }

    #[test]
    fn from_the_reference_point_the_predicted_rate_is_the_fitted_rate() {
        let at_centre = LeverArm {
            offset: [0.0; 3],
            velocity: [0.0; 3],
        };
        assert!((predicted_rate(&state(), -150.0, &at_centre) + 150.0).abs() < 1e-12);
        assert!((rate_at_reference_point(-150.0, &state(), &at_centre) + 150.0).abs() < 1e-12);
    }

    #[test]
    fn referring_a_rate_to_the_reference_point_inverts_the_prediction() {
        // A sensor 30 m off the centre, moving at 2 m/s: ρ_i of its predicted rate is ρ̂.
        let arm = LeverArm {
            offset: [10.0, 20.0, 20.0],
            velocity: [1.5, -0.3, 1.2],
        };
        let seen = predicted_rate(&state(), -150.0, &arm);
        assert!(
            (seen + 150.0).abs() > 0.1,
            "the lever arm changes what the sensor sees"
        );
        assert!((rate_at_reference_point(seen, &state(), &arm) + 150.0).abs() < 1e-9);
    }

    #[test]
    fn predicted_rate_is_the_derivative_of_the_distance_from_the_moving_sensor() {
        // Straight-line target and sensor motion; ρ̂ = dr̂/dt from the reference point.
        let target = |t: f64| [3000.0 + 120.0 * t, 400.0 - 2.0 * t, 9000.0 - 80.0 * t];
        let sensor = |t: f64| [5.0 + 0.8 * t, 18.0 + 0.1 * t, -2.0 - 0.4 * t];
        let polar = |p: Vec3| crate::geometry::polar_from_cartesian(p);
        let dt = 1e-4;
        let (r0, a0, e0) = polar(target(0.0));
        let (r1, a1, e1) = polar(target(dt));
        let (rm, am, em) = polar(target(-dt));
        let state = FitState {
            range_m: r0,
            azimuth_rad: a0,
            elevation_rad: e0,
            range_rate: (r1 - rm) / (2.0 * dt),
            azimuth_rate: (a1 - am) / (2.0 * dt),
            elevation_rate: (e1 - em) / (2.0 * dt),
        };
        let arm = LeverArm {
            offset: sensor(0.0),
            velocity: [0.8, 0.1, -0.4],
        };
        let distance = |t: f64| {
            let (p, s) = (target(t), sensor(t));
            dot(
                [p[0] - s[0], p[1] - s[1], p[2] - s[2]],
                [p[0] - s[0], p[1] - s[1], p[2] - s[2]],
            )
            .sqrt()
        };
        let numeric = (distance(dt) - distance(-dt)) / (2.0 * dt);
        let predicted = predicted_rate(&state, state.range_rate, &arm);
        assert!(within(numeric, predicted, 1e-5), "{numeric} vs {predicted}");
    }
}
