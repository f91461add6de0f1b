//! The report's Plots section as inline SVG: the tracks with the reference fit and its
//! windows, each sensor's residuals against the fit, and the order sweep.

use maud::{Markup, PreEscaped, html};

use super::plots::{PLOT_SIZE, ResidualPlots, sensor_residual_plots};
use super::svg::{Mark, Series, colours, plot, thinned};
use crate::palette::{self, css};
use boresight_core::acceptance::AcceptanceRow;
use boresight_core::geometry::CorrectedTrial;
use boresight_core::notices::fit_holds;
use boresight_core::quantity::{Parameter, RowKind};
use boresight_core::report::Report;
use boresight_core::sweep::Sweep;
use boresight_core::trial::Sample;

const PLOT: (u32, u32) = PLOT_SIZE;
const WIDE: (u32, u32) = (860, 300);

/// `sensor`'s colour, the workbench's (the rule is [`palette::SensorColours`]).
fn sensor_colour(colours: &palette::SensorColours<'_>, sensor: &str) -> plotters::style::RGBColor {
    colours::of(colours.of(sensor))
}

/// A position limit in the results' units (m, deg), when one is given.
fn limit_of(acceptance: Option<&[AcceptanceRow]>, sensor: &str, p: Parameter) -> Option<f64> {
    acceptance?
        .iter()
        .find(|r| r.sensor == sensor && r.kind == RowKind::Position(p))?
        .bias_limit
}

/// The Plots section but its last part (the error model, `html.rs`): the tracks with
/// the reference fit, each sensor's residuals and the order sweep.
pub(super) fn plots_section(
    corrected: &CorrectedTrial,
    report: &Report,
    sweep: Option<&Sweep>,
    acceptance: Option<&[AcceptanceRow]>,
) -> Markup {
    let truth = corrected.trial.truth_sensors.contains(&report.reference);
    html! {
        h2 { "Plots" }
        h3 { "Tracks, the reference fit and its windows" }
        (tracks_key(corrected))
        div.plots { @for p in Parameter::ALL { (PreEscaped(track_plot(corrected, report, p))) } }
        @for sensor in report.sensors.iter().skip(1) {
            h3 { "Residuals of " (sensor.sensor) " against the reference fit" }
            (residual_key(acceptance.is_some()))
            @for (p, plots) in sensor_residual_plots(report, &sensor.sensor, Parameter::ALL.map(|p| limit_of(acceptance, &sensor.sensor, p))) {
                (sensor_plot_pair(&plots, &sensor.sensor, p))
            }
        }
        @if truth {
            h3 { "Order sweep" }
            p.note {
                "Left out: a truth reference's fit is judged by its adequacy (its residuals against every sensor's precision), "
                "not by the normality checks the sweep compares orders by, which a truth's quantisation fails at every order."
            }
        } @else if let Some(sweep) = sweep {
            h3 { "Order sweep" }
            div.plots { (PreEscaped(sweep_plot(sweep))) }
        }
    }
}

/// Each sensor's colour in the track plots, and the fit's.
fn tracks_key(corrected: &CorrectedTrial) -> Markup {
    let colours = palette::SensorColours::for_names(corrected.sensors());
    html! {
        p.note.key {
            @for sensor in corrected.sensors() {
                span { i style={"background:" (css(colours.of(sensor)))} {} (sensor) }
            }
            span { i style={"background:" (css(palette::on_light::FIT))} {} "the reference fit, one line per window" }
        }
    }
}

/// What the residual plots' colours mean, once above them (the plots are too small for
/// a legend of their own).
fn residual_key(with_limits: bool) -> Markup {
    let swatch = |rgb: palette::Rgb, dashed: bool, text: &str| {
        let colour = css(rgb);
        html! {
            span {
                @if dashed { i.dashed style={"border-color:" (colour)} {} }
                @else { i style={"background:" (colour)} {} }
                (text)
            }
        }
    };
    html! {
        p.note.key {
            (swatch(palette::DATA, false, "residuals"))
            (swatch(palette::WINDOW_BIAS, false, "each window's bias and 95 % interval"))
            (swatch(palette::ESTIMATE, false, "the calibrated bias; the normal density"))
            (swatch(palette::on_light::INTERVAL, true, "its 95 % interval"))
            @if with_limits { (swatch(palette::on_light::TOLERANCE, true, "tolerance ± the limit")) }
        }
    }
}

fn sensor_plot_pair(plots: &ResidualPlots, sensor: &str, p: Parameter) -> Markup {
    let [residuals, histogram] = plots.svg(&format!("{sensor} {}", p.name()), PLOT);
    html! { div.plots { (PreEscaped(residuals)) (PreEscaped(histogram)) } }
}

fn track_plot(corrected: &CorrectedTrial, report: &Report, p: Parameter) -> String {
    let value = |s: &Sample| match p {
        Parameter::Range => s.range_m,
        Parameter::Azimuth => s.azimuth_rad.to_degrees(),
        Parameter::Elevation => s.elevation_rad.to_degrees(),
    };
    let mut series: Vec<Series> = Vec::new();
    let colours = palette::SensorColours::for_names(corrected.sensors());
    for sensor in corrected.sensors() {
        let points: Vec<(f64, f64)> = corrected
            .series()
            .iter()
            .filter(|s| s.sensor == sensor)
            .flat_map(|s| s.samples.iter().map(|m| (m.time_s, value(m))))
            .filter(|(_, v)| !v.is_nan())
            .collect();
        if !points.is_empty() {
            series.push(Series::new(
                sensor,
                sensor_colour(&colours, sensor),
                Mark::Dots,
                thinned(&points),
            ));
        }
    }
    // The fit as one line per window, at most a few hundred windows drawn.
    let stride = report.windows.len().div_ceil(300).max(1);
    for (k, w) in report.windows.iter().step_by(stride).enumerate() {
        let fit = match p {
            Parameter::Range => &w.fit.range_m,
            Parameter::Azimuth => &w.fit.azimuth_rad,
            Parameter::Elevation => &w.fit.elevation_rad,
        };
        let points = (0..=8)
            .map(|i| {
                let t = w.window.t_start + (w.window.t_end - w.window.t_start) * f64::from(i) / 8.0;
                let v = fit.value(t);
                (t, if p == Parameter::Range { v } else { v.to_degrees() })
            })
            .collect();
        let name = if k == 0 {
            "reference fit, one line per window"
        } else {
            ""
        };
        series.push(Series::new(name, colours::FIT, Mark::Line, points));
    }
    plot(
        &format!("{} (every sensor, corrected)", p.name()),
        "time (s)",
        &format!("{} ({})", p.name(), p.unit()),
        &series,
        PLOT,
    )
}

fn sweep_plot(sweep: &Sweep) -> String {
    let mut valid = Vec::new();
    let mut invalid = Vec::new();
    for column in &sweep.columns {
        let Ok(report) = &column.outcome else {
            continue;
        };
        let Some(p) = report.lack_of_fit_min_p() else {
            continue;
        };
        let point = (column.order as f64, p.max(1e-300).log10());
        if fit_holds(report) {
            valid.push(point);
        } else {
            invalid.push(point);
        }
    }
    plot(
        "Order sweep: smallest lack-of-fit p per order",
        "order L",
        "log10 p",
        &[
            Series::new("reference fit holds", colours::GOOD, Mark::Dots, valid),
            Series::new("a fit check fails", colours::BAD, Mark::Dots, invalid),
        ],
        WIDE,
    )
}
