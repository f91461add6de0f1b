//! method §10.2: the motion of a sensor's lever arm from the attitude rates, which the
//! range rate (a Doppler measurement from the sensor's own centre) includes.

use crate::geometry::{Attitude, Mat3, Vec3, mat_mul, rotation_factors, row_times, wrap_degrees_180};
use crate::trial::AttitudeSample;

/// Attitude rates, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AttitudeRate {
    pub heading: f64,
    pub pitch: f64,
    pub roll: f64,
}

/// The slopes of method §2's interpolation at `time_s`: 0 outside the series' span,
/// with fewer than two samples, or without attitude.
#[must_use]
pub(crate) fn attitude_rate_at(series: &[AttitudeSample], time_s: f64) -> AttitudeRate {
    let n = series.len();
    if n < 2 || time_s < series[0].time_s || time_s > series[n - 1].time_s {
        return AttitudeRate::default();
    }
    // The largest i with t_i <= t, capped at n − 2.
    let i = (series.partition_point(|s| s.time_s <= time_s) - 1).min(n - 2);
    let (a, b) = (&series[i], &series[i + 1]);
    let dt = b.time_s - a.time_s;
    AttitudeRate {
        heading: wrap_degrees_180(b.heading_deg - a.heading_deg).to_radians() / dt,
        pitch: (b.pitch_deg - a.pitch_deg).to_radians() / dt,
        roll: (b.roll_deg - a.roll_deg).to_radians() / dt,
    }
}

fn scaled_sum(terms: [(&Mat3, f64); 3]) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for (m, factor) in terms {
        for i in 0..3 {
            for j in 0..3 {
                out[i][j] += factor * m[i][j];
            }
        }
    }
    out
}

/// Ṁ = B'·P·H·ḃ + B·P'·H·ṗ + B·P·H'·ḣ (method §10.2).
#[must_use]
pub(crate) fn inertial_from_body_rate(attitude: Attitude, rate: AttitudeRate) -> Mat3 {
    let [b, p, h] = rotation_factors(attitude.heading_rad, attitude.pitch_rad, attitude.roll_rad);
    let (sb, cb) = attitude.roll_rad.sin_cos();
    let (sp, cp) = attitude.pitch_rad.sin_cos();
    let (sh, ch) = attitude.heading_rad.sin_cos();
    let db = [[-sb, -cb, 0.0], [cb, -sb, 0.0], [0.0, 0.0, 0.0]];
    let dp = [[0.0, 0.0, 0.0], [0.0, -sp, -cp], [0.0, cp, -sp]];
    let dh = [[-sh, 0.0, -ch], [0.0, 0.0, 0.0], [ch, 0.0, -sh]];
    scaled_sum([
        (&mat_mul(&mat_mul(&db, &p), &h), rate.roll),
        (&mat_mul(&mat_mul(&b, &dp), &h), rate.pitch),
        (&mat_mul(&mat_mul(&b, &p), &dh), rate.heading),
    ])
}

/// ȯ_s = v_s·Ṁ: the velocity of the sensor's centre relative to the ship's reference point.
#[must_use]
pub fn offset_rate(mount_body: Vec3, attitude: Attitude, rate: AttitudeRate) -> Vec3 {
    row_times(mount_body, &inertial_from_body_rate(attitude, rate))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::offset_in_inertial;
    use crate::test_support::within;

    fn sample(time_s: f64, heading_deg: f64, pitch_deg: f64, roll_deg: f64) -> AttitudeSample {
        AttitudeSample {
            time_s,
            heading_deg,
            pitch_deg,
            roll_deg,
        }
    }

    #[test]
    fn rates_are_the_interpolation_slopes_with_heading_across_north() {
        let series = [
            sample(0.0, 359.0, 1.0, -2.0),
            sample(2.0, 1.0, 2.0, 0.0),
            sample(3.0, 2.0, 2.0, 0.0),
        ];
        let r = attitude_rate_at(&series, 1.0);
        assert!(
            within(r.heading, 1f64.to_radians(), 1e-15),
            "2 deg over 2 s, the short way"
        );
        assert!(within(r.pitch, 0.5f64.to_radians(), 1e-15));
        assert!(within(r.roll, 1f64.to_radians(), 1e-15));
        // At the last sample the index is capped at n − 2: the last interval's slope.
        assert!(within(
            attitude_rate_at(&series, 3.0).heading,
            1f64.to_radians(),
            1e-15
        ));
        assert_eq!(attitude_rate_at(&series, 3.5), AttitudeRate::default());
        assert_eq!(attitude_rate_at(&series[..1], 0.0), AttitudeRate::default());
    }

    #[test]
    fn offset_rate_is_the_derivative_of_the_offset() {
        let mount = [3.0, 14.0, 40.0];
        let rate = AttitudeRate {
            heading: 0.02,
            pitch: -0.05,
            roll: 0.11,
        };
        let at = |t: f64| Attitude {
            heading_rad: 0.7 + rate.heading * t,
            pitch_rad: 0.03 + rate.pitch * t,
            roll_rad: -0.1 + rate.roll * t,
        };
        let dt = 1e-5;
        let ahead = offset_in_inertial(mount, at(dt));
        let behind = offset_in_inertial(mount, at(-dt));
        let analytic = offset_rate(mount, at(0.0), rate);
        for k in 0..3 {
            let numeric = (ahead[k] - behind[k]) / (2.0 * dt);
            assert!(
                within(numeric, analytic[k], 1e-7),
                "{k}: {numeric} vs {}",
                analytic[k]
            );
        }
    }
}
