//! What the windows leave out (the product's own count, beside method §3). A window
//! covers a sensor's measurements of its target from its first reference point to its
//! last, so a measurement that falls between one window's last point and the next
//! one's first, in a skipped window, or outside the reference's track of that target is
//! in no residual. The summary and the report count them per sensor, so that a gap in
//! the data is never mistaken for a sensor that was not there.

use std::collections::BTreeMap;

use crate::geometry::CorrectedTrial;
use crate::report::Report;

/// One sensor's measurements in no window, by why.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LeftOut {
    pub sensor: String,
    /// Measurements of targets the reference has windows for.
    pub measurements: usize,
    /// Between two consecutive windows of their target.
    pub between_windows: usize,
    /// Inside a window the tiling skipped (too few reference points).
    pub in_skipped: usize,
    /// Before the first or after the last window of their target.
    pub outside_reference: usize,
}

impl LeftOut {
    #[must_use]
    pub fn total(&self) -> usize {
        self.between_windows + self.in_skipped + self.outside_reference
    }
}

/// Per sensor other than the reference with results rows, in the report's order: its
/// measurements of targets the reference has windows for that no window covers.
/// Sensors with none left out are not listed.
#[must_use]
pub fn left_out(corrected: &CorrectedTrial, report: &Report) -> Vec<LeftOut> {
    // Each target's window spans in time order.
    let mut spans: BTreeMap<&str, Vec<(f64, f64)>> = BTreeMap::new();
    for w in &report.windows {
        spans
            .entry(w.window.target.as_str())
            .or_default()
            .push((w.window.t_start, w.window.t_end));
    }
    for list in spans.values_mut() {
        list.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let mut out = Vec::new();
    for sensor in report.sensors.iter().skip(1) {
        let mut count = LeftOut {
            sensor: sensor.sensor.clone(),
            ..LeftOut::default()
        };
        for series in corrected.series().iter().filter(|s| s.sensor == sensor.sensor) {
            let Some(windows) = spans.get(series.target.as_str()) else {
                continue;
            };
            let (Some(first), Some(last)) = (windows.first(), windows.last()) else {
                continue;
            };
            let latest_end = windows.iter().map(|w| w.1).fold(f64::NEG_INFINITY, f64::max);
            for sample in &series.samples {
                let t = sample.time_s;
                count.measurements += 1;
                // Windows may overlap when picked by hand: the last one starting at or
                // before t, or any earlier one reaching t, covers it.
                let starts = windows.partition_point(|w| w.0 <= t);
                if windows[..starts].iter().rev().any(|w| w.1 >= t) {
                    continue;
                }
                if t < first.0 || t > latest_end.max(last.1) {
                    count.outside_reference += 1;
                } else if report
                    .skipped
                    .iter()
                    .any(|s| s.target == series.target && s.t_start <= t && t <= s.t_end)
                {
                    count.in_skipped += 1;
                } else {
                    count.between_windows += 1;
                }
            }
        }
        if count.total() > 0 {
            out.push(count);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::Settings;
    use crate::trial::{Sample, Series, Trial};

    fn series(sensor: &str, times: impl Iterator<Item = f64>) -> Series {
        Series {
            sensor: sensor.into(),
            target: "T1".into(),
            samples: times
                .map(|t| Sample {
                    time_s: t,
                    range_m: 10_000.0 + 50.0 * t,
                    azimuth_rad: 0.3 + 0.001 * t,
                    elevation_rad: 0.05,
                    range_rate_mps: f64::NAN,
                })
                .collect(),
        }
    }

    #[test]
    fn a_faster_sensor_loses_the_rows_between_tiled_windows() {
        // The reference every 1 s (t = 0 … 79: two windows of 40, 0–39 and 40–79), the
        // sensor every 0.25 s from 0 to 80: the three rows in (39, 40) and the four
        // after 79 are in no window.
        let trial = Trial {
            series: vec![
                series("fcr", (0..80).map(f64::from)),
                series("srch", (0..=320).map(|i| 0.25 * f64::from(i))),
            ],
            ..Trial::default()
        };
        let corrected = crate::correct_trial(trial);
        let settings = Settings {
            reference: Some("fcr".into()),
            order: 2,
            ..Settings::default()
        };
        let report = crate::analyze(&corrected, &settings).unwrap();
        assert_eq!(report.windows.len(), 2);
        let counts = left_out(&corrected, &report);
        assert_eq!(
            counts,
            vec![LeftOut {
                sensor: "srch".into(),
                measurements: 321,
                between_windows: 3,
                in_skipped: 0,
                outside_reference: 4,
            }]
        );
    }
}
