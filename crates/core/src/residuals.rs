//! Residuals of every covered measurement against a window's reference fit (method §5).

use std::borrow::Cow;

use crate::fit::WindowFit;
use crate::geometry::{Completion, wrap_to_pi};
use crate::quantity::Parameter;
use crate::trial::{Sample, Series};
use crate::window::Window;

/// Residuals of one sensor in one window: metres and degrees (method §5).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SensorResiduals {
    pub sensor: String,
    pub time_s: Vec<f64>,
    pub range_m: Vec<f64>,
    pub azimuth_deg: Vec<f64>,
    pub elevation_deg: Vec<f64>,
    /// ξ_ṙ in m/s (method §10.3), NaN for a measurement without a range rate; empty when
    /// the trial has no range rates at all.
    pub range_rate_mps: Vec<f64>,
}

impl SensorResiduals {
    #[must_use]
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// One parameter's residuals aligned with `time_s`: NaN where the row did not
    /// measure it (method §12).
    #[must_use]
    pub fn column(&self, parameter: Parameter) -> &[f64] {
        match parameter {
            Parameter::Range => &self.range_m,
            Parameter::Azimuth => &self.azimuth_deg,
            Parameter::Elevation => &self.elevation_deg,
        }
    }

    /// The residuals of one parameter that exist (method §12), borrowed when every row
    /// has one.
    #[must_use]
    pub fn values(&self, parameter: Parameter) -> Cow<'_, [f64]> {
        measured_only(self.column(parameter), self.column(parameter))
    }

    /// The times of [`Self::values`].
    #[must_use]
    pub fn times(&self, parameter: Parameter) -> Cow<'_, [f64]> {
        measured_only(self.column(parameter), &self.time_s)
    }

    /// n of one parameter: its residuals that exist.
    #[must_use]
    pub fn count(&self, parameter: Parameter) -> usize {
        self.column(parameter).iter().filter(|v| !v.is_nan()).count()
    }

    /// The range-rate residuals of the measurements that carry a range rate.
    #[must_use]
    pub fn range_rates(&self) -> Vec<f64> {
        self.range_rate_mps
            .iter()
            .copied()
            .filter(|v| !v.is_nan())
            .collect()
    }

    fn extend_from(&mut self, other: &SensorResiduals) {
        self.range_rate_mps.extend_from_slice(&other.range_rate_mps);
        self.time_s.extend_from_slice(&other.time_s);
        self.range_m.extend_from_slice(&other.range_m);
        self.azimuth_deg.extend_from_slice(&other.azimuth_deg);
        self.elevation_deg.extend_from_slice(&other.elevation_deg);
    }

    /// Splits into the measurements `keep` accepts (by index) and the others.
    #[must_use]
    pub fn split(&self, keep: impl Fn(usize) -> bool) -> (SensorResiduals, SensorResiduals) {
        let mut kept = SensorResiduals {
            sensor: self.sensor.clone(),
            ..SensorResiduals::default()
        };
        let mut dropped = kept.clone();
        for i in 0..self.len() {
            let into = if keep(i) { &mut kept } else { &mut dropped };
            into.time_s.push(self.time_s[i]);
            into.range_m.push(self.range_m[i]);
            into.azimuth_deg.push(self.azimuth_deg[i]);
            into.elevation_deg.push(self.elevation_deg[i]);
            if let Some(&rate) = self.range_rate_mps.get(i) {
                into.range_rate_mps.push(rate);
            }
        }
        (kept, dropped)
    }

    /// All residuals of one sensor pooled over several windows.
    #[must_use]
    pub fn pooled<'a>(sensor: &str, parts: impl IntoIterator<Item = &'a SensorResiduals>) -> Self {
        let mut out = SensorResiduals {
            sensor: sensor.to_owned(),
            ..SensorResiduals::default()
        };
        let parts: Vec<&SensorResiduals> = parts.into_iter().collect();
        let total = parts.iter().map(|p| p.len()).sum();
        for column in [
            &mut out.time_s,
            &mut out.range_m,
            &mut out.azimuth_deg,
            &mut out.elevation_deg,
        ] {
            column.reserve_exact(total);
        }
        for part in parts {
            out.extend_from(part);
        }
        out
    }
}

/// `of` where `by` is not NaN; borrowed when nothing is left out.
fn measured_only<'a>(by: &[f64], of: &'a [f64]) -> Cow<'a, [f64]> {
    if by.iter().any(|v| v.is_nan()) {
        Cow::Owned(
            by.iter()
                .zip(of)
                .filter(|(b, _)| !b.is_nan())
                .map(|(_, v)| *v)
                .collect(),
        )
    } else {
        Cow::Borrowed(of)
    }
}

/// method §5: residuals of every measurement of `series` with t_a ≤ t ≤ t_b; method §12:
/// incomplete rows are first corrected with `completion`, when the sensor is mounted.
#[must_use]
pub(crate) fn residuals_in_window(
    series: &Series,
    window: &Window,
    fit: &WindowFit,
    completion: Option<Completion<'_>>,
) -> SensorResiduals {
    let covered = &series.samples[series.index_range(window.t_start, window.t_end)];
    match completion {
        Some(completion) if covered.iter().any(|s| !s.is_complete()) => {
            let corrected: Vec<Sample> = covered
                .iter()
                .map(|s| {
                    if s.is_complete() {
                        *s
                    } else {
                        let [range, azimuth, elevation] = fit.values_at(s.time_s);
                        completion.correct(s, (range, azimuth, elevation))
                    }
                })
                .collect();
            residuals_of(&series.sensor, &corrected, fit)
        }
        _ => residuals_of(&series.sensor, covered, fit),
    }
}

/// method §5 residuals of the given measurements of one sensor; a coordinate a row did
/// not measure (NaN) has a NaN residual (method §12).
#[must_use]
pub fn residuals_of(sensor: &str, covered: &[Sample], fit: &WindowFit) -> SensorResiduals {
    let mut out = SensorResiduals {
        sensor: sensor.to_owned(),
        time_s: Vec::with_capacity(covered.len()),
        range_m: Vec::with_capacity(covered.len()),
        azimuth_deg: Vec::with_capacity(covered.len()),
        elevation_deg: Vec::with_capacity(covered.len()),
        range_rate_mps: Vec::new(),
    };
    each_residual(covered, fit, |s, [range, azimuth, elevation]| {
        out.time_s.push(s.time_s);
        out.range_m.push(range);
        out.azimuth_deg.push(azimuth);
        out.elevation_deg.push(elevation);
    });
    out
}

/// Calls `f` with each sample and its residuals ξ = measured − fitted (m, deg, deg;
/// the azimuth's wrapped to (−180°, 180°]), in order; the fit is evaluated at four
/// times together ([`WindowFit::values_at_lanes`]).
fn each_residual(covered: &[Sample], fit: &WindowFit, mut f: impl FnMut(&Sample, [f64; 3])) {
    let mut residual = |s: &Sample, [range, azimuth, elevation]: [f64; 3]| {
        f(
            s,
            [
                s.range_m - range,
                wrap_to_pi(s.azimuth_rad - azimuth).to_degrees(),
                (s.elevation_rad - elevation).to_degrees(),
            ],
        );
    };
    let mut chunks = covered.chunks_exact(4);
    for chunk in &mut chunks {
        let fitted = fit.values_at_lanes::<4>(std::array::from_fn(|k| chunk[k].time_s));
        for (s, values) in chunk.iter().zip(fitted) {
            residual(s, values);
        }
    }
    for s in chunks.remainder() {
        residual(s, fit.values_at(s.time_s));
    }
}

/// Σ ξ² per parameter of [`residuals_of`]'s residuals, from the same values summed in
/// the same order, without keeping them: the lack-of-fit refit needs only these.
#[must_use]
pub(crate) fn squared_residual_sums(covered: &[Sample], fit: &WindowFit) -> [f64; 3] {
    // From −0.0, as `Iterator::sum` starts, so the bits are those of summing the columns.
    let mut sums = [-0.0; 3];
    each_residual(covered, fit, |_, values| {
        for (sum, v) in sums.iter_mut().zip(values) {
            if !v.is_nan() {
                *sum += v * v;
            }
        }
    });
    sums
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::within;
    use crate::trial::Sample;

    fn sample(time_s: f64, range_m: f64, azimuth_deg: f64, elevation_deg: f64) -> Sample {
        Sample {
            time_s,
            range_m,
            azimuth_rad: azimuth_deg.to_radians(),
            elevation_rad: elevation_deg.to_radians(),
            range_rate_mps: f64::NAN,
        }
    }

    #[test]
    fn squared_sums_are_the_columns_sums_bit_for_bit() {
        let noisy = |i: u32, scale: f64| scale * (f64::from(i) * 0.7).sin();
        let reference = Series {
            sensor: "ref".into(),
            target: "1".into(),
            samples: (0..200)
                .map(|i| {
                    let t = 0.1 * f64::from(i);
                    sample(
                        t,
                        9000.0 + 40.0 * t + noisy(i, 3.0),
                        (359.5 + 0.01 * t + noisy(i, 0.02)) % 360.0,
                        2.0 + noisy(i, 0.01),
                    )
                })
                .collect(),
        };
        let window = Window {
            number: 1,
            target: "1".into(),
            first: 0,
            last: 199,
            t_start: 0.0,
            t_end: 19.9,
        };
        let fit = WindowFit::new(&reference, &window, 3).unwrap();
        let set = residuals_of("ref", &reference.samples, &fit);
        let sums = squared_residual_sums(&reference.samples, &fit);
        for p in Parameter::ALL {
            let expected: f64 = set.values(p).iter().map(|v| v * v).sum();
            assert!(expected > 0.0);
            assert_eq!(sums[p as usize].to_bits(), expected.to_bits(), "{p:?}");
        }
    }

    #[test]
    fn residuals_wrap_azimuth_across_north_and_cover_the_closed_span() {
        // A reference on a straight line through north: 359.0, 359.5, 0.0, 0.5, 1.0 deg.
        let reference = Series {
            sensor: "ref".into(),
            target: "1".into(),
            samples: (0..5)
                .map(|i| {
                    sample(
                        f64::from(i),
                        1000.0 + f64::from(i),
                        (359.0 + 0.5 * f64::from(i)) % 360.0,
                        2.0,
                    )
                })
                .collect(),
        };
        let window = Window {
            number: 1,
            target: "1".into(),
            first: 0,
            last: 4,
            t_start: 0.0,
            t_end: 4.0,
        };
        let fit = WindowFit::new(&reference, &window, 1).unwrap();
        // Another sensor at t = 2 reads 359.9 deg (fit: 360.0 = 0.0) and 3 m long; t = 4.5 is outside.
        let other = Series {
            sensor: "b".into(),
            target: "1".into(),
            samples: vec![
                sample(0.0, 1003.0, 359.0, 2.1),
                sample(2.0, 1005.0, 359.9, 2.0),
                sample(4.5, 1.0, 1.0, 1.0),
            ],
        };
        let r = residuals_in_window(&other, &window, &fit, None);
        assert_eq!(r.time_s, vec![0.0, 2.0], "t_a <= t <= t_b");
        assert!(within(r.range_m[1], 3.0, 1e-9));
        assert!((r.azimuth_deg[1] + 0.1).abs() < 1e-9, "{}", r.azimuth_deg[1]);
        assert!(within(r.elevation_deg[0], 0.1, 1e-9));
        let own = residuals_in_window(&reference, &window, &fit, None);
        assert!(
            own.azimuth_deg.iter().all(|a| a.abs() < 1e-9),
            "a line fits a line exactly"
        );
    }
}
