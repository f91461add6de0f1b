//! The trial report: one self-contained HTML file (no scripts, fonts or images from
//! elsewhere) with the verdicts, both methods' tables, the plots as inline SVG, the
//! settings, the warnings and where every number came from. It prints to PDF from a
//! browser: a print stylesheet keeps each section on its own pages.

use std::fmt::Write as _;
use std::path::Path;

use maud::{DOCTYPE, Markup, PreEscaped, html};
use sha2::{Digest, Sha256};

use crate::analysis::acceptance::{AcceptanceRow, Tolerance, precision_interval};
use crate::analysis::calibrated::CalibratedParam;
use crate::analysis::checks::{coverage_warning, trial_warnings};
use crate::analysis::distributions::normal_cdf;
use crate::analysis::error_model::{SensorErrorModel, Term};
use crate::analysis::fit_notice::{FitStatus, fit_holds, fit_notices};
use crate::analysis::geometry::CorrectedTrial;
use crate::analysis::io::calibrated_table::{CALIBRATED_COLUMNS, calibrated_rows};
use crate::analysis::io::export::{RESULTS_COLUMNS, results_rows};
use crate::analysis::io::report_svg::{Mark, Series, colours, plot, thinned};
use crate::analysis::io::table::{column_names, format_number};
use crate::analysis::load_context::LoadContext;
use crate::analysis::quantity::Parameter;
use crate::analysis::quantity::RowKind;
use crate::analysis::report::Report;
use crate::analysis::settings::WindowMode;
use crate::analysis::stats::{Histogram, Verdict, ks_gap, normalised_sorted, summarize};
use crate::analysis::sweep::Sweep;
use crate::analysis::trial::Sample;

/// Which method's table comes first (the other is folded).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FirstMethod {
    Paper,
    Calibrated,
}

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

/// The SHA-256 of `bytes`, in lower-case hex.
#[must_use]
pub fn sha256_of(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// The current time as RFC 3339 UTC, or `SOURCE_DATE_EPOCH`'s when it is set (the
/// reproducible-builds convention: a report made twice is then the same bytes).
#[must_use]
pub fn generated_now() -> String {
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
pub struct ReportInputs<'a> {
    pub corrected: &'a CorrectedTrial,
    pub report: &'a Report,
    pub sweep: Option<&'a Sweep>,
    pub error_models: Option<&'a [SensorErrorModel]>,
    pub first: FirstMethod,
    pub provenance: Provenance,
    /// Acceptance against tolerances, when limits were given.
    pub acceptance: Option<Vec<AcceptanceRow>>,
}

const STYLE: &str = r"
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 75em; color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
table { border-collapse: collapse; font-size: .85em; margin: .6em 0; }
th, td { border: 1px solid #ddd; padding: .2em .45em; text-align: right; }
th { background: #f3f3f3; } td.text, th.text { text-align: left; }
.biased { background: #fdd9b5; } .unbiased { background: #c8ecc8; } .undetermined { background: #fff3b0; } .reference { background: #e4e4e4; }
.banner { padding: .6em .9em; border-radius: .3em; margin: .4em 0; }
.valid { background: #dff3df; } .invalid { background: #fde0d6; }
.warnings li { margin: .2em 0; } .note { color: #666; font-size: .9em; }
.plots { display: flex; flex-wrap: wrap; gap: .5em; } .plots svg { border: 1px solid #eee; }
code { font-size: .9em; } details summary { cursor: pointer; margin: .5em 0; }
.wide { overflow-x: auto; }
@page { size: A4 landscape; margin: 10mm; }
@media print {
  body { margin: 0; max-width: none; } section { break-before: page; } section.first { break-before: auto; }
  table { font-size: 5.5pt; } th, td { padding: .1em .2em; } .wide { overflow: visible; }
  h2, h3 { break-after: avoid; }
  details > summary { display: none; } details::details-content { display: block; content-visibility: visible; }
  .plots svg { break-inside: avoid; }
}
";

/// The whole report as HTML.
#[must_use]
pub fn report_html(inputs: &ReportInputs<'_>) -> String {
    let ReportInputs {
        corrected,
        report,
        sweep,
        error_models,
        first,
        provenance,
        acceptance,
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
                style { (PreEscaped(STYLE)) }
            }
            body {
                h1 { (title) }
                p.note { "Generated " (provenance.generated_utc) " by Boresight " (env!("CARGO_PKG_VERSION")) "." }
                section.first { (verdicts_section(report, acceptance.as_deref())) (warnings_list(corrected, report)) }
                section { (tables_section(report, *first)) }
                section { (plots_section(corrected, report, *sweep, *error_models)) }
                section { (settings_section(corrected, report, *first, &provenance.context)) }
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
fn signing_table(report: &Report, acceptance: Option<&[AcceptanceRow]>) -> Markup {
    html! {
        table {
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
                            (tolerance_cell(row.and_then(|r| r.bias_verdict)))
                            (tolerance_cell(row.and_then(|r| r.precision_verdict)))
                        }
                    }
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
/// amber.
fn tolerance_cell(verdict: Option<Tolerance>) -> Markup {
    let Some(v) = verdict else {
        return html! { td {} };
    };
    let class = match v {
        Tolerance::Within => "unbiased",
        Tolerance::Exceeds => "biased",
        Tolerance::NotShown => "undetermined",
    };
    html! { td.text.(class) { (v.as_str()) } }
}

fn verdicts_section(report: &Report, acceptance: Option<&[AcceptanceRow]>) -> Markup {
    html! {
        h2 { "Verdicts" }
        @for notice in fit_notices(report) {
            div.banner.(match notice.status {
                FitStatus::Good => "valid",
                FitStatus::Bad => "invalid",
                FitStatus::Warning | FitStatus::Note => "note",
            }) { (notice.sentence()) }
        }
        (signing_table(report, acceptance))
        p.note {
            "biased: the bias differs from zero beyond the 0.1 % level; unbiased: within the 1 % level; "
            "undetermined: in between. The calibrated test carries the reference fit's own error into each bias; "
            "the paper's does not, so it says \"biased\" too often."
        }
    }
}

/// The warnings the workbench and the CLI summary show.
fn warnings(corrected: &CorrectedTrial, report: &Report) -> Vec<String> {
    let mut out: Vec<String> = trial_warnings(corrected)
        .iter()
        .map(ToString::to_string)
        .collect();
    out.extend(
        corrected
            .trial
            .coverage_lines()
            .into_iter()
            .map(|l| format!("partial sensor {l}")),
    );
    // The fit's own notices (lack of fit, a truth's adequacy) are the banners above.
    out.extend(coverage_warning(&corrected.trial, report));
    out.extend(report.range_rate_note());
    out.extend(report.robust_note());
    out
}

fn warnings_list(corrected: &CorrectedTrial, report: &Report) -> Markup {
    let warnings = warnings(corrected, report);
    html! {
        h2 { "Warnings and skipped windows" }
        @if warnings.is_empty() && report.skipped.is_empty() {
            p { "None." }
        }
        ul.warnings {
            @for w in &warnings { li { (w) } }
            @for s in &report.skipped {
                li { "window skipped: target " code { (s.target) } " " (s.t_start) "–" (s.t_end) " s (" (s.points) " points): " (s.reason) }
            }
        }
    }
}

fn csv_table(columns: &[&str], rows: &[Vec<String>]) -> Markup {
    html! {
        div.wide { table {
            tr { @for c in columns { th { (c) } } }
            @for row in rows {
                tr { @for cell in row {
                    @if Verdict::ALL_TEXT.contains(&cell.as_str()) { td.(cell) { (cell) } }
                    @else { td { (cell) } }
                } }
            }
        } }
    }
}

fn tables_section(report: &Report, first: FirstMethod) -> Markup {
    let paper = html! {
        h3 { "The paper's method (results table)" }
        (csv_table(&column_names(&RESULTS_COLUMNS), &results_rows(report)))
    };
    let calibrated = html! {
        h3 { "The calibrated method (calibrated table)" }
        (csv_table(&column_names(&CALIBRATED_COLUMNS), &calibrated_rows(report)))
    };
    html! {
        h2 { "Results tables" }
        p.note { "The same numbers as the CSV exports, to the last digit. Units: m and deg (range rate m/s)." }
        @match first {
            FirstMethod::Calibrated => { (calibrated) details { summary { "The paper's table" } (paper) } }
            FirstMethod::Paper => { (paper) details { summary { "The calibrated table" } (calibrated) } }
        }
    }
}

const PLOT: (u32, u32) = (380, 260);
const WIDE: (u32, u32) = (1140, 320);

fn sensor_colour(report: &Report, sensor: &str) -> plotters::style::RGBColor {
    let index = report
        .sensors
        .iter()
        .position(|s| s.sensor == sensor)
        .unwrap_or(0);
    colours::SENSORS[index % colours::SENSORS.len()]
}

fn plots_section(
    corrected: &CorrectedTrial,
    report: &Report,
    sweep: Option<&Sweep>,
    error_models: Option<&[SensorErrorModel]>,
) -> Markup {
    html! {
        h2 { "Plots" }
        h3 { "Tracks, the reference fit and its windows" }
        div.plots { @for p in Parameter::ALL { (PreEscaped(track_plot(corrected, report, p))) } }
        @for sensor in report.sensors.iter().skip(1) {
            h3 { "Residuals of " (sensor.sensor) " against the reference fit" }
            (PreEscaped(sensor_plots(report, &sensor.sensor)))
        }
        @if let Some(sweep) = sweep {
            h3 { "Order sweep" }
            div.plots { (PreEscaped(sweep_plot(sweep))) }
        }
        @if let Some(models) = error_models {
            h3 { "Error model" }
            (error_model_table(models))
        }
    }
}

fn track_plot(corrected: &CorrectedTrial, report: &Report, p: Parameter) -> String {
    let value = |s: &Sample| match p {
        Parameter::Range => s.range_m,
        Parameter::Azimuth => s.azimuth_rad.to_degrees(),
        Parameter::Elevation => s.elevation_rad.to_degrees(),
    };
    let mut series: Vec<Series> = Vec::new();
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
                sensor_colour(report, sensor),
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

/// A sensor's residuals, histogram and K-S plot for each parameter it measures.
fn sensor_plots(report: &Report, sensor: &str) -> String {
    let residuals = report.pooled_residuals(sensor, None);
    let mut out = String::new();
    for p in Parameter::ALL {
        let values = residuals.values(p);
        let Some(summary) = summarize(&values) else {
            continue;
        };
        let unit = p.unit();
        out.push_str("<div class=\"plots\">");
        let mut points: Vec<(f64, f64)> = residuals
            .times(p)
            .iter()
            .zip(values.iter())
            .map(|(&t, &v)| (t, v))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (first, last) = (
            points.first().map_or(0.0, |p| p.0),
            points.last().map_or(1.0, |p| p.0),
        );
        out.push_str(&plot(
            &format!("{sensor} {} residuals", p.name()),
            "time (s)",
            &format!("residual ({unit})"),
            &[
                Series::new("residuals", colours::DATA, Mark::Dots, thinned(&points)),
                Series::new(
                    format!("bias {:.4}", summary.bias),
                    colours::ESTIMATE,
                    Mark::Line,
                    vec![(first, summary.bias), (last, summary.bias)],
                ),
            ],
            PLOT,
        ));
        let bins = ((values.len() as f64).sqrt().ceil() as usize).clamp(5, 40);
        if let Some(histogram) = Histogram::of(&values, bins) {
            let bars = histogram
                .counts
                .iter()
                .enumerate()
                .map(|(i, &c)| (histogram.low + (i as f64 + 0.5) * histogram.bin_width, c as f64))
                .collect();
            let (lo, hi) = (histogram.low, histogram.high());
            let density = if summary.precision > 0.0 {
                (0..=80)
                    .map(|k| {
                        let x = lo + (hi - lo) * f64::from(k) / 80.0;
                        (x, histogram.expected_count(x, summary.bias, summary.precision))
                    })
                    .collect()
            } else {
                Vec::new()
            };
            out.push_str(&plot(
                &format!("{sensor} {} histogram", p.name()),
                &format!("residual ({unit})"),
                "count",
                &[
                    Series::new("residuals", colours::DATA, Mark::Bars(histogram.bin_width), bars),
                    Series::new("normal density", colours::ESTIMATE, Mark::Line, density),
                ],
                PLOT,
            ));
        }
        if summary.precision > 0.0 {
            let z = normalised_sorted(&values, &summary);
            if let Some(gap) = ks_gap(&z) {
                let n = z.len() as f64;
                let steps: Vec<(f64, f64)> = z
                    .iter()
                    .enumerate()
                    .map(|(i, &v)| (v, (i as f64 + 1.0) / n))
                    .collect();
                let theory = (0..=80)
                    .map(|k| {
                        let x = -4.0 + 8.0 * f64::from(k) / 80.0;
                        (x, normal_cdf(x))
                    })
                    .collect();
                out.push_str(&plot(
                    &format!("{sensor} {} K-S", p.name()),
                    "normalised residual z",
                    "cumulative probability",
                    &[
                        Series::new("empirical CDF", colours::DATA, Mark::Line, thinned(&steps)),
                        Series::new("Φ(z)", colours::THEORY, Mark::Line, theory),
                        Series::new(
                            format!("D = {:.4}", gap.d),
                            colours::ESTIMATE,
                            Mark::Line,
                            vec![(gap.z, gap.edf), (gap.z, gap.cdf)],
                        ),
                    ],
                    PLOT,
                ));
            }
        }
        out.push_str("</div>");
    }
    out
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

fn error_model_table(models: &[SensorErrorModel]) -> Markup {
    let format = format_number;
    html! {
        table {
            tr { th.text { "sensor" } th.text { "term" } th { "estimate" } th { "95 % interval" } th { "verdict" } }
            @for model in models {
                @if let Some(fit) = &model.fit {
                    @for term in Term::ALL {
                        @if let Some(estimate) = fit.term(term) {
                            tr {
                                td.text { (model.sensor) }
                                td.text { (term.name()) " (" (term.unit()) ")" }
                                td { (format(estimate.value)) }
                                td { @if let Some(test) = estimate.test { "[" (format(test.ci95_low)) ", " (format(test.ci95_high)) "]" } @else { "—" } }
                                (verdict_cell(Some(estimate.verdict)))
                            }
                        }
                    }
                } @else {
                    tr { td.text { (model.sensor) } td.text colspan="4" { "not estimated" } }
                }
            }
        }
    }
}

fn settings_section(
    corrected: &CorrectedTrial,
    report: &Report,
    first: FirstMethod,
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
            tr { th.text { "method first" } td.text { (match first { FirstMethod::Paper => "paper", FirstMethod::Calibrated => "calibrated" }) } }
            tr { th.text { "robust statistics" } td.text { (if settings.robust { "on" } else { "off" }) } }
            tr { th.text { "angle unit" } td.text { "degrees" } }
            tr { th.text { "measurements" } td.text { (corrected.measurement_count()) } }
            @for (label, value) in context.rows(&corrected.trial) {
                tr { th.text { (label) } td.text { (value) } }
            }
        }
        @if let WindowMode::Manual(spans) = &settings.windows {
            table {
                tr { th.text { "target" } th { "from (s)" } th { "to (s)" } }
                @for s in spans { tr { td.text { (s.target) } td { (s.t0) } td { (s.t1) } } }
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
