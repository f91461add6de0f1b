//! Seeded trial simulator (method §8). It writes ordinary input files, so simulated
//! and recorded trials take the same path.

use std::f64::consts::TAU;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use boresight_core::geometry::{Attitude, Vec3};

mod files;

pub use crate::simulation::{
    ASTERIX_RENAME_FILE, SensorTruth, Simulation, SimulationOptions, TargetTruth, Truth,
};

/// The built-in scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// Paper §3 data set 1: `low` clearly biased.
    PaperSet1,
    /// Paper §3 data set 2: `low` with a bias too small to show.
    PaperSet2,
    /// A ship at sea: attitude, lever arms, three sensors, four targets.
    ShipTrial,
    /// The ship trial with Doppler range rates (fcr, srch) and method §10's error terms:
    /// a time bias on eo, a range gain and a range-rate bias on srch.
    ShipRates,
    /// method §12: the ship trial with a 2-D surveillance radar (`surv`: range and
    /// azimuth, the azimuth in radians) and the EO tracker's laser firing in one row of
    /// four.
    ShipPartial,
    /// method §11: a moving ship on the clock with GNSS truth as the reference, NMEA
    /// navigation and a radar in a foreign dialect read through an import profile.
    GeoTrial,
    /// method §10.9: the ship trial with gross errors planted at random, three in each
    /// sensor, listed in `truth.json` (`gross_errors`).
    ShipOutliers,
}

impl Scenario {
    pub const ALL: [Scenario; 7] = [
        Scenario::PaperSet1,
        Scenario::PaperSet2,
        Scenario::ShipTrial,
        Scenario::ShipRates,
        Scenario::ShipPartial,
        Scenario::GeoTrial,
        Scenario::ShipOutliers,
    ];

    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scenario::PaperSet1 => "paper-set1",
            Scenario::PaperSet2 => "paper-set2",
            Scenario::ShipTrial => "ship-trial",
            Scenario::ShipRates => "ship-rates",
            Scenario::ShipPartial => "ship-partial",
            Scenario::GeoTrial => "geo-trial",
            Scenario::ShipOutliers => "ship-outliers",
        }
    }

    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }
}

enum Motion {
    /// p(t) = p0 + v (t − t0) + ½ a (t − t0)²
    Straight { p0: Vec3, v: Vec3, a: Vec3 },
    /// A level turn about a centre at constant speed.
    Orbit {
        centre: Vec3,
        radius: f64,
        omega: f64,
        phase: f64,
    },
}

struct TargetPlan {
    truth: TargetTruth,
    motion: Motion,
    /// Times the reference sensor loses track (start, end).
    reference_gap: Option<(f64, f64)>,
}

impl TargetPlan {
    fn position(&self, t: f64) -> Vec3 {
        let dt = t - self.truth.start_s;
        match self.motion {
            Motion::Straight { p0, v, a } => [0, 1, 2].map(|i| p0[i] + v[i] * dt + 0.5 * a[i] * dt * dt),
            Motion::Orbit {
                centre,
                radius,
                omega,
                phase,
            } => {
                let angle = phase + omega * dt;
                [
                    centre[0] + radius * angle.sin(),
                    centre[1],
                    centre[2] + radius * angle.cos(),
                ]
            }
        }
    }
}

impl TargetPlan {
    fn velocity(&self, t: f64) -> Vec3 {
        let dt = t - self.truth.start_s;
        match self.motion {
            Motion::Straight { v, a, .. } => [0, 1, 2].map(|i| v[i] + a[i] * dt),
            Motion::Orbit {
                radius, omega, phase, ..
            } => {
                let angle = phase + omega * dt;
                [radius * omega * angle.cos(), 0.0, -radius * omega * angle.sin()]
            }
        }
    }
}

struct SensorPlan {
    truth: SensorTruth,
    phase_s: f64,
    is_reference: bool,
    /// The file's columns (method §12): range, azimuth, elevation.
    columns: [bool; 3],
    /// Range in one row of this many (a laser that fires now and then); 1: every row.
    range_every: usize,
    /// The azimuth column in radians rather than degrees.
    azimuth_rad: bool,
}

impl SensorPlan {
    fn new(truth: SensorTruth, phase_s: f64, is_reference: bool) -> Self {
        SensorPlan {
            truth,
            phase_s,
            is_reference,
            columns: [true; 3],
            range_every: 1,
            azimuth_rad: false,
        }
    }

    /// The tracks file's header.
    fn header(&self, with_rates: bool, time_column: &'static str) -> String {
        let mut columns = vec!["sensor", "target", time_column];
        let [range, azimuth, elevation] = self.columns;
        if range {
            columns.push("range_m");
        }
        if azimuth {
            columns.push(if self.azimuth_rad {
                "azimuth_rad"
            } else {
                "azimuth_deg"
            });
        }
        if elevation {
            columns.push("elevation_deg");
        }
        if with_rates {
            columns.push("range_rate_mps");
        }
        let mut header = columns.join(",");
        header.push('\n');
        header
    }
}

/// The ship-partial scenario (method §12): the ship trial's sensors, the EO tracker's
/// laser in one row of four, and a 2-D surveillance radar.
fn ship_partial_plan() -> (Vec<SensorPlan>, Vec<TargetPlan>) {
    let (mut sensors, targets) = ship_plan();
    for sensor in &mut sensors {
        if sensor.truth.name == "eo" {
            sensor.truth.kind = "electro-optical tracker, laser range in one row of four".into();
            sensor.range_every = 4;
        }
    }
    let mut surv = SensorPlan::new(
        SensorTruth {
            name: SURVEILLANCE_RADAR.into(),
            kind: "2-D surveillance radar (range and azimuth)".into(),
            rate_hz: 0.25,
            noise: [30.0, 0.15, 0.0],
            bias: [-25.0, 0.3, 0.0],
            mount_m: Some([-2.0, 30.0, -15.0]),
            ..SensorTruth::plain()
        },
        // A whole number of 1/128 s, as an ASTERIX time of day is.
        1.25,
        false,
    );
    surv.columns = [true, true, false];
    surv.azimuth_rad = true;
    sensors.push(surv);
    (sensors, targets)
}

/// The 2-D radar of the ship-partial scenario.
pub const SURVEILLANCE_RADAR: &str = "surv";

/// Ship motion of the ship trial: a slow yaw about a base course, pitch and roll.
fn ship_attitude(t: f64) -> (f64, f64, f64) {
    let heading = 40.0 + 1.5 * (TAU * t / 60.0).sin();
    let pitch = 2.0 * (TAU * t / 7.0).sin();
    let roll = 6.0 * (TAU * t / 11.0 + 0.5).sin();
    (heading, pitch, roll)
}

/// d/dt of [`ship_attitude`], deg/s.
fn ship_attitude_rate(t: f64) -> (f64, f64, f64) {
    let heading = 1.5 * TAU / 60.0 * (TAU * t / 60.0).cos();
    let pitch = 2.0 * TAU / 7.0 * (TAU * t / 7.0).cos();
    let roll = 6.0 * TAU / 11.0 * (TAU * t / 11.0 + 0.5).cos();
    (heading, pitch, roll)
}

fn ship_attitude_rad(t: f64) -> Attitude {
    let (h, p, r) = ship_attitude(t);
    Attitude {
        heading_rad: h.to_radians(),
        pitch_rad: p.to_radians(),
        roll_rad: r.to_radians(),
    }
}

/// The ship-rates scenario: the ship trial's sensors with Doppler and method §10's terms.
fn ship_rates_plan() -> (Vec<SensorPlan>, Vec<TargetPlan>) {
    let (mut sensors, targets) = ship_plan();
    for sensor in &mut sensors {
        let truth = &mut sensor.truth;
        match truth.name.as_str() {
            // A tracking radar in fine track: the §10 regressors (the reference fit's
            // rates) are then precise enough that their noise biases τ by under 1 %.
            "fcr" => {
                truth.noise = [3.0, 0.02, 0.02];
                truth.range_rate_noise_mps = Some(0.1);
            }
            "eo" => truth.time_bias_s = 0.15,
            "srch" => {
                truth.range_rate_noise_mps = Some(0.3);
                truth.range_rate_bias_mps = 0.5;
                truth.range_gain_ppm = 1000.0;
            }
            _ => {}
        }
    }
    (sensors, targets)
}

fn paper_plan(low_bias: [f64; 3]) -> (Vec<SensorPlan>, Vec<TargetPlan>) {
    let sensors = vec![
        SensorPlan::new(
            SensorTruth {
                name: "high".into(),
                kind: "fire-control radar (reference)".into(),
                rate_hz: 2.0,
                noise: [30.0, 0.2, 0.2],
                bias: [0.0; 3],
                mount_m: None,
                ..SensorTruth::plain()
            },
            0.0,
            true,
        ),
        SensorPlan::new(
            SensorTruth {
                name: "low".into(),
                kind: "search radar".into(),
                rate_hz: 1.0,
                noise: [50.0, 0.3, 0.3],
                bias: low_bias,
                mount_m: None,
                ..SensorTruth::plain()
            },
            0.3,
            false,
        ),
    ];
    let targets = vec![
        TargetPlan {
            truth: TargetTruth {
                id: "ca".into(),
                description: "straight line, constant acceleration 4 m/s² from 180 m/s, 2 km altitude".into(),
                start_s: 0.0,
                end_s: 160.0,
            },
            motion: Motion::Straight {
                p0: [14_000.0, 2_000.0, 16_000.0],
                v: [-60.0, 0.0, -170.0],
                a: [-1.3, 0.0, -3.8],
            },
            reference_gap: None,
        },
        TargetPlan {
            truth: TargetTruth {
                id: "cv".into(),
                description: "straight line, constant velocity 250 m/s, 1.5 km altitude".into(),
                start_s: 0.0,
                end_s: 160.0,
            },
            motion: Motion::Straight {
                p0: [-8_000.0, 1_500.0, 22_000.0],
                v: [150.0, 0.0, -200.0],
                a: [0.0; 3],
            },
            reference_gap: None,
        },
    ];
    (sensors, targets)
}

fn ship_plan() -> (Vec<SensorPlan>, Vec<TargetPlan>) {
    let sensor = |name: &str, kind: &str, rate_hz, noise, bias, mount, phase_s, is_reference| {
        SensorPlan::new(
            SensorTruth {
                name: name.into(),
                kind: kind.into(),
                rate_hz,
                noise,
                bias,
                mount_m: Some(mount),
                ..SensorTruth::plain()
            },
            phase_s,
            is_reference,
        )
    };
    let sensors = vec![
        sensor(
            "fcr",
            "fire-control radar (reference)",
            4.0,
            [5.0, 0.05, 0.05],
            [0.0; 3],
            [0.0, 18.0, 25.0],
            0.0,
            true,
        ),
        sensor(
            "eo",
            "electro-optical tracker with laser range finder",
            2.0,
            [8.0, 0.03, 0.03],
            [-15.0, 0.08, -0.05],
            [3.0, 14.0, 40.0],
            0.1,
            false,
        ),
        sensor(
            "srch",
            "rotating search radar",
            0.5,
            [25.0, 0.25, 0.3],
            [40.0, -0.4, 0.2],
            [0.0, 32.0, 5.0],
            0.7,
            false,
        ),
    ];
    let straight = |id: &str, description: &str, start_s, end_s, p0, v, a, gap| TargetPlan {
        truth: TargetTruth {
            id: id.into(),
            description: description.into(),
            start_s,
            end_s,
        },
        motion: Motion::Straight { p0, v, a },
        reference_gap: gap,
    };
    let targets = vec![
        straight(
            "T1",
            "crossing north at 9 km, 120 m/s, 800 m altitude",
            0.0,
            100.0,
            [-6_000.0, 800.0, 9_000.0],
            [120.0, 0.0, 0.0],
            [0.0; 3],
            None,
        ),
        straight(
            "T2",
            "sea-skimmer inbound from 16 km, 30 m altitude",
            10.0,
            110.0,
            [8_000.0, 30.0, 14_000.0],
            [-50.0, 0.0, -90.0],
            [0.0; 3],
            None,
        ),
        TargetPlan {
            truth: TargetTruth {
                id: "T3".into(),
                description: "level orbit of 4 km radius at 3 km altitude, 80 m/s".into(),
                start_s: 0.0,
                end_s: 150.0,
            },
            motion: Motion::Orbit {
                centre: [5_000.0, 3_000.0, -12_000.0],
                radius: 4_000.0,
                omega: 0.02,
                phase: 1.0,
            },
            reference_gap: None,
        },
        straight(
            "T4",
            "accelerating outbound, reference loses track for 20 s",
            20.0,
            140.0,
            [2_000.0, 1_200.0, 5_000.0],
            [90.0, 5.0, 60.0],
            [1.5, 0.0, 1.0],
            Some((70.0, 90.0)),
        ),
    ];
    (sensors, targets)
}

/// With `asterix`: trial time 0 is 2026-05-01T10:00:00Z.
pub const ASTERIX_EPOCH_S: i64 = 1_777_629_600;
/// The 2-D radar's ASTERIX data source (SAC, SIC) and its first track number.
pub(crate) const ASTERIX_SOURCE: (u8, u8) = (25, 201);
const ASTERIX_FIRST_TRACK: u16 = 3561;

/// Simulates a scenario with a seed; the same inputs always give the same files.
#[must_use]
pub fn simulate(scenario: Scenario, seed: u64) -> Simulation {
    simulate_with(scenario, seed, SimulationOptions::default())
}

/// [`simulate`] with the scenario changed as `options` say.
#[must_use]
pub fn simulate_with(scenario: Scenario, seed: u64, options: SimulationOptions) -> Simulation {
    let (mut sensors, targets) = match scenario {
        // Its own files (truth, NMEA, a foreign export): a generator of its own.
        Scenario::GeoTrial => return crate::simulate_geo::simulate_geo(seed, options),
        Scenario::PaperSet1 => paper_plan([100.0, 1.5, 1.5]),
        Scenario::PaperSet2 => paper_plan([5.0, 0.05, 0.05]),
        Scenario::ShipTrial | Scenario::ShipOutliers => ship_plan(),
        Scenario::ShipRates => ship_rates_plan(),
        Scenario::ShipPartial => ship_partial_plan(),
    };
    if !options.biases {
        remove_biases(&mut sensors);
    }
    let shape = files::TrialShape {
        ship_motion: matches!(
            scenario,
            Scenario::ShipTrial | Scenario::ShipRates | Scenario::ShipPartial | Scenario::ShipOutliers
        ),
        with_rates: sensors.iter().any(|s| s.truth.range_rate_noise_mps.is_some()),
        asterix: options.asterix && scenario == Scenario::ShipPartial,
    };
    // One generator for every sensor, drawn in file order.
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut files = Vec::new();
    let mut binary_files = Vec::new();
    for sensor in &sensors {
        match files::sensor_file(sensor, &targets, shape, &mut rng) {
            files::SensorFile::Text(name, text) => files.push((name, text)),
            files::SensorFile::Binary(name, bytes) => binary_files.push((name, bytes)),
        }
    }
    if shape.asterix {
        files.push((ASTERIX_RENAME_FILE.into(), files::asterix_renames(&targets)));
    }
    if shape.ship_motion {
        files.push(("sensors.csv".into(), files::mounts_file(&sensors)));
        files.push(("attitude.csv".into(), files::attitude_file(&targets, shape)));
    }
    let gross_errors = if scenario == Scenario::ShipOutliers {
        files::plant_gross_errors(&mut files, &sensors, seed)
    } else {
        Vec::new()
    };
    let truth = Truth {
        scenario: scenario.name().into(),
        seed,
        gross_errors,
        sensors: sensors.into_iter().map(|s| s.truth).collect(),
        targets: targets.into_iter().map(|t| t.truth).collect(),
        ship_motion: shape.ship_motion.then(|| {
            "heading 40° ± 1.5° (60 s), pitch ± 2° (7 s), roll ± 6° (11 s), sampled at 10 Hz".to_owned()
        }),
    };
    Simulation {
        files,
        binary_files,
        date_days: shape.asterix.then(|| ASTERIX_EPOCH_S.div_euclid(86_400)),
        truth,
    }
}

/// Every sensor unbiased: no offsets, time bias, range gain or range-rate bias.
fn remove_biases(sensors: &mut [SensorPlan]) {
    for sensor in sensors {
        let truth = &mut sensor.truth;
        truth.bias = [0.0; 3];
        truth.time_bias_s = 0.0;
        truth.range_gain_ppm = 0.0;
        truth.range_rate_bias_mps = 0.0;
    }
}
