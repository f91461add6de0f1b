//! The results view: both methods' verdicts side by side, the method §7 / §9 tables
//! drawn from the export's typed cells, the validity banner, copy as tab-separated text.

use egui::{Color32, RichText};

use crate::action::Action;
use crate::long_list::{SHOWN_IN_FULL, folded_ui, long_list_ui};
use crate::palette::{self, BIASED, UNBIASED, UNDETERMINED};
use crate::settings::{AngleUnit, Method, UiSettings};
use boresight_core::acceptance::{AcceptanceRow, Limits, Tolerance, acceptance};
use boresight_core::calibrated::{CORRELATED_RATIO, CalibratedParam};
use boresight_core::notices::{Notice, Severity};
use boresight_core::stats::Verdict;
use boresight_core::{Parameter, Report, RowKind};
use boresight_io::tables::calibrated::{CALIBRATED_COLUMNS, calibrated_cells};
use boresight_io::tables::export::{RESULTS_COLUMNS, results_cells};
use boresight_io::tables::model::{Cell, Column};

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

/// Decimals a measured value is shown with: a millimetre, a mm/s, a hundredth of a
/// milliradian, or 1e-5 degrees (about 0.2 µrad): finer than any sensor resolves, so a
/// reference's own bias of -6.9e-14 m reads as the zero it is.
fn measure_decimals(kind: RowKind, unit: AngleUnit) -> usize {
    match (kind.is_angle(), unit) {
        (true, AngleUnit::Degrees) => 5,
        (false, _) | (true, AngleUnit::Milliradians) => 3,
    }
}

/// A measured value (a bias, a precision, an interval end) to fixed decimals, with no
/// "-0.000".
fn measure(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text.trim_start_matches('-').to_owned()
    } else {
        text
    }
}

/// One cell as shown: its text, and what it is, for its colour.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ShownCell {
    pub text: String,
    pub kind: ShownKind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ShownKind {
    Plain,
    Verdict(Verdict),
    Pass(bool),
}

impl ShownCell {
    /// A typed cell as the screen shows it: angles in the chosen unit, numbers shortened.
    fn of(cell: Cell<'_>, kind: RowKind, unit: AngleUnit) -> Self {
        let angle = kind.is_angle();
        let plain = |text: String| ShownCell {
            text,
            kind: ShownKind::Plain,
        };
        match cell {
            Cell::Unit(_) if angle => plain(unit.label().to_owned()),
            Cell::Measure(v) if angle => plain(measure(unit.from_degrees(v), measure_decimals(kind, unit))),
            Cell::Measure(v) => plain(measure(v, measure_decimals(kind, unit))),
            Cell::Number(v) => plain(short(v)),
            Cell::Pass(pass) => ShownCell {
                text: if pass { "pass" } else { "FAIL" }.to_owned(),
                kind: ShownKind::Pass(pass),
            },
            Cell::Verdict(verdict) => ShownCell {
                text: verdict.as_str().to_owned(),
                kind: ShownKind::Verdict(verdict),
            },
            Cell::Text(_) | Cell::Unit(_) | Cell::Count(_) | Cell::Empty => plain(cell.to_csv()),
        }
    }

    fn rich(&self) -> RichText {
        let text = RichText::new(&self.text);
        match self.kind {
            ShownKind::Plain | ShownKind::Pass(true) => text,
            ShownKind::Pass(false) => text.color(BIASED),
            ShownKind::Verdict(verdict) => {
                palette::verdict(verdict).map_or(text.clone(), |c| text.color(c).strong())
            }
        }
    }
}

/// One method's full table as shown: its columns and rows.
pub(crate) struct ShownTable {
    pub columns: &'static [Column],
    pub rows: Vec<Vec<ShownCell>>,
}

impl ShownTable {
    /// The chosen method's full table (method §7 or §9), as shown in `unit`.
    #[must_use]
    pub fn of(report: &Report, method: Method, unit: AngleUnit) -> Self {
        let shown = |kind: RowKind, cells: Vec<Cell<'_>>| -> Vec<ShownCell> {
            cells.into_iter().map(|c| ShownCell::of(c, kind, unit)).collect()
        };
        match method {
            Method::Paper => ShownTable {
                columns: &RESULTS_COLUMNS,
                rows: report
                    .sensors
                    .iter()
                    .flat_map(|sensor| {
                        sensor
                            .rows()
                            .into_iter()
                            .map(|(kind, stats)| shown(kind, results_cells(&sensor.sensor, kind, stats)))
                    })
                    .collect(),
            },
            Method::Calibrated => ShownTable {
                columns: &CALIBRATED_COLUMNS,
                rows: report
                    .calibrated
                    .iter()
                    .flat_map(|sensor| {
                        sensor.parameters().into_iter().map(|p| {
                            shown(
                                RowKind::Position(p),
                                calibrated_cells(&sensor.sensor, p, sensor.param(p)),
                            )
                        })
                    })
                    .collect(),
            },
        }
    }

    /// Tab-separated text, header first (pastes into a spreadsheet).
    #[must_use]
    pub fn to_tsv(&self) -> String {
        let mut text = self.columns.iter().map(|c| c.name).collect::<Vec<_>>().join("\t");
        text.push('\n');
        for row in &self.rows {
            let cells: Vec<&str> = row.iter().map(|c| c.text.as_str()).collect();
            text.push_str(&cells.join("\t"));
            text.push('\n');
        }
        text
    }

    /// Column order on screen: the verdict third, where it is seen first (the CSV keeps
    /// the method's order).
    fn screen_order(&self) -> Vec<usize> {
        let verdict = self
            .rows
            .first()
            .and_then(|row| row.iter().position(|c| matches!(c.kind, ShownKind::Verdict(_))));
        let Some(verdict) = verdict.filter(|&v| v >= 2) else {
            return (0..self.columns.len()).collect();
        };
        let mut order = vec![0, 1, verdict];
        order.extend((2..self.columns.len()).filter(|&i| i != verdict));
        order
    }
}

/// Tab-separated text of one method's shown table, header first.
#[must_use]
pub(crate) fn table_as_tsv(report: &Report, method: Method, unit: AngleUnit) -> String {
    ShownTable::of(report, method, unit).to_tsv()
}

fn banner_ui(ui: &mut egui::Ui, colour: Color32, text: String) {
    egui::Frame::new()
        .fill(colour.gamma_multiply(0.25))
        .inner_margin(6.0)
        .show(ui, |ui| {
            ui.label(RichText::new(text).color(ui.visuals().strong_text_color()));
        });
}

/// Every notice of the analysis as a banner coloured by its severity: the list the CLI
/// summary and the report show, in the same order and words. Past the first few
/// warnings the rest fold where the next would be, so a recording with a warning per
/// target cannot push whether the reference fit holds, or the table, off the window.
pub(crate) fn notices_ui(ui: &mut egui::Ui, notices: &[Notice]) {
    let is_warning = |n: &&Notice| n.severity == Severity::Warning;
    let folded: Vec<&Notice> = notices.iter().filter(is_warning).skip(SHOWN_IN_FULL).collect();
    let mut warnings = 0;
    for notice in notices {
        if is_warning(&notice) {
            warnings += 1;
            if warnings == SHOWN_IN_FULL + 1 {
                folded_ui(
                    ui,
                    "notices",
                    "warning",
                    severity_colour(Severity::Warning),
                    folded.len(),
                    |ui| {
                        for notice in &folded {
                            banner_ui(ui, severity_colour(notice.severity), notice.sentence());
                        }
                    },
                );
            }
            if warnings > SHOWN_IN_FULL {
                continue;
            }
        }
        banner_ui(ui, severity_colour(notice.severity), notice.sentence());
    }
}

/// Above the plots: only the notices that fail or warn, one line each.
pub(crate) fn warnings_ui(ui: &mut egui::Ui, notices: &[Notice]) {
    // The bad first, each kind in one list that folds when long: a recording with a
    // warning per target would otherwise push the view off the window.
    for (severity, what) in [(Severity::Bad, "problem"), (Severity::Warning, "warning")] {
        let lines: Vec<String> = notices
            .iter()
            .filter(|n| n.severity == severity)
            .map(Notice::sentence)
            .collect();
        long_list_ui(ui, what, what, severity_colour(severity), &lines);
    }
}

fn severity_colour(severity: Severity) -> Color32 {
    match severity {
        Severity::Good => UNBIASED,
        Severity::Bad => BIASED,
        Severity::Warning => UNDETERMINED,
        Severity::Note => palette::OUTLIER,
    }
}

/// Why the two methods can disagree.
pub(crate) const METHOD_HELP: &str = "Paper: the paper's t-test of each sensor's mean residual against the reference's. It ignores that all residuals of a window share the reference fit's error, so it says \"biased\" too often and its interval is too narrow. Calibrated: that error is propagated into each bias (se_fit), so the 95 % interval covers the true bias 95 % of the time and false \"biased\" stays below 1 % per trial (boresight validate).";

/// Paper / Calibrated: which verdict leads, and the limits file's button.
fn method_switch_ui(
    ui: &mut egui::Ui,
    method: &mut Method,
    limits: Option<&Limits>,
    actions: &mut Vec<Action>,
) {
    ui.horizontal(|ui| {
        ui.label("Verdicts first:");
        for m in [Method::Paper, Method::Calibrated] {
            ui.selectable_value(method, m, m.label());
        }
        ui.separator();
        if ui
            .button("Limits…")
            .on_hover_text("Pick a limits CSV (sensor,parameter,unit,bias_limit,precision_limit): each sensor's bias and precision are then judged within, exceeds or not shown against its tolerance")
            .clicked()
        {
            actions.push(Action::PickLimits);
        }
        if let Some(limits) = limits {
            ui.label(format!("Tolerances from {}", limits.file));
        }
    });
    ui.label(RichText::new(METHOD_HELP).small());
}

/// What a side-by-side row says beyond the verdicts.
#[must_use]
pub(crate) fn row_note(paper: Verdict, calibrated: Option<&CalibratedParam>) -> String {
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
    let decimals = measure_decimals(RowKind::Position(p), unit);
    format!(
        "[{}, {}]",
        measure(unit.show(p, low), decimals),
        measure(unit.show(p, high), decimals)
    )
}

fn method_name(method: Method) -> &'static str {
    match method {
        Method::Paper => "paper",
        Method::Calibrated => "calibrated",
    }
}

fn tolerance_colour(verdict: Tolerance) -> Color32 {
    match verdict {
        Tolerance::Within => UNBIASED,
        Tolerance::Exceeds => BIASED,
        Tolerance::NotShown => palette::OUTLIER,
    }
}

/// The tolerance verdicts of one row, coloured, with its limits and intervals on hover.
fn tolerance_ui(ui: &mut egui::Ui, row: Option<&AcceptanceRow>, has_limits: bool) {
    let Some(row) = row else {
        ui.label(if has_limits { "no limit" } else { "" });
        return;
    };
    let unit = row.kind.unit();
    let mut hover = Vec::new();
    ui.horizontal(|ui| {
        for (what, verdict, limit, interval, level, sign) in [
            ("bias", row.bias_verdict, row.bias_limit, row.bias_90, "90", "±"),
            ("precision", row.precision_verdict, row.precision_limit, row.precision_95, "95", ""),
        ] {
            let Some(limit) = limit else { continue };
            let Some(verdict) = verdict else {
                ui.label(format!("{what}: no calibrated row"));
                continue;
            };
            ui.label(RichText::new(format!("{what} {}", verdict.as_str())).color(tolerance_colour(verdict)));
            if let Some((low, high)) = interval {
                hover.push(format!(
                    "{what}: limit {sign}{} {} ({limit} {unit}); {level} % interval {low:.6} to {high:.6} {unit}",
                    limit / row.limit_scale,
                    row.limit_unit
                ));
            }
        }
    })
    .response
    .on_hover_text(hover.join("\n"));
}

/// Both methods' verdicts side by side for every sensor other than the reference,
/// the chosen method's first.
fn verdicts_ui(
    ui: &mut egui::Ui,
    report: &Report,
    notices: &[Notice],
    method: Method,
    unit: AngleUnit,
    limits: Option<&Limits>,
) {
    let (first, second) = (method, method.other());
    let accepted = limits.map(|l| acceptance(report, l)).unwrap_or_default();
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
                "tolerance".to_owned(),
                "note".to_owned(),
            ];
            for header in headers {
                ui.strong(header);
            }
            ui.end_row();
            for sensor in report.sensors.iter().skip(1) {
                let calibrated = report.calibrated_of(&sensor.sensor);
                for p in sensor.parameters() {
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
                        let verdict = verdict_of(m);
                        let mut rich = RichText::new(verdict.map_or("-", Verdict::as_str));
                        if let Some(colour) = verdict.and_then(palette::verdict) {
                            rich = rich.color(colour);
                        }
                        ui.label(if leading { rich.strong() } else { rich });
                    }
                    let decimals = measure_decimals(RowKind::Position(p), unit);
                    let shown = |v: f64| measure(unit.show(p, v), decimals);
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
                    tolerance_ui(
                        ui,
                        accepted
                            .iter()
                            .find(|r| r.sensor == sensor.sensor && r.kind == RowKind::Position(p)),
                        limits.is_some(),
                    );
                    // A warning about this sensor (its clock) stands beside its verdicts.
                    let warned = notices
                        .iter()
                        .find(|n| n.sensor.as_deref() == Some(sensor.sensor.as_str()));
                    ui.horizontal(|ui| {
                        ui.label(row_note(paper.verdict, cal));
                        if let Some(notice) = warned {
                            ui.colored_label(severity_colour(notice.severity), "see the warning above")
                                .on_hover_text(notice.sentence());
                        }
                    });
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
            s.parameters().into_iter().map(|p| {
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
    let table = ShownTable::of(report, method, unit);
    let order = table.screen_order();
    egui::ScrollArea::horizontal()
        .id_salt(("table-scroll", method_name(method)))
        .show(ui, |ui| {
            egui::Grid::new(("results-table", method_name(method)))
                .striped(true)
                .min_col_width(40.0)
                .show(ui, |ui| {
                    for &i in &order {
                        let column = table.columns[i];
                        ui.strong(column.name).on_hover_text(column.help);
                    }
                    ui.end_row();
                    for row in &table.rows {
                        for &i in &order {
                            ui.label(row[i].rich());
                        }
                        ui.end_row();
                    }
                });
        });
}

/// The results view with the analysis' `notices`, judged against `limits` when a
/// limits file is loaded.
pub(crate) fn results_ui(
    ui: &mut egui::Ui,
    report: &Report,
    notices: &[Notice],
    settings: &mut UiSettings,
    limits: Option<&Limits>,
    actions: &mut Vec<Action>,
) {
    let unit = settings.angle_unit;
    method_switch_ui(ui, &mut settings.method, limits, actions);
    let method = settings.method;
    notices_ui(ui, notices);
    egui::ScrollArea::vertical()
        .id_salt("results-scroll")
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                if ui
                    .button("Copy table")
                    .on_hover_text(
                        "Copy the leading method's full table as tab-separated text (pastes into a spreadsheet)",
                    )
                    .clicked()
                {
                    actions.push(Action::CopyResultsTable);
                }
                ui.label(format!(
                    "{} windows, reference `{}`, order {}",
                    report.windows.len(),
                    report.reference,
                    report.settings.order
                ));
            });
            verdicts_ui(ui, report, notices, method, unit, limits);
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use boresight_core::calibrated::CalibratedTest;
    use egui_kittest::Harness;
    use egui_kittest::kittest::Queryable as _;

    #[test]
    fn many_warnings_fold_and_leave_the_fit_verdict_on_screen() {
        let mut notices: Vec<Notice> = (0..60)
            .map(|i| Notice {
                severity: Severity::Warning,
                text: format!("target T{i:04} jumps"),
                sensor: None,
            })
            .collect();
        notices.push(Notice {
            severity: Severity::Good,
            text: "reference fit: valid".into(),
            sensor: None,
        });
        let mut harness = Harness::builder()
            .with_size(egui::vec2(800.0, 400.0))
            .build_ui(|ui| notices_ui(ui, &notices));
        harness.run();
        assert!(harness.query_by_label("Target T0002 jumps").is_some());
        assert!(harness.query_by_label("Target T0003 jumps").is_none(), "folded");
        let verdict = harness.get_by_label("Reference fit: valid").rect();
        assert!(
            verdict.max.y < 400.0,
            "the fit's verdict on screen at {verdict:?}"
        );
        harness.get_by_label("57 more warnings").click();
        harness.run();
        assert!(harness.query_by_label("Target T0003 jumps").is_some(), "opened");
        let verdict = harness.get_by_label("Reference fit: valid").rect();
        assert!(
            verdict.max.y < 400.0,
            "still on screen when opened, at {verdict:?}"
        );
    }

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
    fn measured_values_read_to_fixed_decimals_and_never_as_minus_zero() {
        let range = RowKind::Position(Parameter::Range);
        let azimuth = RowKind::Position(Parameter::Azimuth);
        let cell = |v: f64, kind: RowKind, unit: AngleUnit| ShownCell::of(Cell::Measure(v), kind, unit).text;
        assert_eq!(cell(-6.9031e-14, range, AngleUnit::Degrees), "0.000");
        assert_eq!(cell(6.1734, range, AngleUnit::Degrees), "6.173");
        assert_eq!(cell(-0.047_123_4, azimuth, AngleUnit::Degrees), "-0.04712");
        assert_eq!(cell(1.0, azimuth, AngleUnit::Milliradians), "17.453");
        assert_eq!(cell(-1e-9, azimuth, AngleUnit::Milliradians), "0.000");
        assert_eq!(
            interval(-0.0004, 12.25, Parameter::Range, AngleUnit::Degrees),
            "[0.000, 12.250]"
        );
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
