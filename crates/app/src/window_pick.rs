//! Picking manual windows on the track plot. A drag starts where the button went
//! down (not where egui recognised the drag, a few pixels on), belongs to the target
//! whose reference track is under the press, and snaps to that track's reference
//! points: the rubber band shows the window the analysis will fit, with its start,
//! end and point count. Pressing on a manual window's edge moves that edge instead.

use std::fmt::Write as _;

use egui::Color32;
use egui_plot::{PlotPoint, PlotPoints, PlotUi, Polygon, Text};

use crate::palette;
use boresight_core::ManualSpan;
use boresight_core::trial::Series;

/// How close to a window's edge (screen points) a press grabs the edge.
const EDGE_GRAB_POINTS: f32 = 6.0;

/// A drag under way on the track plot.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Pick {
    /// A new window of `target`, from the press time to the pointer.
    New {
        target: String,
        t_press: f64,
        t_now: f64,
    },
    /// Moving one edge of the manual span at `index`.
    Edge {
        index: usize,
        moving_start: bool,
        t_now: f64,
    },
}

impl Pick {
    pub fn follow(&mut self, t: f64) {
        match self {
            Pick::New { t_now, .. } | Pick::Edge { t_now, .. } => *t_now = t,
        }
    }

    /// The span the drag asks for now, before snapping.
    #[must_use]
    pub fn span(&self, spans: &[ManualSpan]) -> Option<ManualSpan> {
        match self {
            Pick::New {
                target,
                t_press,
                t_now,
            } => Some(ManualSpan {
                target: target.clone(),
                t0: t_press.min(*t_now),
                t1: t_press.max(*t_now),
            }),
            Pick::Edge {
                index,
                moving_start,
                t_now,
            } => {
                let span = spans.get(*index)?;
                let (a, b) = if *moving_start {
                    (*t_now, span.t1)
                } else {
                    (span.t0, *t_now)
                };
                Some(ManualSpan {
                    target: span.target.clone(),
                    t0: a.min(b),
                    t1: a.max(b),
                })
            }
        }
    }
}

/// A span snapped to the reference points it holds.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Snapped {
    /// The span from the first to the last reference point inside.
    pub span: ManualSpan,
    pub points: usize,
}

/// `span` shrunk to the first and last reference point of `series` inside it; `None`
/// when it holds none.
#[must_use]
pub(crate) fn snap(series: &Series, span: &ManualSpan) -> Option<Snapped> {
    let range = series.index_range(span.t0, span.t1);
    if range.is_empty() {
        return None;
    }
    Some(Snapped {
        span: ManualSpan {
            target: span.target.clone(),
            t0: series.samples[range.start].time_s,
            t1: series.samples[range.end - 1].time_s,
        },
        points: range.len(),
    })
}

/// The manual span whose edge is within grab distance of `press_x` (screen), and
/// whether it is the start edge.
#[must_use]
pub(crate) fn edge_under(
    spans: &[ManualSpan],
    shown: impl Fn(&str) -> bool,
    press_x: f32,
    x_of: impl Fn(f64) -> f32,
) -> Option<(usize, bool)> {
    spans
        .iter()
        .enumerate()
        .filter(|(_, span)| shown(&span.target))
        .flat_map(|(i, span)| [(i, true, span.t0), (i, false, span.t1)])
        .map(|(i, start, t)| (i, start, (x_of(t) - press_x).abs()))
        .filter(|(_, _, distance)| *distance <= EDGE_GRAB_POINTS)
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(i, start, _)| (i, start))
}

/// The lowest and highest plotted value of the reference points `first..=last`, padded
/// so a flat track still gets a visible box.
#[must_use]
pub(crate) fn track_box(
    series: &Series,
    first: usize,
    last: usize,
    value: impl Fn(&boresight_core::trial::Sample) -> f64,
) -> Option<(f64, f64)> {
    let (lo, hi) = series
        .samples
        .get(first..=last)?
        .iter()
        .map(value)
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return None;
    }
    let pad = ((hi - lo) * 0.15).max(hi.abs().max(1.0) * 1e-4);
    Some((lo - pad, hi + pad))
}

/// A filled box over [t0, t1] x [lo, hi], outlined in `stroke`.
pub(crate) fn shade_box(
    plot_ui: &mut PlotUi<'_>,
    (t0, t1): (f64, f64),
    (lo, hi): (f64, f64),
    fill: Color32,
    stroke: Color32,
) {
    let corners = vec![[t0, lo], [t1, lo], [t1, hi], [t0, hi]];
    plot_ui.polygon(
        Polygon::new("", PlotPoints::from(corners))
            .fill_color(fill)
            .stroke(egui::Stroke::new(1.0, stroke))
            .allow_hover(false),
    );
}

/// The rubber band of a drag: the snapped window over its target's track, and what
/// it holds. Too few points for the order is said in the error colour.
pub(crate) fn draw_band(
    plot_ui: &mut PlotUi<'_>,
    series: &Series,
    snapped: &Snapped,
    needed: usize,
    value: impl Fn(&boresight_core::trial::Sample) -> f64,
) {
    let range = series.index_range(snapped.span.t0, snapped.span.t1);
    let Some((lo, hi)) = track_box(series, range.start, range.end.saturating_sub(1), value) else {
        return;
    };
    let enough = snapped.points >= needed;
    let colour = if enough { palette::SELECTED } else { palette::ERROR };
    shade_box(
        plot_ui,
        (snapped.span.t0, snapped.span.t1),
        (lo, hi),
        colour.gamma_multiply(0.25),
        colour,
    );
    let mut text = format!(
        "{}: {} – {} s, {} points",
        snapped.span.target,
        seconds(snapped.span.t0),
        seconds(snapped.span.t1),
        snapped.points
    );
    if !enough {
        let _ = write!(text, " (needs {needed})");
    }
    plot_ui.text(
        Text::new(
            "",
            PlotPoint::new(snapped.span.t0, hi),
            egui::RichText::new(text).strong(),
        )
        .color(colour)
        .anchor(egui::Align2::LEFT_BOTTOM),
    );
}

/// The order the analysis numbers manual windows in (target, then time), which the
/// side panel lists them in.
#[must_use]
pub(crate) fn span_order(
    a: &boresight_core::ManualSpan,
    b: &boresight_core::ManualSpan,
) -> std::cmp::Ordering {
    a.target
        .cmp(&b.target)
        .then(a.t0.total_cmp(&b.t0))
        .then(a.t1.total_cmp(&b.t1))
}

/// A time as the side panel lists it (two decimals).
#[must_use]
pub fn seconds(t: f64) -> String {
    format!("{t:.2}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use boresight_core::trial::Sample;

    fn series(times: &[f64]) -> Series {
        Series {
            sensor: "ref".into(),
            target: "T1".into(),
            samples: times
                .iter()
                .map(|&t| Sample {
                    time_s: t,
                    range_m: 1000.0 + t,
                    azimuth_rad: 0.1,
                    elevation_rad: 0.01,
                    range_rate_mps: f64::NAN,
                })
                .collect(),
        }
    }

    #[test]
    fn a_span_snaps_to_the_first_and_last_reference_point_inside() {
        let s = series(&[0.0, 1.0, 2.0, 3.0, 4.0]);
        let span = ManualSpan {
            target: "T1".into(),
            t0: 0.4,
            t1: 3.0,
        };
        let snapped = snap(&s, &span).expect("points inside");
        assert_eq!((snapped.span.t0, snapped.span.t1, snapped.points), (1.0, 3.0, 3));
        let empty = ManualSpan {
            target: "T1".into(),
            t0: 1.2,
            t1: 1.8,
        };
        assert_eq!(snap(&s, &empty), None);
    }

    #[test]
    fn a_press_near_an_edge_grabs_the_nearest_edge_of_a_shown_window() {
        let spans = vec![
            ManualSpan {
                target: "T1".into(),
                t0: 10.0,
                t1: 20.0,
            },
            ManualSpan {
                target: "T2".into(),
                t0: 21.0,
                t1: 30.0,
            },
        ];
        let x_of = |t: f64| (t * 10.0) as f32;
        assert_eq!(edge_under(&spans, |_| true, 203.0, x_of), Some((0, false)));
        assert_eq!(edge_under(&spans, |_| true, 208.0, x_of), Some((1, true)));
        assert_eq!(edge_under(&spans, |t| t == "T1", 208.0, x_of), None);
        assert_eq!(edge_under(&spans, |_| true, 150.0, x_of), None);
        let pick = Pick::Edge {
            index: 0,
            moving_start: true,
            t_now: 25.0,
        };
        let moved = pick.span(&spans).expect("span");
        assert_eq!(
            (moved.t0, moved.t1),
            (20.0, 25.0),
            "an edge dragged past the other"
        );
    }
}
