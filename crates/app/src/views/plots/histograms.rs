//! The histogram view: each parameter's residuals binned, with the fitted normal
//! density.

use super::{
    Bar, BarChart, CALIBRATED_INTERVAL, Histogram, Legend, Line, Parameter, Plot, PlotPoint, Report, Text,
    UiSettings, VLine, ViewCache, ViewKey, calibrated_interval, focus_sensor_ui, gathering_ui, nice_grid,
    palette, summarize, tick_label,
};

/// Histogram of each parameter's residuals with the fitted normal density.
/// One parameter's histogram as the view draws it.
pub(super) struct HistogramPlot {
    pub(super) histogram: Histogram,
    pub(super) mean: f64,
    pub(super) sd: f64,
    pub(super) n: usize,
    /// Values beyond the bins (the axis leaves the outermost 0.1 % at each end out).
    pub(super) outside: usize,
}

/// What the histogram view shows per parameter, built once per report, sensor, target
/// filter and unit: pooling a million residuals takes longer than a frame.
pub(crate) struct HistogramData {
    /// Per parameter: the plot, or the line shown instead of it.
    pub(super) per_parameter: [Result<HistogramPlot, Option<String>>; 3],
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

pub(crate) fn histograms_ui(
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
