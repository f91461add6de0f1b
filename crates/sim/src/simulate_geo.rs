//! `geo-trial` (method §8 style, for §11): a synthetic flight, not a recording. A ship
//! steaming north-east off the coast and rolling, with a GNSS antenna on its mast and
//! two radars on lever arms; two aircraft whose own GNSS pod records them (the truth);
//! every file on the clock. The ship's navigation is written as NMEA 0183, one radar in
//! another tool's dialect with an import profile, so a newcomer meets every input kind.

use std::fmt::Write as _;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::simulation::{SensorTruth, Simulation, SimulationOptions, TargetTruth, Truth};
use boresight_core::clock::NS_PER_S;
use boresight_core::geodesy::{offset_geodetic, truth_measurement};
use boresight_core::geometry::{Attitude, cartesian_from_polar, offset_in_inertial, polar_from_cartesian};
use boresight_core::trial::{GeodeticPosition, OwnshipSample};
use boresight_io::tables::model::format_number;

/// 2026-05-01T10:00:00Z, the trial's t = 0.
const START_UNIX_S: i64 = 1_777_629_600;
/// Where the ship's antenna starts.
const ORIGIN: GeodeticPosition = GeodeticPosition {
    latitude_deg: 43.05,
    longitude_deg: 6.0,
    height_m: 31.0,
};
/// The geoid's height above the ellipsoid there (GGA gives the altitude above the geoid).
const GEOID_SEPARATION_M: f64 = 48.5;
const GNSS_MOUNT: [f64; 3] = [1.5, 28.0, -12.0];
const COURSE_DEG: f64 = 40.0;
const SPEED_MPS: f64 = 7.0;
const END_S: f64 = 150.0;

fn rfc3339(t: f64) -> String {
    let ns = (t * NS_PER_S as f64).round() as i64;
    let seconds = START_UNIX_S + ns.div_euclid(NS_PER_S);
    let fraction = ns.rem_euclid(NS_PER_S);
    let base = jiff::Timestamp::from_second(seconds).map_or_else(|_| String::new(), |ts| ts.to_string());
    // `…:05Z` → `…:05.250000000Z`
    format!("{}.{fraction:09}Z", base.trim_end_matches('Z'))
}

fn attitude_deg(t: f64) -> (f64, f64, f64) {
    let tau = std::f64::consts::TAU;
    (
        (COURSE_DEG + 1.5 * (tau * t / 60.0).sin()).rem_euclid(360.0),
        2.0 * (tau * t / 7.0).sin(),
        6.0 * (tau * t / 11.0).sin(),
    )
}

fn attitude(t: f64) -> Attitude {
    let (h, p, r) = attitude_deg(t);
    Attitude {
        heading_rad: h.to_radians(),
        pitch_rad: p.to_radians(),
        roll_rad: r.to_radians(),
    }
}

/// The antenna moves along the course; a slow heave.
fn antenna(t: f64) -> GeodeticPosition {
    let (s, c) = COURSE_DEG.to_radians().sin_cos();
    offset_geodetic(
        ORIGIN,
        [SPEED_MPS * t * s, SPEED_MPS * t * c, 0.4 * (0.5 * t).sin()],
    )
}

/// The aircraft, east-north-up of the starting antenna position.
fn aircraft(target: usize, t: f64) -> GeodeticPosition {
    let enu = match target {
        0 => [-9000.0 + 140.0 * t, 11_000.0, 1500.0 + 2.0 * t],
        _ => [7000.0 - 20.0 * t, -4000.0 + 95.0 * t, 4000.0],
    };
    offset_geodetic(ORIGIN, enu)
}

struct Radar {
    truth: SensorTruth,
    phase_s: f64,
}

fn radars(biases: bool) -> Vec<Radar> {
    let radar = |name: &str, kind: &str, rate_hz, noise, bias: [f64; 3], mount, phase_s| Radar {
        truth: SensorTruth {
            name: String::from(name),
            kind: String::from(kind),
            rate_hz,
            noise,
            bias: if biases { bias } else { [0.0; 3] },
            mount_m: Some(mount),
            ..SensorTruth::plain()
        },
        phase_s,
    };
    vec![
        radar(
            "fcr",
            "fire-control radar",
            4.0,
            [5.0, 0.05, 0.05],
            [6.0, 0.03, -0.02],
            [0.0, 18.0, 25.0],
            0.05,
        ),
        radar(
            "srch",
            "search radar",
            0.5,
            [25.0, 0.25, 0.3],
            [40.0, -0.4, 0.2],
            [0.0, 32.0, 5.0],
            0.3,
        ),
    ]
}

/// `ddmm.mmmmmmmm,N` / `dddmm.mmmmmmmm,E`.
fn nmea_angle(value: f64, degree_digits: usize, positive: char, negative: char) -> String {
    let hemisphere = if value >= 0.0 { positive } else { negative };
    let value = value.abs();
    let degrees = value.floor();
    let minutes = (value - degrees) * 60.0;
    format!(
        "{:0width$}{minutes:011.8},{hemisphere}",
        degrees as u32,
        width = degree_digits
    )
}

fn nmea_sentence(body: &str) -> String {
    boresight_io::load::nmea::sentence(body) + "\n"
}

/// `hhmmss.ss` of trial time `t` (10:00:00 at t = 0).
fn time_of_day(t: f64) -> String {
    let centis = ((36_000.0 + t) * 100.0).round() as i64;
    let (s, cs) = (centis.div_euclid(100), centis.rem_euclid(100));
    format!("{:02}{:02}{:02}.{cs:02}", s / 3600, s / 60 % 60, s % 60)
}

/// The geo trial's files; `options.biases` false makes every radar unbiased.
#[must_use]
pub(crate) fn simulate_geo(seed: u64, options: SimulationOptions) -> Simulation {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut noise = move || -> f64 { StandardNormal.sample(&mut rng) };
    let radars = radars(options.biases);
    // The truth's noise is drawn first, then the radars'.
    let truth = truth_file(&mut noise);
    let (fcr, srch) = radar_files(&radars, &ownship_track(), &mut noise);
    let sensors = sensors_file(&radars);
    Simulation {
        binary_files: Vec::new(),
        date_days: None,
        files: vec![
            ("srch-profile.json".into(), SRCH_PROFILE.into()),
            ("truth.csv".into(), truth),
            ("nav.nmea".into(), navigation_log()),
            ("fcr.csv".into(), fcr),
            ("srch-export.csv".into(), srch),
            ("sensors.csv".into(), sensors),
        ],
        truth: geo_truth(seed, radars),
    }
}

/// The ownship the truth is placed with, sampled as densely as the NMEA log.
fn ownship_track() -> Vec<OwnshipSample> {
    (0..=((END_S + 4.0) as usize))
        .map(|i| {
            let time_s = i as f64 - 2.0;
            OwnshipSample {
                time_s,
                position: antenna(time_s),
            }
        })
        .collect()
}

/// The ship's navigation as NMEA 0183: a ZDA date, PASHR attitude at 10 Hz and GGA
/// positions at 1 Hz, from 2 s before the trial to 2 s after.
fn navigation_log() -> String {
    let mut nav = nmea_sentence("GPZDA,095958.00,01,05,2026,00,00");
    for i in 0..=((END_S as usize + 4) * 10) {
        let t = -2.0 + i as f64 / 10.0;
        let (h, p, r) = attitude_deg(t);
        nav += &nmea_sentence(&format!(
            "PASHR,{},{h:.5},T,{r:.5},{p:.5},0.00,0.010,0.010,0.020,2,1",
            time_of_day(t)
        ));
        if i % 10 == 0 {
            let a = antenna(t);
            nav += &nmea_sentence(&format!(
                "GPGGA,{},{},{},4,14,0.7,{:.4},M,{GEOID_SEPARATION_M:.1},M,1.0,0000",
                time_of_day(t),
                nmea_angle(a.latitude_deg, 2, 'N', 'S'),
                nmea_angle(a.longitude_deg, 3, 'E', 'W'),
                a.height_m - GEOID_SEPARATION_M,
            ));
        }
    }
    nav
}

/// The aircraft the geo trial flies.
const TARGETS: [&str; 2] = ["A1", "A2"];

/// The truth pod's file: 5 Hz, a few decimetres of noise.
fn truth_file(noise: &mut impl FnMut() -> f64) -> String {
    let mut truth = String::from("time_utc,sensor,target,lat_deg,lon_deg,alt_m\n");
    for (k, id) in TARGETS.iter().enumerate() {
        for i in 0..=((END_S as usize) * 5) {
            let t = i as f64 / 5.0;
            let p = offset_geodetic(aircraft(k, t), [0.3 * noise(), 0.3 * noise(), 0.5 * noise()]);
            let _ = writeln!(
                truth,
                "{},tspi,{id},{},{},{}",
                rfc3339(t),
                format_number(p.latitude_deg),
                format_number(p.longitude_deg),
                format_number(p.height_m)
            );
        }
    }
    truth
}

/// The radars' files: the fire-control radar's in Boresight's columns, the search
/// radar's in another tool's dialect (semicolons, decimal commas, nautical miles, mils).
fn radar_files(
    radars: &[Radar],
    ownship: &[OwnshipSample],
    noise: &mut impl FnMut() -> f64,
) -> (String, String) {
    let mut fcr = String::from("time_utc,sensor,target,range_m,azimuth_deg,elevation_deg\n");
    let mut srch = String::from("Zeitstempel;Radar;Spur;Entfernung_NM;Peilung_mil;Elevation_mil\n");
    for radar in radars {
        let step = 1.0 / radar.truth.rate_hz;
        for (k, id) in TARGETS.iter().enumerate() {
            let count = ((END_S - radar.phase_s) / step).floor() as usize;
            for i in 0..=count {
                let t = radar.phase_s + i as f64 * step;
                let Some(m) = truth_measurement(ownship, t, aircraft(k, t), attitude(t), GNSS_MOUNT) else {
                    continue;
                };
                // From the ship's reference point to the radar's own centre.
                let q = cartesian_from_polar(m.range_m, m.azimuth_rad, m.elevation_rad);
                let o = offset_in_inertial(radar.truth.mount_m.unwrap_or([0.0; 3]), attitude(t));
                let (range, az, el) = polar_from_cartesian([q[0] - o[0], q[1] - o[1], q[2] - o[2]]);
                let [nr, na, ne] = radar.truth.noise;
                let [br, ba, be] = radar.truth.bias;
                let range_m = (range + br + nr * noise()).max(0.0);
                let azimuth_deg = (az.to_degrees() + ba + na * noise()).rem_euclid(360.0);
                let elevation_deg = el.to_degrees() + be + ne * noise();
                if radar.truth.name == "fcr" {
                    let _ = writeln!(
                        fcr,
                        "{},fcr,{id},{},{},{}",
                        rfc3339(t),
                        format_number(range_m),
                        format_number(azimuth_deg),
                        format_number(elevation_deg)
                    );
                } else {
                    let decimal_comma = |v: f64| format_number(v).replace('.', ",");
                    let _ = writeln!(
                        srch,
                        "{};srch;{id};{};{};{}",
                        rfc3339(t),
                        decimal_comma(range_m / 1852.0),
                        decimal_comma(azimuth_deg * 6400.0 / 360.0),
                        decimal_comma(elevation_deg * 6400.0 / 360.0)
                    );
                }
            }
        }
    }
    (fcr, srch)
}

/// The lever arms: each radar's and the GNSS antenna's.
fn sensors_file(radars: &[Radar]) -> String {
    let mut sensors = String::from("sensor,x_m,y_m,z_m\n");
    for radar in radars {
        let m = radar.truth.mount_m.unwrap_or([0.0; 3]);
        let _ = writeln!(sensors, "{},{},{},{}", radar.truth.name, m[0], m[1], m[2]);
    }
    let _ = writeln!(
        sensors,
        "gnss,{},{},{}",
        GNSS_MOUNT[0], GNSS_MOUNT[1], GNSS_MOUNT[2]
    );
    sensors
}

/// The import profile of the search radar's export.
const SRCH_PROFILE: &str = r#"{
  "name": "search radar export",
  "columns": {
    "Zeitstempel": "time_utc",
    "Radar": "sensor",
    "Spur": "target",
    "Entfernung_NM": "range_nmi",
    "Peilung_mil": "azimuth_mil",
    "Elevation_mil": "elevation_mil"
  }
}
"#;

/// What the geo trial was made with (`truth.json`).
fn geo_truth(seed: u64, radars: Vec<Radar>) -> Truth {
    let mut sensor_truths: Vec<SensorTruth> = vec![SensorTruth {
        name: "tspi".into(),
        kind: "the aircraft's own GNSS pod (truth, the reference)".into(),
        rate_hz: 5.0,
        ..SensorTruth::plain()
    }];
    sensor_truths.extend(radars.into_iter().map(|r| r.truth));
    Truth {
        gross_errors: Vec::new(),
        scenario: "geo-trial".into(),
        seed,
        sensors: sensor_truths,
        targets: vec![
            TargetTruth {
                id: "A1".into(),
                description: "east-bound 11 km north of the ship's start, climbing from 1500 m".into(),
                start_s: 0.0,
                end_s: END_S,
            },
            TargetTruth {
                id: "A2".into(),
                description: "north-bound at 4000 m, passing 7 km east".into(),
                start_s: 0.0,
                end_s: END_S,
            },
        ],
        ship_motion: Some(format!(
            "{SPEED_MPS} m/s on {COURSE_DEG}° from 43.05° N 6° E; heading ± 1.5° (60 s), pitch ± 2° (7 s), roll ± 6° (11 s); NMEA at 10 Hz (PASHR) and 1 Hz (GGA); GNSS antenna at (1.5, 28, -12) m"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use boresight_core::geodesy::antenna_at;

    #[test]
    fn times_are_rfc3339_on_the_trial_clock() {
        assert_eq!(rfc3339(0.0), "2026-05-01T10:00:00.000000000Z");
        assert_eq!(rfc3339(65.25), "2026-05-01T10:01:05.250000000Z");
        assert_eq!(time_of_day(65.25), "100105.25");
        assert_eq!(time_of_day(-2.0), "095958.00");
        assert_eq!(nmea_angle(43.5, 2, 'N', 'S'), "4330.00000000,N");
        assert_eq!(nmea_angle(-6.25, 3, 'E', 'W'), "00615.00000000,W");
    }

    #[test]
    fn the_antenna_track_is_what_the_ownship_interpolation_sees() {
        let track: Vec<OwnshipSample> = (0..3)
            .map(|i| OwnshipSample {
                time_s: f64::from(i),
                position: antenna(f64::from(i)),
            })
            .collect();
        let mid = antenna_at(&track, 1.0).unwrap();
        assert_eq!(mid, antenna(1.0));
    }
}
