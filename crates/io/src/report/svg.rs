//! The trial report's plots as inline SVG (plotters' SVG backend: text stays text, so
//! no fonts are needed to draw and the browser renders them).

use plotters::prelude::*;

/// Points of one series drawn at most: a report's plot is a few hundred pixels wide.
pub(crate) const MAX_POINTS: usize = 1500;

/// Plots narrower than this (pixels) draw no legend: the page around them gives the key.
pub(crate) const LEGEND_MIN_WIDTH: u32 = 600;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark {
    Dots,
    Line,
    /// A dashed line (an interval's bound, a tolerance).
    Dashed,
    /// Points taken in pairs, each pair one line segment (a window's bias over its span).
    Segments,
    /// Points taken in pairs, each pair the opposite corners of a translucent box (a
    /// window's interval over its span).
    Boxes,
    /// Vertical bars of this width centred on each x, from 0 to y.
    Bars(f64),
}

/// One named series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub colour: RGBColor,
    pub mark: Mark,
    pub points: Vec<(f64, f64)>,
}

impl Series {
    #[must_use]
    pub fn new(name: impl Into<String>, colour: RGBColor, mark: Mark, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            colour,
            mark,
            points,
        }
    }
}

/// Every `stride`-th point, so that at most `MAX_POINTS` remain (the last kept).
#[must_use]
pub fn thinned(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let stride = points.len().div_ceil(MAX_POINTS).max(1);
    let mut out: Vec<(f64, f64)> = points.iter().step_by(stride).copied().collect();
    if stride > 1
        && let Some(&last) = points.last()
    {
        out.push(last);
    }
    out
}

/// The report's colours: the workbench's palette, with the roles a light page needs.
pub mod colours {
    use crate::palette::{self, Rgb, on_light};
    use plotters::style::RGBColor;
    pub(crate) const fn of(c: Rgb) -> RGBColor {
        RGBColor(c[0], c[1], c[2])
    }
    pub const DATA: RGBColor = of(palette::DATA);
    pub const FIT: RGBColor = of(on_light::FIT);
    pub const ESTIMATE: RGBColor = of(palette::ESTIMATE);
    pub const INTERVAL: RGBColor = of(on_light::INTERVAL);
    pub const TOLERANCE: RGBColor = of(on_light::TOLERANCE);
    pub const WINDOW_BIAS: RGBColor = of(palette::WINDOW_BIAS);
    pub const THEORY: RGBColor = of(palette::THEORY);
    pub const GOOD: RGBColor = of(palette::UNBIASED);
    pub const BAD: RGBColor = of(palette::BIASED);
}

/// A tick label with the decimals a tick step over `span` needs, never "-0.0".
#[must_use]
pub(crate) fn tick_text(value: f64, span: f64) -> String {
    // plotters puts about ten ticks on an axis: the step is near a tenth of the span.
    let step = (span / 10.0).abs();
    let decimals = if step > 0.0 && step.is_finite() {
        (-step.log10().floor()).clamp(0.0, 12.0) as usize
    } else {
        3
    };
    let text = format!("{value:.decimals$}");
    if text.starts_with('-') && text[1..].chars().all(|c| c == '0' || c == '.') {
        text[1..].to_owned()
    } else {
        text
    }
}

/// The SVG of one plot, `width` × `height` pixels; a short note instead when nothing
/// can be drawn.
#[must_use]
pub fn plot(title: &str, x_label: &str, y_label: &str, series: &[Series], size: (u32, u32)) -> String {
    let mut svg = String::new();
    match draw(&mut svg, title, x_label, y_label, series, size) {
        Ok(()) => svg,
        Err(why) => format!("<p class=\"note\">{title}: not drawn ({why})</p>"),
    }
}

/// One chart of a plot: its title, axis labels and series.
pub struct Panel<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: &'a [Series],
}

/// Several panels one above the other in one SVG of `size` (a file to paste into a
/// report), under a heading; a short note instead when nothing can be drawn.
#[must_use]
pub(crate) fn stacked(heading: &str, panels: &[Panel<'_>], size: (u32, u32)) -> String {
    let mut svg = String::new();
    let drawn = (|| -> Result<(), String> {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let body = root
            .titled(heading, ("sans-serif", 16))
            .map_err(|e| e.to_string())?;
        for (area, panel) in body.split_evenly((panels.len().max(1), 1)).iter().zip(panels) {
            draw_on(area, &panel.title, &panel.x_label, &panel.y_label, panel.series)?;
        }
        root.present().map_err(|e| e.to_string())
    })();
    match drawn {
        Ok(()) => svg,
        Err(why) => format!("<p class=\"note\">{heading}: not drawn ({why})</p>"),
    }
}

fn draw(
    svg: &mut String,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    size: (u32, u32),
) -> Result<(), String> {
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    draw_on(&root, title, x_label, y_label, series)?;
    root.present().map_err(|e| e.to_string())
}

fn draw_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    let all = || {
        series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| p.0.is_finite() && p.1.is_finite())
    };
    let (x0, x1) = span(all().map(|p| p.0)).ok_or("no points")?;
    let (mut y0, mut y1) = span(all().map(|p| p.1)).ok_or("no points")?;
    if series.iter().any(|s| matches!(s.mark, Mark::Bars(_))) {
        y0 = y0.min(0.0);
        y1 = y1.max(0.0);
    }
    let pad = |lo: f64, hi: f64| {
        let room = if hi > lo {
            0.04 * (hi - lo)
        } else {
            0.5 * lo.abs().max(1.0)
        };
        (lo - room, hi + room)
    };
    let ((x0, x1), (y0, y1)) = (pad(x0, x1), pad(y0, y1));
    let failed = |e: &dyn std::fmt::Display| e.to_string();
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 14))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| failed(&e))?;
    let (x_span, y_span) = (x1 - x0, y1 - y0);
    let x_tick = move |v: &f64| tick_text(*v, x_span);
    let y_tick = move |v: &f64| tick_text(*v, y_span);
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .label_style(("sans-serif", 11))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| failed(&e))?;
    for s in series {
        let colour = s.colour;
        let drawn = match s.mark {
            Mark::Dots => chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 2, colour.filled()))),
            Mark::Line => {
                chart.draw_series(LineSeries::new(s.points.iter().copied(), colour.stroke_width(1)))
            }
            Mark::Dashed => chart.draw_series(DashedLineSeries::new(
                s.points.iter().copied(),
                6,
                4,
                colour.stroke_width(1),
            )),
            Mark::Segments => chart.draw_series(
                s.points
                    .chunks_exact(2)
                    .map(|pair| PathElement::new(vec![pair[0], pair[1]], colour.stroke_width(2))),
            ),
            Mark::Boxes => chart.draw_series(
                s.points
                    .chunks_exact(2)
                    .map(|pair| Rectangle::new([pair[0], pair[1]], colour.mix(0.18).filled())),
            ),
            Mark::Bars(width) => chart.draw_series(s.points.iter().map(|&(x, y)| {
                Rectangle::new(
                    [(x - width / 2.0, 0.0), (x + width / 2.0, y)],
                    colour.mix(0.5).filled(),
                )
            })),
        }
        .map_err(|e| failed(&e))?;
        if !s.name.is_empty() {
            drawn
                .label(s.name.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y - 4), (x + 12, y + 4)], colour.filled()));
        }
    }
    // A small plot's legend would hide its data: the page gives the key instead.
    let (width, _) = root.dim_in_pixel();
    if width >= LEGEND_MIN_WIDTH && series.iter().any(|s| !s.name.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 11))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .draw()
            .map_err(|e| failed(&e))?;
    }
    Ok(())
}

fn span(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plot_is_an_svg_with_its_title_labels_and_legend() {
        let series = [
            Series::new(
                "measured",
                colours::DATA,
                Mark::Dots,
                vec![(0.0, 1.0), (1.0, 2.0), (2.0, 1.5)],
            ),
            Series::new("fit", colours::FIT, Mark::Line, vec![(0.0, 1.1), (2.0, 1.6)]),
        ];
        let svg = plot(
            "Range & more",
            "time (s)",
            "range (m)",
            &series,
            (LEGEND_MIN_WIDTH, 300),
        );
        assert!(svg.starts_with("<svg"), "{}", &svg[..60.min(svg.len())]);
        for text in ["Range &amp; more", "time (s)", "range (m)", "measured", "fit"] {
            assert!(svg.contains(text), "{text} missing");
        }
    }

    #[test]
    fn tick_labels_have_the_decimals_of_their_step_and_no_negative_zero() {
        assert_eq!(tick_text(-0.000_01, 1.0), "0.0");
        assert_eq!(tick_text(-1e-17, 0.02), "0.000");
        assert_eq!(tick_text(-0.25, 2.0), "-0.2");
        assert_eq!(tick_text(1500.0, 400.0), "1500");
        assert_eq!(tick_text(0.05, 0.5), "0.05");
        let svg = plot(
            "Around zero",
            "x",
            "y",
            &[Series::new(
                "",
                colours::DATA,
                Mark::Line,
                vec![(-1.0, -0.5), (1.0, 0.5)],
            )],
            (300, 200),
        );
        assert!(!svg.contains(">-0.0<") && !svg.contains(">-0<"), "{svg}");
    }

    #[test]
    fn nothing_to_draw_says_so_and_thinning_keeps_both_ends() {
        assert!(plot("Empty", "x", "y", &[], (200, 100)).contains("not drawn"));
        let points: Vec<(f64, f64)> = (0..10_000).map(|i| (f64::from(i), 0.0)).collect();
        let thin = thinned(&points);
        assert!(thin.len() <= MAX_POINTS + 1);
        assert_eq!(thin.first(), points.first());
        assert_eq!(thin.last(), points.last());
    }
}
