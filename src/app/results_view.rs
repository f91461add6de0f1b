//! The SPEC §7 results table on screen: verdict colours, tooltips, validity banner,
//! copy as tab-separated text.

use egui::{Color32, RichText};

use super::settings::AngleUnit;
use crate::analysis::Report;
use crate::analysis::io::export::{Cell, RESULTS_COLUMNS, results_cells};
use crate::analysis::residuals::Parameter;
use crate::analysis::stats::{ParamStats, Verdict};

pub const BIASED: Color32 = Color32::from_rgb(220, 60, 50);
pub const UNBIASED: Color32 = Color32::from_rgb(40, 160, 70);
pub const UNDETERMINED: Color32 = Color32::from_rgb(220, 150, 30);

/// What each column tests or means, with its threshold.
#[must_use]
pub fn column_tooltip(column: &str) -> &'static str {
    match column {
        "sensor" => "Sensor name; the reference sensor comes first",
        "parameter" => "Measured parameter: range, azimuth or elevation",
        "unit" => "Unit of bias, precision, standard error and interval",
        "n" => "Number of residuals pooled over all windows",
        "bias" => "Mean residual against the reference fit (paper Eq. 12)",
        "precision" => "Sample standard deviation of the residuals, divisor n - 1 (Eq. 13)",
        "std_error" => "Standard error of the bias: precision / sqrt(n)",
        "ci95_low" | "ci95_high" => "95 % interval of the bias: bias ± t(0.975, n-1) · std_error",
        "ks_d" => "Kolmogorov-Smirnov distance D between the normalised residuals and N(0,1) (Eq. 15)",
        "ks_threshold" => "K-S threshold 1.36 / sqrt(n - 1), the paper's 95 % value",
        "ks_pass" => "K-S normality check passes when D <= threshold",
        "chi2" => "Chi-square statistic over k = min(20, n/5) equiprobable bins (Eq. 16); needs n >= 20",
        "chi2_dof" => "Chi-square degrees of freedom k - 3",
        "chi2_threshold" => "0.99 quantile of chi-square(k - 3)",
        "chi2_pass" => "Chi-square normality check passes when chi2 < threshold",
        "t" => "Two-sample Student t of this sensor's bias against the reference's (Eq. 17)",
        "t_dof" => "Degrees of freedom n1 + n2 - 2",
        "t_crit_01" => "T2 = t(0.995, dof): |t| <= T2 is unbiased (two-sided 0.01 level)",
        "t_crit_001" => "T1 = t(0.9995, dof): |t| > T1 is biased (two-sided 0.001 level)",
        "p_value" => "Two-sided p-value of |t|",
        "verdict" => {
            "biased (|t| > T1), unbiased (|t| <= T2), undetermined in between; reference for the reference sensor"
        }
        _ => "",
    }
}

fn short(value: f64) -> String {
    if value == 0.0 {
        "0".into()
    } else if value.abs() >= 1e-3 && value.abs() < 1e6 {
        let digits = (5 - value.abs().log10().floor() as i32).clamp(0, 8) as usize;
        format!("{value:.digits$}")
    } else {
        format!("{value:.4e}")
    }
}

/// The table as shown: angles in the chosen unit, numbers shortened.
#[must_use]
pub fn display_rows(report: &Report, unit: AngleUnit) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for sensor in &report.sensors {
        for p in Parameter::ALL {
            rows.push(display_row(&sensor.sensor, p, sensor.param(p), unit));
        }
    }
    rows
}

fn display_row(sensor: &str, p: Parameter, stats: &ParamStats, unit: AngleUnit) -> Vec<String> {
    let angle = p != Parameter::Range;
    results_cells(sensor, p, stats)
        .into_iter()
        .enumerate()
        .map(|(column, cell)| match cell {
            // The unit column follows the angle unit shown.
            Cell::Text(_) if column == 2 && angle => unit.label().to_owned(),
            Cell::Text(text) => text.to_owned(),
            Cell::Count(n) => n.to_string(),
            Cell::Measure(v) if angle => short(unit.from_degrees(v)),
            Cell::Measure(v) | Cell::Number(v) => short(v),
            Cell::Flag(pass) => if pass { "pass" } else { "FAIL" }.to_owned(),
            Cell::Empty => String::new(),
        })
        .collect()
}

/// Tab-separated text of the shown table, header first (pastes into a spreadsheet).
#[must_use]
pub fn table_as_tsv(report: &Report, unit: AngleUnit) -> String {
    let mut text = RESULTS_COLUMNS.join("\t");
    text.push('\n');
    for row in display_rows(report, unit) {
        text.push_str(&row.join("\t"));
        text.push('\n');
    }
    text
}

#[must_use]
pub fn verdict_colour(verdict: &str) -> Option<Color32> {
    match verdict {
        "biased" => Some(BIASED),
        "unbiased" => Some(UNBIASED),
        "undetermined" => Some(UNDETERMINED),
        _ => None,
    }
}

/// The reference-fit validity banner.
pub fn validity_banner_ui(ui: &mut egui::Ui, report: &Report) {
    let (colour, text) = if report.validity.valid {
        (
            UNBIASED,
            format!(
                "Reference fit valid: `{}` residuals pass K-S and chi-square for range, azimuth and elevation (order {}).",
                report.reference, report.settings.order
            ),
        )
    } else {
        (
            BIASED,
            format!(
                "Reference fit NOT valid: {}. The fit under- or over-fits: try another order or window length.",
                report.validity.failures.join("; ")
            ),
        )
    };
    egui::Frame::new()
        .fill(colour.gamma_multiply(0.25))
        .inner_margin(6.0)
        .show(ui, |ui| {
            ui.label(RichText::new(text).color(ui.visuals().strong_text_color()));
        });
}

/// The results view. Returns true when the user asked to copy the table.
pub fn results_ui(ui: &mut egui::Ui, report: &Report, unit: AngleUnit) -> bool {
    validity_banner_ui(ui, report);
    let mut copy = false;
    ui.horizontal(|ui| {
        copy = ui
            .button("Copy table")
            .on_hover_text("Copy the table as tab-separated text (pastes into a spreadsheet)")
            .clicked();
        ui.label(format!(
            "{} windows, reference `{}`, order {}",
            report.windows.len(),
            report.reference,
            report.settings.order
        ));
    });
    egui::ScrollArea::both().id_salt("results-scroll").show(ui, |ui| {
        egui::Grid::new("results-table")
            .striped(true)
            .min_col_width(40.0)
            .show(ui, |ui| {
                let order = screen_order();
                for &i in &order {
                    ui.strong(RESULTS_COLUMNS[i])
                        .on_hover_text(column_tooltip(RESULTS_COLUMNS[i]));
                }
                ui.end_row();
                for row in display_rows(report, unit) {
                    for &i in &order {
                        let (column, cell) = (RESULTS_COLUMNS[i], row[i].clone());
                        let text = RichText::new(&cell);
                        let text = match column {
                            "verdict" => {
                                verdict_colour(&cell).map_or(text.clone(), |c| text.color(c).strong())
                            }
                            "ks_pass" | "chi2_pass" if cell == "FAIL" => text.color(BIASED),
                            _ => text,
                        };
                        ui.label(text);
                    }
                    ui.end_row();
                }
            });
    });
    copy
}

/// On screen the verdict comes third, where it is seen first; the CSV keeps SPEC order.
fn screen_order() -> Vec<usize> {
    let verdict = RESULTS_COLUMNS.len() - 1;
    let mut order = vec![0, 1, verdict];
    order.extend(2..verdict);
    order
}

/// The verdict of one row, for tests and summaries.
#[must_use]
pub fn verdict_of(report: &Report, sensor: &str, p: Parameter) -> Option<Verdict> {
    report.stats(sensor, p).map(|s| s.verdict)
}
