//! The plot views: tracks with fits and windows, residuals, histograms, K-S, plan.
//! They draw what the analysis returns (pooled residuals, the K-S gap, histograms,
//! window biases) and compute no statistic of their own.

use std::fmt::Write as _;

use egui::Color32;
use egui_plot::{
    Bar, BarChart, GridInput, GridMark, HLine, Legend, Line, Plot, PlotPoint, PlotPoints, Points, Polygon,
    Text, VLine,
};

use super::decimate::Decimated;
use super::density;
use super::job::{INLINE_MEASUREMENTS, Job, drop_off_thread};
use super::palette;
use super::settings::{AngleUnit, UiSettings};
use super::window_pick;
use boresight_core::distributions::normal_cdf;
use boresight_core::geodesy::GeographicPlan;
use boresight_core::geometry::{cartesian_from_polar, wrap_to_tau};
use boresight_core::report::WindowBias;
use boresight_core::residuals::SensorResiduals;
use boresight_core::stats::{Histogram, ks_gap, ks_test, normalised_sorted, summarize};
use boresight_core::window_analysis::WindowAnalysis;
use boresight_core::{CorrectedTrial, Parameter, Report};

/// Grid lines at 1-2-5 steps, the labelled ones at least 62 points apart (egui_plot
/// hides x labels closer than 60), so that a narrow plot still gets several readable
/// tick labels: egui_plot's default base-10 steps leave one label, "0", on a histogram
/// a third of the window wide.
#[must_use]
#[allow(clippy::needless_pass_by_value)] // egui_plot's grid spacers take GridInput by value
pub fn nice_grid(input: GridInput) -> Vec<GridMark> {
    // base_step_size is the data span of egui_plot's smallest grid spacing (8 points).
    let per_point = input.base_step_size / 8.0;
    let labelled = nice_step_at_least(LABEL_SPACING_POINTS * per_point);
    let steps = [labelled / 10.0, labelled / 2.0, labelled];
    let (lo, hi) = input.bounds;
    let mut marks = Vec::new();
    if !(lo.is_finite() && hi.is_finite() && labelled > 0.0) || (hi - lo) / steps[0] > 10_000.0 {
        return marks;
    }
    let first = (lo / steps[0]).ceil() as i64;
    let last = (hi / steps[0]).floor() as i64;
    for k in first..=last {
        let value = k as f64 * steps[0];
        // The largest step this value is a multiple of sets its line's weight.
        let step_size = if k % 10 == 0 {
            labelled
        } else if k % 5 == 0 {
            steps[1]
        } else {
            steps[0]
        };
        marks.push(GridMark { value, step_size });
    }
    marks
}

const LABEL_SPACING_POINTS: f64 = 62.0;

/// A tick label with as many decimals as its step needs (0.05 → 2, 2.5 → 1, 20 → 0):
/// egui_plot's default rounds the step's logarithm and so prints 0.05 steps as
/// "0.0, 0.1, 0.1".
#[must_use]
pub fn tick_label(mark: GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let decimals = (0..=9)
        .find(|&d| {
            let scaled = mark.step_size * 10f64.powi(d);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(9) as usize;
    // -0.0 would print as "-0".
    let value = if mark.value.abs() < mark.step_size * 1e-9 {
        0.0
    } else {
        mark.value
    };
    format!("{value:.decimals$}")
}

/// The smallest of 1, 2, 5 × 10^k that is at least `minimum`.
fn nice_step_at_least(minimum: f64) -> f64 {
    if !(minimum > 0.0) || !minimum.is_finite() {
        return 0.0;
    }
    let decade = 10f64.powf(minimum.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|step| *step >= minimum)
        .unwrap_or(10.0 * decade)
}

/// One colour per sensor, kept by its name from trial to trial: each name has a
/// preferred palette slot (from a hash of the name), and a name whose slot another
/// sensor of the trial took first (in name order) takes the next free one. The names
/// are gathered once per plot: gathering them for each of a day's thousands of tracks
/// was most of a frame.
pub struct SensorColours<'a>(Vec<(&'a str, usize)>);

impl<'a> SensorColours<'a> {
    #[must_use]
    pub fn of(corrected: &'a CorrectedTrial) -> Self {
        Self::for_names(corrected.trial.sensors())
    }

    /// The colours of these sensor names (all of a trial's, in name order).
    #[must_use]
    pub fn for_names(names: Vec<&'a str>) -> Self {
        let slots = palette::SENSORS.len();
        let mut taken = vec![false; slots];
        let assigned = names
            .into_iter()
            .map(|name| {
                let preferred = name_slot(name, slots);
                let slot = (0..slots)
                    .map(|k| (preferred + k) % slots)
                    .find(|&s| !taken[s])
                    .unwrap_or(preferred);
                taken[slot] = true;
                (name, slot)
            })
            .collect();
        SensorColours(assigned)
    }

    #[must_use]
    pub fn colour(&self, sensor: &str) -> Color32 {
        let slot = self
            .0
            .iter()
            .find(|(s, _)| *s == sensor)
            .map_or_else(|| name_slot(sensor, palette::SENSORS.len()), |(_, slot)| *slot);
        palette::SENSORS[slot]
    }
}

/// A name's preferred palette slot: FNV-1a of its bytes (the same on every run).
fn name_slot(name: &str, slots: usize) -> usize {
    let hash = name.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    (hash % slots as u64) as usize
}

#[cfg(test)]
mod colour_tests {
    use super::*;

    #[test]
    fn a_sensor_keeps_its_colour_in_another_trial_and_no_two_share_one() {
        let one = SensorColours::for_names(vec!["eo", "fcr", "srch", "surv"]);
        let other = SensorColours::for_names(vec!["fcr", "nav", "srch"]);
        let colours: Vec<Color32> = ["eo", "fcr", "srch", "surv"]
            .iter()
            .map(|s| one.colour(s))
            .collect();
        for (i, a) in colours.iter().enumerate() {
            assert!(colours[i + 1..].iter().all(|b| b != a), "{colours:?}");
        }
        // Kept by name unless another name of the trial took the slot first.
        for name in ["fcr", "srch"] {
            let preferred = palette::SENSORS[name_slot(name, palette::SENSORS.len())];
            if one.colour(name) == preferred && other.colour(name) == preferred {
                continue;
            }
            panic!(
                "{name} moved: {:?} then {:?}",
                one.colour(name),
                other.colour(name)
            );
        }
    }
}

fn parameter_of(index: usize) -> Parameter {
    Parameter::ALL[index.min(2)]
}

/// A measured or fitted value as plotted: m, or angles in the chosen unit.
fn shown(p: Parameter, value_si: f64, unit: AngleUnit) -> f64 {
    match p {
        Parameter::Range => value_si,
        Parameter::Azimuth | Parameter::Elevation => unit.from_degrees(value_si.to_degrees()),
    }
}

fn axis_label(p: Parameter, unit: AngleUnit) -> String {
    match p {
        Parameter::Range => "range (m)".into(),
        Parameter::Azimuth => format!("azimuth ({})", unit.label()),
        Parameter::Elevation => format!("elevation ({})", unit.label()),
    }
}

/// The x span and pixel columns to decimate to: the plot's bounds, or the points'
/// extent before the plot has bounds.
fn view_of(plot_ui: &egui_plot::PlotUi<'_>, points: &[[f64; 2]]) -> (f64, f64, usize) {
    let bounds = plot_ui.plot_bounds();
    let columns = plot_ui.response().rect.width().max(1.0) as usize;
    let (lo, hi) = (bounds.min()[0], bounds.max()[0]);
    if lo.is_finite() && hi.is_finite() && hi > lo {
        (lo, hi, columns)
    } else {
        (
            points.first().map_or(0.0, |p| p[0]),
            points.last().map_or(1.0, |p| p[0]),
            columns,
        )
    }
}

fn track_value(p: Parameter, s: &boresight_core::trial::Sample, unit: AngleUnit) -> f64 {
    match p {
        Parameter::Range => s.range_m,
        Parameter::Azimuth => shown(p, wrap_to_tau(s.azimuth_rad), unit),
        Parameter::Elevation => shown(p, s.elevation_rad, unit),
    }
}

/// The target of the measurement of `sensor` at (t, y), for the hover label.
fn target_at(
    corrected: &CorrectedTrial,
    sensor: &str,
    t: f64,
    y: f64,
    p: Parameter,
    unit: AngleUnit,
) -> Option<String> {
    corrected
        .series()
        .iter()
        .filter(|s| s.sensor == sensor)
        .filter_map(|s| {
            let i = s.samples.partition_point(|m| m.time_s < t);
            let m = s.samples.get(i).filter(|m| m.time_s == t)?;
            Some(((track_value(p, m, unit) - y).abs(), s.target.clone()))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, target)| target)
}

/// Excluded measurements where a view draws them, each with why it was excluded.
type ExcludedPoints = Vec<([f64; 2], String)>;

/// The legend entry of the measurements robust statistics excluded.
const EXCLUDED_POINTS: &str = "excluded (outliers)";

/// Why an excluded measurement was excluded: its score and the parameter that gave it.
fn exclusion_text(e: &boresight_core::robust::Exclusion) -> String {
    format!(
        "excluded: {} {}, window {}, t = {:.3} s\nscore {:.2} in {} (above 1: more than 5 x 1.4826 x MAD from the median)",
        e.sensor, e.target, e.window, e.time_s, e.score, e.parameter
    )
}

/// The reason of the excluded point nearest (t, y) among `points`.
fn why_excluded(points: &[([f64; 2], String)], t: f64, y: f64) -> String {
    points
        .iter()
        .min_by(|a, b| {
            let d = |p: &[f64; 2]| ((p[0] - t).abs(), (p[1] - y).abs());
            d(&a.0).partial_cmp(&d(&b.0)).unwrap_or(std::cmp::Ordering::Equal)
        })
        .map_or_else(String::new, |(_, why)| why.clone())
}

/// The measurements robust statistics excluded, where the track view draws them, with
/// why each was excluded (the shown target only, when one is chosen).
fn excluded_track_points(
    corrected: &CorrectedTrial,
    report: Option<&Report>,
    settings: &UiSettings,
    p: Parameter,
    unit: AngleUnit,
) -> ExcludedPoints {
    let Some(robust) = report.and_then(|r| r.robust.as_ref()) else {
        return Vec::new();
    };
    robust
        .exclusions
        .iter()
        .filter(|e| settings.target_filter.as_deref().is_none_or(|t| t == e.target))
        .filter_map(|e| {
            let series = corrected.series_of(&e.sensor, &e.target)?;
            let i = series.samples.partition_point(|m| m.time_s < e.time_s);
            let m = series.samples.get(i).filter(|m| m.time_s == e.time_s)?;
            let y = track_value(p, m, unit);
            (!y.is_nan()).then(|| ([e.time_s, y], exclusion_text(e)))
        })
        .collect()
}

/// The track view's points, built once per trial, parameter and unit rather than
/// on every frame (a million points take tens of milliseconds to gather).
pub struct TrackPoints {
    trial: std::sync::Weak<CorrectedTrial>,
    parameter: Parameter,
    unit: AngleUnit,
    /// (sensor, target, [time, value]) per series, in trial order, with its last
    /// decimation.
    series: Vec<(String, String, Vec<[f64; 2]>, Decimated)>,
}

impl TrackPoints {
    fn for_trial(corrected: &std::sync::Arc<CorrectedTrial>, parameter: Parameter, unit: AngleUnit) -> Self {
        TrackPoints {
            trial: std::sync::Arc::downgrade(corrected),
            parameter,
            unit,
            // method §12: a sensor's rows without this parameter are not drawn, and a
            // sensor that never measures it has no series here.
            series: corrected
                .series()
                .iter()
                .map(|s| {
                    let points: Vec<[f64; 2]> = s
                        .samples
                        .iter()
                        .map(|m| [m.time_s, track_value(parameter, m, unit)])
                        .filter(|p| !p[1].is_nan())
                        .collect();
                    (s.sensor.clone(), s.target.clone(), points, Decimated::default())
                })
                .filter(|(_, _, points, _)| !points.is_empty())
                .collect(),
        }
    }

    fn is_for(
        &self,
        corrected: &std::sync::Arc<CorrectedTrial>,
        parameter: Parameter,
        unit: AngleUnit,
    ) -> bool {
        self.parameter == parameter
            && self.unit == unit
            && std::ptr::eq(self.trial.as_ptr(), std::sync::Arc::as_ptr(corrected))
    }
}

/// The track view's points for the trial, parameter and unit shown, gathered on a
/// thread for a large trial (1.1 M points took 76 ms, a frame and a half).
#[derive(Default)]
pub struct TrackCache {
    shown: Option<TrackPoints>,
    building: Option<Job<(usize, Parameter, AngleUnit), TrackPoints>>,
}

impl TrackCache {
    /// True while the points are gathered on a thread.
    #[must_use]
    pub fn is_building(&self) -> bool {
        self.building.as_ref().is_some_and(Job::is_running)
    }

    fn get(
        &mut self,
        ctx: &egui::Context,
        corrected: &std::sync::Arc<CorrectedTrial>,
        parameter: Parameter,
        unit: AngleUnit,
    ) -> Option<&mut TrackPoints> {
        if !self
            .shown
            .as_ref()
            .is_some_and(|t| t.is_for(corrected, parameter, unit))
        {
            let key = (std::sync::Arc::as_ptr(corrected) as usize, parameter, unit);
            if !self.building.as_ref().is_some_and(|job| job.is_for(&key)) {
                let trial = std::sync::Arc::clone(corrected);
                self.building = Some(Job::start(
                    key,
                    corrected.measurement_count() <= INLINE_MEASUREMENTS,
                    Some(ctx),
                    move || TrackPoints::for_trial(&trial, parameter, unit),
                ));
            }
            if let Some((_, Some(points))) = Job::take_ended(&mut self.building) {
                self.shown = Some(points);
            }
        }
        self.shown
            .as_mut()
            .filter(|t| t.is_for(corrected, parameter, unit))
    }
}

/// Markers the track view draws per pixel column at most, over all tracks.
const TRACK_MARKERS_PER_COLUMN: usize = 16;
/// The coarsest decimation the budget may impose, in columns across the plot.
const MIN_TRACK_COLUMNS: usize = 64;

/// An upper bound on the markers [`Decimated::of`] keeps of sorted `points` over
/// [x_lo, x_hi] at `columns`: two per column the track covers, and never more than its
/// points in view (plus the two ends kept outside it).
fn markers_at_most(points: &[[f64; 2]], x_lo: f64, x_hi: f64, columns: usize) -> usize {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return 0;
    };
    if !(x_hi > x_lo) {
        return points.len();
    }
    let start = points.partition_point(|p| p[0] < x_lo);
    let end = points.partition_point(|p| p[0] <= x_hi);
    let covered = (last[0].min(x_hi) - first[0].max(x_lo)).max(0.0) / (x_hi - x_lo);
    let by_columns = 2 * ((covered * columns as f64).ceil() as usize + 1);
    (end - start).min(by_columns) + 2
}

/// Track view: the tracks, the reference fit and its windows; in manual mode a drag
/// adds a window or moves a window's edge (see `window_pick`). Returns the plot's
/// transform, so a caller (or a test) can tell which time a screen point shows.
pub fn tracks_ui(
    ui: &mut egui::Ui,
    corrected: &std::sync::Arc<CorrectedTrial>,
    report: Option<&Report>,
    settings: &mut UiSettings,
    cache: &mut TrackCache,
) -> Option<egui_plot::PlotTransform> {
    let drag_adds = settings.drag_adds_window && settings.manual_windows;
    ui.horizontal(|ui| {
        for (i, p) in Parameter::ALL.iter().enumerate() {
            ui.radio_value(&mut settings.track_parameter, i, p.name());
        }
        ui.separator();
        ui.label(if drag_adds {
            "Drag along a target's track to add a window; drag a window's edge to move it; click a window to select it, Delete removes it."
        } else {
            "Click: select a window · legend: hide a sensor · drag, scroll: pan · Ctrl+scroll: zoom · right-drag: zoom to a box · double-click: reset"
        });
    });
    let p = parameter_of(settings.track_parameter);
    let unit = settings.angle_unit;
    let filter = settings.target_filter.clone();
    let keep = |target: &str| filter.as_deref().is_none_or(|f| f == target);
    let selected = settings.selected_window;
    let y_name = axis_label(p, unit);
    let Some(track_points) = cache.get(ui.ctx(), corrected, p, unit) else {
        gathering_ui(ui, "tracks");
        return None;
    };
    let track_points = track_points.series.as_mut_slice();
    let lookup = std::sync::Arc::clone(corrected);
    let excluded = std::sync::Arc::new(excluded_track_points(corrected, report, settings, p, unit));
    let excluded_hover = std::sync::Arc::clone(&excluded);
    let reference = report
        .map(|r| r.reference.clone())
        .or_else(|| corrected.trial.default_reference().map(str::to_owned))
        .unwrap_or_default();
    let pick_id = egui::Id::unique("tracks-window-pick");
    let mut pick: Option<window_pick::Pick> = ui.data(|d| d.get_temp(pick_id));
    let pointer_screen = ui.input(|i| i.pointer.interact_pos());
    let press_screen = ui.input(|i| i.pointer.press_origin());
    let needed = settings.order + 2;
    let spans = settings.manual_spans.clone();
    let plot = Plot::new("tracks-plot")
        .legend(
            Legend::default()
                .position(egui_plot::Corner::LeftTop)
                .background_alpha(0.85),
        )
        .x_axis_label("time (s)")
        .y_axis_label(y_name.clone())
        .allow_drag(!drag_adds)
        .allow_boxed_zoom(!drag_adds)
        .label_formatter(move |pos| match pos {
            egui_plot::HoverPosition::NearDataPoint {
                plot_name, position, ..
            } if *plot_name == EXCLUDED_POINTS => Some(why_excluded(&excluded_hover, position.x, position.y)),
            egui_plot::HoverPosition::NearDataPoint {
                plot_name, position, ..
            } => {
                let target = target_at(&lookup, plot_name, position.x, position.y, p, unit);
                Some(match target {
                    Some(target) => format!(
                        "sensor {plot_name}\ntarget {target}\nt = {:.3} s\n{y_name} = {:.5}",
                        position.x, position.y
                    ),
                    None => format!(
                        "{plot_name}\nt = {:.3} s\n{y_name} = {:.5}",
                        position.x, position.y
                    ),
                })
            }
            egui_plot::HoverPosition::Elsewhere { position } => Some(format!("t = {:.2} s", position.x)),
        });
    let response = plot.show(ui, |plot_ui| {
        let bounds = plot_ui.plot_bounds();
        let (x_lo, x_hi) = (bounds.min()[0], bounds.max()[0]);
        let columns = plot_ui.response().rect.width().max(1.0);
        let in_view = |w: &&WindowAnalysis| {
            keep(&w.window.target)
                && !(x_hi.is_finite() && (w.window.t_start > x_hi || w.window.t_end < x_lo))
        };
        let visible_windows = report.map_or(0, |r| r.windows.iter().filter(in_view).count());
        // With more than one window per four pixel columns, shading and fits would only
        // paint the plot over: they appear once the user zooms in.
        let shade = visible_windows as f32 <= columns / 4.0;
        // Fit lines share the plot's pixel budget: fewer samples per window when many show.
        let steps = ((2.0 * columns) as usize / visible_windows.max(1)).clamp(2, 60);
        if let Some(report) = report.filter(|_| shade) {
            for w in report.windows.iter().filter(in_view) {
                let Some(series) = corrected.series_of(&report.reference, &w.window.target) else {
                    continue;
                };
                let value = |s: &boresight_core::trial::Sample| track_value(p, s, unit);
                let Some(y_box) = window_pick::track_box(series, w.window.first, w.window.last, value) else {
                    continue;
                };
                let (fill, stroke) = if selected == Some(w.window.number) {
                    (palette::SELECTED.gamma_multiply(0.25), palette::SELECTED)
                } else {
                    (
                        palette::WINDOW.gamma_multiply(0.18),
                        palette::WINDOW.gamma_multiply(0.7),
                    )
                };
                window_pick::shade_box(plot_ui, (w.window.t_start, w.window.t_end), y_box, fill, stroke);
            }
        }
        // Points first, fits on top, so the fitted line stays visible through dense tracks.
        // Many tracks at once (a day of targets, zoomed out) would each get two markers
        // per pixel column: past a budget the columns widen, so a frame draws about as
        // many markers as the plot has pixels across, however many tracks there are.
        let columns = columns as usize;
        let drawn: usize = track_points
            .iter()
            .filter(|(_, t, _, _)| keep(t))
            .map(|(_, _, points, _)| markers_at_most(points, x_lo, x_hi, columns))
            .sum();
        let budget = TRACK_MARKERS_PER_COLUMN * columns;
        let track_columns = if drawn > budget {
            (columns * budget / drawn).max(MIN_TRACK_COLUMNS)
        } else {
            columns
        };
        let colours = SensorColours::of(corrected);
        for (sensor, target, points, kept) in track_points.iter_mut().filter(|(_, t, _, _)| keep(t)) {
            let colour = colours.colour(sensor);
            let (lo, hi, _) = view_of(plot_ui, points);
            let shown_points = kept.of(points, lo, hi, track_columns).to_vec();
            // One legend entry per sensor: items with the same name toggle together.
            plot_ui.points(
                Points::new(sensor.clone(), shown_points)
                    .color(colour)
                    .radius(1.8)
                    .id(("pts", sensor, target)),
            );
        }
        if !excluded.is_empty() {
            let points: Vec<[f64; 2]> = excluded.iter().map(|(point, _)| *point).collect();
            plot_ui.points(
                Points::new(EXCLUDED_POINTS, points)
                    .color(palette::EXCLUDED)
                    .shape(egui_plot::MarkerShape::Cross)
                    .radius(5.0),
            );
        }
        if let Some(report) = report.filter(|_| shade) {
            for w in report.windows.iter().filter(in_view) {
                let mut segment: Vec<[f64; 2]> = Vec::new();
                let mut last_y: Option<f64> = None;
                for k in 0..=steps {
                    let t = w.window.t_start + (w.window.t_end - w.window.t_start) * k as f64 / steps as f64;
                    let y = match p {
                        Parameter::Range => w.fit.range_m.value(t),
                        Parameter::Azimuth => shown(p, wrap_to_tau(w.fit.azimuth_rad.value(t)), unit),
                        Parameter::Elevation => shown(p, w.fit.elevation_rad.value(t), unit),
                    };
                    // A fitted azimuth crossing north is drawn as two pieces, not a jump.
                    if p == Parameter::Azimuth
                        && last_y.is_some_and(|l| (l - y).abs() > unit.from_degrees(180.0))
                    {
                        plot_ui.line(
                            Line::new("reference fit", std::mem::take(&mut segment))
                                .color(palette::FIT)
                                .width(1.2),
                        );
                    }
                    segment.push([t, y]);
                    last_y = Some(y);
                }
                plot_ui.line(Line::new("reference fit", segment).color(palette::FIT).width(1.2));
            }
            if let Some(number) = selected
                && let Some(w) = report
                    .windows
                    .iter()
                    .find(|w| w.window.number == number && keep(&w.window.target))
                && let Some(series) = corrected.series_of(&report.reference, &w.window.target)
            {
                let pts: Vec<[f64; 2]> = series.samples[w.window.first..=w.window.last]
                    .iter()
                    .map(|s| [s.time_s, track_value(p, s, unit)])
                    .collect();
                let top = pts.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max);
                plot_ui.points(
                    Points::new("selected window", pts)
                        .color(palette::SELECTED)
                        .radius(3.0),
                );
                plot_ui.text(
                    Text::new(
                        "",
                        PlotPoint::new(w.window.t_start, top),
                        egui::RichText::new(format!("window {number}")).strong(),
                    )
                    .color(palette::SELECTED)
                    .anchor(egui::Align2::LEFT_BOTTOM),
                );
            }
        }
        // The rubber band of a drag under way, snapped to its target's reference points.
        if let Some(pick) = &mut pick {
            if let Some(at) = pointer_screen {
                pick.follow(plot_ui.plot_from_screen(at).x);
            }
            if let Some(span) = pick.span(&spans)
                && let Some(series) = corrected.series_of(&reference, &span.target)
                && let Some(snapped) = window_pick::snap(series, &span)
            {
                window_pick::draw_band(plot_ui, series, &snapped, needed, |s| track_value(p, s, unit));
            }
        }
        press_screen.map(|at| plot_ui.plot_from_screen(at))
    });
    let press_at = response.inner;
    let plot_response = &response.response;
    let transform = response.transform;
    if drag_adds {
        if plot_response.drag_started()
            && let (Some(press), Some(press_at)) = (press_screen, press_at)
        {
            let edge = window_pick::edge_under(&spans, keep, press.x, |t| transform.position_from_point_x(t));
            pick = match edge {
                Some((index, moving_start)) => Some(window_pick::Pick::Edge {
                    index,
                    moving_start,
                    t_now: press_at.x,
                }),
                None => settings
                    .target_filter
                    .clone()
                    .or_else(|| nearest_target(corrected, report, press_at.x, press_at.y, p, unit))
                    .map(|target| window_pick::Pick::New {
                        target,
                        t_press: press_at.x,
                        t_now: press_at.x,
                    }),
            };
        }
        if plot_response.drag_stopped()
            && let Some(done) = pick.take()
        {
            finish_pick(corrected, &reference, &done, settings);
        }
    } else {
        pick = None;
    }
    ui.data_mut(|d| match &pick {
        Some(pick) => {
            d.insert_temp(pick_id, pick.clone());
        }
        None => d.remove::<window_pick::Pick>(pick_id),
    });
    if plot_response.clicked()
        && let (Some(report), Some(at)) = (report, press_at)
    {
        settings.selected_window = report
            .windows
            .iter()
            .filter(|w| keep(&w.window.target))
            .find(|w| w.window.t_start <= at.x && at.x <= w.window.t_end)
            .map(|w| w.window.number);
    }
    Some(transform)
}

/// Adds the window a drag picked, or moves the edge it dragged, snapped to the
/// reference points; a drag that holds no reference point changes nothing.
fn finish_pick(
    corrected: &CorrectedTrial,
    reference: &str,
    pick: &window_pick::Pick,
    settings: &mut UiSettings,
) {
    let Some(span) = pick.span(&settings.manual_spans) else {
        return;
    };
    let Some(snapped) = corrected
        .series_of(reference, &span.target)
        .and_then(|series| window_pick::snap(series, &span))
    else {
        return;
    };
    match pick {
        window_pick::Pick::New { .. } => settings.manual_spans.push(snapped.span.clone()),
        window_pick::Pick::Edge { index, .. } => {
            if let Some(edited) = settings.manual_spans.get_mut(*index) {
                *edited = snapped.span.clone();
            }
        }
    }
    // The window just picked is the selected one, numbered as the side panel lists it.
    settings.manual_spans.sort_by(window_pick::span_order);
    settings.selected_window = settings
        .manual_spans
        .iter()
        .position(|s| *s == snapped.span)
        .map(|i| i + 1);
}

/// The target whose reference track passes nearest to where the drag started.
fn nearest_target(
    corrected: &CorrectedTrial,
    report: Option<&Report>,
    t: f64,
    y: f64,
    p: Parameter,
    unit: AngleUnit,
) -> Option<String> {
    let reference = report
        .map(|r| r.reference.clone())
        .or_else(|| corrected.trial.default_reference().map(str::to_owned))?;
    corrected
        .series()
        .iter()
        .filter(|s| s.sensor == reference)
        .filter_map(|s| {
            let i = s.samples.partition_point(|m| m.time_s < t);
            let before = i.checked_sub(1).and_then(|k| s.samples.get(k));
            let nearest = [before, s.samples.get(i)]
                .into_iter()
                .flatten()
                .min_by(|a, b| (a.time_s - t).abs().total_cmp(&(b.time_s - t).abs()))?;
            // A track that does not exist near t is not a candidate.
            let span = s.samples.last()?.time_s - s.samples.first()?.time_s;
            ((nearest.time_s - t).abs() <= 0.05 * span.max(1.0))
                .then(|| ((track_value(p, nearest, unit) - y).abs(), s.target.clone()))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, target)| target)
}

/// Picks the sensor the residual views show.
pub fn focus_sensor_ui(ui: &mut egui::Ui, report: &Report, settings: &mut UiSettings) -> String {
    let names: Vec<String> = report.sensors.iter().map(|s| s.sensor.clone()).collect();
    let current = settings
        .focus_sensor
        .clone()
        .filter(|s| names.contains(s))
        .or_else(|| names.get(1).or(names.first()).cloned())
        .unwrap_or_default();
    let mut chosen = current.clone();
    egui::ComboBox::from_label("Sensor")
        .selected_text(&chosen)
        .show_ui(ui, |ui| {
            for name in &names {
                ui.selectable_value(&mut chosen, name.clone(), name);
            }
        });
    settings.focus_sensor = Some(chosen.clone());
    chosen
}

/// The residual view's points sorted by time and each window's calibrated bias, built
/// once per report, sensor, target filter and unit: pooling and sorting a million
/// residuals takes longer than a frame.
pub struct ResidualPoints {
    per_parameter: [Vec<[f64; 2]>; 3],
    /// The sensor's excluded measurements per parameter, with why each was excluded.
    excluded: [std::sync::Arc<ExcludedPoints>; 3],
    /// Each parameter's axis span (the central 99.8 % of its residuals, zero and the
    /// bias), and the residuals beyond it.
    y_range: [Option<(f64, f64)>; 3],
    outliers: [Vec<[f64; 2]>; 3],
    density: [density::DensityView; 3],
    window_biases: Vec<WindowBias>,
    /// The first and last time over all three parameters.
    time_extent: Option<(f64, f64)>,
}

impl ResidualPoints {
    fn build(report: &std::sync::Arc<Report>, key: &ViewKey) -> Self {
        let residuals = report.pooled_residuals(&key.0, key.1.as_deref());
        let per_parameter = Parameter::ALL.map(|p| {
            let scale = key.2.show(p, 1.0);
            let mut points: Vec<[f64; 2]> = residuals
                .time_s
                .iter()
                .zip(residuals.column(p))
                .filter(|(_, v)| !v.is_nan())
                .map(|(&t, &v)| [t, v * scale])
                .collect();
            points.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]));
            points
        });
        let reasons: Vec<(f64, String)> = report
            .robust
            .iter()
            .flat_map(|r| &r.exclusions)
            .filter(|e| e.sensor == key.0 && key.1.as_deref().is_none_or(|t| t == e.target))
            .map(|e| (e.time_s, exclusion_text(e)))
            .collect();
        let excluded = Parameter::ALL.map(|p| {
            let scale = key.2.show(p, 1.0);
            let points: ExcludedPoints = report
                .windows
                .iter()
                .filter(|w| key.1.as_deref().is_none_or(|t| t == w.window.target))
                .flat_map(|w| w.excluded.iter().filter(|s| s.sensor == key.0))
                .flat_map(|set| set.time_s.iter().zip(set.column(p)))
                .filter(|(_, v)| !v.is_nan())
                .map(|(&t, &v)| {
                    let why = reasons
                        .iter()
                        .find(|(time, _)| *time == t)
                        .map(|(_, w)| w.clone());
                    ([t, v * scale], why.unwrap_or_default())
                })
                .collect();
            std::sync::Arc::new(points)
        });
        let time_extent = per_parameter
            .iter()
            .filter_map(|points| Some((points.first()?[0], points.last()?[0])))
            .reduce(|(lo, hi), (a, b)| (lo.min(a), hi.max(b)));
        let y_range = Parameter::ALL.map(|p| {
            let scale = key.2.show(p, 1.0);
            let bias = report
                .stats(&key.0, p)
                .and_then(|s| s.summary)
                .map_or(0.0, |s| s.bias * scale);
            let values: Vec<f64> = per_parameter[p as usize].iter().map(|q| q[1]).collect();
            boresight_core::stats::plot_range(&values, &[0.0, bias])
        });
        let outliers = Parameter::ALL.map(|p| match y_range[p as usize] {
            Some((lo, hi)) => per_parameter[p as usize]
                .iter()
                .filter(|q| q[1] < lo || q[1] > hi)
                .copied()
                .collect(),
            None => Vec::new(),
        });
        ResidualPoints {
            time_extent,
            excluded,
            window_biases: report.window_biases(&key.0, key.1.as_deref()),
            per_parameter,
            y_range,
            outliers,
            density: Default::default(),
        }
    }
}

/// The settings the residual and histogram views are built for: sensor, target
/// filter, angle unit.
pub type ViewKey = (String, Option<String>, AngleUnit);

/// What a report view shows, built once per report and view settings, and its
/// build for a new report or setting while it runs: pooling, sorting and each
/// window's interval take a tenth of a second at a million rows and seconds at ten
/// million, which the UI thread must not wait for.
pub struct ViewCache<K, T> {
    /// The report the data is for (held weakly: its address is not reused while this
    /// lives), the view settings, the data.
    shown: Option<(std::sync::Weak<Report>, K, T)>,
    building: Option<Job<(usize, K), T>>,
    /// Reports with at most this many residuals are built inline, within the frame.
    inline_up_to: usize,
}

impl<K, T> Default for ViewCache<K, T> {
    fn default() -> Self {
        ViewCache {
            shown: None,
            building: None,
            inline_up_to: INLINE_MEASUREMENTS,
        }
    }
}

impl<K: PartialEq + Clone + Send + 'static, T: Send + 'static> ViewCache<K, T> {
    /// True while data for a new report or setting is built on a thread.
    #[must_use]
    pub fn is_building(&self) -> bool {
        self.building.as_ref().is_some_and(Job::is_running)
    }

    /// The data for `report` and `key` once built by `build`; starts the build when it
    /// is not under way, inline for a small report.
    fn get(
        &mut self,
        ctx: &egui::Context,
        report: &std::sync::Arc<Report>,
        key: &K,
        build: fn(&std::sync::Arc<Report>, &K) -> T,
    ) -> Option<&mut T> {
        let is_current = |shown: &(std::sync::Weak<Report>, K, T)| {
            std::ptr::eq(shown.0.as_ptr(), std::sync::Arc::as_ptr(report)) && shown.1 == *key
        };
        if !self.shown.as_ref().is_some_and(is_current) {
            let job_key = (std::sync::Arc::as_ptr(report) as usize, key.clone());
            if !self.building.as_ref().is_some_and(|job| job.is_for(&job_key)) {
                let residuals: usize = report
                    .windows
                    .iter()
                    .flat_map(|w| &w.residuals)
                    .map(SensorResiduals::len)
                    .sum();
                // Not shown while the build runs: its memory goes back at once.
                if let Some(old) = self.shown.take() {
                    drop_off_thread(old);
                }
                let job_report = std::sync::Arc::clone(report);
                let view_key = key.clone();
                self.building = Some(Job::start(
                    job_key,
                    residuals <= self.inline_up_to,
                    Some(ctx),
                    move || build(&job_report, &view_key),
                ));
            }
            if let Some(((_, built_key), Some(data))) = Job::take_ended(&mut self.building) {
                self.shown = Some((std::sync::Arc::downgrade(report), built_key, data));
            }
        }
        self.shown
            .as_mut()
            .filter(|shown| is_current(shown))
            .map(|(_, _, data)| data)
    }
}

/// A spinner in place of a view whose data is being gathered.
fn gathering_ui(ui: &mut egui::Ui, what: &str) {
    ui.horizontal(|ui| {
        ui.spinner();
        ui.label(format!("gathering the {what}…"));
    });
}

/// Residuals against time for one sensor, each parameter: the points, the pooled bias
/// with its calibrated interval, and each window's own bias and interval over its span.
pub fn residuals_ui(
    ui: &mut egui::Ui,
    report: &std::sync::Arc<Report>,
    settings: &mut UiSettings,
    cache: &mut ViewCache<ViewKey, ResidualPoints>,
) {
    let sensor = focus_sensor_ui(ui, report, settings);
    let unit = settings.angle_unit;
    let key = (sensor.clone(), settings.target_filter.clone(), unit);
    let ctx = ui.ctx().clone();
    let Some(cached) = cache.get(&ctx, report, &key, ResidualPoints::build) else {
        gathering_ui(ui, "residuals");
        return;
    };
    residual_key(ui, cached.excluded.iter().any(|e| !e.is_empty()));
    // Each plot has a heading line above it; the rest is split between the plots.
    let height =
        (ui.available_height() / 3.0 - 8.0 - 2.0 * ui.text_style_height(&egui::TextStyle::Body)).max(80.0);
    // The three plots share their x axis, and each would fit the points it is given:
    // a decimation keeps each pixel column's extremes, whose times differ by
    // parameter, so the shared range alternated between two plots' fits and every
    // point was decimated again on every frame. All include the same extent instead.
    let (t_first, t_last) = cached.time_extent.unwrap_or((0.0, 1.0));
    for p in Parameter::ALL {
        let scale = unit.show(p, 1.0);
        let points = &cached.per_parameter[p as usize];
        let stats = report.stats(&sensor, p);
        let name = format!("{} residual ({})", p.name(), unit.unit_of(p));
        let excluded = std::sync::Arc::clone(&cached.excluded[p as usize]);
        let excluded_hover = std::sync::Arc::clone(&excluded);
        let y_name = name.clone();
        let y_range = cached.y_range[p as usize];
        residual_heading(ui, report, &sensor, p, unit, cached.outliers[p as usize].len());
        let mut plot = Plot::new(("residual-plot", p.name()));
        if let Some((lo, hi)) = y_range {
            plot = plot.include_y(lo).include_y(hi);
        }
        plot.height(height)
            .x_axis_label("time (s)")
            .y_axis_label(name.clone())
            .x_grid_spacer(nice_grid)
            .x_axis_formatter(tick_label)
            .y_grid_spacer(nice_grid)
            .y_axis_formatter(tick_label)
            .link_axis(egui::Id::unique("residual-x"), [true, false])
            .include_x(t_first)
            .include_x(t_last)
            .label_formatter(move |pos| match pos {
                egui_plot::HoverPosition::NearDataPoint {
                    plot_name, position, ..
                } if *plot_name == EXCLUDED_POINTS => {
                    Some(why_excluded(&excluded_hover, position.x, position.y))
                }
                egui_plot::HoverPosition::NearDataPoint {
                    plot_name, position, ..
                } => Some(format!(
                    "{plot_name}\nt = {:.3} s\n{y_name} = {:.5}",
                    position.x, position.y
                )),
                egui_plot::HoverPosition::Elsewhere { position } => Some(format!("t = {:.2} s", position.x)),
            })
            .show(ui, |plot_ui| {
                let name = format!("{sensor} · residuals");
                let (lo, hi) = y_range.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
                let (x_lo, x_hi, columns) = view_of(plot_ui, points);
                if density::too_many(points, (x_lo, x_hi), columns) {
                    cached.density[p as usize].draw(
                        plot_ui,
                        &name,
                        points,
                        [(t_first, t_last), (lo, hi)],
                        palette::DATA,
                    );
                } else {
                    let start = points.partition_point(|q| q[0] < x_lo);
                    let end = points.partition_point(|q| q[0] <= x_hi);
                    let inside: Vec<[f64; 2]> = points[start..end]
                        .iter()
                        .filter(|q| q[1] >= lo && q[1] <= hi)
                        .copied()
                        .collect();
                    plot_ui.points(Points::new(name, inside).color(palette::DATA).radius(1.8));
                }
                if let Some(range) = y_range {
                    density::edge_outliers(plot_ui, &cached.outliers[p as usize], range, palette::OUTLIER);
                }
                if !excluded.is_empty() {
                    let points: Vec<[f64; 2]> = excluded.iter().map(|(point, _)| *point).collect();
                    plot_ui.points(
                        Points::new(EXCLUDED_POINTS, points)
                            .color(palette::EXCLUDED)
                            .shape(egui_plot::MarkerShape::Cross)
                            .radius(5.0),
                    );
                }
                plot_ui.hline(HLine::new("", 0.0).color(palette::THEORY));
                window_bias_bars(plot_ui, &cached.window_biases, p, scale);
                if let Some(summary) = stats.and_then(|s| s.summary) {
                    plot_ui.hline(
                        HLine::new(format!("bias {:.4}", summary.bias * scale), summary.bias * scale)
                            .color(palette::ESTIMATE)
                            .width(3.0),
                    );
                }
                if let Some((low, high)) = calibrated_interval(report, &sensor, p) {
                    for bound in [low, high] {
                        plot_ui.hline(
                            HLine::new(CALIBRATED_INTERVAL, bound * scale)
                                .color(palette::interval())
                                .style(egui_plot::LineStyle::dashed_loose())
                                .width(1.5),
                        );
                    }
                }
            });
    }
}

/// What the residual plots' colours mean, once above them: the plots' own legends
/// covered the points.
fn residual_key(ui: &mut egui::Ui, with_excluded: bool) {
    ui.horizontal_wrapped(|ui| {
        ui.colored_label(
            palette::DATA,
            "residuals (shaded by how many fall in a pixel where they crowd)",
        );
        ui.colored_label(palette::ESTIMATE, "pooled bias");
        ui.colored_label(palette::interval(), "its 95 % interval, calibrated (dashed)");
        ui.colored_label(palette::WINDOW_BIAS, "each window's bias and 95 % interval");
        ui.colored_label(palette::OUTLIER, "beyond the axis (triangles at its edge)");
        if with_excluded {
            ui.colored_label(palette::EXCLUDED, "excluded outliers (crosses)");
        }
    });
}

/// One residual plot's numbers above it: the pooled bias, its interval, what the axis
/// leaves out.
fn residual_heading(
    ui: &mut egui::Ui,
    report: &Report,
    sensor: &str,
    p: Parameter,
    unit: AngleUnit,
    beyond: usize,
) {
    let scale = unit.show(p, 1.0);
    let unit_label = unit.unit_of(p);
    let mut text = format!("{}:", p.name());
    if let Some(summary) = report.stats(sensor, p).and_then(|s| s.summary) {
        let _ = write!(text, " bias {:.4} {unit_label}", summary.bias * scale);
    }
    if let Some((low, high)) = calibrated_interval(report, sensor, p) {
        let _ = write!(
            text,
            ", 95 % interval [{:.4}, {:.4}] {unit_label}",
            low * scale,
            high * scale
        );
    }
    if beyond > 0 {
        let _ = write!(text, ", {beyond} residuals beyond the axis");
    }
    ui.label(text);
}

/// Each window's bias as a bar over its span and its interval as a translucent band of
/// the same hue (overlapping windows of several targets stay readable), when the windows
/// are wide enough on screen to tell apart.
fn window_bias_bars(plot_ui: &mut egui_plot::PlotUi<'_>, biases: &[WindowBias], p: Parameter, scale: f64) {
    let bounds = plot_ui.plot_bounds();
    let (lo, hi) = (bounds.min()[0], bounds.max()[0]);
    let in_view = || biases.iter().filter(|b| b.t_end >= lo && b.t_start <= hi);
    // Too many to tell apart: counted only up to the limit (a day has 10⁵ windows).
    let limit = (plot_ui.response().rect.width().max(1.0) / 6.0) as usize;
    let count = in_view().take(limit + 1).count();
    if count == 0 || count > limit {
        return;
    }
    for bias in in_view() {
        let Some((mean, low, high)) = bias.per_parameter[p as usize] else {
            continue;
        };
        let (t0, t1) = (bias.t_start, bias.t_end);
        let (low, high) = (low * scale, high * scale);
        plot_ui.polygon(
            Polygon::new(
                WINDOW_INTERVAL,
                vec![[t0, low], [t1, low], [t1, high], [t0, high]],
            )
            .fill_color(palette::WINDOW_BIAS.gamma_multiply(0.18))
            .stroke(egui::Stroke::NONE),
        );
        plot_ui.line(
            Line::new(WINDOW_BIAS, vec![[t0, mean * scale], [t1, mean * scale]])
                .color(palette::WINDOW_BIAS)
                .width(2.0),
        );
    }
}

const CALIBRATED_INTERVAL: &str = "95 % interval of the bias (calibrated)";
const WINDOW_BIAS: &str = "bias per window";
const WINDOW_INTERVAL: &str = "95 % interval per window (calibrated)";

/// The method §9 interval of a sensor's bias (deg for angles), when it has one.
fn calibrated_interval(report: &Report, sensor: &str, p: Parameter) -> Option<(f64, f64)> {
    let row = report.calibrated_of(sensor)?.param(p);
    row.test.map(|t| (t.ci95_low, t.ci95_high))
}

/// Histogram of each parameter's residuals with the fitted normal density.
/// One parameter's histogram as the view draws it.
struct HistogramPlot {
    histogram: Histogram,
    mean: f64,
    sd: f64,
    n: usize,
    /// Values beyond the bins (the axis leaves the outermost 0.1 % at each end out).
    outside: usize,
}

/// What the histogram view shows per parameter, built once per report, sensor, target
/// filter and unit: pooling a million residuals takes longer than a frame.
pub struct HistogramData {
    /// Per parameter: the plot, or the line shown instead of it.
    per_parameter: [Result<HistogramPlot, Option<String>>; 3],
}

impl HistogramData {
    fn build(report: &std::sync::Arc<Report>, key: &ViewKey) -> Self {
        let residuals = report.pooled_residuals(&key.0, key.1.as_deref());
        let per_parameter = Parameter::ALL.map(|p| {
            if !residuals.is_empty() && residuals.count(p) == 0 {
                return Err(Some(format!(
                    "{}: not measured by {}",
                    p.name(),
                    residuals.sensor
                )));
            }
            let scale = key.2.show(p, 1.0);
            let values: Vec<f64> = residuals.values(p).iter().map(|v| v * scale).collect();
            // Bins over the same span as the residual view's axis: a few wild values
            // no longer put the bulk into one bar.
            let binned = Histogram::for_plot(&values);
            match (summarize(&values), binned) {
                (Some(summary), Some((histogram, outside))) => Ok(HistogramPlot {
                    histogram,
                    mean: summary.bias,
                    sd: summary.precision,
                    n: values.len(),
                    outside,
                }),
                _ => Err(Some(format!("{}: fewer than 2 residuals", p.name()))),
            }
        });
        HistogramData { per_parameter }
    }
}

pub fn histograms_ui(
    ui: &mut egui::Ui,
    report: &std::sync::Arc<Report>,
    settings: &mut UiSettings,
    cache: &mut ViewCache<ViewKey, HistogramData>,
) {
    let sensor = focus_sensor_ui(ui, report, settings);
    let unit = settings.angle_unit;
    let key = (sensor.clone(), settings.target_filter.clone(), unit);
    let ctx = ui.ctx().clone();
    let Some(cached) = cache.get(&ctx, report, &key, HistogramData::build) else {
        gathering_ui(ui, "residuals");
        return;
    };
    let width = (ui.available_width() / 3.0 - 8.0).max(120.0);
    let height = (ui.available_height() - 30.0).max(150.0);
    ui.horizontal(|ui| {
        for p in Parameter::ALL {
            let plot = match &cached.per_parameter[p as usize] {
                Ok(plot) => plot,
                Err(line) => {
                    if let Some(line) = line {
                        ui.label(line);
                    }
                    continue;
                }
            };
            let scale = unit.show(p, 1.0);
            let (histogram, mean, sd) = (&plot.histogram, plot.mean, plot.sd);
            let bars: Vec<Bar> = histogram
                .counts
                .iter()
                .enumerate()
                .map(|(i, &c)| {
                    Bar::new(histogram.low + (i as f64 + 0.5) * histogram.bin_width, c as f64)
                        .width(histogram.bin_width)
                })
                .collect();
            let unit_label = unit.unit_of(p);
            let (lo, hi) = (histogram.low, histogram.high());
            let density: Vec<[f64; 2]> = if sd > 0.0 {
                (0..=120)
                    .map(|k| {
                        let x = lo + (hi - lo) * f64::from(k) / 120.0;
                        [x, histogram.expected_count(x, mean, sd)]
                    })
                    .collect()
            } else {
                Vec::new()
            };
            ui.vertical(|ui| {
                ui.label(format!(
                    "{}: bias {mean:.4} {unit_label}, precision {sd:.4} {unit_label}, n = {}",
                    p.name(),
                    plot.n
                ));
                if plot.outside > 0 {
                    ui.weak(format!("{} beyond the axis, not drawn", plot.outside))
                        .on_hover_text("The axis spans the central 99.8 % of the residuals; the statistics include every one");
                }
                Plot::new(("histogram", p.name()))
                    .width(width)
                    .height(height)
                    .legend(Legend::default().position(egui_plot::Corner::LeftTop))
                    .x_axis_label(format!("residual ({unit_label})"))
                    .y_axis_label("count")
                    .x_grid_spacer(nice_grid)
                    .x_axis_formatter(tick_label)
                    .y_grid_spacer(nice_grid)
                    .y_axis_formatter(tick_label)
                    .show(ui, |plot_ui| {
                        plot_ui.bar_chart(BarChart::new("residuals", bars).color(palette::DATA));
                        plot_ui.line(
                            Line::new("normal fit", density)
                                .color(palette::ESTIMATE)
                                .width(2.0),
                        );
                        plot_ui.vline(VLine::new("bias", mean).color(palette::ESTIMATE).width(2.0));
                        if let Some((low, high)) = calibrated_interval(report, &sensor, p) {
                            for bound in [low, high] {
                                plot_ui.vline(
                                    VLine::new(CALIBRATED_INTERVAL, bound * scale)
                                        .color(palette::interval())
                                        .style(egui_plot::LineStyle::dashed_loose())
                                        .width(1.5),
                                );
                            }
                        }
                        let top = histogram.counts.iter().copied().max().unwrap_or(1) as f64;
                        plot_ui.text(Text::new(
                            "",
                            PlotPoint::new(mean, top * 1.05),
                            format!("bias {mean:.4}\nσ {sd:.4}"),
                        ));
                    });
            });
        }
    });
}

/// One parameter's K-S plot: the test, where D lies, and the empirical CDF's steps
/// (thinned to what a plot can show).
struct KsPlot {
    test: boresight_core::stats::KsTest,
    gap: boresight_core::stats::KsGap,
    steps: Vec<[f64; 2]>,
}

/// What the K-S view shows per parameter, built once per report, sensor and target
/// filter: normalising and sorting a million residuals takes longer than a frame.
pub struct KsData {
    per_parameter: [Result<KsPlot, String>; 3],
}

/// Steps of the empirical CDF drawn at most; the plot is a few hundred pixels wide.
const KS_STEPS: usize = 4000;

impl KsData {
    fn build(report: &std::sync::Arc<Report>, key: &(String, Option<String>)) -> Self {
        let residuals = report.pooled_residuals(&key.0, key.1.as_deref());
        let per_parameter = Parameter::ALL.map(|p| {
            if !residuals.is_empty() && residuals.count(p) == 0 {
                return Err(format!("{}: not measured by {}", p.name(), residuals.sensor));
            }
            let values = residuals.values(p);
            let not_applicable = || format!("{}: not applicable (n < 2 or σ = 0)", p.name());
            let summary = summarize(&values)
                .filter(|s| s.precision > 0.0)
                .ok_or_else(not_applicable)?;
            let z = normalised_sorted(&values, &summary);
            let (test, gap) = (ks_test(&z), ks_gap(&z).ok_or_else(not_applicable)?);
            let n = z.len() as f64;
            let stride = z.len().div_ceil(KS_STEPS).max(1);
            let mut steps = Vec::with_capacity(2 * KS_STEPS + 2);
            let last = z.len() - 1;
            for i in (0..z.len()).step_by(stride).chain(std::iter::once(last)) {
                steps.push([z[i], i as f64 / n]);
                steps.push([z[i], (i as f64 + 1.0) / n]);
            }
            Ok(KsPlot { test, gap, steps })
        });
        KsData { per_parameter }
    }
}

/// Empirical CDF of the normalised residuals against Φ, with D marked where it lies.
pub fn ks_ui(
    ui: &mut egui::Ui,
    report: &std::sync::Arc<Report>,
    settings: &mut UiSettings,
    cache: &mut ViewCache<(String, Option<String>), KsData>,
) {
    let sensor = focus_sensor_ui(ui, report, settings);
    let key = (sensor, settings.target_filter.clone());
    let ctx = ui.ctx().clone();
    let Some(cached) = cache.get(&ctx, report, &key, KsData::build) else {
        gathering_ui(ui, "normalised residuals");
        return;
    };
    let width = (ui.available_width() / 3.0 - 8.0).max(120.0);
    let height = (ui.available_height() - 30.0).max(150.0);
    ui.horizontal(|ui| {
        for p in Parameter::ALL {
            let plot = match &cached.per_parameter[p as usize] {
                Ok(plot) => plot,
                Err(line) => {
                    ui.label(line);
                    continue;
                }
            };
            let (test, gap) = (plot.test, plot.gap);
            // The axis spans ±4 σ and the central 99.8 % of the residuals (a few at
            // 200 σ would squeeze the curve into a step), and always D.
            let (z_lo, z_hi) = ks_axis(&plot.steps, gap.z);
            let theory: Vec<[f64; 2]> = (0..=240)
                .map(|k| {
                    let z = z_lo + (z_hi - z_lo) * f64::from(k) / 240.0;
                    [z, normal_cdf(z)]
                })
                .collect();
            let steps: Vec<[f64; 2]> = plot
                .steps
                .iter()
                .filter(|q| q[0] >= z_lo && q[0] <= z_hi)
                .copied()
                .collect();
            ui.vertical(|ui| {
                let verdict = if test.pass { "pass" } else { "FAIL" };
                ui.label(format!(
                    "{}: D = {:.4}, threshold 1.36/√(n−1) = {:.4}: {verdict}",
                    p.name(),
                    test.d,
                    test.threshold
                ));
                Plot::new(("ks", p.name()))
                    .width(width)
                    .height(height)
                    .x_axis_label("normalised residual z (σ)")
                    .y_axis_label("cumulative probability")
                    .x_grid_spacer(nice_grid)
                    .x_axis_formatter(tick_label)
                    .legend(Legend::default().position(egui_plot::Corner::LeftTop))
                    .show(ui, |plot_ui| {
                        // The band the empirical CDF must stay inside to pass: Φ ± threshold.
                        let zs: Vec<f64> = theory.iter().map(|q| q[0]).collect();
                        let upper: Vec<f64> =
                            theory.iter().map(|q| (q[1] + test.threshold).min(1.0)).collect();
                        let lower: Vec<f64> =
                            theory.iter().map(|q| (q[1] - test.threshold).max(0.0)).collect();
                        plot_ui.add(
                            egui_plot::FilledArea::new(
                                format!("Φ ± threshold {:.4}", test.threshold),
                                &zs,
                                &lower,
                                &upper,
                            )
                            .fill_color(palette::THEORY.gamma_multiply(0.35))
                            .allow_hover(false),
                        );
                        plot_ui.line(Line::new("Φ(z)", theory.clone()).color(palette::THEORY));
                        plot_ui.line(Line::new("empirical CDF", steps).color(palette::DATA));
                        let d_colour = if test.pass {
                            palette::ESTIMATE
                        } else {
                            palette::ERROR
                        };
                        let ends = vec![[gap.z, gap.edf], [gap.z, gap.cdf]];
                        let d_name = format!("D = {:.4}", gap.d);
                        plot_ui.line(Line::new(d_name.clone(), ends.clone()).color(d_colour).width(4.0));
                        plot_ui.points(Points::new(d_name, ends).color(d_colour).radius(5.0).filled(true));
                        plot_ui.text(
                            Text::new(
                                "",
                                PlotPoint::new(gap.z, gap.edf.max(gap.cdf)),
                                egui::RichText::new(format!("  D = {:.4}", gap.d)).strong(),
                            )
                            .color(d_colour)
                            .anchor(egui::Align2::LEFT_BOTTOM),
                        );
                    });
            });
        }
    });
}

/// The z span of the K-S plot: ±4 σ widened to the 0.1 % and 99.9 % points of the
/// empirical CDF `steps` ([z, F] in z order) and to where D lies.
fn ks_axis(steps: &[[f64; 2]], d_at: f64) -> (f64, f64) {
    let at = |f: f64| steps.iter().find(|q| q[1] >= f).map(|q| q[0]);
    let lo = at(0.001).unwrap_or(-4.0).min(-4.0).min(d_at);
    let hi = at(0.999).unwrap_or(4.0).max(4.0).max(d_at);
    (lo, hi)
}

/// Points drawn in the plan view, over all series.
const PLAN_POINTS: usize = 60_000;

/// The geographic plan: the ship's own track and the measurements, east and north of
/// the first ship position, latitude and longitude on hover.
pub fn geographic_plan_ui(
    ui: &mut egui::Ui,
    plan: &std::sync::Arc<GeographicPlan>,
    corrected: &CorrectedTrial,
    settings: &UiSettings,
) {
    let filter = settings.target_filter.clone();
    let lookup = std::sync::Arc::clone(plan);
    Plot::new("geo-plan-plot")
        .data_aspect(1.0)
        .legend(Legend::default())
        .x_axis_label("east of the first ship position (m)")
        .y_axis_label("north (m)")
        .label_formatter(move |pos| {
            let p = match pos {
                egui_plot::HoverPosition::NearDataPoint { position, .. }
                | egui_plot::HoverPosition::Elsewhere { position } => position,
            };
            let (latitude, longitude) = lookup.latitude_longitude(p.x, p.y);
            Some(format!(
                "east {:.0} m, north {:.0} m\n{latitude:.6}°, {longitude:.6}°",
                p.x, p.y
            ))
        })
        .show(ui, |plot_ui| {
            let shown: Vec<&(String, String, Vec<[f64; 2]>)> = plan
                .series
                .iter()
                .filter(|(_, target, _)| filter.as_deref().is_none_or(|f| f == target))
                .collect();
            let total: usize = shown.iter().map(|(_, _, p)| p.len()).sum();
            let step = total.div_ceil(PLAN_POINTS).max(1);
            let colours = SensorColours::of(corrected);
            for (sensor, _, points) in shown {
                let thinned: Vec<[f64; 2]> = points.iter().step_by(step).copied().collect();
                plot_ui.points(
                    Points::new(sensor.clone(), PlotPoints::new(thinned))
                        .color(colours.colour(sensor))
                        .radius(1.5),
                );
            }
            plot_ui.line(
                Line::new("ship (GNSS antenna)", plan.ship.clone())
                    .color(palette::FIT)
                    .width(2.0),
            );
        });
}

/// The plan view's points, one set per sensor, built once per trial and target filter.
pub struct PlanPoints {
    trial: std::sync::Weak<CorrectedTrial>,
    filter: Option<String>,
    per_sensor: Vec<(String, Vec<[f64; 2]>)>,
}

impl PlanPoints {
    fn build(corrected: &std::sync::Arc<CorrectedTrial>, filter: Option<String>) -> Self {
        let series: Vec<&boresight_core::trial::Series> = corrected
            .series()
            .iter()
            .filter(|s| filter.as_deref().is_none_or(|f| f == s.target))
            .collect();
        // A plan view needs the tracks' shapes, not every point: one stride over all
        // series keeps the frame fast however long the trial.
        let total: usize = series.iter().map(|s| s.samples.len()).sum();
        let step = total.div_ceil(PLAN_POINTS).max(1);
        let mut per_sensor: Vec<(String, Vec<[f64; 2]>)> = Vec::new();
        for series in series {
            let thinned = series
                .samples
                .iter()
                .step_by(step)
                .filter(|s| !(s.range_m.is_nan() || s.azimuth_rad.is_nan()))
                .map(|s| {
                    // A 2-D radar's plot: its slant range as the ground range.
                    let elevation = if s.elevation_rad.is_nan() {
                        0.0
                    } else {
                        s.elevation_rad
                    };
                    let q = cartesian_from_polar(s.range_m, s.azimuth_rad, elevation);
                    [q[0] / 1000.0, q[2] / 1000.0]
                });
            // Series come sorted by sensor: one set (and one plot item) per sensor.
            match per_sensor.last_mut() {
                Some((sensor, points)) if *sensor == series.sensor => points.extend(thinned),
                _ => per_sensor.push((series.sensor.clone(), thinned.collect())),
            }
        }
        PlanPoints {
            trial: std::sync::Arc::downgrade(corrected),
            filter,
            per_sensor,
        }
    }

    fn is_for(&self, corrected: &std::sync::Arc<CorrectedTrial>, filter: Option<&str>) -> bool {
        std::ptr::eq(self.trial.as_ptr(), std::sync::Arc::as_ptr(corrected))
            && self.filter.as_deref() == filter
    }
}

/// The corrected tracks from above, east and north around the ship.
pub fn plan_ui(
    ui: &mut egui::Ui,
    corrected: &std::sync::Arc<CorrectedTrial>,
    settings: &UiSettings,
    cache: &mut Option<PlanPoints>,
) {
    let filter = settings.target_filter.as_deref();
    if !cache.as_ref().is_some_and(|c| c.is_for(corrected, filter)) {
        *cache = Some(PlanPoints::build(corrected, filter.map(str::to_owned)));
    }
    let Some(cached) = cache.as_ref() else {
        return;
    };
    Plot::new("plan-plot")
        .data_aspect(1.0)
        .legend(Legend::default())
        .x_axis_label("east (km)")
        .y_axis_label("north (km)")
        .label_formatter(|pos| match pos {
            egui_plot::HoverPosition::NearDataPoint {
                plot_name, position, ..
            } => Some(format!(
                "{plot_name}\neast {:.3} km\nnorth {:.3} km",
                position.x, position.y
            )),
            egui_plot::HoverPosition::Elsewhere { position } => {
                Some(format!("east {:.2} km, north {:.2} km", position.x, position.y))
            }
        })
        .show(ui, |plot_ui| {
            let colours = SensorColours::of(corrected);
            for (sensor, points) in &cached.per_sensor {
                plot_ui.points(
                    Points::new(sensor.clone(), PlotPoints::new(points.clone()))
                        .color(colours.colour(sensor))
                        .radius(1.5),
                );
            }
            plot_ui.points(
                Points::new("ship", vec![[0.0, 0.0]])
                    .shape(egui_plot::MarkerShape::Diamond)
                    .radius(6.0)
                    .color(palette::FIT),
            );
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_reports_view_data_is_built_off_the_ui_thread_and_then_shown() {
        use boresight_sim::simulate::{Scenario, simulate};
        let corrected = boresight_core::correct_trial(simulate(Scenario::ShipTrial, 1).load().unwrap());
        let report = std::sync::Arc::new(
            boresight_core::analyze(&corrected, &boresight_core::Settings::default()).unwrap(),
        );
        let ctx = egui::Context::default();
        let key: ViewKey = ("eo".to_owned(), None, AngleUnit::Degrees);
        // Every report counts as large here, so the build goes to a thread.
        let mut cache: ViewCache<ViewKey, ResidualPoints> = ViewCache {
            inline_up_to: 0,
            ..ViewCache::default()
        };
        let wait_for = |cache: &mut ViewCache<ViewKey, ResidualPoints>, key: &ViewKey| {
            assert!(
                cache.get(&ctx, &report, key, ResidualPoints::build).is_none(),
                "not waited for"
            );
            assert!(cache.is_building());
            for _ in 0..2000 {
                if let Some(points) = cache.get(&ctx, &report, key, ResidualPoints::build) {
                    return points.per_parameter.clone();
                }
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
            panic!("not built within 10 s");
        };
        let shown = wait_for(&mut cache, &key);
        assert!(!cache.is_building());
        assert_eq!(shown, ResidualPoints::build(&report, &key).per_parameter);
        // Another sensor starts another build, and eo's points are not shown for it.
        let other: ViewKey = ("srch".to_owned(), None, AngleUnit::Degrees);
        let other_shown = wait_for(&mut cache, &other);
        assert_eq!(other_shown, ResidualPoints::build(&report, &other).per_parameter);
        assert_ne!(other_shown, shown);
    }

    #[test]
    fn hovering_an_excluded_point_names_its_score_and_parameter() {
        let exclusion = |t: f64, score: f64, parameter| boresight_core::robust::Exclusion {
            sensor: "eo".into(),
            target: "T1".into(),
            window: 3,
            time_s: t,
            score,
            parameter,
        };
        let points: ExcludedPoints = vec![
            ([10.0, 5.0], exclusion_text(&exclusion(10.0, 4.25, "range"))),
            ([11.0, -3.0], exclusion_text(&exclusion(11.0, 1.5, "azimuth"))),
        ];
        let why = why_excluded(&points, 10.9, -2.0);
        assert!(
            why.contains("score 1.50 in azimuth") && why.contains("t = 11.000 s"),
            "{why}"
        );
        assert!(why_excluded(&points, 9.0, 5.0).contains("score 4.25 in range"));
    }

    /// The labelled marks of a plot `width_points` wide over `bounds`.
    fn labelled(bounds: (f64, f64), width_points: f64) -> Vec<f64> {
        let base_step_size = (bounds.1 - bounds.0) / width_points * 8.0;
        let marks = nice_grid(GridInput {
            bounds,
            base_step_size,
        });
        let largest = marks.iter().map(|m| m.step_size).fold(0.0, f64::max);
        marks
            .into_iter()
            .filter(|m| m.step_size == largest)
            .map(|m| m.value)
            .collect()
    }

    #[test]
    fn narrow_plots_get_several_tick_labels_far_enough_apart_to_show() {
        // The K-S plot (z from -4 to 4) and a range histogram a third of the window wide:
        // egui_plot's base-10 spacer labelled only 0 on both.
        for (bounds, width) in [
            ((-4.2, 4.2), 290.0),
            ((-41.0, 9.0), 290.0),
            ((-0.03, 0.19), 290.0),
        ] {
            let labels = labelled(bounds, width);
            assert!(labels.len() >= 3, "{bounds:?}: {labels:?}");
            let spacing = (labels[1] - labels[0]) / (bounds.1 - bounds.0) * width;
            assert!(spacing >= LABEL_SPACING_POINTS, "{bounds:?}: {spacing}");
        }
        assert_eq!(labelled((-4.0, 4.0), 290.0), vec![-4.0, -2.0, 0.0, 2.0, 4.0]);
    }

    #[test]
    fn nice_steps_are_one_two_or_five_times_a_power_of_ten() {
        assert_eq!(nice_step_at_least(0.7), 1.0);
        assert_eq!(nice_step_at_least(1.3), 2.0);
        assert_eq!(nice_step_at_least(3.0), 5.0);
        assert_eq!(nice_step_at_least(6.0), 10.0);
        assert!((nice_step_at_least(0.023) - 0.05).abs() < 1e-15);
        assert_eq!(nice_step_at_least(0.0), 0.0);
    }

    #[test]
    fn tick_labels_have_the_decimals_their_step_needs() {
        let label = |value: f64, step_size: f64| tick_label(GridMark { value, step_size }, &(0.0..=1.0));
        assert_eq!(label(0.15, 0.05), "0.15");
        assert_eq!(label(0.1, 0.05), "0.10");
        assert_eq!(label(7.5, 2.5), "7.5");
        assert_eq!(label(-40.0, 20.0), "-40");
        assert_eq!(label(-1e-17, 0.2), "0.0");
    }
}
