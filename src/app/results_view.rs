//! The SPEC §7 results table on screen: verdict colours, tooltips, validity banner,
//! copy as tab-separated text.

use egui::{Color32, RichText};

use super::settings::{AngleUnit, Method, UiSettings};
use crate::analysis::Report;
use crate::analysis::calibrated::CalibratedParam;
use crate::analysis::io::calibrated_table::{CALIBRATED_COLUMNS, calibrated_cells};
use crate::analysis::io::export::{Cell, RESULTS_COLUMNS, RowKind, results_cells};
use crate::analysis::residuals::Parameter;
use crate::analysis::stats::Verdict;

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
        "windows" => "Windows covering this sensor (K_s), or all windows for the reference",
        "precision_cal" => {
            "The sensor's own noise: the sample sd with the reference fit's share taken out (SPEC 9)"
        }
        "se_own" => "Standard error from the sensor's own scatter: s / sqrt(N)",
        "se_fit" => {
            "Standard error the reference fit's error adds to the bias (propagated through each window's fit)"
        }
        "std_error_cal" => "Calibrated standard error of the bias: sqrt(se_own^2 + se_fit^2)",
        "ci95_low_cal" | "ci95_high_cal" => {
            "Calibrated 95 % interval: bias ± t(0.975, t_cal_dof) · std_error_cal"
        }
        "t_cal" => "bias / std_error_cal",
        "t_cal_dof" => "Welch-Satterthwaite degrees of freedom (real, not rounded)",
        "p_value_cal" => "Two-sided p-value of |t_cal|",
        "verdict_cal" => {
            "Calibrated verdict: biased (|t_cal| > T1), unbiased (<= T2), undetermined in between"
        }
        "se_windows" => {
            "Window-clustered standard error, model-free: trust it over std_error_cal for filtered (correlated) tracks"
        }
        "se_windows_dof" => "K_s - 1",
        "ad_a2" | "ad_a2_star" => {
            "Anderson-Darling A^2 (and A*^2 corrected for n) of the reference's studentized residuals"
        }
        "ad_crit_05" | "ad_crit_01" => "Critical values of A*^2 at 5 % and 1 %",
        "ad_p" => "Approximate p-value of A*^2 (D'Agostino & Stephens)",
        "ad_pass" => "The calibrated fit is valid for this parameter when A*^2 <= 1.035",
        "lof_x2" | "lof_dof" | "lof_p" => {
            "Lack of fit: does order L+2 fit the reference clearly better? Chi-square over windows with m >= L+4"
        }
        "lof_pass" => "Passes when p >= 0.01; a failure is a warning to try a higher order",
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
        for (kind, stats) in sensor.rows() {
            rows.push(display_cells(
                kind,
                results_cells(&sensor.sensor, kind, stats),
                unit,
            ));
        }
    }
    rows
}

/// The calibrated table (SPEC §9) as shown.
#[must_use]
pub fn calibrated_display_rows(report: &Report, unit: AngleUnit) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for sensor in &report.calibrated {
        for p in Parameter::ALL {
            rows.push(display_cells(
                RowKind::Position(p),
                calibrated_cells(&sensor.sensor, p, sensor.param(p)),
                unit,
            ));
        }
    }
    rows
}

fn display_cells(kind: RowKind, cells: Vec<Cell<'_>>, unit: AngleUnit) -> Vec<String> {
    let angle = kind.is_angle();
    cells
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

/// The columns and shown rows of one method's full table.
fn table_of(report: &Report, method: Method, unit: AngleUnit) -> (&'static [&'static str], Vec<Vec<String>>) {
    match method {
        Method::Paper => (&RESULTS_COLUMNS, display_rows(report, unit)),
        Method::Calibrated => (&CALIBRATED_COLUMNS, calibrated_display_rows(report, unit)),
    }
}

/// Tab-separated text of one method's shown table, header first (pastes into a spreadsheet).
#[must_use]
pub fn table_as_tsv(report: &Report, method: Method, unit: AngleUnit) -> String {
    let (columns, rows) = table_of(report, method, unit);
    let mut text = columns.join("\t");
    text.push('\n');
    for row in rows {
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

fn banner_ui(ui: &mut egui::Ui, colour: Color32, text: String) {
    egui::Frame::new()
        .fill(colour.gamma_multiply(0.25))
        .inner_margin(6.0)
        .show(ui, |ui| {
            ui.label(RichText::new(text).color(ui.visuals().strong_text_color()));
        });
}

/// The reference-fit validity banner of the chosen method, with the calibrated mode's
/// lack-of-fit warning.
pub fn validity_banner_ui(ui: &mut egui::Ui, report: &Report, method: Method) {
    let order = report.settings.order;
    match method {
        Method::Paper if report.validity.valid => banner_ui(
            ui,
            UNBIASED,
            format!(
                "Reference fit valid (paper): `{}` residuals pass K-S and chi-square for range, azimuth and elevation (order {order}).",
                report.reference
            ),
        ),
        Method::Paper => banner_ui(
            ui,
            BIASED,
            format!(
                "Reference fit NOT valid (paper): {}. The fit under- or over-fits: try another order or window length.",
                report.validity.failures.join("; ")
            ),
        ),
        Method::Calibrated => {
            let validity = &report.calibrated_validity;
            if validity.valid {
                banner_ui(
                    ui,
                    UNBIASED,
                    format!(
                        "Reference fit valid (calibrated): `{}` studentized residuals pass Anderson-Darling (A*2 <= 1.035) for range, azimuth and elevation (order {order}).",
                        report.reference
                    ),
                );
            } else {
                banner_ui(
                    ui,
                    BIASED,
                    format!(
                        "Reference fit NOT valid (calibrated): {}. Try another order or window length.",
                        validity.failures.join("; ")
                    ),
                );
            }
            if !validity.lack_of_fit.is_empty() {
                banner_ui(
                    ui,
                    UNDETERMINED,
                    format!(
                        "Lack of fit (a warning): {}. Order {order} leaves structure in the reference track; the order sweep recommends an order.",
                        validity.lack_of_fit.join("; ")
                    ),
                );
            }
        }
    }
}

/// Why the two methods can disagree.
pub const METHOD_HELP: &str = "Paper: the paper's t-test of each sensor's mean residual against the reference's. It ignores that all residuals of a window share the reference fit's error, so it says \"biased\" too often and its interval is too narrow. Calibrated: that error is propagated into each bias (se_fit), so the 95 % interval covers the true bias 95 % of the time and false \"biased\" stays below 1 % per trial (boresight validate).";

/// Paper / Calibrated: which verdict leads.
pub fn method_switch_ui(ui: &mut egui::Ui, method: &mut Method) {
    ui.horizontal(|ui| {
        ui.label("Verdicts first:");
        for m in [Method::Paper, Method::Calibrated] {
            ui.selectable_value(method, m, m.label());
        }
    });
    ui.label(RichText::new(METHOD_HELP).small());
}

/// se_windows this many times SE_cal suggests correlated errors.
pub const CORRELATED_RATIO: f64 = 1.5;

/// What a side-by-side row says beyond the verdicts.
#[must_use]
pub fn row_note(paper: Verdict, calibrated: Option<&CalibratedParam>) -> String {
    let mut notes = Vec::new();
    if let Some(c) = calibrated
        && c.verdict != paper
    {
        notes.push(if paper == Verdict::Biased {
            "the methods differ: the paper's test leaves out the reference fit's error".to_owned()
        } else {
            "the methods differ: compare the two intervals".to_owned()
        });
    }
    if let Some(c) = calibrated
        && let (Some((windows_se, _)), Some(test)) = (c.se_windows, c.test)
        && windows_se > CORRELATED_RATIO * test.std_error
    {
        notes.push(format!(
            "errors look correlated (a filtered track, or a time bias: see Error model): se_windows is {:.1}x SE_cal, trust se_windows",
            windows_se / test.std_error
        ));
    }
    notes.join("; ")
}

fn interval(low: f64, high: f64, p: Parameter, unit: AngleUnit) -> String {
    format!("[{}, {}]", short(unit.show(p, low)), short(unit.show(p, high)))
}

fn method_name(method: Method) -> &'static str {
    match method {
        Method::Paper => "paper",
        Method::Calibrated => "calibrated",
    }
}

/// Both methods' verdicts side by side for every sensor other than the reference,
/// the chosen method's first.
fn verdicts_ui(ui: &mut egui::Ui, report: &Report, method: Method, unit: AngleUnit) {
    let (first, second) = (method, method.other());
    egui::Grid::new("verdicts-side-by-side")
        .striped(true)
        .show(ui, |ui| {
            let headers = [
                "sensor".to_owned(),
                "parameter".to_owned(),
                format!("verdict, {}", method_name(first)),
                format!("verdict, {}", method_name(second)),
                "bias".to_owned(),
                "95 % interval, paper".to_owned(),
                "95 % interval, calibrated".to_owned(),
                "precision / precision_cal".to_owned(),
                "note".to_owned(),
            ];
            for header in headers {
                ui.strong(header);
            }
            ui.end_row();
            for sensor in report.sensors.iter().skip(1) {
                let calibrated = report.calibrated.iter().find(|c| c.sensor == sensor.sensor);
                for p in Parameter::ALL {
                    let paper = sensor.param(p);
                    let cal = calibrated.map(|c| c.param(p));
                    let verdict_of = |m: Method| match m {
                        Method::Paper => Some(paper.verdict),
                        Method::Calibrated => cal.map(|c| c.verdict),
                    };
                    ui.label(&sensor.sensor);
                    let unit_label = unit.unit_of(p);
                    ui.label(format!("{} ({unit_label})", p.name()));
                    for (m, leading) in [(first, true), (second, false)] {
                        let text = verdict_of(m).map_or("-", Verdict::as_str);
                        let mut rich = RichText::new(text);
                        if let Some(colour) = verdict_colour(text) {
                            rich = rich.color(colour);
                        }
                        ui.label(if leading { rich.strong() } else { rich });
                    }
                    let shown = |v: f64| short(unit.show(p, v));
                    ui.label(paper.summary.map_or(String::new(), |s| shown(s.bias)));
                    ui.label(
                        paper
                            .summary
                            .map_or(String::new(), |s| interval(s.ci95_low, s.ci95_high, p, unit)),
                    );
                    ui.label(
                        cal.and_then(|c| c.test)
                            .map_or(String::new(), |t| interval(t.ci95_low, t.ci95_high, p, unit)),
                    );
                    ui.label(format!(
                        "{} / {}",
                        paper.summary.map_or(String::new(), |s| shown(s.precision)),
                        cal.and_then(|c| c.precision_cal).map_or(String::new(), shown)
                    ));
                    ui.label(row_note(paper.verdict, cal));
                    ui.end_row();
                }
            }
        });
}

/// The calibrated verdicts of the window selected in the track view, on its own.
fn selected_window_ui(ui: &mut egui::Ui, report: &Report, number: usize) {
    let Some(window) = report.windows.iter().find(|w| w.window.number == number) else {
        return;
    };
    let verdicts: Vec<String> = window
        .calibrated_stats()
        .iter()
        .skip(1)
        .flat_map(|s| {
            Parameter::ALL.map(|p| {
                let row = s.param(p);
                format!(
                    "{} {} {} (n = {})",
                    s.sensor,
                    p.name(),
                    row.verdict.as_str(),
                    row.n
                )
            })
        })
        .collect();
    ui.label(format!(
        "Selected window {number} (target {}, {:.1}-{:.1} s) on its own, calibrated: {}",
        window.window.target,
        window.window.t_start,
        window.window.t_end,
        if verdicts.is_empty() {
            "no other sensor covered".to_owned()
        } else {
            verdicts.join(", ")
        }
    ));
}

fn full_table_ui(ui: &mut egui::Ui, report: &Report, method: Method, unit: AngleUnit) {
    let (columns, rows) = table_of(report, method, unit);
    // On screen the verdict comes third, where it is seen first; the CSV keeps SPEC order.
    let verdict = columns.iter().position(|c| c.starts_with("verdict")).unwrap_or(0);
    let mut order = vec![0, 1, verdict];
    order.extend((2..columns.len()).filter(|&i| i != verdict));
    egui::ScrollArea::horizontal()
        .id_salt(("table-scroll", method_name(method)))
        .show(ui, |ui| {
            egui::Grid::new(("results-table", method_name(method)))
                .striped(true)
                .min_col_width(40.0)
                .show(ui, |ui| {
                    for &i in &order {
                        ui.strong(columns[i]).on_hover_text(column_tooltip(columns[i]));
                    }
                    ui.end_row();
                    for row in rows {
                        for &i in &order {
                            let text = RichText::new(&row[i]);
                            let text = if i == verdict {
                                verdict_colour(&row[i]).map_or(text.clone(), |c| text.color(c).strong())
                            } else if columns[i].ends_with("_pass") && row[i] == "FAIL" {
                                text.color(BIASED)
                            } else {
                                text
                            };
                            ui.label(text);
                        }
                        ui.end_row();
                    }
                });
        });
}

/// The results view. Returns true when the user asked to copy the table.
pub fn results_ui(ui: &mut egui::Ui, report: &Report, settings: &mut UiSettings) -> bool {
    let unit = settings.angle_unit;
    method_switch_ui(ui, &mut settings.method);
    let method = settings.method;
    validity_banner_ui(ui, report, method);
    for note in [report.range_rate_note(), report.robust_note()]
        .into_iter()
        .flatten()
    {
        ui.label(note);
    }
    let mut copy = false;
    egui::ScrollArea::vertical()
        .id_salt("results-scroll")
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                copy = ui
                .button("Copy table")
                .on_hover_text(
                    "Copy the leading method's full table as tab-separated text (pastes into a spreadsheet)",
                )
                .clicked();
                ui.label(format!(
                    "{} windows, reference `{}`, order {}",
                    report.windows.len(),
                    report.reference,
                    report.settings.order
                ));
            });
            verdicts_ui(ui, report, method, unit);
            if let Some(number) = settings.selected_window {
                selected_window_ui(ui, report, number);
            }
            ui.separator();
            ui.strong(format!("Full table, {}", method.label()));
            full_table_ui(ui, report, method, unit);
            egui::CollapsingHeader::new(format!("Full table, {}", method.other().label()))
                .default_open(false)
                .show(ui, |ui| full_table_ui(ui, report, method.other(), unit));
        });
    copy
}

/// The verdict of one row, for tests and summaries.
#[must_use]
pub fn verdict_of(report: &Report, sensor: &str, p: Parameter) -> Option<Verdict> {
    report.stats(sensor, p).map(|s| s.verdict)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::calibrated::CalibratedTest;

    fn row(verdict: Verdict, se: f64, se_windows: f64) -> CalibratedParam {
        CalibratedParam {
            is_reference: false,
            n: 100,
            windows: 10,
            bias: Some(1.0),
            precision_cal: Some(1.0),
            test: Some(CalibratedTest {
                se_own: se,
                se_fit: 0.0,
                std_error: se,
                ci95_low: 0.0,
                ci95_high: 2.0,
                t: 1.0 / se,
                dof: 99.0,
                crit_01: 2.6,
                crit_001: 3.4,
                p_value: 0.3,
            }),
            verdict,
            se_windows: Some((se_windows, 9)),
            anderson_darling: None,
            lack_of_fit: None,
        }
    }

    #[test]
    fn notes_say_when_methods_differ_and_when_errors_look_correlated() {
        assert_eq!(
            row_note(Verdict::Biased, Some(&row(Verdict::Biased, 0.1, 0.1))),
            ""
        );
        assert!(
            row_note(Verdict::Biased, Some(&row(Verdict::Unbiased, 0.1, 0.1)))
                .contains("leaves out the reference fit")
        );
        assert_eq!(
            row_note(Verdict::Unbiased, Some(&row(Verdict::Unbiased, 0.1, 0.15))),
            "",
            "1.5x is the limit"
        );
        let note = row_note(Verdict::Unbiased, Some(&row(Verdict::Unbiased, 0.1, 0.2)));
        assert!(note.contains("correlated") && note.contains("2.0x"), "{note}");
    }
}
