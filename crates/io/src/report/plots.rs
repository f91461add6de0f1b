//! A sensor's residual plots as the workbench draws them, on a light page: residuals
//! against time with each window's bias and interval, the pooled calibrated bias and its
//! interval, and the histogram with the fitted normal density, each with the tolerance
//! band ±δ when a limit is given. The report shows them; the workbench exports them as
//! SVG files.

use super::svg::{Mark, Panel, Series, colours, plot, stacked, thinned};
use boresight_core::quantity::Parameter;
use boresight_core::report::{Report, WindowBias};
use boresight_core::residuals::SensorResiduals;
use boresight_core::stats::{Histogram, summarize};

/// Windows drawn one by one at most: beyond this many, bars a pixel wide say nothing.
const WINDOWS_DRAWN: usize = 300;

/// One plot's size in the report: two side by side fit an A4 portrait page.
pub(crate) const PLOT_SIZE: (u32, u32) = (420, 280);

/// The series of one sensor's and parameter's two plots (residuals, histogram).
pub(crate) struct ResidualPlots {
    pub residuals: Vec<Series>,
    pub histogram: Vec<Series>,
    /// Axis label: "residual (m)".
    pub y_label: String,
}

/// The plots of every parameter `sensor` has at least two residuals of (deg for
/// angles), each with the tolerance ±`limits[p]` in the same unit. Its residuals are
/// pooled and its windows' biases found once for all three.
#[must_use]
pub(crate) fn sensor_residual_plots(
    report: &Report,
    sensor: &str,
    limits: [Option<f64>; 3],
) -> Vec<(Parameter, ResidualPlots)> {
    let pooled = report.pooled_residuals(sensor, None);
    let windows = report.window_biases(sensor, None);
    Parameter::ALL
        .into_iter()
        .filter_map(|p| {
            residual_plots(report, &pooled, &windows, p, limits[p as usize]).map(|plots| (p, plots))
        })
        .collect()
}

/// One parameter's plots from the sensor's pooled residuals and window biases; `None`
/// with fewer than two residuals.
fn residual_plots(
    report: &Report,
    pooled: &SensorResiduals,
    windows: &[WindowBias],
    p: Parameter,
    limit: Option<f64>,
) -> Option<ResidualPlots> {
    let sensor = pooled.sensor.as_str();
    let values = pooled.values(p);
    let summary = summarize(&values)?;
    let mut points: Vec<(f64, f64)> = pooled
        .times(p)
        .iter()
        .zip(values.iter())
        .map(|(&t, &v)| (t, v))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (first, last) = (points.first()?.0, points.last()?.0);
    let across = |y: f64| vec![(first, y), (last, y)];
    let mut residuals = vec![Series::new(
        "residuals",
        colours::DATA,
        Mark::Dots,
        thinned(&points),
    )];
    if windows.len() <= WINDOWS_DRAWN {
        let mut bars = Vec::new();
        let mut boxes = Vec::new();
        for w in windows {
            if let Some((mean, low, high)) = w.per_parameter[p as usize] {
                bars.extend([(w.t_start, mean), (w.t_end, mean)]);
                boxes.extend([(w.t_start, low), (w.t_end, high)]);
            }
        }
        residuals.push(Series::new(
            "each window's 95 % interval",
            colours::WINDOW_BIAS,
            Mark::Boxes,
            boxes,
        ));
        residuals.push(Series::new(
            "each window's bias",
            colours::WINDOW_BIAS,
            Mark::Segments,
            bars,
        ));
    }
    let calibrated = report.calibrated_of(sensor).map(|c| c.param(p));
    let bias = calibrated.and_then(|c| c.bias).unwrap_or(summary.bias);
    residuals.push(Series::new(
        "bias (calibrated)",
        colours::ESTIMATE,
        Mark::Line,
        across(bias),
    ));
    if let Some(test) = calibrated.and_then(|c| c.test) {
        residuals.push(Series::new(
            "its 95 % interval",
            colours::INTERVAL,
            Mark::Dashed,
            across(test.ci95_low),
        ));
        residuals.push(Series::new(
            "",
            colours::INTERVAL,
            Mark::Dashed,
            across(test.ci95_high),
        ));
    }
    if let Some(limit) = limit {
        residuals.push(Series::new(
            "tolerance ± limit",
            colours::TOLERANCE,
            Mark::Dashed,
            across(limit),
        ));
        residuals.push(Series::new("", colours::TOLERANCE, Mark::Dashed, across(-limit)));
    }
    let mut histogram = Vec::new();
    if let Some((bins, _outside)) = Histogram::for_plot(&values) {
        let bars = bins
            .counts
            .iter()
            .enumerate()
            .map(|(i, &c)| (bins.low + (i as f64 + 0.5) * bins.bin_width, c as f64))
            .collect();
        let (lo, hi) = (bins.low, bins.high());
        histogram.push(Series::new(
            "residuals",
            colours::DATA,
            Mark::Bars(bins.bin_width),
            bars,
        ));
        if summary.precision > 0.0 {
            let density = (0..=80)
                .map(|k| {
                    let x = lo + (hi - lo) * f64::from(k) / 80.0;
                    (x, bins.expected_count(x, summary.bias, summary.precision))
                })
                .collect();
            histogram.push(Series::new(
                "normal density",
                colours::ESTIMATE,
                Mark::Line,
                density,
            ));
        }
        if let Some(limit) = limit {
            let top = bins.counts.iter().copied().max().unwrap_or(0) as f64;
            histogram.push(Series::new(
                "tolerance ± limit",
                colours::TOLERANCE,
                Mark::Dashed,
                vec![(limit, 0.0), (limit, top)],
            ));
            histogram.push(Series::new(
                "",
                colours::TOLERANCE,
                Mark::Dashed,
                vec![(-limit, 0.0), (-limit, top)],
            ));
        }
    }
    Some(ResidualPlots {
        residuals,
        histogram,
        y_label: format!("residual ({})", p.unit()),
    })
}

impl ResidualPlots {
    /// The two plots as SVG, each `size`, titled "`title` residuals" and "… histogram".
    #[must_use]
    pub fn svg(&self, title: &str, size: (u32, u32)) -> [String; 2] {
        [
            plot(
                &format!("{title} residuals"),
                "time (s)",
                &self.y_label,
                &self.residuals,
                size,
            ),
            plot(
                &format!("{title} histogram"),
                &self.y_label,
                "count",
                &self.histogram,
                size,
            ),
        ]
    }
}

/// Which of a sensor's plots an exported file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotKind {
    Residuals,
    Histograms,
}

/// One SVG file of `sensor`'s residual plots or histograms, every parameter it measures
/// one above the other, under a heading naming the trial and the sensor (for pasting
/// into a report of one's own). `limits` per parameter, in the results' units.
#[must_use]
pub fn sensor_plots_svg(
    report: &Report,
    trial: &str,
    sensor: &str,
    kind: PlotKind,
    limits: [Option<f64>; 3],
) -> String {
    let plots = sensor_residual_plots(report, sensor, limits);
    let panels: Vec<Panel<'_>> = plots
        .iter()
        .map(|(p, plots)| match kind {
            PlotKind::Residuals => Panel {
                title: p.name().to_owned(),
                x_label: "time (s)".to_owned(),
                y_label: plots.y_label.clone(),
                series: &plots.residuals,
            },
            PlotKind::Histograms => Panel {
                title: p.name().to_owned(),
                x_label: plots.y_label.clone(),
                y_label: "count".to_owned(),
                series: &plots.histogram,
            },
        })
        .collect();
    let what = match kind {
        PlotKind::Residuals => "residuals against the reference fit",
        PlotKind::Histograms => "histograms of the residuals",
    };
    let height = 40 + 300 * u32::try_from(panels.len().max(1)).unwrap_or(3);
    stacked(
        &format!("{trial}: {sensor}, {what} (reference {})", report.reference),
        &panels,
        (900, height),
    )
}
