//! The order sweep: bias and precision per sensor and parameter for several orders,
//! side by side like the paper's Tables 3–5, with both methods' fit validity, the
//! lack-of-fit p-value and a recommended order (SPEC §9).

use super::results_view::{BIASED, UNBIASED, UNDETERMINED};
use super::settings::AngleUnit;
use crate::analysis::report::{RECOMMENDABLE_ORDERS, recommended_order};
use crate::analysis::residuals::Parameter;
use crate::analysis::{CorrectedTrial, Report, Settings, analyze};

/// One order's outcome.
pub struct SweepColumn {
    pub order: usize,
    pub outcome: Result<Report, String>,
}

/// Results of the sweep for the settings it was computed with.
pub struct Sweep {
    pub trial: std::sync::Arc<CorrectedTrial>,
    pub settings: Settings,
    pub columns: Vec<SweepColumn>,
    /// Among orders 1..=12 (SPEC §9 validity and lack of fit).
    pub recommended: Option<usize>,
}

/// Analyses the trial at each sweep order (and the current one).
#[must_use]
pub fn compute_sweep(corrected: &std::sync::Arc<CorrectedTrial>, settings: &Settings) -> Sweep {
    let mut orders: Vec<usize> = RECOMMENDABLE_ORDERS.collect();
    if !orders.contains(&settings.order) {
        orders.push(settings.order);
        orders.sort_unstable();
    }
    let columns = orders
        .into_iter()
        .map(|order| {
            let mut s = settings.clone();
            s.order = order;
            SweepColumn {
                order,
                outcome: analyze(corrected, &s).map_err(|e| e.to_string()),
            }
        })
        .collect::<Vec<_>>();
    let recommended = recommended_order(columns.iter().filter_map(|c| {
        let report = c.outcome.as_ref().ok()?;
        RECOMMENDABLE_ORDERS
            .contains(&c.order)
            .then_some((c.order, report))
    }));
    Sweep {
        trial: std::sync::Arc::clone(corrected),
        settings: settings.clone(),
        columns,
        recommended,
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

/// The sweep table.
pub fn sweep_ui(ui: &mut egui::Ui, sweep: &Sweep, unit: AngleUnit) {
    ui.label("Bias / precision per order (residuals against each order's reference fit).");
    match sweep.recommended {
        Some(order) => ui.label(format!(
            "Recommended order: L = {order}, the smallest of 1..=12 whose calibrated fit is valid (Anderson-Darling) and passes lack of fit for range, azimuth and elevation (if none does: the one whose smallest lack-of-fit p is largest)."
        )),
        None => ui.label("No order could be recommended: no order of 1..=12 could be analysed."),
    };
    let Some(first) = sweep.columns.iter().find_map(|c| c.outcome.as_ref().ok()) else {
        ui.label("No order could be analysed.");
        return;
    };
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
                ui.strong(title);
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
                for p in Parameter::ALL {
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
                                format!("{:.4} / {:.4}", unit.show(p, s.bias), unit.show(p, s.precision))
                            });
                        ui.label(cell);
                    }
                    ui.end_row();
                }
            }
        });
    });
}
