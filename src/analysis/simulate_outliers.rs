//! Gross errors for the `ship-outliers` scenario (SPEC §10.9's test bed): in each
//! sensor's file, a few measurements chosen at random get one coordinate moved by 30 to
//! 60 times that coordinate's noise. Their own random stream leaves every other value
//! of the trial as `ship-trial` of the same seed has it.

use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::analysis::io::table::format_number;

/// Gross errors planted per sensor.
pub const GROSS_ERRORS_PER_SENSOR: usize = 3;

/// One planted gross error, as `truth.json` lists it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct GrossError {
    pub sensor: String,
    pub target: String,
    pub time_s: f64,
    /// range, azimuth or elevation.
    pub parameter: &'static str,
    /// Added to the measurement (m or deg).
    pub delta: f64,
}

const PARAMETERS: [&str; 3] = ["range", "azimuth", "elevation"];

/// Plants [`GROSS_ERRORS_PER_SENSOR`] errors in each sensor's file (`sensor,target,
/// time_s,range_m,azimuth_deg,elevation_deg`), at distinct rows, and lists them.
/// `sensors` gives each sensor's name and noise σ (range m, azimuth and elevation deg).
pub fn plant_gross_errors(
    files: &mut [(String, String)],
    sensors: &[(String, [f64; 3])],
    seed: u64,
) -> Vec<GrossError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6772_6f73_7365_7272);
    let mut planted = Vec::new();
    for (name, noise) in sensors {
        let Some((_, text)) = files.iter_mut().find(|(file, _)| *file == format!("{name}.csv")) else {
            continue;
        };
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        let rows = lines.len().saturating_sub(1);
        let mut chosen: Vec<usize> = Vec::new();
        while chosen.len() < GROSS_ERRORS_PER_SENSOR.min(rows) {
            let row = rng.random_range(1..=rows);
            if !chosen.contains(&row) {
                chosen.push(row);
            }
        }
        for row in chosen {
            let parameter = rng.random_range(0..3);
            let size = rng.random_range(30.0..60.0) * noise[parameter];
            let delta = if rng.random_bool(0.5) { size } else { -size };
            let mut fields: Vec<String> = lines[row].split(',').map(str::to_owned).collect();
            let (Some(time), Some(value)) = (
                fields.get(2).and_then(|f| f.parse::<f64>().ok()),
                fields.get(3 + parameter).and_then(|f| f.parse::<f64>().ok()),
            ) else {
                continue;
            };
            // An azimuth stays in [0, 360).
            let moved = if parameter == 1 {
                (value + delta).rem_euclid(360.0)
            } else {
                value + delta
            };
            fields[3 + parameter] = format_number(moved);
            planted.push(GrossError {
                sensor: name.clone(),
                target: fields[1].clone(),
                time_s: time,
                parameter: PARAMETERS[parameter],
                delta,
            });
            lines[row] = fields.join(",");
        }
        *text = lines.join("\n") + "\n";
    }
    planted
}
