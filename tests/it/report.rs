//! The trial report (`analyze --report`): self-contained, every number of the tables.

use crate::common;

use std::path::{Path, PathBuf};

use boresight_core::stats::Verdict;
use boresight_sim::simulate::{Scenario, simulate};

fn trial(dir: &Path) -> Vec<String> {
    common::csv_files(Scenario::ShipPartial, 1, dir)
}

/// Runs `analyze FILES --report R --results … --calibrated …` with a fixed date; the
/// report, the results CSV and the calibrated CSV.
fn run(dir: &Path, files: &[String], extra: &[&str]) -> (String, String, String) {
    let [report, results, calibrated]: [PathBuf; 3] =
        ["report.html", "results.csv", "calibrated.csv"].map(|n| dir.join(n));
    let out = common::binary()
        .arg("analyze")
        .args(files)
        .args(["--report", report.to_str().unwrap()])
        .args(["--results", results.to_str().unwrap()])
        .args(["--calibrated", calibrated.to_str().unwrap()])
        .args(extra)
        .env("SOURCE_DATE_EPOCH", "1780000000")
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", common::stderr(&out));
    let read = |p: &Path| std::fs::read_to_string(p).unwrap();
    (read(&report), read(&results), read(&calibrated))
}

/// A CSV data row as the report's table writes it.
fn html_row(line: &str) -> String {
    line.split(',')
        .map(|cell| {
            if Verdict::ALL_TEXT.contains(&cell) {
                format!("<td class=\"{cell}\">{cell}</td>")
            } else {
                format!("<td>{cell}</td>")
            }
        })
        .collect()
}

#[test]
fn the_report_holds_every_row_of_both_tables_and_needs_nothing_from_outside() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let (html, results, calibrated) = run(
        dir.path(),
        &files,
        &["--error-model", &dir.path().join("em.csv").display().to_string()],
    );
    for table in [&results, &calibrated] {
        let mut lines = table.lines();
        lines.next();
        let mut rows = 0;
        for line in lines {
            assert!(
                html.contains(&html_row(line)),
                "row missing from the report: {line}"
            );
            rows += 1;
        }
        assert!(rows >= 9, "{rows} rows");
    }
    // Every verdict of the results CSV is in the verdict matrix too.
    let verdict_column = results
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "verdict")
        .unwrap();
    for line in results.lines().skip(1) {
        let verdict = line.split(',').nth(verdict_column).unwrap();
        assert!(html.contains(&format!("<td class=\"{verdict}\">{verdict}</td>")));
    }
    for external in [
        "<script",
        "<img",
        "<link",
        "src=\"http",
        "href=\"http",
        "@import",
        "url(",
    ] {
        assert!(
            !html.contains(external),
            "the report refers outside itself: {external}"
        );
    }
    for section in [
        "Verdicts",
        "Appendix: the full-precision tables",
        "Plots",
        "Order sweep",
        "Error model",
        "Settings",
        "Provenance",
    ] {
        assert!(html.contains(&format!(">{section}</h")), "no section {section}");
    }
    assert!(html.matches("<svg").count() >= 10, "the plots are inline SVG");
    assert!(html.contains("@media print"), "a print stylesheet");
    // Provenance: each input with its hash, and the fixed date.
    for file in &files {
        assert!(html.contains(file.as_str()), "{file}");
    }
    assert!(
        html.contains("2026-05-28T20:26:40Z"),
        "SOURCE_DATE_EPOCH sets the date"
    );
    assert!(
        html.contains("elevation not measured (2-D)"),
        "the trial's warnings"
    );
}

#[test]
fn the_same_analysis_gives_the_same_bytes_and_the_method_picks_the_first_table() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let (first, _, _) = run(dir.path(), &files, &[]);
    let (again, _, _) = run(dir.path(), &files, &[]);
    assert_eq!(first, again);
    let calibrated_at = |html: &str| html.find("The calibrated method").unwrap();
    let paper_at = |html: &str| {
        html.find("The paper&#39;s method")
            .or_else(|| html.find("The paper's method"))
            .unwrap()
    };
    assert!(
        calibrated_at(&first) < paper_at(&first),
        "calibrated first by default"
    );
    let (paper, _, _) = run(dir.path(), &files, &["--method", "paper"]);
    assert!(paper_at(&paper) < calibrated_at(&paper));
}

#[test]
fn an_unwritable_report_exits_4_and_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let target = dir.path().join("missing-folder").join("report.html");
    let out = common::binary()
        .arg("analyze")
        .args(&files)
        .args(["--report", target.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(4), "{}", common::stderr(&out));
    assert!(!target.exists());
}

#[test]
fn the_report_names_the_trial_and_what_the_load_was_told() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let rename = dir.path().join("names.csv");
    std::fs::write(&rename, "sensor,target,as_sensor,as_target\nfcr,*,fcr,*\n").unwrap();
    let profile = dir.path().join("p.json");
    std::fs::write(
        &profile,
        r#"{"name": "acme export", "columns": {"Zeit": "time_utc"}}"#,
    )
    .unwrap();
    let (html, _, _) = run(
        dir.path(),
        &files,
        &[
            "--trial",
            "sea trial 12",
            "--date",
            "2026-05-01",
            "--rename",
            rename.to_str().unwrap(),
            "--profile",
            profile.to_str().unwrap(),
        ],
    );
    assert!(
        html.contains("<h1>Boresight trial report: sea trial 12 (reference "),
        "title"
    );
    let row =
        |label: &str, value: &str| format!("<th class=\"text\">{label}</th><td class=\"text\">{value}</td>");
    for (label, value) in [
        ("trial", "sea trial 12".to_owned()),
        ("date of times of day", "2026-05-01".to_owned()),
        ("import profiles", "`acme export`".to_owned()),
        ("renames", rename.display().to_string()),
    ] {
        assert!(html.contains(&row(label, &value)), "{label}");
    }
    let mounts = html
        .split("<th class=\"text\">mounting positions</th><td class=\"text\">")
        .nth(1)
        .unwrap();
    let mounts = &mounts[..mounts.find("</td>").unwrap()];
    // Every row of the sensors file, as it was written.
    let sensors = std::fs::read_to_string(dir.path().join("sensors.csv")).unwrap();
    let mut expected: Vec<String> = sensors
        .lines()
        .skip(1)
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let n = |i: usize| f[i].parse::<f64>().unwrap();
            format!("{} ({}, {}, {}) m", f[0], n(1), n(2), n(3))
        })
        .collect();
    expected.sort();
    assert_eq!(mounts, expected.join(", "));
}

#[test]
fn the_report_judges_a_truth_reference_as_the_summary_does() {
    let dir = tempfile::tempdir().unwrap();
    let simulation = simulate(Scenario::GeoTrial, 1);
    simulation.write_to(dir.path()).unwrap();
    let path = |name: &str| dir.path().join(name).display().to_string();
    let files: Vec<String> = [
        "fcr.csv",
        "nav.nmea",
        "sensors.csv",
        "srch-export.csv",
        "truth.csv",
    ]
    .iter()
    .map(|n| path(n))
    .collect();
    let report = dir.path().join("report.html");
    let out = common::binary()
        .arg("analyze")
        .args(&files)
        .args(["--profile", &path("srch-profile.json"), "--results", "/dev/null"])
        .args(["--report", report.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", common::stderr(&out));
    let summary = common::stderr(&out);
    let html = std::fs::read_to_string(&report).unwrap();
    // Every notice of the summary (its warnings, notes and fit lines) is a notice of
    // the report's first page, and the fit lines are the summary's.
    let fit_lines: Vec<&str> = summary
        .lines()
        .map(|l| l.trim_start_matches("note: ").trim_start_matches("warning: "))
        .filter(|l| l.starts_with("reference fit") || l.starts_with("against a truth reference"))
        .collect();
    assert_eq!(fit_lines.len(), 2, "{summary}");
    assert!(
        fit_lines[0].starts_with("reference fit (truth): adequate"),
        "{summary}"
    );
    let first_page = &html[..html.find("<h2>Plots</h2>").unwrap()];
    let notices = summary_notices(&summary);
    assert!(notices.len() >= 2, "{summary}");
    for line in &notices {
        assert!(
            first_page.contains(&as_banner(line)),
            "the report's first page lacks: {line}"
        );
    }
    assert!(
        !html.contains("NOT valid") && !html.to_lowercase().contains("not valid"),
        "a truth reference is judged by adequacy only"
    );
    assert_eq!(first_page.matches("class=\"notice ").count(), notices.len());
    assert!(
        html.contains("Left out: a truth reference"),
        "no order sweep by the paper's validity for a truth"
    );
}

/// The summary's notices: its warning and note lines and the reference-fit lines.
fn summary_notices(summary: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_notices = false;
    for line in summary.lines() {
        // The notices come after the windows line and before the verdicts.
        if line.starts_with("windows: ") {
            in_notices = true;
            continue;
        }
        if line.starts_with("verdicts (paper / calibrated)") {
            break;
        }
        if in_notices {
            out.push(
                line.trim_start_matches("note: ")
                    .trim_start_matches("warning: ")
                    .to_owned(),
            );
        }
    }
    out
}

/// A notice as the report's HTML writes it: a sentence, escaped.
fn as_banner(text: &str) -> String {
    let mut chars = text.chars();
    let sentence: String = chars.next().unwrap().to_uppercase().chain(chars).collect();
    sentence
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[test]
fn the_first_table_gives_each_bias_with_its_interval_and_the_tolerance_verdicts() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let limits = dir.path().join("limits.csv");
    std::fs::write(
        &limits,
        "sensor,parameter,unit,bias_limit,precision_limit\n*,range,m,1000,1000\n",
    )
    .unwrap();
    let (html, _, calibrated) = run(dir.path(), &files, &["--limits", limits.to_str().unwrap()]);
    let (header, rows) = common::parse_table(&calibrated);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let mut checked = 0;
    for row in rows.iter().filter(|r| !r[column("std_error_cal")].is_empty()) {
        let number = |name: &str| row[column(name)].parse::<f64>().unwrap();
        let half = (number("ci95_high_cal") - number("ci95_low_cal")) / 2.0;
        let (bias, half) = boresight_io::report::html::rounded_pair(number("bias"), half);
        let unit = &row[column("unit")];
        assert!(
            html.contains(&format!("{bias} ± {half} {unit}")),
            "{} {}",
            row[0],
            row[1]
        );
        checked += 1;
    }
    assert!(checked >= 6, "{checked}");
    // A kilometre is far beyond every range bias and precision here.
    assert!(html.contains("<th class=\"text\">bias tolerance</th>"));
    assert!(
        html.matches(">within</td>").count() >= 2 * 3,
        "three sensors' range, both verdicts"
    );
}

/// `value ± half` to the decimal place of the half-width's second significant digit,
/// written here from the rule itself (not the report's code): 6.17 ± 0.28, 1230 ± 120.
fn signed_off(value: f64, half: f64) -> String {
    let place = half.log10().floor() as i32 - 1;
    if place >= 0 {
        let step = 10f64.powi(place);
        let round = |v: f64| (v / step).round() * step;
        return format!("{:.0} ± {:.0}", round(value), round(half));
    }
    let decimals = (-place) as usize;
    let mut value_text = format!("{value:.decimals$}");
    if value_text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        value_text = value_text.trim_start_matches('-').to_owned();
    }
    format!("{value_text} ± {half:.decimals$}")
}

/// The text a reader sees: tags dropped, and of the inline plots only their labels.
fn visible_text(html: &str) -> String {
    let mut text = String::new();
    let mut rest = html;
    while let Some(open) = rest.find('<') {
        text.push_str(&rest[..open]);
        text.push(' ');
        let tail = &rest[open..];
        let close = tail.find('>').unwrap();
        rest = &tail[close + 1..];
    }
    text.push_str(rest);
    text
}

/// Significant digits of a number as written: leading zeros and the sign do not count.
fn significant_digits(number: &str) -> usize {
    let mantissa = number.split(['e', 'E']).next().unwrap();
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    digits.trim_start_matches('0').len()
}

#[test]
fn the_first_page_rounds_every_bias_to_its_interval_and_only_the_appendix_has_full_digits() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let (html, _, calibrated) = run(dir.path(), &files, &[]);
    let first_page = &html[..html.find("<h2>Plots</h2>").unwrap()];
    let (header, rows) = common::parse_table(&calibrated);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let mut checked = 0;
    for row in rows.iter().filter(|r| !r[column("std_error_cal")].is_empty()) {
        let number = |name: &str| row[column(name)].parse::<f64>().unwrap();
        let half = (number("ci95_high_cal") - number("ci95_low_cal")) / 2.0;
        let shown = format!("{} {}", signed_off(number("bias"), half), row[column("unit")]);
        assert!(first_page.contains(&shown), "{} {}: no {shown}", row[0], row[1]);
        checked += 1;
    }
    assert!(checked >= 6, "{checked}");
    // Outside the appendix no decimal number carries more digits than a reader needs.
    // Whole numbers are counts (rows, bytes) and exact; the plots' own coordinates are
    // not text a reader sees, so only their labels are read.
    let start = html.find("<section id=\"appendix\">").unwrap();
    let end = start + html[start..].find("</section>").unwrap();
    let outside = format!("{}{}", &html[..start], &html[end..]);
    let text = visible_text(&outside);
    let long: Vec<&str> = text
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .filter(|t| t.contains('.') && t.chars().any(|c| c.is_ascii_digit()))
        .filter(|t| significant_digits(t) > 6)
        .collect();
    assert!(
        long.is_empty(),
        "numbers with more than 6 significant digits: {long:?}"
    );
    // The appendix holds the CSV's digits.
    assert!(html[start..end].contains(&rows[1][column("bias")]));
}
