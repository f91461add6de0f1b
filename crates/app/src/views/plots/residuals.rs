//! The residual view: each parameter's residuals against time with the pooled bias,
//! its interval, and each window's bias and interval.

use super::{
    AngleUnit, EXCLUDED_POINTS, ExcludedPoints, HLine, Line, Parameter, Plot, Points, Polygon, Report,
    UiSettings, ViewCache, ViewKey, WindowBias, density, exclusion_text, focus_sensor_ui, gathering_ui,
    nice_grid, palette, tick_label, view_of, why_excluded,
};
use std::fmt::Write as _;

/// The residual view's points sorted by time and each window's calibrated bias, built
/// once per report, sensor, target filter and unit: pooling and sorting a million
/// residuals takes longer than a frame.
pub(crate) struct ResidualPoints {
    pub(super) per_parameter: [Vec<[f64; 2]>; 3],
    /// The sensor's excluded measurements per parameter, with why each was excluded.
    pub(super) excluded: [std::sync::Arc<ExcludedPoints>; 3],
    /// Each parameter's axis span (the central 99.8 % of its residuals, zero and the
    /// bias), and the residuals beyond it.
    pub(super) y_range: [Option<(f64, f64)>; 3],
    pub(super) outliers: [Vec<[f64; 2]>; 3],
    pub(super) density: [density::DensityView; 3],
    pub(super) window_biases: Vec<WindowBias>,
    /// The first and last time over all three parameters.
    pub(super) time_extent: Option<(f64, f64)>,
}

impl ResidualPoints {
    pub(super) fn build(report: &std::sync::Arc<Report>, key: &ViewKey) -> Self {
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

/// Residuals against time for one sensor, each parameter: the points, the pooled bias
/// with its calibrated interval, and each window's own bias and interval over its span.
pub(crate) fn residuals_ui(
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
pub(super) fn residual_key(ui: &mut egui::Ui, with_excluded: bool) {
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
pub(super) fn residual_heading(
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
pub(super) fn window_bias_bars(
    plot_ui: &mut egui_plot::PlotUi<'_>,
    biases: &[WindowBias],
    p: Parameter,
    scale: f64,
) {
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

pub(super) const CALIBRATED_INTERVAL: &str = "95 % interval of the bias (calibrated)";
pub(super) const WINDOW_BIAS: &str = "bias per window";
pub(super) const WINDOW_INTERVAL: &str = "95 % interval per window (calibrated)";

/// The method §9 interval of a sensor's bias (deg for angles), when it has one.
pub(super) fn calibrated_interval(report: &Report, sensor: &str, p: Parameter) -> Option<(f64, f64)> {
    let row = report.calibrated_of(sensor)?.param(p);
    row.test.map(|t| (t.ci95_low, t.ci95_high))
}
