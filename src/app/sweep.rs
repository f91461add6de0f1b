//! The order sweep: bias and precision per sensor and parameter for several orders,
//! side by side like the paper's Tables 3–5, with fit validity per order.

use super::settings::AngleUnit;
use crate::analysis::residuals::Parameter;
use crate::analysis::{CorrectedTrial, Report, Settings, analyze};

/// Orders the sweep always shows (the paper's), plus the current one.
pub const SWEEP_ORDERS: [usize; 4] = [3, 5, 7, 9];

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
}

/// Analyses the trial at each sweep order (and the current one).
#[must_use]
pub fn compute_sweep(corrected: &std::sync::Arc<CorrectedTrial>, settings: &Settings) -> Sweep {
    let mut orders = SWEEP_ORDERS.to_vec();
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
        .collect();
    Sweep {
        trial: std::sync::Arc::clone(corrected),
        settings: settings.clone(),
        columns,
    }
}

/// The sweep table.
pub fn sweep_ui(ui: &mut egui::Ui, sweep: &Sweep, unit: AngleUnit) {
    ui.label("Bias / precision per order (residuals against each order's reference fit).");
    let Some(first) = sweep.columns.iter().find_map(|c| c.outcome.as_ref().ok()) else {
        ui.label("No order could be analysed.");
        return;
    };
    egui::ScrollArea::both().id_salt("sweep-scroll").show(ui, |ui| {
        egui::Grid::new("sweep-grid").striped(true).show(ui, |ui| {
            ui.strong("sensor");
            ui.strong("parameter");
            for column in &sweep.columns {
                let current = column.order == sweep.settings.order;
                ui.strong(format!(
                    "L = {}{}",
                    column.order,
                    if current { " (current)" } else { "" }
                ));
            }
            ui.end_row();
            ui.label("fit validity");
            ui.label("");
            for column in &sweep.columns {
                match &column.outcome {
                    Ok(report) if report.validity.valid => {
                        ui.colored_label(super::results_view::UNBIASED, "valid");
                    }
                    Ok(report) => {
                        ui.colored_label(super::results_view::BIASED, "NOT valid")
                            .on_hover_text(report.validity.failures.join("\n"));
                    }
                    Err(e) => {
                        ui.colored_label(super::results_view::BIASED, "error")
                            .on_hover_text(e);
                    }
                }
            }
            ui.end_row();
            for sensor in &first.sensors {
                for p in Parameter::ALL {
                    ui.label(&sensor.sensor);
                    let unit_label = if p == Parameter::Range { "m" } else { unit.label() };
                    ui.label(format!("{} ({unit_label})", p.name()));
                    for column in &sweep.columns {
                        let cell = column
                            .outcome
                            .as_ref()
                            .ok()
                            .and_then(|r| r.stats(&sensor.sensor, p))
                            .and_then(|s| s.summary)
                            .map_or_else(String::new, |s| {
                                let scale = |v: f64| {
                                    if p == Parameter::Range {
                                        v
                                    } else {
                                        unit.from_degrees(v)
                                    }
                                };
                                format!("{:.4} / {:.4}", scale(s.bias), scale(s.precision))
                            });
                        ui.label(cell);
                    }
                    ui.end_row();
                }
            }
        });
    });
}
