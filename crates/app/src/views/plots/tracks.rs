//! The track view: every sensor's corrected measurements with the reference fit and
//! its windows, and picking manual windows by dragging.

use super::{
    AngleUnit, CorrectedTrial, Decimated, EXCLUDED_POINTS, INLINE_MEASUREMENTS, Job, Legend, Line, Parameter,
    Plot, PlotPoint, Points, Report, SensorColours, Text, UiSettings, WindowAnalysis, axis_label,
    excluded_track_points, gathering_ui, palette, parameter_of, shown, target_at, track_value, view_of,
    why_excluded, window_pick, wrap_to_tau,
};

/// The track view's points, built once per trial, parameter and unit rather than
/// on every frame (a million points take tens of milliseconds to gather).
pub(crate) struct TrackPoints {
    pub(super) trial: std::sync::Weak<CorrectedTrial>,
    pub(super) parameter: Parameter,
    pub(super) unit: AngleUnit,
    /// (sensor, target, [time, value]) per series, in trial order, with its last
    /// decimation.
    pub(super) series: Vec<(String, String, Vec<[f64; 2]>, Decimated)>,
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
pub(crate) struct TrackCache {
    pub(super) shown: Option<TrackPoints>,
    pub(super) building: Option<Job<(usize, Parameter, AngleUnit), TrackPoints>>,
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
pub(super) const TRACK_MARKERS_PER_COLUMN: usize = 16;
/// The coarsest decimation the budget may impose, in columns across the plot.
pub(super) const MIN_TRACK_COLUMNS: usize = 64;

/// An upper bound on the markers [`Decimated::of`] keeps of sorted `points` over
/// [x_lo, x_hi] at `columns`: two per column the track covers, and never more than its
/// points in view (plus the two ends kept outside it).
pub(super) fn markers_at_most(points: &[[f64; 2]], x_lo: f64, x_hi: f64, columns: usize) -> usize {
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

/// What one frame of the track view draws from: the trial, its report, the parameter
/// and unit shown, the target filter and the selected window.
struct TrackFrame<'a> {
    corrected: &'a std::sync::Arc<CorrectedTrial>,
    report: Option<&'a Report>,
    p: Parameter,
    unit: AngleUnit,
    filter: Option<String>,
    selected: Option<usize>,
}

impl TrackFrame<'_> {
    fn keep(&self, target: &str) -> bool {
        self.filter.as_deref().is_none_or(|f| f == target)
    }

    /// A window of a kept target that overlaps the plot's [x_lo, x_hi].
    fn in_view(&self, w: &WindowAnalysis, (x_lo, x_hi): (f64, f64)) -> bool {
        self.keep(&w.window.target)
            && !(x_hi.is_finite() && (w.window.t_start > x_hi || w.window.t_end < x_lo))
    }

    fn value(&self, s: &boresight_core::trial::Sample) -> f64 {
        track_value(self.p, s, self.unit)
    }
}

/// Track view: the tracks, the reference fit and its windows; in manual mode a drag
/// adds a window or moves a window's edge (see `window_pick`). Returns the plot's
/// transform, so a caller (or a test) can tell which time a screen point shows.
pub(crate) fn tracks_ui(
    ui: &mut egui::Ui,
    corrected: &std::sync::Arc<CorrectedTrial>,
    report: Option<&Report>,
    settings: &mut UiSettings,
    cache: &mut TrackCache,
) -> Option<egui_plot::PlotTransform> {
    let drag_adds = settings.drag_adds_window && settings.choice.manual_windows;
    track_controls_ui(ui, settings, drag_adds);
    let frame = TrackFrame {
        corrected,
        report,
        p: parameter_of(settings.track_parameter),
        unit: settings.angle_unit,
        filter: settings.target_filter.clone(),
        selected: settings.selected_window,
    };
    let Some(track_points) = cache.get(ui.ctx(), corrected, frame.p, frame.unit) else {
        gathering_ui(ui, "tracks");
        return None;
    };
    let track_points = track_points.series.as_mut_slice();
    let excluded = std::sync::Arc::new(excluded_track_points(
        corrected, report, settings, frame.p, frame.unit,
    ));
    let reference = report
        .map(|r| r.reference.clone())
        .or_else(|| corrected.trial.default_reference().map(str::to_owned))
        .unwrap_or_default();
    let pick_id = egui::Id::unique("tracks-window-pick");
    let mut pick: Option<window_pick::Pick> = ui.data(|d| d.get_temp(pick_id));
    let pointer_screen = ui.input(|i| i.pointer.interact_pos());
    let press_screen = ui.input(|i| i.pointer.press_origin());
    let needed = settings.choice.order + 2;
    let spans = settings.choice.manual_spans.clone();
    let y_name = axis_label(frame.p, frame.unit);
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
        .label_formatter(hover_label(&frame, &excluded, y_name));
    let response = plot.show(ui, |plot_ui| {
        let bounds = plot_ui.plot_bounds();
        let x_range = (bounds.min()[0], bounds.max()[0]);
        let columns = plot_ui.response().rect.width().max(1.0);
        let visible_windows = report.map_or(0, |r| {
            r.windows.iter().filter(|w| frame.in_view(w, x_range)).count()
        });
        // With more than one window per four pixel columns, shading and fits would only
        // paint the plot over: they appear once the user zooms in.
        let shade = visible_windows as f32 <= columns / 4.0;
        if shade {
            shade_windows(plot_ui, &frame, x_range);
        }
        // Points first, fits on top, so the fitted line stays visible through dense tracks.
        track_points_ui(plot_ui, &frame, track_points, x_range, columns as usize);
        excluded_points_ui(plot_ui, &excluded);
        if shade {
            // Fit lines share the plot's pixel budget: fewer samples per window when many show.
            let steps = ((2.0 * columns) as usize / visible_windows.max(1)).clamp(2, 60);
            fit_lines_ui(plot_ui, &frame, x_range, steps);
            selected_window_ui(plot_ui, &frame);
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
                window_pick::draw_band(plot_ui, series, &snapped, needed, |s| frame.value(s));
            }
        }
        press_screen.map(|at| plot_ui.plot_from_screen(at))
    });
    let press_at = response.inner;
    let plot_response = &response.response;
    let transform = response.transform;
    if drag_adds {
        drag_pick(
            &frame,
            &mut pick,
            plot_response,
            (press_screen, press_at),
            &transform,
            settings,
            &reference,
        );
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
            .filter(|w| frame.keep(&w.window.target))
            .find(|w| w.window.t_start <= at.x && at.x <= w.window.t_end)
            .map(|w| w.window.number);
    }
    Some(transform)
}

/// The parameter shown, and what the mouse does on the plot.
fn track_controls_ui(ui: &mut egui::Ui, settings: &mut UiSettings, drag_adds: bool) {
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
}

/// The hover text: an excluded point's reason, a point's sensor, target and value.
fn hover_label(
    frame: &TrackFrame<'_>,
    excluded: &std::sync::Arc<super::ExcludedPoints>,
    y_name: String,
) -> impl Fn(&egui_plot::HoverPosition<'_>) -> Option<String> + 'static {
    let lookup = std::sync::Arc::clone(frame.corrected);
    let excluded = std::sync::Arc::clone(excluded);
    let (p, unit) = (frame.p, frame.unit);
    move |pos| match pos {
        egui_plot::HoverPosition::NearDataPoint {
            plot_name, position, ..
        } if *plot_name == EXCLUDED_POINTS => Some(why_excluded(&excluded, position.x, position.y)),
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
    }
}

/// Each window in view shaded over its span of its target's track, the selected one
/// in the selection's colour.
fn shade_windows(plot_ui: &mut egui_plot::PlotUi<'_>, frame: &TrackFrame<'_>, x_range: (f64, f64)) {
    let Some(report) = frame.report else {
        return;
    };
    for w in report.windows.iter().filter(|w| frame.in_view(w, x_range)) {
        let Some(series) = frame.corrected.series_of(&report.reference, &w.window.target) else {
            continue;
        };
        let Some(y_box) = window_pick::track_box(series, w.window.first, w.window.last, |s| frame.value(s))
        else {
            continue;
        };
        let (fill, stroke) = if frame.selected == Some(w.window.number) {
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

/// Every kept track's points in its sensor's colour, decimated to the plot's columns.
fn track_points_ui(
    plot_ui: &mut egui_plot::PlotUi<'_>,
    frame: &TrackFrame<'_>,
    track_points: &mut [(String, String, Vec<[f64; 2]>, Decimated)],
    (x_lo, x_hi): (f64, f64),
    columns: usize,
) {
    // Many tracks at once (a day of targets, zoomed out) would each get two markers
    // per pixel column: past a budget the columns widen, so a frame draws about as
    // many markers as the plot has pixels across, however many tracks there are.
    let drawn: usize = track_points
        .iter()
        .filter(|(_, t, _, _)| frame.keep(t))
        .map(|(_, _, points, _)| markers_at_most(points, x_lo, x_hi, columns))
        .sum();
    let budget = TRACK_MARKERS_PER_COLUMN * columns;
    let track_columns = if drawn > budget {
        (columns * budget / drawn).max(MIN_TRACK_COLUMNS)
    } else {
        columns
    };
    let colours = SensorColours::of(frame.corrected);
    for (sensor, target, points, kept) in track_points.iter_mut().filter(|(_, t, _, _)| frame.keep(t)) {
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
}

/// The points robust statistics left out, as crosses.
fn excluded_points_ui(plot_ui: &mut egui_plot::PlotUi<'_>, excluded: &super::ExcludedPoints) {
    if excluded.is_empty() {
        return;
    }
    let points: Vec<[f64; 2]> = excluded.iter().map(|(point, _)| *point).collect();
    plot_ui.points(
        Points::new(EXCLUDED_POINTS, points)
            .color(palette::EXCLUDED)
            .shape(egui_plot::MarkerShape::Cross)
            .radius(5.0),
    );
}

/// The reference fit of each window in view, `steps` segments each.
fn fit_lines_ui(
    plot_ui: &mut egui_plot::PlotUi<'_>,
    frame: &TrackFrame<'_>,
    x_range: (f64, f64),
    steps: usize,
) {
    let Some(report) = frame.report else {
        return;
    };
    let (p, unit) = (frame.p, frame.unit);
    for w in report.windows.iter().filter(|w| frame.in_view(w, x_range)) {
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
            if p == Parameter::Azimuth && last_y.is_some_and(|l| (l - y).abs() > unit.from_degrees(180.0)) {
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
}

/// The selected window's reference points, marked and numbered.
fn selected_window_ui(plot_ui: &mut egui_plot::PlotUi<'_>, frame: &TrackFrame<'_>) {
    let (Some(report), Some(number)) = (frame.report, frame.selected) else {
        return;
    };
    let Some(w) = report
        .windows
        .iter()
        .find(|w| w.window.number == number && frame.keep(&w.window.target))
    else {
        return;
    };
    let Some(series) = frame.corrected.series_of(&report.reference, &w.window.target) else {
        return;
    };
    let pts: Vec<[f64; 2]> = series.samples[w.window.first..=w.window.last]
        .iter()
        .map(|s| [s.time_s, frame.value(s)])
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

/// A drag on the plot in manual mode: its start picks a window edge to move or a
/// target to add a window on, its end adds or moves the window.
fn drag_pick(
    frame: &TrackFrame<'_>,
    pick: &mut Option<window_pick::Pick>,
    plot_response: &egui::Response,
    (press_screen, press_at): (Option<egui::Pos2>, Option<PlotPoint>),
    transform: &egui_plot::PlotTransform,
    settings: &mut UiSettings,
    reference: &str,
) {
    if plot_response.drag_started()
        && let (Some(press), Some(press_at)) = (press_screen, press_at)
    {
        let edge = window_pick::edge_under(
            &settings.choice.manual_spans,
            |t| frame.keep(t),
            press.x,
            |t| transform.position_from_point_x(t),
        );
        *pick = match edge {
            Some((index, moving_start)) => Some(window_pick::Pick::Edge {
                index,
                moving_start,
                t_now: press_at.x,
            }),
            None => settings
                .target_filter
                .clone()
                .or_else(|| {
                    nearest_target(
                        frame.corrected,
                        frame.report,
                        press_at.x,
                        press_at.y,
                        frame.p,
                        frame.unit,
                    )
                })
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
        finish_pick(frame.corrected, reference, &done, settings);
    }
}

/// Adds the window a drag picked, or moves the edge it dragged, snapped to the
/// reference points; a drag that holds no reference point changes nothing.
pub(super) fn finish_pick(
    corrected: &CorrectedTrial,
    reference: &str,
    pick: &window_pick::Pick,
    settings: &mut UiSettings,
) {
    let Some(span) = pick.span(&settings.choice.manual_spans) else {
        return;
    };
    let Some(snapped) = corrected
        .series_of(reference, &span.target)
        .and_then(|series| window_pick::snap(series, &span))
    else {
        return;
    };
    match pick {
        window_pick::Pick::New { .. } => settings.choice.manual_spans.push(snapped.span.clone()),
        window_pick::Pick::Edge { index, .. } => {
            if let Some(edited) = settings.choice.manual_spans.get_mut(*index) {
                *edited = snapped.span.clone();
            }
        }
    }
    // The window just picked is the selected one, numbered as the side panel lists it.
    settings.choice.manual_spans.sort_by(window_pick::span_order);
    settings.selected_window = settings
        .choice
        .manual_spans
        .iter()
        .position(|s| *s == snapped.span)
        .map(|i| i + 1);
}

/// The target whose reference track passes nearest to where the drag started.
pub(super) fn nearest_target(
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
