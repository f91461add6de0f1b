//! The order sweep view (method §9): bias and precision per sensor and parameter for
//! each order side by side, both methods' fit validity, the lack-of-fit p-value and
//! the recommended order.

use crate::palette::{BIASED, UNBIASED, UNDETERMINED};
use crate::settings::AngleUnit;
use boresight_core::Report;
use boresight_core::settings::SWEEP_ORDERS;
use boresight_core::sweep::Sweep;

/// `value`, but 0 where it would print as "-0.0000" at `decimals` (a reference's own
/// bias is zero up to rounding).
fn without_minus_zero(value: f64, decimals: i32) -> f64 {
    if value.abs() < 0.5 * 10f64.powi(-decimals) {
        0.0
    } else {
        value
    }
}

/// One row of pass/fail per order, with the reasons on hover.
fn validity_row(ui: &mut egui::Ui, sweep: &Sweep, label: &str, of: impl Fn(&Report) -> (bool, String)) {
    ui.label(label);
    ui.label("");
    for column in &sweep.columns {
        match &column.outcome {
            Ok(report) => {
                let (valid, why) = of(report);
                if valid {
                    ui.colored_label(UNBIASED, "valid");
                } else {
                    ui.colored_label(BIASED, "NOT valid").on_hover_text(why);
                }
            }
            Err(e) => {
                ui.colored_label(BIASED, "error").on_hover_text(e);
            }
        }
    }
    ui.end_row();
}

/// The sweep: the recommended order, a plot of each sensor's bias and precision
/// against L per parameter, and the table. Returns the order the user chose to use.
pub(crate) fn sweep_ui(ui: &mut egui::Ui, sweep: &Sweep, unit: AngleUnit) -> Option<usize> {
    let mut chosen = None;
    ui.label("Bias and precision per order (residuals against each order's reference fit).");
    match sweep.recommended {
        Some(order) => {
            ui.horizontal_wrapped(|ui| {
                ui.label(format!(
                    "Recommended order: L = {order}, the smallest of {} to {} whose calibrated fit is valid (Anderson–Darling) and passes lack of fit for range, azimuth and elevation (if none does: the one whose smallest lack-of-fit p is largest).",
                    SWEEP_ORDERS.start(),
                    SWEEP_ORDERS.end()
                ));
                if order != sweep.settings.order && ui.button(format!("Use L = {order}")).clicked() {
                    chosen = Some(order);
                }
            });
        }
        None => {
            ui.label(format!(
                "No order could be recommended: no order of {} to {} could be analysed.",
                SWEEP_ORDERS.start(),
                SWEEP_ORDERS.end()
            ));
        }
    }
    let Some(first) = sweep.columns.iter().find_map(|c| c.outcome.as_ref().ok()) else {
        ui.label("No order could be analysed.");
        return chosen;
    };
    sweep_plots(ui, sweep, first, unit);
    egui::ScrollArea::both().id_salt("sweep-scroll").show(ui, |ui| {
        egui::Grid::new("sweep-grid").striped(true).show(ui, |ui| {
            ui.strong("sensor");
            ui.strong("parameter");
            for column in &sweep.columns {
                let mut marks = Vec::new();
                if column.order == sweep.settings.order {
                    marks.push("current");
                }
                if Some(column.order) == sweep.recommended {
                    marks.push("recommended");
                }
                let title = if marks.is_empty() {
                    format!("L = {}", column.order)
                } else {
                    format!("L = {} ({})", column.order, marks.join(", "))
                };
                ui.horizontal(|ui| {
                    ui.strong(title);
                    if column.order != sweep.settings.order
                        && column.outcome.is_ok()
                        && ui
                            .small_button("use")
                            .on_hover_text(format!("Analyse with order L = {}", column.order))
                            .clicked()
                    {
                        chosen = Some(column.order);
                    }
                });
            }
            ui.end_row();
            validity_row(ui, sweep, "fit validity, paper", |r| {
                (r.validity.valid, r.validity.failures.join("\n"))
            });
            validity_row(ui, sweep, "fit validity, calibrated", |r| {
                (
                    r.calibrated_validity.valid,
                    r.calibrated_validity.failures.join("\n"),
                )
            });
            ui.label("lack of fit, smallest p");
            ui.label("");
            for column in &sweep.columns {
                let Ok(report) = &column.outcome else {
                    ui.label("");
                    continue;
                };
                match report.lack_of_fit_min_p() {
                    Some(p) if p >= 0.01 => ui.colored_label(UNBIASED, format!("{p:.3}")),
                    Some(p) => ui
                        .colored_label(UNDETERMINED, format!("{p:.1e}"))
                        .on_hover_text(report.calibrated_validity.lack_of_fit.join("\n")),
                    None => ui
                        .label("n/a")
                        .on_hover_text("no window has L + 4 points for the refit"),
                };
            }
            ui.end_row();
            for sensor in &first.sensors {
                // method §12: a parameter the sensor never measured has no row.
                for p in sensor.parameters() {
                    ui.label(&sensor.sensor);
                    let unit_label = unit.unit_of(p);
                    ui.label(format!("{} ({unit_label})", p.name()));
                    for column in &sweep.columns {
                        let cell = column
                            .outcome
                            .as_ref()
                            .ok()
                            .and_then(|r| r.stats(&sensor.sensor, p))
                            .and_then(|s| s.summary)
                            .map_or_else(String::new, |s| {
                                format!(
                                    "{:.4} / {:.4}",
                                    without_minus_zero(unit.show(p, s.bias), 4),
                                    unit.show(p, s.precision)
                                )
                            });
                        ui.label(cell);
                    }
                    ui.end_row();
                }
            }
        });
    });
    chosen
}

/// Per parameter, each sensor's precision (solid) and bias (dashed) against L, the
/// current and recommended orders marked.
fn sweep_plots(ui: &mut egui::Ui, sweep: &Sweep, first: &Report, unit: AngleUnit) {
    use egui_plot::{Line, LineStyle, Plot, VLine};
    let width = (ui.available_width() / 3.0 - 8.0).max(160.0);
    let mut names: Vec<&str> = first.sensors.iter().map(|s| s.sensor.as_str()).collect();
    names.sort_unstable();
    let colours = crate::views::common::SensorColours::for_names(names);
    // The key once above the plots: their own legends covered the lines.
    ui.horizontal_wrapped(|ui| {
        for sensor in first.sensors.iter().filter(|s| s.sensor != first.reference) {
            ui.colored_label(colours.colour(&sensor.sensor), &sensor.sensor);
        }
        ui.label("— precision solid, bias dashed;");
        ui.colored_label(crate::palette::THEORY, "current L");
        ui.colored_label(crate::palette::UNBIASED, "recommended L (dashed)");
    });
    ui.horizontal(|ui| {
        for p in boresight_core::Parameter::ALL {
            Plot::new(("sweep-plot", p.name()))
                .width(width)
                .height(220.0)
                .x_axis_label("order L")
                .y_axis_label(format!("{} ({})", p.name(), unit.unit_of(p)))
                .x_grid_spacer(crate::views::common::nice_grid)
                .x_axis_formatter(crate::views::common::tick_label)
                .y_axis_formatter(crate::views::common::tick_label)
                .show(ui, |plot_ui| {
                    for sensor in first
                        .sensors
                        .iter()
                        .filter(|s| s.sensor != first.reference && s.parameters().contains(&p))
                    {
                        let colour = colours.colour(&sensor.sensor);
                        let of = |pick: fn(&boresight_core::stats::Summary) -> f64| -> Vec<[f64; 2]> {
                            sweep
                                .columns
                                .iter()
                                .filter_map(|c| {
                                    let report = c.outcome.as_ref().ok()?;
                                    let summary = report.stats(&sensor.sensor, p)?.summary?;
                                    Some([c.order as f64, unit.show(p, pick(&summary))])
                                })
                                .collect()
                        };
                        plot_ui.line(
                            Line::new(format!("{} precision", sensor.sensor), of(|s| s.precision))
                                .color(colour)
                                .width(2.0),
                        );
                        plot_ui.line(
                            Line::new(format!("{} bias", sensor.sensor), of(|s| s.bias))
                                .color(colour)
                                .style(LineStyle::dashed_loose()),
                        );
                    }
                    plot_ui.vline(
                        VLine::new("current L", sweep.settings.order as f64).color(crate::palette::THEORY),
                    );
                    if let Some(order) = sweep.recommended {
                        plot_ui.vline(
                            VLine::new("recommended L", order as f64)
                                .color(crate::palette::UNBIASED)
                                .style(LineStyle::dashed_loose()),
                        );
                    }
                });
        }
    });
}
