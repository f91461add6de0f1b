//! A large, realistic trial written as it is generated (issue: performance at trial
//! scale): four sensors at different rates with biases, ship attitude, many targets
//! of 10–60 minutes each flying straight legs and turns.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use boresight_core::geometry::{Attitude, offset_in_inertial, polar_from_cartesian};

struct LargeSensor {
    name: &'static str,
    rate_hz: f64,
    noise: [f64; 3],
    bias: [f64; 3],
    mount: [f64; 3],
}

const SENSORS: [LargeSensor; 4] = [
    LargeSensor {
        name: "fcr",
        rate_hz: 10.0,
        noise: [5.0, 0.05, 0.05],
        bias: [0.0; 3],
        mount: [0.0, 18.0, 25.0],
    },
    LargeSensor {
        name: "eo",
        rate_hz: 5.0,
        noise: [8.0, 0.03, 0.03],
        bias: [-15.0, 0.08, -0.05],
        mount: [3.0, 14.0, 40.0],
    },
    LargeSensor {
        name: "nav",
        rate_hz: 1.0,
        noise: [15.0, 0.15, 0.2],
        bias: [10.0, 0.1, 0.1],
        mount: [-2.0, 25.0, 15.0],
    },
    LargeSensor {
        name: "srch",
        rate_hz: 0.5,
        noise: [25.0, 0.25, 0.3],
        bias: [40.0, -0.4, 0.2],
        mount: [0.0, 32.0, 5.0],
    },
];

/// One leg of a target's flight: constant speed, constant turn rate (0: straight).
#[derive(Clone, Copy)]
struct Leg {
    start_s: f64,
    position: [f64; 3],
    heading_rad: f64,
    turn_rad_s: f64,
}

struct Flight {
    start_s: f64,
    end_s: f64,
    speed: f64,
    legs: Vec<Leg>,
}

impl Flight {
    fn random(rng: &mut ChaCha8Rng, start_s: f64) -> Self {
        let duration = rng.random_range(600.0..3600.0);
        let speed = rng.random_range(120.0..300.0);
        let bearing: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let range = rng.random_range(10_000.0..40_000.0);
        let altitude = rng.random_range(300.0..8000.0);
        let mut leg = Leg {
            start_s,
            position: [range * bearing.sin(), altitude, range * bearing.cos()],
            heading_rad: rng.random_range(0.0..std::f64::consts::TAU),
            turn_rad_s: 0.0,
        };
        let mut legs = vec![leg];
        let mut t = start_s;
        while t < start_s + duration {
            let length = rng.random_range(60.0..300.0);
            let turning = rng.random_bool(0.4);
            leg.turn_rad_s = if turning {
                rng.random_range(-0.03..0.03)
            } else {
                0.0
            };
            let end = (t + length).min(start_s + duration);
            leg.start_s = t;
            if let Some(last) = legs.last_mut() {
                *last = leg;
            }
            let (position, heading) = Self::advance(&leg, speed, end - t);
            // Keep targets within radar cover: turn back towards the ship when far out.
            let distance = position[0].hypot(position[2]);
            let heading = if distance > 60_000.0 {
                position[0].atan2(position[2]) + std::f64::consts::PI
            } else {
                heading
            };
            leg = Leg {
                start_s: end,
                position,
                heading_rad: heading,
                turn_rad_s: 0.0,
            };
            legs.push(leg);
            t = end;
        }
        Flight {
            start_s,
            end_s: start_s + duration,
            speed,
            legs,
        }
    }

    fn advance(leg: &Leg, speed: f64, dt: f64) -> ([f64; 3], f64) {
        let h0 = leg.heading_rad;
        let [x, y, z] = leg.position;
        if leg.turn_rad_s.abs() < 1e-9 {
            return ([x + speed * dt * h0.sin(), y, z + speed * dt * h0.cos()], h0);
        }
        let w = leg.turn_rad_s;
        let h1 = h0 + w * dt;
        let r = speed / w;
        (
            [x + r * (h0.cos() - h1.cos()), y, z + r * (h1.sin() - h0.sin())],
            h1,
        )
    }

    fn position(&self, t: f64) -> [f64; 3] {
        let i = self.legs.partition_point(|l| l.start_s <= t).max(1) - 1;
        let leg = &self.legs[i];
        Self::advance(leg, self.speed, t - leg.start_s).0
    }
}

fn ship_attitude(t: f64) -> (f64, f64, f64) {
    let heading = 40.0 + 10.0 * (std::f64::consts::TAU * t / 1800.0).sin();
    let pitch = 2.0 * (std::f64::consts::TAU * t / 7.0).sin();
    let roll = 6.0 * (std::f64::consts::TAU * t / 11.0 + 0.5).sin();
    (heading, pitch, roll)
}

/// Writes about `rows` measurements into `dir`: one tracks file per sensor, sensors,
/// attitude and a short truth.json. Memory stays small whatever `rows` is.
///
/// # Errors
/// The folder or a file cannot be written.
pub fn write_large_trial(dir: &Path, rows: u64, seed: u64) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut writers = Vec::new();
    let mut paths = Vec::new();
    for sensor in &SENSORS {
        let path = dir.join(format!("{}.csv", sensor.name));
        let mut w = BufWriter::with_capacity(1 << 20, std::fs::File::create(&path)?);
        writeln!(w, "sensor,target,time_s,range_m,azimuth_deg,elevation_deg")?;
        writers.push(w);
        paths.push(path);
    }
    let mut written = 0u64;
    let mut target = 0u32;
    let mut last_end = 0.0f64;
    while written < rows {
        // Targets overlap in time: each starts a while after the previous one.
        let start = f64::from(target) * 240.0;
        let flight = Flight::random(&mut rng, start);
        last_end = last_end.max(flight.end_s);
        let id = format!("T{target:04}");
        for (sensor, w) in SENSORS.iter().zip(writers.iter_mut()) {
            let step = 1.0 / sensor.rate_hz;
            let mut t = flight.start_s + rng.random_range(0.0..step);
            while t < flight.end_s && written < rows {
                let p = flight.position(t);
                let (h, pi, r) = ship_attitude(t);
                let o = offset_in_inertial(
                    sensor.mount,
                    Attitude {
                        heading_rad: h.to_radians(),
                        pitch_rad: pi.to_radians(),
                        roll_rad: r.to_radians(),
                    },
                );
                let (range, az, el) = polar_from_cartesian([p[0] - o[0], p[1] - o[1], p[2] - o[2]]);
                let mut noise = || -> f64 { StandardNormal.sample(&mut rng) };
                let range_m = (range + sensor.bias[0] + sensor.noise[0] * noise()).max(0.0);
                let azimuth =
                    (az.to_degrees() + sensor.bias[1] + sensor.noise[1] * noise()).rem_euclid(360.0);
                let elevation =
                    (el.to_degrees() + sensor.bias[2] + sensor.noise[2] * noise()).clamp(-90.0, 90.0);
                writeln!(
                    w,
                    "{},{id},{t:.3},{range_m:.2},{azimuth:.5},{elevation:.5}",
                    sensor.name
                )?;
                written += 1;
                t += step;
            }
        }
        target += 1;
    }
    for w in &mut writers {
        w.flush()?;
    }
    let sensors_path = dir.join("sensors.csv");
    let mut w = BufWriter::new(std::fs::File::create(&sensors_path)?);
    writeln!(w, "sensor,x_m,y_m,z_m")?;
    for s in &SENSORS {
        writeln!(w, "{},{},{},{}", s.name, s.mount[0], s.mount[1], s.mount[2])?;
    }
    w.flush()?;
    paths.push(sensors_path);
    let attitude_path = dir.join("attitude.csv");
    let mut w = BufWriter::with_capacity(1 << 20, std::fs::File::create(&attitude_path)?);
    writeln!(w, "time_s,heading_deg,pitch_deg,roll_deg")?;
    let samples = ((last_end + 10.0) * 10.0) as u64;
    for i in 0..=samples {
        let t = -5.0 + i as f64 / 10.0;
        let (h, p, r) = ship_attitude(t);
        writeln!(w, "{t:.1},{h:.5},{p:.5},{r:.5}")?;
    }
    w.flush()?;
    paths.push(attitude_path);
    let truth: Vec<String> = SENSORS
        .iter()
        .map(|s| {
            format!(
                "{{\"name\":\"{}\",\"rate_hz\":{},\"noise\":{:?},\"bias\":{:?},\"mount_m\":{:?}}}",
                s.name, s.rate_hz, s.noise, s.bias, s.mount
            )
        })
        .collect();
    let truth_path = dir.join("truth.json");
    std::fs::write(
        &truth_path,
        format!(
            "{{\"scenario\":\"large\",\"seed\":{seed},\"rows\":{written},\"targets\":{target},\"sensors\":[{}]}}\n",
            truth.join(",")
        ),
    )?;
    paths.push(truth_path);
    Ok(paths)
}
