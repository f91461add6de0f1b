//! Frames and position correction (method §2).
//!
//! Inertial frame: x east, y up, z north. Body frame: x starboard, y up, z bow.
//! Row-vector convention: `o = v_body · M` with `M = B·P·H` (paper Eq. 4–8).

use std::f64::consts::TAU;

use crate::trial::{AttitudeSample, MountBody, Sample, Series, Trial};

pub type Vec3 = [f64; 3];
pub(crate) type Mat3 = [[f64; 3]; 3];

/// method §2: polar (r, θ from north clockwise, φ up) to inertial Cartesian.
#[must_use]
pub fn cartesian_from_polar(range_m: f64, azimuth_rad: f64, elevation_rad: f64) -> Vec3 {
    let (sin_el, cos_el) = elevation_rad.sin_cos();
    let (sin_az, cos_az) = azimuth_rad.sin_cos();
    [
        range_m * cos_el * sin_az,
        range_m * sin_el,
        range_m * cos_el * cos_az,
    ]
}

/// method §2: inertial Cartesian to (r, θ in [0, 2π), φ).
#[must_use]
pub fn polar_from_cartesian(q: Vec3) -> (f64, f64, f64) {
    let [x, y, z] = q;
    let range = (x * x + y * y + z * z).sqrt();
    let azimuth = wrap_to_tau(x.atan2(z));
    let elevation = y.atan2(x.hypot(z));
    (range, azimuth, elevation)
}

/// Maps an angle into [0, 2π).
#[must_use]
pub fn wrap_to_tau(angle_rad: f64) -> f64 {
    let wrapped = angle_rad.rem_euclid(TAU);
    // rem_euclid of a tiny negative number rounds up to exactly 2π.
    if wrapped >= TAU { 0.0 } else { wrapped }
}

/// Wraps an angle difference into (−π, π].
#[must_use]
pub(crate) fn wrap_to_pi(angle_rad: f64) -> f64 {
    // Residuals are nearly always in range already: no rounding call for them.
    if angle_rad > -std::f64::consts::PI && angle_rad <= std::f64::consts::PI {
        return angle_rad;
    }
    let wrapped = angle_rad - TAU * (angle_rad / TAU).round();
    if wrapped <= -std::f64::consts::PI {
        wrapped + TAU
    } else if wrapped > std::f64::consts::PI {
        wrapped - TAU
    } else {
        wrapped
    }
}

pub(crate) fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

/// Row vector times matrix.
#[must_use]
pub(crate) fn row_times(v: Vec3, m: &Mat3) -> Vec3 {
    let mut out = [0.0; 3];
    for (j, cell) in out.iter_mut().enumerate() {
        *cell = v[0] * m[0][j] + v[1] * m[1][j] + v[2] * m[2][j];
    }
    out
}

/// method §2: `M = B·P·H`, taking body row vectors to the inertial frame.
#[must_use]
pub(crate) fn inertial_from_body(heading_rad: f64, pitch_rad: f64, roll_rad: f64) -> Mat3 {
    let [b, p, h] = rotation_factors(heading_rad, pitch_rad, roll_rad);
    mat_mul(&mat_mul(&b, &p), &h)
}

/// method §2's B (roll), P (pitch) and H (heading), whose product is M.
#[must_use]
pub(crate) fn rotation_factors(heading_rad: f64, pitch_rad: f64, roll_rad: f64) -> [Mat3; 3] {
    let (sb, cb) = roll_rad.sin_cos();
    let (sp, cp) = pitch_rad.sin_cos();
    let (sh, ch) = heading_rad.sin_cos();
    [
        [[cb, -sb, 0.0], [sb, cb, 0.0], [0.0, 0.0, 1.0]],
        [[1.0, 0.0, 0.0], [0.0, cp, -sp], [0.0, sp, cp]],
        [[ch, 0.0, -sh], [0.0, 1.0, 0.0], [sh, 0.0, ch]],
    ]
}

/// Ship attitude at one instant, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    pub heading_rad: f64,
    pub pitch_rad: f64,
    pub roll_rad: f64,
}

/// method §2: attitude at `time_s` by linear interpolation (heading along the shorter
/// arc); outside the series' span the nearest sample. Returns `(attitude, outside)`.
#[must_use]
pub fn attitude_at(series: &[AttitudeSample], time_s: f64) -> (Attitude, bool) {
    let upper = series.partition_point(|s| s.time_s <= time_s);
    attitude_below(series, upper, time_s)
}

/// [`attitude_at`] for times that mostly come in order (a series' measurements): the
/// search starts where the last one ended, so a day's recording is not a binary search
/// per measurement. The same attitude, to the bit.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct AttitudeCursor {
    upper: usize,
}

impl AttitudeCursor {
    #[must_use]
    pub fn at(&mut self, series: &[AttitudeSample], time_s: f64) -> (Attitude, bool) {
        let moved_back =
            self.upper > series.len() || (self.upper > 0 && series[self.upper - 1].time_s > time_s);
        if moved_back {
            self.upper = series.partition_point(|s| s.time_s <= time_s);
        } else {
            while self.upper < series.len() && series[self.upper].time_s <= time_s {
                self.upper += 1;
            }
        }
        attitude_below(series, self.upper, time_s)
    }
}

/// The attitude at `time_s`, `upper` being the number of samples at or before it.
fn attitude_below(series: &[AttitudeSample], upper: usize, time_s: f64) -> (Attitude, bool) {
    let from_sample = |s: &AttitudeSample| Attitude {
        heading_rad: s.heading_deg.to_radians(),
        pitch_rad: s.pitch_deg.to_radians(),
        roll_rad: s.roll_deg.to_radians(),
    };
    let (Some(first), Some(last)) = (series.first(), series.last()) else {
        return (
            Attitude {
                heading_rad: 0.0,
                pitch_rad: 0.0,
                roll_rad: 0.0,
            },
            false,
        );
    };
    if time_s < first.time_s {
        return (from_sample(first), true);
    }
    if time_s > last.time_s {
        return (from_sample(last), true);
    }
    if upper >= series.len() {
        return (from_sample(last), false);
    }
    let a = &series[upper - 1];
    let b = &series[upper];
    let fraction = (time_s - a.time_s) / (b.time_s - a.time_s);
    let heading_step = wrap_degrees_180(b.heading_deg - a.heading_deg);
    let lerp = |x: f64, y: f64| x + fraction * (y - x);
    (
        Attitude {
            heading_rad: (a.heading_deg + fraction * heading_step).to_radians(),
            pitch_rad: lerp(a.pitch_deg, b.pitch_deg).to_radians(),
            roll_rad: lerp(a.roll_deg, b.roll_deg).to_radians(),
        },
        false,
    )
}

/// Wraps a heading difference into (−180°, 180°].
#[must_use]
pub fn wrap_degrees_180(delta_deg: f64) -> f64 {
    let wrapped = delta_deg - 360.0 * (delta_deg / 360.0).round();
    if wrapped <= -180.0 {
        wrapped + 360.0
    } else if wrapped > 180.0 {
        wrapped - 360.0
    } else {
        wrapped
    }
}

/// The trial with every measurement referred to the ship's reference point. The
/// recorded values are corrected in place: keeping both would double the memory of a
/// day's recording, and nothing downstream needs the uncorrected ones.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CorrectedTrial {
    pub trial: Trial,
    /// Measurements (of mounted sensors) outside the attitude series' span.
    pub outside_attitude: usize,
    /// Some measurement carries a range rate (method §10.1).
    pub has_range_rates: bool,
    /// The trial's sensor names in byte-wise order, computed once: every window needs
    /// them, and a day's recording has thousands of series to gather them from.
    sensor_names: Vec<String>,
    /// Per series (in the trial's order): whether any row lacks a coordinate and so
    /// needs a window's prediction to be corrected (method §12). Most series have none,
    /// and every window would otherwise scan its rows for them.
    incomplete: Vec<bool>,
}

impl CorrectedTrial {
    /// Every corrected series, in the trial's order (sensor, then target).
    #[must_use]
    pub fn series(&self) -> &[Series] {
        &self.trial.series
    }

    /// Measurements over all sensors and targets.
    #[must_use]
    pub fn measurement_count(&self) -> usize {
        self.trial.series.iter().map(|s| s.samples.len()).sum()
    }

    /// The corrected series of one sensor and target: a binary search, as the series
    /// are sorted by (sensor, target).
    #[must_use]
    pub fn series_of(&self, sensor: &str, target: &str) -> Option<&Series> {
        self.series_index(sensor, target).map(|i| &self.trial.series[i])
    }

    /// The index in [`Self::series`] of one sensor's series for one target.
    #[must_use]
    pub fn series_index(&self, sensor: &str, target: &str) -> Option<usize> {
        self.trial
            .series
            .binary_search_by(|s| (s.sensor.as_str(), s.target.as_str()).cmp(&(sensor, target)))
            .ok()
    }

    /// Whether series `index` has a row that lacks a coordinate (method §12).
    #[must_use]
    pub fn has_incomplete_rows(&self, index: usize) -> bool {
        self.incomplete.get(index).copied().unwrap_or(true)
    }

    /// Sensor names in byte-wise order.
    #[must_use]
    pub fn sensors(&self) -> Vec<&str> {
        self.sensor_names.iter().map(String::as_str).collect()
    }
}

/// method §2: converts each mounted sensor's measurements to the ship's reference
/// point. Computed once per load; analyses reuse it.
#[must_use]
pub fn correct_trial(mut trial: Trial) -> CorrectedTrial {
    use rayon::prelude::*;
    let (mounts, attitude) = (&trial.mounts, &trial.attitude);
    // Series are independent: one task each (a day's recording has hundreds).
    let outside_attitude = trial
        .series
        .par_iter_mut()
        .map(|series| {
            let Some(&mount) = mounts.get(&series.sensor) else {
                return 0;
            };
            let mut outside_count = 0;
            let mut cursor = AttitudeCursor::default();
            for sample in &mut series.samples {
                let (at, outside) = cursor.at(attitude, sample.time_s);
                outside_count += usize::from(outside);
                // method §12: an incomplete row needs a window's prediction to be
                // corrected, so it stays as measured until a window covers it.
                if sample.is_complete() {
                    *sample = correct_sample(sample, mount, at);
                }
            }
            outside_count
        })
        .sum();
    let has_range_rates = trial
        .series
        .iter()
        .any(|s| s.samples.iter().any(|m| m.range_rate().is_some()));
    let sensor_names = trial.sensors().into_iter().map(str::to_owned).collect();
    let incomplete = trial
        .series
        .iter()
        .map(|s| s.samples.iter().any(|m| !m.is_complete()))
        .collect();
    CorrectedTrial {
        trial,
        outside_attitude,
        has_range_rates,
        sensor_names,
        incomplete,
    }
}

/// The sensor's offset from the ship's reference point in the inertial frame.
#[must_use]
pub fn offset_in_inertial(mount_body: Vec3, attitude: Attitude) -> Vec3 {
    row_times(
        mount_body,
        &inertial_from_body(attitude.heading_rad, attitude.pitch_rad, attitude.roll_rad),
    )
}

/// method §12: how a mounted sensor's incomplete rows are completed and corrected in a
/// window, from the target the window's fit predicts.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Completion<'a> {
    pub mount: MountBody,
    pub attitude: &'a [AttitudeSample],
}

impl<'a> Completion<'a> {
    /// The completion a sensor's incomplete rows need: `None` without a mounting
    /// position (the rows are used as loaded).
    #[must_use]
    pub fn for_sensor(corrected: &'a CorrectedTrial, sensor: &str) -> Option<Self> {
        let mount = *corrected.trial.mounts.get(sensor)?;
        Some(Completion {
            mount,
            attitude: &corrected.trial.attitude,
        })
    }

    /// The row corrected to the ship's reference point, its missing coordinates taken
    /// from `predicted` (r̂, θ̂, φ̂ of the fit at the row's time) as seen from the
    /// sensor; the coordinates the row lacked stay NaN, so they get no residual.
    #[must_use]
    pub fn correct(&self, sample: &Sample, predicted: (f64, f64, f64)) -> Sample {
        let (attitude, _) = attitude_at(self.attitude, sample.time_s);
        let offset = offset_in_inertial(self.mount, attitude);
        let p_hat = cartesian_from_polar(predicted.0, predicted.1, predicted.2);
        let (range, azimuth, elevation) = polar_from_cartesian([0, 1, 2].map(|k| p_hat[k] - offset[k]));
        let or = |measured: f64, seen: f64| if measured.is_nan() { seen } else { measured };
        let filled = Sample {
            range_m: or(sample.range_m, range),
            azimuth_rad: or(sample.azimuth_rad, azimuth),
            elevation_rad: or(sample.elevation_rad, elevation),
            ..*sample
        };
        let done = correct_sample(&filled, self.mount, attitude);
        let keep = |measured: f64, value: f64| if measured.is_nan() { f64::NAN } else { value };
        Sample {
            range_m: keep(sample.range_m, done.range_m),
            azimuth_rad: keep(sample.azimuth_rad, done.azimuth_rad),
            elevation_rad: keep(sample.elevation_rad, done.elevation_rad),
            ..done
        }
    }
}

fn correct_sample(sample: &Sample, mount_body: Vec3, attitude: Attitude) -> Sample {
    let offset = offset_in_inertial(mount_body, attitude);
    let q = cartesian_from_polar(sample.range_m, sample.azimuth_rad, sample.elevation_rad);
    let (range_m, azimuth_rad, elevation_rad) =
        polar_from_cartesian([q[0] + offset[0], q[1] + offset[1], q[2] + offset[2]]);
    Sample {
        time_s: sample.time_s,
        range_m,
        azimuth_rad,
        elevation_rad,
        range_rate_mps: sample.range_rate_mps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::within;
    use proptest::prelude::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        a.iter().zip(b).all(|(&x, y)| within(x, y, 1e-12))
    }

    #[test]
    fn spec_orientation_checks() {
        let h90 = inertial_from_body(90f64.to_radians(), 0.0, 0.0);
        assert!(
            close(row_times([0.0, 0.0, 1.0], &h90), [1.0, 0.0, 0.0]),
            "bow -> east"
        );
        assert!(
            close(row_times([1.0, 0.0, 0.0], &h90), [0.0, 0.0, -1.0]),
            "starboard -> south"
        );
        let pitched = inertial_from_body(0.0, 5f64.to_radians(), 0.0);
        assert!(
            row_times([0.0, 0.0, 1.0], &pitched)[1] > 0.0,
            "bow rises with p > 0"
        );
        let rolled = inertial_from_body(0.0, 0.0, 5f64.to_radians());
        assert!(
            row_times([1.0, 0.0, 0.0], &rolled)[1] < 0.0,
            "starboard sinks with b > 0"
        );
    }

    #[test]
    fn hand_computed_polar_conversion() {
        // r = 1000, θ = 90° (east), φ = 30°: x = 1000·cos30 = 866.025..., y = 500, z = 0.
        let q = cartesian_from_polar(1000.0, 90f64.to_radians(), 30f64.to_radians());
        assert!(within(q[0], 866.025_403_784_438_6, 1e-9));
        assert!(within(q[1], 500.0, 1e-9));
        assert!(q[2].abs() < 1e-9);
        // Due west is 270°, not −90°.
        let (_, az, _) = polar_from_cartesian([-1.0, 0.0, 0.0]);
        assert!(within(az, 270f64.to_radians(), 1e-15));
    }

    #[test]
    fn heading_interpolates_along_the_shorter_arc() {
        let series = [
            AttitudeSample {
                time_s: 0.0,
                heading_deg: 350.0,
                pitch_deg: 0.0,
                roll_deg: 2.0,
            },
            AttitudeSample {
                time_s: 2.0,
                heading_deg: 10.0,
                pitch_deg: 4.0,
                roll_deg: -2.0,
            },
        ];
        let (mid, outside) = attitude_at(&series, 1.0);
        assert!(!outside);
        assert!(
            wrap_to_tau(mid.heading_rad).abs() < 1e-12 || within(wrap_to_tau(mid.heading_rad), TAU, 1e-12)
        );
        assert!(within(mid.pitch_rad, 2f64.to_radians(), 1e-15));
        assert!(mid.roll_rad.abs() < 1e-15);
        let (before, outside) = attitude_at(&series, -5.0);
        assert!(outside);
        // The cursor gives the same attitudes, in order and out of order.
        let mut cursor = AttitudeCursor::default();
        for t in [-1.0, 0.0, 0.5, 1.0, 2.0, 3.0, 0.25, 1.5, -2.0, 1.75] {
            assert_eq!(cursor.at(&series, t), attitude_at(&series, t), "t = {t}");
        }
        assert!(within(before.heading_rad, 350f64.to_radians(), 1e-15));
        let (_, at_end) = attitude_at(&series, 2.0);
        assert!(!at_end, "the last sample's own time is inside the span");
    }

    #[test]
    fn an_incomplete_row_is_completed_from_the_prediction_and_corrected() {
        // A noise-free 2-D radar on a lever arm: it sees the target from its own
        // place, without elevation. Completed from the exact prediction, its range and
        // azimuth become the reference point's, and elevation stays unmeasured.
        let attitude = [AttitudeSample {
            time_s: 0.0,
            heading_deg: 40.0,
            pitch_deg: 2.0,
            roll_deg: -5.0,
        }];
        let mount = [3.0, 30.0, -12.0];
        let target = [4_000.0, 900.0, 7_000.0];
        let (at, _) = attitude_at(&attitude, 0.0);
        let offset = offset_in_inertial(mount, at);
        let (range, azimuth, _) = polar_from_cartesian([0, 1, 2].map(|k| target[k] - offset[k]));
        let seen = Sample {
            time_s: 0.0,
            range_m: range,
            azimuth_rad: azimuth,
            elevation_rad: f64::NAN,
            range_rate_mps: f64::NAN,
        };
        let completion = Completion {
            mount,
            attitude: &attitude,
        };
        let predicted = polar_from_cartesian(target);
        let done = completion.correct(&seen, predicted);
        assert!(
            within(done.range_m, predicted.0, 1e-8),
            "{} vs {}",
            done.range_m,
            predicted.0
        );
        assert!(wrap_to_pi(done.azimuth_rad - predicted.1).abs() < 1e-12);
        assert!(
            done.elevation_rad.is_nan(),
            "only measured parameters get a residual"
        );
        // The lever arm matters here: uncorrected, the azimuth is off by far more.
        assert!(wrap_to_pi(azimuth - predicted.1).abs() > 1e-4);
    }

    #[test]
    fn wraps() {
        assert!(within(
            wrap_to_pi(3.0 * std::f64::consts::PI),
            std::f64::consts::PI,
            1e-12
        ));
        assert!(within(
            wrap_to_pi(-std::f64::consts::PI),
            std::f64::consts::PI,
            1e-12
        ));
        // In range already: returned as it is, as the rounding formula gives it.
        for angle in [-3.1, -1e-300, 0.0, 0.5, std::f64::consts::PI - 1e-15] {
            let by_rounding = angle - TAU * (angle / TAU).round();
            assert_eq!(wrap_to_pi(angle).to_bits(), by_rounding.to_bits(), "{angle}");
        }
        assert_eq!(wrap_to_pi(std::f64::consts::PI), std::f64::consts::PI);
        assert_eq!(wrap_to_tau(-1e-300), 0.0);
        assert_eq!(wrap_degrees_180(-180.0), 180.0);
        assert_eq!(wrap_degrees_180(350.0), -10.0);
    }

    proptest! {
        #[test]
        fn polar_cartesian_polar_is_identity(r in 1.0f64..1e6, az in 0.0f64..TAU, el in -1.5f64..1.5) {
            let (r2, az2, el2) = polar_from_cartesian(cartesian_from_polar(r, az, el));
            prop_assert!((r2 - r).abs() <= 1e-9 * r);
            prop_assert!(wrap_to_pi(az2 - az).abs() < 1e-9);
            prop_assert!(within(el2, el, 1e-9));
        }

        #[test]
        fn rotation_is_orthonormal(h in -7.0f64..7.0, p in -0.5f64..0.5, b in -0.7f64..0.7) {
            let m = inertial_from_body(h, p, b);
            for i in 0..3 {
                for j in 0..3 {
                    let dot: f64 = (0..3).map(|k| m[i][k] * m[j][k]).sum();
                    let expected = if i == j { 1.0 } else { 0.0 };
                    prop_assert!(within(dot, expected, 1e-12));
                }
            }
            let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
            prop_assert!(within(det, 1.0, 1e-12));
        }

        #[test]
        fn azimuth_wrap_at_north(a in -0.1f64..0.1, b in -0.1f64..0.1) {
            let d = wrap_to_pi(wrap_to_tau(a) - wrap_to_tau(b));
            prop_assert!(within(d, a - b, 1e-12));
        }
    }
}
