//! method §3: the reference sensor, and its windows: tiling with gaps and remainders,
//! or the user's manual spans, numbered in the method's order.

use crate::error::AnalysisError;
use crate::geometry::CorrectedTrial;
use crate::settings::{ManualSpan, Settings, WindowMode};
use crate::stats::median;
use crate::trial::Series;

/// A run of consecutive reference measurements of one target.
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    /// 1-based number among the windows in use (method §3 order).
    pub number: usize,
    pub target: String,
    /// Inclusive index range into the reference's corrected series for the target.
    pub first: usize,
    pub last: usize,
    pub t_start: f64,
    pub t_end: f64,
}

impl Window {
    /// Number of reference points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.last - self.first + 1
    }

    /// Never true: a window has at least one point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// A window the tiling could not use, with the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct SkippedWindow {
    pub target: String,
    pub t_start: f64,
    pub t_end: f64,
    pub points: usize,
    pub reason: String,
}

/// The windows in use and the ones skipped.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct WindowPlan {
    pub windows: Vec<Window>,
    pub skipped: Vec<SkippedWindow>,
}

/// method §3: cuts a time series at gaps (> 5 × median step) into segments,
/// returned as inclusive index ranges.
#[must_use]
pub(crate) fn segments(times: &[f64]) -> Vec<(usize, usize)> {
    if times.is_empty() {
        return Vec::new();
    }
    let mut steps: Vec<f64> = times.windows(2).map(|p| p[1] - p[0]).collect();
    let Some(median_step) = median(&mut steps) else {
        return vec![(0, 0)];
    };
    let limit = 5.0 * median_step;
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..times.len() {
        if times[i] - times[i - 1] > limit {
            out.push((start, i - 1));
            start = i;
        }
    }
    out.push((start, times.len() - 1));
    out
}

/// method §3 tiling of one reference series. Returns windows (numbers unset, 0) and skips.
#[must_use]
pub(crate) fn tile_series(series: &Series, window_len: usize, order: usize) -> WindowPlan {
    let times: Vec<f64> = series.samples.iter().map(|s| s.time_s).collect();
    let needed = order + 2;
    let mut plan = WindowPlan::default();
    let consider = |first: usize, last: usize, plan: &mut WindowPlan, why: &str| {
        let points = last - first + 1;
        if points >= needed {
            plan.windows.push(Window {
                number: 0,
                target: series.target.clone(),
                first,
                last,
                t_start: times[first],
                t_end: times[last],
            });
        } else {
            plan.skipped.push(SkippedWindow {
                target: series.target.clone(),
                t_start: times[first],
                t_end: times[last],
                points,
                reason: format!("{why}: {points} points, order {order} needs at least {needed}"),
            });
        }
    };
    for (seg_first, seg_last) in segments(&times) {
        let m = seg_last - seg_first + 1;
        let k = m / window_len;
        if k == 0 {
            consider(
                seg_first,
                seg_last,
                &mut plan,
                "segment shorter than the window length",
            );
            continue;
        }
        for j in 0..k {
            let first = seg_first + j * window_len;
            let last = if j + 1 == k {
                seg_last
            } else {
                first + window_len - 1
            };
            consider(first, last, &mut plan, "window too short");
        }
    }
    plan
}

/// method §3 manual window: every reference point of the target with t0 <= t <= t1.
///
/// # Errors
/// Reversed span, or fewer than L + 2 points.
pub(crate) fn manual_window(
    series: &Series,
    span: &ManualSpan,
    order: usize,
) -> Result<Window, AnalysisError> {
    if span.t0 > span.t1 || span.t0.is_nan() || span.t1.is_nan() {
        return Err(AnalysisError::ManualWindowReversed {
            target: span.target.clone(),
            t0: span.t0,
            t1: span.t1,
        });
    }
    let range = series.index_range(span.t0, span.t1);
    let needed = order + 2;
    if range.len() < needed {
        return Err(AnalysisError::ManualWindowTooSmall {
            target: span.target.clone(),
            t0: span.t0,
            t1: span.t1,
            points: range.len(),
            order,
            needed,
        });
    }
    Ok(Window {
        number: 0,
        target: series.target.clone(),
        first: range.start,
        last: range.end - 1,
        t_start: series.samples[range.start].time_s,
        t_end: series.samples[range.end - 1].time_s,
    })
}

/// Numbers windows 1, 2, … by target (byte-wise), then time (method §3).
pub(crate) fn number_windows(windows: &mut [Window]) {
    windows.sort_by(|a, b| {
        a.target
            .cmp(&b.target)
            .then(a.t_start.total_cmp(&b.t_start))
            .then(a.t_end.total_cmp(&b.t_end))
    });
    for (i, w) in windows.iter_mut().enumerate() {
        w.number = i + 1;
    }
}

/// Sensor names with the reference first, the rest in byte-wise order.
#[must_use]
pub(crate) fn reference_first<'a>(reference: &'a str, sensors: &[&'a str]) -> Vec<&'a str> {
    let mut out = vec![reference];
    out.extend(sensors.iter().copied().filter(|s| *s != reference));
    out
}

/// The reference sensor the settings name, or the method §3 default.
///
/// # Errors
/// An unknown or partial (method §12) sensor named, an empty trial, or no complete sensor.
pub(crate) fn choose_reference(
    corrected: &CorrectedTrial,
    settings: &Settings,
) -> Result<String, AnalysisError> {
    let trial = &corrected.trial;
    match &settings.reference {
        Some(name) => {
            if trial.measurement_count(name) == 0 {
                Err(AnalysisError::UnknownReference {
                    name: name.clone(),
                    known: trial.sensors().join(", "),
                })
            } else if let Some(coverage) = trial.coverage(name) {
                Err(AnalysisError::PartialReference {
                    name: name.clone(),
                    first_incomplete: coverage.first_incomplete.clone(),
                })
            } else {
                Ok(name.clone())
            }
        }
        None if trial.series.is_empty() => Err(AnalysisError::EmptyTrial),
        None => trial
            .default_reference()
            .map(str::to_owned)
            .ok_or_else(|| AnalysisError::NoCompleteSensor {
                partial: trial.partial.keys().cloned().collect::<Vec<_>>().join(", "),
            }),
    }
}

/// method §3: the windows in use, numbered, and the skipped ones.
///
/// # Errors
/// Bad settings, an unknown target, a manual window too small, or no usable window.
pub(crate) fn plan_windows(
    corrected: &CorrectedTrial,
    reference: &str,
    settings: &Settings,
) -> Result<WindowPlan, AnalysisError> {
    settings.check()?;
    let mut plan = WindowPlan::default();
    match &settings.windows {
        WindowMode::Tiled => {
            for series in corrected.series().iter().filter(|s| s.sensor == reference) {
                let tiled = tile_series(series, settings.window_len, settings.order);
                plan.windows.extend(tiled.windows);
                plan.skipped.extend(tiled.skipped);
            }
        }
        WindowMode::Manual(spans) => {
            for span in spans {
                let series = corrected.series_of(reference, &span.target).ok_or_else(|| {
                    AnalysisError::UnknownTarget {
                        reference: reference.to_owned(),
                        target: span.target.clone(),
                    }
                })?;
                plan.windows.push(manual_window(series, span, settings.order)?);
            }
        }
    }
    if plan.windows.is_empty() {
        let why = match (&settings.windows, plan.skipped.first()) {
            (WindowMode::Manual(_), _) => {
                "no manual window given: add one (type its span, or drag across the track plot)".to_owned()
            }
            (WindowMode::Tiled, Some(first)) => format!(
                "all {} candidate windows were skipped (first: target `{}`, {})",
                plan.skipped.len(),
                first.target,
                first.reason
            ),
            (WindowMode::Tiled, None) => format!("reference `{reference}` has no measurements"),
        };
        return Err(AnalysisError::NoUsableWindow { why });
    }
    number_windows(&mut plan.windows);
    Ok(plan)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trial::Sample;

    fn series(times: &[f64]) -> Series {
        Series {
            sensor: "ref".into(),
            target: "1".into(),
            samples: times
                .iter()
                .map(|&time_s| Sample {
                    time_s,
                    range_m: 1.0,
                    azimuth_rad: 0.0,
                    elevation_rad: 0.0,
                    range_rate_mps: f64::NAN,
                })
                .collect(),
        }
    }

    #[test]
    fn gaps_cut_segments_only_beyond_five_median_steps() {
        // Steps 1,1,1,5,1,1,6: median 1; 5 is not > 5, 6 is.
        let times = [0.0, 1.0, 2.0, 3.0, 8.0, 9.0, 10.0, 16.0];
        assert_eq!(segments(&times), vec![(0, 6), (7, 7)]);
    }

    #[test]
    fn tiling_gives_remainder_to_the_last_window() {
        let times: Vec<f64> = (0..100).map(f64::from).collect();
        let plan = tile_series(&series(&times), 40, 7);
        let sizes: Vec<usize> = plan.windows.iter().map(Window::len).collect();
        assert_eq!(sizes, vec![40, 60]);
        assert!(plan.skipped.is_empty());
    }

    #[test]
    fn short_segments_form_one_window_or_are_skipped() {
        // Segment of 12 points (>= L + 2 = 9) and one of 5 (skipped).
        let mut times: Vec<f64> = (0..12).map(f64::from).collect();
        times.extend((0..5).map(|i| 100.0 + f64::from(i)));
        let plan = tile_series(&series(&times), 40, 7);
        assert_eq!(plan.windows.len(), 1);
        assert_eq!(plan.windows[0].len(), 12);
        assert_eq!(plan.skipped.len(), 1);
        assert_eq!(plan.skipped[0].points, 5);
    }

    #[test]
    fn manual_window_is_inclusive_and_checked() {
        let times: Vec<f64> = (0..20).map(f64::from).collect();
        let s = series(&times);
        let w = manual_window(
            &s,
            &ManualSpan {
                target: "1".into(),
                t0: 2.0,
                t1: 11.0,
            },
            7,
        )
        .unwrap();
        assert_eq!((w.first, w.last, w.len()), (2, 11, 10));
        let err = manual_window(
            &s,
            &ManualSpan {
                target: "1".into(),
                t0: 2.0,
                t1: 9.0,
            },
            7,
        )
        .unwrap_err();
        assert!(matches!(
            err,
            AnalysisError::ManualWindowTooSmall {
                points: 8,
                needed: 9,
                ..
            }
        ));
    }
}
