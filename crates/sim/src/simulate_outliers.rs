//! Gross errors for the `ship-outliers` scenario (method §10.9's test bed): in each
//! sensor's file, a few measurements chosen at random get one coordinate moved by 30 to
//! 60 times that coordinate's noise, and in the reference's file two more sit on a
//! window's first and on a window's last point (at the default window length), where
//! the fit leans hardest towards an error. Their own random stream leaves every other
//! value of the trial as `ship-trial` of the same seed has it.

use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use boresight_io::tables::model::format_number;

/// Gross errors planted per sensor at random rows.
pub const GROSS_ERRORS_PER_SENSOR: usize = 3;

/// Gross errors planted in the reference on window end points: one on a window's first
/// point, one on another window's last.
pub const END_POINT_ERRORS: usize = 2;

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

/// One sensor the errors are planted in: its name, noise σ (range m, azimuth and
/// elevation deg) and whether it is the trial's reference.
pub(crate) struct Planted<'a> {
    pub name: &'a str,
    pub noise: [f64; 3],
    pub is_reference: bool,
}

/// The rows (1-based, under the header) of a window's first point and of another
/// window's last point, tiling each target's rows in time order by `window_len` as the
/// analysis does (the last window takes the remainder).
fn window_end_rows(lines: &[String], window_len: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let mut by_target: std::collections::BTreeMap<&str, Vec<(f64, usize)>> =
        std::collections::BTreeMap::new();
    for (row, line) in lines.iter().enumerate().skip(1) {
        let mut fields = line.split(',');
        let (Some(target), Some(time)) = (fields.nth(1), fields.next().and_then(|f| f.parse::<f64>().ok()))
        else {
            continue;
        };
        by_target.entry(target).or_default().push((time, row));
    }
    let mut ends: Vec<(usize, bool)> = Vec::new(); // (row, is a first point)
    for rows in by_target.values_mut() {
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let windows = rows.len() / window_len;
        for j in 0..windows {
            let last = if j + 1 == windows {
                rows.len() - 1
            } else {
                (j + 1) * window_len - 1
            };
            ends.push((rows[j * window_len].1, true));
            ends.push((rows[last].1, false));
        }
    }
    let firsts: Vec<usize> = ends.iter().filter(|e| e.1).map(|e| e.0).collect();
    let lasts: Vec<usize> = ends.iter().filter(|e| !e.1).map(|e| e.0).collect();
    if firsts.len() < 2 || lasts.len() < 2 {
        return Vec::new();
    }
    let first = rng.random_range(0..firsts.len());
    // Another window's last point: not the last point of the same window.
    let mut last = rng.random_range(0..lasts.len());
    if last == first {
        last = (last + 1) % lasts.len();
    }
    vec![firsts[first], lasts[last]]
}

/// Plants [`GROSS_ERRORS_PER_SENSOR`] errors in each sensor's file (`sensor,target,
/// time_s,range_m,azimuth_deg,elevation_deg`), at distinct rows, and
/// [`END_POINT_ERRORS`] more on window end points of the reference at `window_len`,
/// and lists them.
pub(crate) fn plant_gross_errors(
    files: &mut [(String, String)],
    sensors: &[Planted<'_>],
    window_len: usize,
    seed: u64,
) -> Vec<GrossError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6772_6f73_7365_7272);
    let mut planted = Vec::new();
    for sensor in sensors {
        let (name, noise) = (sensor.name, &sensor.noise);
        let Some((_, text)) = files.iter_mut().find(|(file, _)| *file == format!("{name}.csv")) else {
            continue;
        };
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        let rows = lines.len().saturating_sub(1);
        let mut chosen: Vec<usize> = if sensor.is_reference {
            window_end_rows(&lines, window_len, &mut rng)
        } else {
            Vec::new()
        };
        let wanted = chosen.len() + GROSS_ERRORS_PER_SENSOR.min(rows);
        while chosen.len() < wanted.min(rows) {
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
                sensor: name.to_owned(),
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
