//! The trial report: one self-contained HTML file (no scripts, fonts or images from
//! elsewhere) with the verdicts, both methods' tables, the plots as inline SVG, the
//! settings, the warnings and where every number came from. It prints to PDF from a
//! browser: a print stylesheet keeps each section on its own pages.

use std::path::Path;

use crate::user_files::input_hash::sha256_of;
use maud::{DOCTYPE, Markup, PreEscaped, html};

use super::figures::plots_section;
use crate::palette::{self, css};
use crate::tables::calibrated::{CALIBRATED_COLUMNS, calibrated_rows};
use crate::tables::export::{RESULTS_COLUMNS, results_rows};
use crate::tables::model::column_names;
use boresight_core::acceptance::{AcceptanceRow, Limits, Tolerance, precision_interval};
use boresight_core::calibrated::CalibratedParam;
use boresight_core::clock::epoch_text;
use boresight_core::error_model::{SensorErrorModel, Term};
use boresight_core::geometry::CorrectedTrial;
use boresight_core::load_context::LoadContext;
use boresight_core::notices::{Notice, Severity};
use boresight_core::quantity::RowKind;
use boresight_core::report::Report;
use boresight_core::settings::{Method, WindowMode};
use boresight_core::stats::Verdict;
use boresight_core::sweep::Sweep;

/// Where the report's numbers came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// "boresight analyze …" or "the workbench".
    pub produced_by: String,
    /// The trial's name, date, profiles and renames.
    pub context: LoadContext,
    /// When, as an RFC 3339 UTC time.
    pub generated_utc: String,
    pub inputs: Vec<InputFile>,
}

/// One input file as it was read.
#[derive(Debug, Clone, PartialEq)]
pub struct InputFile {
    pub name: String,
    pub bytes: u64,
    /// Data rows (CSV and NMEA lines that are not headers, comments or blank; ASTERIX records).
    pub rows: u64,
    pub sha256: String,
}

impl InputFile {
    /// The records an ASTERIX input held (the report counts records, not lines).
    #[must_use]
    pub fn asterix_records(corrected: &CorrectedTrial, file: &str) -> Option<u64> {
        corrected
            .trial
            .asterix
            .iter()
            .find(|c| c.file == file)
            .map(|c| c.records as u64)
    }

    /// Reads the file again for its size, rows and hash.
    ///
    /// # Errors
    /// The file cannot be read.
    pub fn of(path: &Path, asterix_records: Option<u64>) -> std::io::Result<Self> {
        let bytes = std::fs::read(path)?;
        Ok(Self::of_bytes(
            &path.display().to_string(),
            &bytes,
            asterix_records,
        ))
    }

    /// The same for contents in memory.
    #[must_use]
    pub fn of_bytes(name: &str, bytes: &[u8], asterix_records: Option<u64>) -> Self {
        InputFile {
            name: name.to_owned(),
            bytes: bytes.len() as u64,
            rows: asterix_records.unwrap_or_else(|| text_rows(bytes)),
            sha256: sha256_of(bytes),
        }
    }
}

/// Lines that are neither blank nor comments, less the header.
fn text_rows(bytes: &[u8]) -> u64 {
    let lines = bytes
        .split(|&b| b == b'\n')
        .filter(|l| {
            let l = l.trim_ascii();
            !l.is_empty() && !l.starts_with(b"#")
        })
        .count() as u64;
    lines.saturating_sub(1)
}

/// The current time as RFC 3339 UTC, or `SOURCE_DATE_EPOCH`'s when it is set (the
/// reproducible-builds convention: a report made twice is then the same bytes).
#[must_use]
pub(crate) fn generated_now() -> String {
    let seconds = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok());
    let time = match seconds.and_then(|s| jiff::Timestamp::from_second(s).ok()) {
        Some(t) => t,
        None => jiff::Timestamp::now(),
    };
    time.strftime("%Y-%m-%dT%H:%M:%SZ").to_string()
}

/// What a report holds besides the analysis itself.
struct ReportInputs<'a> {
    pub corrected: &'a CorrectedTrial,
    pub report: &'a Report,
    pub sweep: Option<&'a Sweep>,
    pub error_models: Option<&'a [SensorErrorModel]>,
    pub first: Method,
    pub provenance: Provenance,
    /// Acceptance against tolerances, when limits were given.
    pub acceptance: Option<Vec<AcceptanceRow>>,
    /// Sensors the limits ask about that have no results row, and why.
    pub not_assessed: Vec<(String, String)>,
    /// What the user must be told about the result (the summary's warnings and notes).
    pub notices: Vec<Notice>,
}

/// One input file of a report: on disk (read again for its hash), or in memory (the
/// workbench's demo trial).
pub enum ReportInput<'a> {
    File(&'a Path),
    Memory { name: &'a str, bytes: &'a [u8] },
}

/// The steps of building a report, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReportStage {
    Sweeping,
    Hashing,
    Drawing,
}

/// Everything a trial report is built from, the command line's and the workbench's
/// alike.
pub struct ReportRequest<'a> {
    pub corrected: &'a CorrectedTrial,
    pub report: &'a std::sync::Arc<Report>,
    /// The order sweep when it is at hand for these settings; else it is run.
    pub sweep: Option<&'a Sweep>,
    pub error_models: Option<&'a [SensorErrorModel]>,
    pub first: Method,
    pub limits: Option<&'a Limits>,
    /// "boresight analyze …" or "the workbench".
    pub produced_by: String,
    pub context: LoadContext,
    pub inputs: Vec<ReportInput<'a>>,
}

/// The trial report of `request` as HTML: runs the order sweep if none was given,
/// hashes every input (one that cannot be read fails the report rather than being left
/// out), judges the tolerances and gathers the notices, then draws. `stage` hears each
/// step as it starts.
///
/// # Errors
/// An input file cannot be read.
pub fn build_report(
    request: ReportRequest<'_>,
    mut stage: impl FnMut(ReportStage),
) -> std::io::Result<String> {
    let ReportRequest {
        corrected,
        report,
        sweep,
        error_models,
        first,
        limits,
        produced_by,
        context,
        inputs,
    } = request;
    let computed;
    let sweep = if let Some(sweep) = sweep {
        sweep
    } else {
        stage(ReportStage::Sweeping);
        computed = boresight_core::sweep::compute_sweep(corrected, &report.settings, Some(report));
        &computed
    };
    stage(ReportStage::Hashing);
    let records = |name: &str| InputFile::asterix_records(corrected, name);
    let inputs = inputs
        .into_iter()
        .map(|input| match input {
            ReportInput::File(path) => InputFile::of(path, records(&path.display().to_string())),
            ReportInput::Memory { name, bytes } => Ok(InputFile::of_bytes(name, bytes, records(name))),
        })
        .collect::<std::io::Result<Vec<_>>>()?;
    stage(ReportStage::Drawing);
    Ok(report_html(&ReportInputs {
        corrected,
        report,
        sweep: Some(sweep),
        error_models,
        first,
        acceptance: limits.map(|limits| boresight_core::acceptance::acceptance(report, limits)),
        not_assessed: limits.map_or_else(Vec::new, |limits| {
            boresight_core::acceptance::not_assessed(&corrected.trial, report, limits)
        }),
        notices: boresight_core::notices::notices(corrected, report, limits, error_models),
        provenance: Provenance {
            produced_by,
            context,
            generated_utc: generated_now(),
            inputs,
        },
    }))
}

/// The page's look; `{BIASED}` and its kin are the workbench's verdict colours.
const STYLE: &str = r"
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 60em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
table { border-collapse: collapse; font-size: .85em; margin: .6em 0; }
th, td { border: 1px solid #ddd; padding: .2em .45em; text-align: right; }
th { background: #f3f3f3; } td.text, th.text { text-align: left; }
.biased { background: {BIASED}; } .unbiased { background: {UNBIASED}; } .undetermined { background: {UNDETERMINED}; } .reference { background: #e4e4e4; }
.notice { padding: .4em .8em; border-left: .4em solid; margin: .3em 0; }
.good { border-color: {UNBIASED_SOLID}; background: {UNBIASED}; } .bad { border-color: {BIASED_SOLID}; background: {BIASED}; }
.warning { border-color: {UNDETERMINED_SOLID}; background: {UNDETERMINED}; } .note-line { border-color: #bbb; background: #f5f5f5; }
.note { color: #555; font-size: .9em; } table.signing { font-size: .95em; }
.key span { display: inline-block; margin-right: 1.2em; } .key i { display: inline-block; width: 1.4em; height: .7em; margin-right: .3em; vertical-align: middle; }
.key i.dashed { height: 0; border-top: 2px dashed; }
.plots { display: flex; flex-wrap: wrap; gap: .5em; } .plots svg { border: 1px solid #eee; max-width: 100%; height: auto; }
code { font-size: .9em; word-break: break-all; } details summary { cursor: pointer; margin: .5em 0; }
.wide { overflow-x: auto; } .print-only { display: none; }
@page { size: portrait; margin: 12mm; }
@media print {
  body { margin: 0; max-width: none; font-size: 10pt; } section { break-before: page; } section.first { break-before: auto; }
  table { font-size: 7.5pt; } th, td { padding: .1em .25em; } .print-only table { width: 100%; }
  table.signing { font-size: 9pt; width: 100%; } .key { font-size: 8pt; } td.text { overflow-wrap: anywhere; }
  h2, h3 { break-after: avoid; } tr, .notice { break-inside: avoid; }
  .screen-only { display: none; } .print-only { display: block; }
  details > summary { display: none; } details::details-content { display: block; content-visibility: visible; }
  .plots svg { break-inside: avoid; width: 48%; }
}
";

/// The stylesheet with the palette's colours put in: light tints for cells and banners,
/// the solid hue for their edges.
fn style() -> String {
    let tint = |rgb: palette::Rgb| {
        let mix = |c: u8| (f64::from(c) + (255.0 - f64::from(c)) * 0.65).round() as u8;
        css([mix(rgb[0]), mix(rgb[1]), mix(rgb[2])])
    };
    STYLE
        .replace("{BIASED_SOLID}", &css(palette::BIASED))
        .replace("{UNBIASED_SOLID}", &css(palette::UNBIASED))
        .replace("{UNDETERMINED_SOLID}", &css(palette::UNDETERMINED))
        .replace("{BIASED}", &tint(palette::BIASED))
        .replace("{UNBIASED}", &tint(palette::UNBIASED))
        .replace("{UNDETERMINED}", &tint(palette::UNDETERMINED))
}

/// The whole report as HTML.
#[must_use]
fn report_html(inputs: &ReportInputs<'_>) -> String {
    let ReportInputs {
        corrected,
        report,
        sweep,
        error_models,
        first,
        provenance,
        acceptance,
        not_assessed,
        notices,
    } = inputs;
    let title = format!(
        "Boresight trial report: {} (reference {})",
        provenance.context.trial, report.reference
    );
    let page = html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                title { (title) }
                style { (PreEscaped(style())) }
            }
            body {
                h1 { (title) }
                p.note { "Generated " (provenance.generated_utc) " by Boresight " (env!("CARGO_PKG_VERSION")) "." }
                section.first {
                    (trial_table(corrected, report, provenance))
                    (notices_list(notices))
                    (verdicts_section(report, acceptance.as_deref(), not_assessed, notices))
                }
                section { (plots_section(corrected, report, *sweep, acceptance.as_deref())) (error_model_part(*error_models)) }
                section { (settings_section(corrected, report, *first, &provenance.context)) }
                section #appendix { (tables_section(report, *first)) }
                section { (provenance_section(corrected, provenance)) }
            }
        }
    };
    page.into_string()
}

fn verdict_cell(verdict: Option<Verdict>) -> Markup {
    if let Some(v) = verdict {
        html! { td.(v.as_str()) { (v.as_str()) } }
    } else {
        html! { td { "—" } }
    }
}

/// `value` to the decimal place of `half_width`'s second significant digit, and the
/// half-width too: `6.17 ± 0.28`, `0.0310 ± 0.0029`, `1230 ± 120`.
#[must_use]
pub fn rounded_pair(value: f64, half_width: f64) -> (String, String) {
    if !(half_width > 0.0) || !half_width.is_finite() || !value.is_finite() {
        return (format!("{value}"), format!("{half_width}"));
    }
    let place = half_width.log10().floor() as i32 - 1;
    if place >= 0 {
        let step = 10f64.powi(place);
        let round = |v: f64| format!("{:.0}", (v / step).round() * step);
        (round(value), round(half_width))
    } else {
        let decimals = (-place) as usize;
        let show = |v: f64| {
            let text = format!("{v:.decimals$}");
            if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
                text.trim_start_matches('-').to_owned()
            } else {
                text
            }
        };
        (show(value), show(half_width))
    }
}

/// The table an engineer signs: per sensor and parameter the calibrated bias with its
/// 95 % half-width, the precision with its 95 % interval, both verdicts and, with
/// limits, the tolerance verdicts, every number rounded to what its interval supports.
fn signing_table(
    report: &Report,
    acceptance: Option<&[AcceptanceRow]>,
    not_assessed: &[(String, String)],
    notices: &[Notice],
) -> Markup {
    let columns = if acceptance.is_some() { 7 } else { 5 };
    html! {
        table.signing {
            tr {
                th.text { "sensor" } th.text { "parameter" } th { "bias (95 %)" } th { "precision (95 % interval)" }
                th.text { "calibrated" } th.text { "paper" }
                @if acceptance.is_some() { th.text { "bias tolerance" } th.text { "precision tolerance" } }
            }
            @for sensor in report.sensors.iter().skip(1) {
                @let calibrated = report.calibrated_of(&sensor.sensor);
                @for p in sensor.parameters() {
                    @let paper = sensor.param(p);
                    @let cal = calibrated.map(|c| c.param(p));
                    @let unit = p.unit();
                    @let row = acceptance.and_then(|rows| rows.iter().find(|r| r.sensor == sensor.sensor && r.kind == RowKind::Position(p)));
                    tr {
                        td.text { (sensor.sensor) }
                        td.text { (p.name()) }
                        td { (bias_text(cal, unit)) }
                        td { (precision_text(cal.and_then(|c| c.precision_cal), cal.map_or(0, |c| c.n), unit)) }
                        (verdict_cell(cal.map(|c| c.verdict)))
                        (verdict_cell(Some(paper.verdict)))
                        @if acceptance.is_some() {
                            (tolerance_cell(row.and_then(|r| r.bias_verdict), row.and_then(|r| r.bias_limit)))
                            (tolerance_cell(row.and_then(|r| r.precision_verdict), row.and_then(|r| r.precision_limit)))
                        }
                    }
                }
                // A warning about this sensor (its clock) is signed with its rows.
                @for notice in notices.iter().filter(|n| n.sensor.as_deref() == Some(sensor.sensor.as_str())) {
                    tr {
                        td.text { (sensor.sensor) }
                        td.text.undetermined colspan=(columns) { "warning: " (notice.text) }
                    }
                }
            }
            // A sensor the limits name that dropped out is on the page, not missing from it.
            @for (sensor, why) in not_assessed {
                tr {
                    td.text { (sensor) }
                    td.text.undetermined colspan=(columns) { "not assessed: " (why) }
                }
            }
        }
    }
}

/// `6.17 ± 0.28 m`: the calibrated bias and its 95 % half-width.
fn bias_text(cal: Option<&CalibratedParam>, unit: &str) -> String {
    match (cal.and_then(|c| c.bias), cal.and_then(|c| c.test)) {
        (Some(bias), Some(test)) => {
            let (bias, half) = rounded_pair(bias, (test.ci95_high - test.ci95_low) / 2.0);
            format!("{bias} ± {half} {unit}")
        }
        _ => String::new(),
    }
}

/// `4.79 (4.64 … 4.96) m`: the precision rounded as its chi-square interval allows.
fn precision_text(precision: Option<f64>, n: usize, unit: &str) -> String {
    let Some(sigma) = precision.filter(|_| n >= 2) else {
        return String::new();
    };
    let (lower, upper) = precision_interval(sigma, n);
    let half = (upper - lower) / 2.0;
    let (shown, _) = rounded_pair(sigma, half);
    let (low, _) = rounded_pair(lower, half);
    let (high, _) = rounded_pair(upper, half);
    format!("{shown} ({low} … {high}) {unit}")
}

/// A tolerance verdict in the verdicts' colours: within green, exceeds red, not shown
/// amber; a dash for a limit with nothing to judge it by.
fn tolerance_cell(verdict: Option<Tolerance>, limit: Option<f64>) -> Markup {
    let Some(v) = verdict else {
        return html! { td.text.note { (if limit.is_some() { "—" } else { "no limit" }) } };
    };
    let class = match v {
        Tolerance::Within => "unbiased",
        Tolerance::Exceeds => "biased",
        Tolerance::NotShown => "undetermined",
    };
    html! { td.text.(class) { (v.as_str()) } }
}

/// What was analysed: the trial, its epoch, its inputs and the reference.
fn trial_table(corrected: &CorrectedTrial, report: &Report, provenance: &Provenance) -> Markup {
    let trial = &corrected.trial;
    let truth = trial.truth_sensors.contains(&report.reference);
    let windows = match &report.settings.windows {
        WindowMode::Tiled => format!("tiled, W = {} reference points", report.settings.window_len),
        WindowMode::Manual(spans) => format!("{} picked by hand", spans.len()),
    };
    html! {
        table {
            tr { th.text { "trial" } td.text { (provenance.context.trial) } }
            tr { th.text { "epoch (time 0)" } td.text { (trial.epoch_unix_s.map_or_else(|| "none: times are relative".to_owned(), epoch_text)) } }
            tr { th.text { "inputs" } td.text { (provenance.inputs.len()) " files (names and hashes under Provenance)" } }
            tr {
                th.text { "reference" }
                td.text {
                    code { (report.reference) } @if truth { " (truth)" }
                    ", order " (report.settings.order) ", windows " (windows) ": "
                    (report.windows.len()) " used, " (report.skipped.len()) " skipped"
                }
            }
        }
    }
}

/// Every notice of the analysis, coloured by its severity, in the summary's order.
fn notices_list(notices: &[Notice]) -> Markup {
    html! {
        @for notice in notices {
            div.notice.(match notice.severity {
                Severity::Good => "good",
                Severity::Bad => "bad",
                Severity::Warning => "warning",
                Severity::Note => "note-line",
            }) { (notice.sentence()) }
        }
    }
}

fn verdicts_section(
    report: &Report,
    acceptance: Option<&[AcceptanceRow]>,
    not_assessed: &[(String, String)],
    notices: &[Notice],
) -> Markup {
    html! {
        h2 { "Verdicts" }
        (signing_table(report, acceptance, not_assessed, notices))
        p.note {
            "Bias: the calibrated bias ± its 95 % half-width; precision: the calibrated precision and its 95 % interval, "
            "each rounded to its interval's second significant digit. "
            "biased: the bias differs from zero beyond the 0.1 % level; unbiased: within the 1 % level; "
            "undetermined: in between. The calibrated test carries the reference fit's own error into each bias; "
            "the paper's does not, so it says \"biased\" too often."
            @if acceptance.is_some() {
                " Tolerance: within when the bias's 90 % interval lies inside ± the limit (and the precision's 95 % interval below it), "
                "exceeds when the bias is beyond it at the 2.5 % level (or the precision's interval above it), not shown otherwise."
            }
        }
    }
}

fn table_cells(columns: &[&str], rows: &[Vec<String>], shown: &[usize]) -> Markup {
    html! {
        table {
            // Long names break after an underscore, not inside a word.
            tr { @for &i in shown { th { (PreEscaped(columns[i].replace('_', "_<wbr>"))) } } }
            @for row in rows {
                tr { @for &i in shown {
                    @let cell = &row[i];
                    @if Verdict::ALL_TEXT.contains(&cell.as_str()) { td.(cell) { (cell) } }
                    @else { td { (cell) } }
                } }
            }
        }
    }
}

/// Columns on one printed block besides the sensor and parameter that start each.
const PRINT_BLOCK_COLUMNS: usize = 6;

/// A CSV's table: whole and scrolling sideways on screen; on paper in blocks of a few
/// columns, each led by the sensor and parameter, so nothing is cut off.
fn csv_table(columns: &[&str], rows: &[Vec<String>]) -> Markup {
    let all: Vec<usize> = (0..columns.len()).collect();
    let keys = [0, 1];
    let rest: Vec<usize> = (2..columns.len()).collect();
    html! {
        div.wide.screen-only { (table_cells(columns, rows, &all)) }
        div.print-only {
            @for block in rest.chunks(PRINT_BLOCK_COLUMNS) {
                @let shown: Vec<usize> = keys.iter().chain(block).copied().collect();
                (table_cells(columns, rows, &shown))
            }
        }
    }
}

fn tables_section(report: &Report, first: Method) -> Markup {
    let paper = html! {
        h3 { "The paper's method (results table)" }
        (csv_table(&column_names(&RESULTS_COLUMNS), &results_rows(report)))
    };
    let calibrated = html! {
        h3 { "The calibrated method (calibrated table)" }
        (csv_table(&column_names(&CALIBRATED_COLUMNS), &calibrated_rows(report)))
    };
    html! {
        h2 { "Appendix: the full-precision tables" }
        p.note { "The same numbers as the CSV exports, to the last digit, for checking. Units: m and deg (range rate m/s)." }
        @match first {
            Method::Calibrated => { (calibrated) details { summary { "The paper's table" } (paper) } }
            Method::Paper => { (paper) details { summary { "The calibrated table" } (calibrated) } }
        }
    }
}

/// The Plots section's last part: the error model's terms, when it was estimated.
fn error_model_part(error_models: Option<&[SensorErrorModel]>) -> Markup {
    html! {
        @if let Some(models) = error_models {
            h3 { "Error model" }
            (error_model_table(models))
        }
    }
}

/// Each estimated term as `value ± half-width unit`, rounded as the signing table is.
fn error_model_table(models: &[SensorErrorModel]) -> Markup {
    html! {
        table {
            tr { th.text { "sensor" } th.text { "term" } th { "estimate (95 %)" } th { "verdict" } }
            @for model in models {
                @if let Some(fit) = &model.fit {
                    @for term in Term::ALL {
                        @if let Some(estimate) = fit.term(term) {
                            tr {
                                td.text { (model.sensor) }
                                td.text { (term.name().replace('_', " ")) }
                                td { @if let Some(test) = estimate.test {
                                    @let (value, half) = rounded_pair(estimate.value, (test.ci95_high - test.ci95_low) / 2.0);
                                    (value) " ± " (half) " " (term.unit())
                                } @else { (rounded_pair(estimate.value, estimate.value.abs() * 1e-4).0) " " (term.unit()) " (no interval)" } }
                                (verdict_cell(Some(estimate.verdict)))
                            }
                        }
                    }
                } @else {
                    tr { td.text { (model.sensor) } td.text colspan="3" { "not estimated" } }
                }
            }
        }
    }
}

fn settings_section(
    corrected: &CorrectedTrial,
    report: &Report,
    first: Method,
    context: &LoadContext,
) -> Markup {
    let settings = &report.settings;
    let windows = match &settings.windows {
        WindowMode::Tiled => format!("tiled, W = {} reference points", settings.window_len),
        WindowMode::Manual(spans) => format!("{} manual", spans.len()),
    };
    html! {
        h2 { "Settings" }
        table {
            tr { th.text { "reference" } td.text { (report.reference) } }
            tr { th.text { "order L" } td.text { (settings.order) } }
            tr { th.text { "windows" } td.text { (windows) " (" (report.windows.len()) " used, " (report.skipped.len()) " skipped)" } }
            tr { th.text { "method first" } td.text { (first.name()) } }
            tr { th.text { "robust statistics" } td.text { (if settings.robust { "on" } else { "off" }) } }
            tr { th.text { "angle unit" } td.text { "degrees" } }
            tr { th.text { "measurements" } td.text { (corrected.measurement_count()) } }
            @for (label, value) in context.rows(&corrected.trial) {
                tr { th.text { (label) } td.text { (value) } }
            }
        }
        @if let WindowMode::Manual(spans) = &settings.windows {
            h3 { "Windows picked by hand" }
            table {
                tr { th.text { "target" } th { "from (s)" } th { "to (s)" } }
                @for s in spans { tr { td.text { (s.target) } td { (format!("{:.3}", s.t0)) } td { (format!("{:.3}", s.t1)) } } }
            }
        }
        @if !report.skipped.is_empty() {
            h3 { "Skipped windows" }
            table {
                tr { th.text { "target" } th { "from (s)" } th { "to (s)" } th { "points" } th.text { "why" } }
                @for s in &report.skipped {
                    tr { td.text { (s.target) } td { (format!("{:.3}", s.t_start)) } td { (format!("{:.3}", s.t_end)) } td { (s.points) } td.text { (s.reason) } }
                }
            }
        }
    }
}

fn provenance_section(corrected: &CorrectedTrial, provenance: &Provenance) -> Markup {
    let epoch = corrected.trial.epoch_unix_s.map(|s| {
        jiff::Timestamp::from_second(s).map_or_else(
            |_| s.to_string(),
            |t| format!("{} (Unix {s} s)", t.strftime("%Y-%m-%dT%H:%M:%SZ")),
        )
    });
    html! {
        h2 { "Provenance" }
        table {
            tr { th.text { "Boresight" } td.text { (env!("CARGO_PKG_VERSION")) ", commit " (option_env!("BORESIGHT_COMMIT").unwrap_or("unknown")) } }
            tr { th.text { "produced by" } td.text { code { (provenance.produced_by) } } }
            tr { th.text { "generated" } td.text { (provenance.generated_utc) } }
            tr { th.text { "epoch (time_s = 0)" } td.text { (epoch.unwrap_or_else(|| "none: relative times".into())) } }
        }
        table {
            tr { th.text { "input file" } th { "bytes" } th { "rows" } th.text { "SHA-256" } }
            @for f in &provenance.inputs {
                tr { td.text { (f.name) } td { (f.bytes) } td { (f.rows) } td.text { code { (f.sha256) } } }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::rounded_pair;

    #[test]
    fn numbers_are_rounded_to_the_half_widths_second_significant_digit() {
        let pair = |v, h| {
            let (a, b) = rounded_pair(v, h);
            format!("{a} ± {b}")
        };
        assert_eq!(pair(6.1734, 0.2834), "6.17 ± 0.28");
        assert_eq!(pair(0.031_04, 0.002_94), "0.0310 ± 0.0029");
        assert_eq!(pair(40.64, 3.86), "40.6 ± 3.9");
        assert_eq!(pair(1234.0, 123.0), "1230 ± 120");
        assert_eq!(pair(-0.0004, 0.28), "0.00 ± 0.28");
    }
}
