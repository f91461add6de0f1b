//! The files of a simulated trial from its plan (method §8): each sensor's rows with
//! their noise (or the 2-D radar's ASTERIX recording), the rename file, the sensors and
//! attitude files, and the gross errors of `ship-outliers`.

use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::{
    ASTERIX_EPOCH_S, ASTERIX_FIRST_TRACK, ASTERIX_SOURCE, SURVEILLANCE_RADAR, SensorPlan, TargetPlan,
    ship_attitude, ship_attitude_rad, ship_attitude_rate,
};
use boresight_core::clock::NS_PER_S;
use boresight_core::geometry::{Vec3, offset_in_inertial, polar_from_cartesian};
use boresight_core::motion::{AttitudeRate, offset_rate};
use boresight_io::tables::model::format_number;

/// What a scenario's files hold beyond the measurements.
#[derive(Clone, Copy)]
pub(super) struct TrialShape {
    /// The ship moves: lever arms turn with its attitude, and a sensors and an attitude
    /// file are written.
    pub(super) ship_motion: bool,
    /// A range-rate column in every tracks file.
    pub(super) with_rates: bool,
    /// The 2-D radar as an ASTERIX recording, every other file on the clock.
    pub(super) asterix: bool,
}

impl TrialShape {
    fn time_column(self) -> &'static str {
        if self.asterix { "time_utc" } else { "time_s" }
    }

    /// Trial time `t` as the files write it: seconds, or clock time from
    /// [`ASTERIX_EPOCH_S`].
    fn time_text(self, t: f64) -> String {
        if self.asterix {
            boresight_core::clock::utc_text(ASTERIX_EPOCH_S * NS_PER_S + (t * NS_PER_S as f64).round() as i64)
        } else {
            format_number(t)
        }
    }
}

/// One sensor's file: a tracks CSV, or its ASTERIX recording.
pub(super) enum SensorFile {
    Text(String, String),
    Binary(String, Vec<u8>),
}

/// One sensor's measurements of every target, noise drawn from `rng` row by row.
pub(super) fn sensor_file(
    sensor: &SensorPlan,
    targets: &[TargetPlan],
    shape: TrialShape,
    rng: &mut ChaCha8Rng,
) -> SensorFile {
    let as_asterix = shape.asterix && sensor.truth.name == SURVEILLANCE_RADAR;
    let mut plots: Vec<boresight_io::asterix::Plot> = Vec::new();
    let mut text = sensor.header(shape.with_rates, shape.time_column());
    let step = 1.0 / sensor.truth.rate_hz;
    for (target_index, target) in targets.iter().enumerate() {
        let count =
            ((target.truth.end_s - target.truth.start_s - sensor.phase_s) / step).floor() as usize + 1;
        for i in 0..count {
            let t = target.truth.start_s + sensor.phase_s + i as f64 * step;
            if sensor.is_reference && target.reference_gap.is_some_and(|(a, b)| t > a && t < b) {
                continue;
            }
            // method §10.5: stamped t, taken at t − τ.
            let taken = t - sensor.truth.time_bias_s;
            let seen = Seen::of(sensor, target, taken, shape.ship_motion);
            let mut noise = || -> f64 { StandardNormal.sample(&mut *rng) };
            let [nr, na, ne] = sensor.truth.noise;
            let [br, ba, be] = sensor.truth.bias;
            let gain = 1.0 + sensor.truth.range_gain_ppm * 1e-6;
            let range_m = (seen.range * gain + br + nr * noise()).max(0.0);
            let azimuth_deg = (seen.azimuth.to_degrees() + ba + na * noise()).rem_euclid(360.0);
            let elevation_deg = (seen.elevation.to_degrees() + be + ne * noise()).clamp(-90.0, 90.0);
            if as_asterix {
                let track = ASTERIX_FIRST_TRACK + target_index as u16;
                plots.push(asterix_plot(track, t, range_m, azimuth_deg));
                continue;
            }
            let mut fields = vec![
                sensor.truth.name.clone(),
                target.truth.id.clone(),
                shape.time_text(t),
            ];
            let [with_range, with_azimuth, with_elevation] = sensor.columns;
            if with_range {
                let fired = i % sensor.range_every == 0;
                fields.push(if fired {
                    format_number(range_m)
                } else {
                    String::new()
                });
            }
            if with_azimuth {
                fields.push(format_number(if sensor.azimuth_rad {
                    azimuth_deg.to_radians()
                } else {
                    azimuth_deg
                }));
            }
            if with_elevation {
                fields.push(format_number(elevation_deg));
            }
            if shape.with_rates {
                fields.push(sensor.truth.range_rate_noise_mps.map_or(String::new(), |sigma| {
                    let rate = seen.range_rate(target.velocity(taken));
                    format_number(rate + sensor.truth.range_rate_bias_mps + sigma * noise())
                }));
            }
            text.push_str(&csv_line(&fields));
        }
    }
    if as_asterix {
        SensorFile::Binary(
            format!("{}.ast", sensor.truth.name),
            asterix_recording(&mut plots),
        )
    } else {
        SensorFile::Text(format!("{}.csv", sensor.truth.name), text)
    }
}

/// The target as a sensor sees it when a measurement is taken: from the sensor's own
/// centre (its lever arm turned with the ship's attitude, method §2), before noise.
struct Seen {
    /// Sensor to target, inertial.
    line_of_sight: Vec3,
    range: f64,
    azimuth: f64,
    elevation: f64,
    /// The lever arm's own velocity ȯ (method §10.1–10.4).
    offset_velocity: Vec3,
}

impl Seen {
    fn of(sensor: &SensorPlan, target: &TargetPlan, taken: f64, ship_motion: bool) -> Self {
        let p = target.position(taken);
        let (offset, offset_velocity) = match (ship_motion, sensor.truth.mount_m) {
            (true, Some(mount)) => {
                let (hd, pd, rd) = ship_attitude_rate(taken);
                let rate = AttitudeRate {
                    heading: hd.to_radians(),
                    pitch: pd.to_radians(),
                    roll: rd.to_radians(),
                };
                let attitude = ship_attitude_rad(taken);
                (
                    offset_in_inertial(mount, attitude),
                    offset_rate(mount, attitude, rate),
                )
            }
            _ => ([0.0; 3], [0.0; 3]),
        };
        let d = [p[0] - offset[0], p[1] - offset[1], p[2] - offset[2]];
        let (range, azimuth, elevation) = polar_from_cartesian(d);
        Seen {
            line_of_sight: d,
            range,
            azimuth,
            elevation,
            offset_velocity,
        }
    }

    /// The true range rate of a target moving at `velocity`, from the sensor's centre,
    /// positive opening (method §10.1–10.4).
    fn range_rate(&self, velocity: Vec3) -> f64 {
        let d = self.line_of_sight;
        let relative = [0, 1, 2].map(|k| velocity[k] - self.offset_velocity[k]);
        (d[0] * relative[0] + d[1] * relative[1] + d[2] * relative[2]) / self.range
    }
}

/// The rename file that gives the ASTERIX recording's source and track numbers the
/// trial's names.
pub(super) fn asterix_renames(targets: &[TargetPlan]) -> String {
    let mut rules = String::from("sensor,target,as_sensor,as_target\n");
    let (sac, sic) = ASTERIX_SOURCE;
    for (i, target) in targets.iter().enumerate() {
        let track = ASTERIX_FIRST_TRACK + i as u16;
        rules.push_str(&csv_line(&[
            format!("{sac}-{sic}"),
            track.to_string(),
            SURVEILLANCE_RADAR.to_owned(),
            target.truth.id.clone(),
        ]));
    }
    rules
}

/// The sensors file: every mounted sensor's lever arm.
pub(super) fn mounts_file(sensors: &[SensorPlan]) -> String {
    let mut mounts = String::from("sensor,x_m,y_m,z_m\n");
    for sensor in sensors {
        if let Some(m) = sensor.truth.mount_m {
            mounts.push_str(&csv_line(&[
                sensor.truth.name.clone(),
                format_number(m[0]),
                format_number(m[1]),
                format_number(m[2]),
            ]));
        }
    }
    mounts
}

/// The ship's attitude file, from 5 s before the first measurement to 5 s after the
/// last: 10 Hz, or 50 Hz with range rates, whose lever-arm term uses the slope between
/// samples.
pub(super) fn attitude_file(targets: &[TargetPlan], shape: TrialShape) -> String {
    let mut attitude = format!("{},heading_deg,pitch_deg,roll_deg\n", shape.time_column());
    let end = targets.iter().map(|t| t.truth.end_s).fold(0.0, f64::max);
    let rate_hz = if shape.with_rates { 50.0 } else { 10.0 };
    for i in 0..=((end + 10.0) * rate_hz) as usize {
        let t = -5.0 + i as f64 / rate_hz;
        let (h, p, r) = ship_attitude(t);
        attitude.push_str(&csv_line(&[
            shape.time_text(t),
            format_number(h),
            format_number(p),
            format_number(r),
        ]));
    }
    attitude
}

/// `ship-outliers`: gross errors planted in the written files (method §10.9's study).
pub(super) fn plant_gross_errors(
    files: &mut [(String, String)],
    sensors: &[SensorPlan],
    seed: u64,
) -> Vec<crate::simulate_outliers::GrossError> {
    let planted: Vec<crate::simulate_outliers::Planted<'_>> = sensors
        .iter()
        .map(|s| crate::simulate_outliers::Planted {
            name: &s.truth.name,
            noise: s.truth.noise,
            is_reference: s.is_reference,
        })
        .collect();
    crate::simulate_outliers::plant_gross_errors(
        files,
        &planted,
        boresight_core::settings::Settings::default().window_len,
        seed,
    )
}

/// One CAT048 plot of the 2-D radar, quantised as the format is (RHO 1/256 NM,
/// THETA 360°/2¹⁶, time of day 1/128 s).
fn asterix_plot(track: u16, t: f64, range_m: f64, azimuth_deg: f64) -> boresight_io::asterix::Plot {
    let (sac, sic) = ASTERIX_SOURCE;
    let time_of_day = ((ASTERIX_EPOCH_S.rem_euclid(86_400) as f64 + t) * 128.0).round() as u32;
    boresight_io::asterix::Plot {
        sac,
        sic,
        track,
        time_of_day,
        rho: (range_m * 256.0 / 1852.0).round().min(f64::from(u16::MAX)) as u16,
        theta: ((azimuth_deg * 65_536.0 / 360.0).round() as u32 % 65_536) as u16,
        offset: 0,
    }
}

/// The plots in time order as raw CAT048 blocks of up to 8 records, a CAT034 north
/// marker before every fifth block, and each block written twice, as two redundant
/// feeds would record it.
fn asterix_recording(plots: &mut [boresight_io::asterix::Plot]) -> Vec<u8> {
    use boresight_io::asterix::encode;
    plots.sort_by_key(|p| (p.time_of_day, p.track));
    let mut out = Vec::new();
    for (n, chunk) in plots.chunks(8).enumerate() {
        let records: Vec<Vec<u8>> = chunk
            .iter()
            .enumerate()
            .map(|(i, p)| encode::record(p, encode::Extras::cycling(n * 8 + i)))
            .collect();
        if n % 5 == 0 {
            let (sac, sic) = ASTERIX_SOURCE;
            out.extend(encode::cat034_north_marker(sac, sic, chunk[0].time_of_day));
        }
        let block = encode::block(boresight_io::asterix::CAT048, &records);
        out.extend(&block);
        out.extend(&block);
    }
    out
}

fn csv_line(fields: &[String]) -> String {
    let mut line = fields.join(",");
    line.push('\n');
    line
}
