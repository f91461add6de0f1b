//! The trial report's plots as inline SVG (plotters' SVG backend: text stays text, so
//! no fonts are needed to draw and the browser renders them).

use plotters::prelude::*;

/// Points of one series drawn at most: a report's plot is a few hundred pixels wide.
pub const MAX_POINTS: usize = 1500;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark {
    Dots,
    Line,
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

/// Every `stride`-th point, so that at most [`MAX_POINTS`] remain (the last kept).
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

/// The colours of the report, one per role.
pub mod colours {
    use plotters::style::RGBColor;
    pub const DATA: RGBColor = RGBColor(31, 119, 180);
    pub const FIT: RGBColor = RGBColor(20, 20, 20);
    pub const ESTIMATE: RGBColor = RGBColor(214, 39, 40);
    pub const THEORY: RGBColor = RGBColor(127, 127, 127);
    pub const GOOD: RGBColor = RGBColor(44, 160, 44);
    pub const BAD: RGBColor = RGBColor(255, 127, 14);
    /// Sensors in name order cycle through these.
    pub const SENSORS: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
    ];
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

fn draw(
    svg: &mut String,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    size: (u32, u32),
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
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    let failed = |e: &dyn std::fmt::Display| e.to_string();
    root.fill(&WHITE).map_err(|e| failed(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 14))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| failed(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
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
    if series.iter().any(|s| !s.name.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 11))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .draw()
            .map_err(|e| failed(&e))?;
    }
    root.present().map_err(|e| failed(&e))?;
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
        let svg = plot("Range & more", "time (s)", "range (m)", &series, (400, 300));
        assert!(svg.starts_with("<svg"), "{}", &svg[..60.min(svg.len())]);
        for text in ["Range &amp; more", "time (s)", "range (m)", "measured", "fit"] {
            assert!(svg.contains(text), "{text} missing");
        }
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
