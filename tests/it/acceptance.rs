//! Acceptance against tolerances on the command line: `--limits` and `--acceptance`,
//! the verdicts recomputed here from the calibrated table with statrs' quantiles.

use crate::common::{self, boresight, write_file};

use std::path::Path;

use statrs::distribution::{ChiSquared, ContinuousCDF, StudentsT};

fn trial(dir: &Path) -> Vec<String> {
    common::csv_files(boresight_sim::simulate::Scenario::ShipTrial, 3, dir)
}

/// A CSV row by column name.
type Record = std::collections::HashMap<String, String>;

/// Rows of a CSV as maps from column name to field.
fn records(path: &Path) -> Vec<Record> {
    let (header, rows) = common::parse_table(&std::fs::read_to_string(path).unwrap());
    rows.into_iter()
        .map(|row| header.iter().cloned().zip(row).collect())
        .collect()
}

#[test]
fn every_verdict_follows_from_the_calibrated_table() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let (calibrated, accepted) = (dir.path().join("cal.csv"), dir.path().join("acc.csv"));
    // A limit at srch's own range bias cannot be shown either way.
    let mut first: Vec<&str> = vec!["analyze"];
    first.extend(files.iter().map(String::as_str));
    first.extend([
        "--calibrated",
        calibrated.to_str().unwrap(),
        "--results",
        "/dev/null",
    ]);
    assert!(boresight(&first).status.success());
    let srch_range = records(&calibrated)
        .into_iter()
        .find(|r| r["sensor"] == "srch" && r["parameter"] == "range")
        .unwrap()["bias"]
        .parse::<f64>()
        .unwrap();
    let limits = write_file(
        dir.path(),
        "limits.csv",
        format!(
            "sensor,parameter,unit,bias_limit,precision_limit\n*,range,m,15,20\n*,azimuth,mrad,2,1\n*,elevation,deg,0.1,\neo,range,km,0.001,0.02\nsrch,range,m,{},\n",
            srch_range.abs()
        ),
    );
    let mut args: Vec<&str> = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    let report = dir.path().join("report.html");
    args.extend([
        "--limits",
        limits.to_str().unwrap(),
        "--acceptance",
        accepted.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    args.extend([
        "--calibrated",
        calibrated.to_str().unwrap(),
        "--results",
        "/dev/null",
    ]);
    let out = boresight(&args);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let cal = records(&calibrated);
    let acc = records(&accepted);
    let sensors: Vec<&str> = cal.iter().skip(3).map(|r| r["sensor"].as_str()).collect();
    assert_eq!(
        acc.len(),
        sensors.len(),
        "a row per non-reference (sensor, parameter)"
    );
    let seen = check_verdicts(&acc, &cal);
    assert_eq!(seen.len(), 3, "every bias verdict occurs: {seen:?}");
    // The summary's line per sensor and the report's first table say the same.
    let summary = common::stderr(&out);
    let html = std::fs::read_to_string(&report).unwrap();
    check_summary_and_report(&acc, &summary, &html);
    // eo's own range row wins over `*`, in metres.
    let eo_range = acc
        .iter()
        .find(|r| r["sensor"] == "eo" && r["parameter"] == "range")
        .unwrap();
    assert_eq!(eo_range["bias_limit"], "1.0");
    assert!(summary.contains("\n  eo: range bias "), "{summary}");
    assert!(
        summary.contains("±0.001 km (90 % interval"),
        "limits as written: {summary}"
    );
}

/// Each acceptance row's intervals and verdicts, recomputed from its calibrated row
/// (method §14); the bias verdicts met.
fn check_verdicts(acc: &[Record], cal: &[Record]) -> std::collections::HashSet<&'static str> {
    let mut seen = std::collections::HashSet::new();
    for row in acc {
        let c = cal
            .iter()
            .find(|c| c["sensor"] == row["sensor"] && c["parameter"] == row["parameter"])
            .unwrap();
        let number = |r: &Record, k: &str| r[k].parse::<f64>().unwrap();
        let (b, se, dof) = (
            number(c, "bias"),
            number(c, "std_error_cal"),
            number(c, "t_cal_dof"),
        );
        let t = StudentsT::new(0.0, 1.0, dof).unwrap();
        let (t95, t975) = (t.inverse_cdf(0.95), t.inverse_cdf(0.975));
        let delta = number(row, "bias_limit");
        let (low, high) = (b - t95 * se, b + t95 * se);
        let tolerance = 1e-9 * (1.0 + b.abs());
        assert!((number(row, "bias_low_90") - low).abs() < tolerance, "{row:?}");
        assert!((number(row, "bias_high_90") - high).abs() < tolerance, "{row:?}");
        let expected = if -delta < low && high < delta {
            "within"
        } else if b.abs() - t975 * se > delta {
            "exceeds"
        } else {
            "not shown"
        };
        assert_eq!(row["bias_verdict"], expected, "{row:?}");
        seen.insert(expected);
        if row["precision_limit"].is_empty() {
            assert_eq!(row["precision_verdict"], "");
            continue;
        }
        let (sigma, n) = (number(c, "precision_cal"), number(c, "n"));
        let chi = ChiSquared::new(n - 1.0).unwrap();
        let upper = sigma * ((n - 1.0) / chi.inverse_cdf(0.05)).sqrt();
        let lower = sigma * ((n - 1.0) / chi.inverse_cdf(0.95)).sqrt();
        assert!(
            (number(row, "precision_high_95") - upper).abs() < 1e-9 * upper,
            "{row:?}"
        );
        let pi = number(row, "precision_limit");
        let expected = if upper <= pi {
            "within"
        } else if lower > pi {
            "exceeds"
        } else {
            "not shown"
        };
        assert_eq!(row["precision_verdict"], expected, "{row:?}");
    }
    seen
}

/// The summary's line per sensor and the report's first table say what each
/// acceptance row says.
fn check_summary_and_report(acc: &[Record], summary: &str, html: &str) {
    let first_table = &html[..html.find("<h2>Plots</h2>").unwrap()];
    for row in acc {
        let line = summary
            .lines()
            .skip_while(|l| !l.starts_with("acceptance against"))
            .find(|l| l.starts_with(&format!("  {}: ", row["sensor"])))
            .unwrap();
        let said = |verdict: &str| match verdict {
            "not shown" => "not shown against".to_owned(),
            other => other.to_owned(),
        };
        assert!(
            line.contains(&format!(
                "{} bias {}",
                row["parameter"],
                said(&row["bias_verdict"])
            )),
            "{line} / {row:?}"
        );
        let cells = format!(
            "<td class=\"text\">{}</td><td class=\"text\">{}</td>",
            row["sensor"], row["parameter"]
        );
        let start = first_table.find(&cells).unwrap();
        let table_row = &first_table[start..start + first_table[start..].find("</tr>").unwrap()];
        let tolerance_cells: Vec<&str> = table_row
            .split("<td class=\"text ")
            .skip(1)
            .map(|cell| &cell[cell.find('>').unwrap() + 1..cell.find("</td>").unwrap()])
            .collect();
        assert_eq!(
            tolerance_cells.first(),
            Some(&row["bias_verdict"].as_str()),
            "{table_row}"
        );
        if !row["precision_verdict"].is_empty() {
            assert_eq!(
                tolerance_cells.get(1),
                Some(&row["precision_verdict"].as_str()),
                "{table_row}"
            );
        }
    }
}

#[test]
fn acceptance_needs_limits_and_a_damaged_limits_file_names_its_place() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let mut args: Vec<&str> = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    let mut without = args.clone();
    without.extend(["--acceptance", "/tmp/never.csv"]);
    assert_eq!(boresight(&without).status.code(), Some(64));
    let damaged = write_file(
        dir.path(),
        "limits.csv",
        "sensor,parameter,unit,bias_limit,precision_limit\n*,range,deg,15,20\n",
    );
    let mut with = args.clone();
    with.extend(["--limits", damaged.to_str().unwrap()]);
    let out = boresight(&with);
    assert_eq!(out.status.code(), Some(2));
    let message = common::stderr(&out);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.contains("limits.csv:2:3: "), "{message}");
    // The limits file is an input: nothing may write over it.
    let mut over = args.clone();
    let fine = write_file(
        dir.path(),
        "ok.csv",
        "sensor,parameter,unit,bias_limit,precision_limit\n*,range,m,15,\n",
    );
    over.extend([
        "--limits",
        fine.to_str().unwrap(),
        "--acceptance",
        fine.to_str().unwrap(),
    ]);
    assert_eq!(boresight(&over).status.code(), Some(4));
}

#[test]
fn a_session_keeps_the_limits_file_with_its_hash() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let limits = write_file(
        dir.path(),
        "limits.csv",
        "sensor,parameter,unit,bias_limit,precision_limit\n*,range,m,15,20\n",
    );
    let (session, first, again) = (
        dir.path().join("s.boresight.json"),
        dir.path().join("a1.csv"),
        dir.path().join("a2.csv"),
    );
    let mut args: Vec<&str> = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--results", "/dev/null", "--limits", limits.to_str().unwrap()]);
    args.extend([
        "--acceptance",
        first.to_str().unwrap(),
        "--save-session",
        session.to_str().unwrap(),
    ]);
    assert!(boresight(&args).status.success());
    let saved = std::fs::read_to_string(&session).unwrap();
    assert!(
        saved.contains("\"limits\"") && saved.contains("limits.csv"),
        "{saved}"
    );
    let replay = [
        "analyze",
        "--session",
        session.to_str().unwrap(),
        "--results",
        "/dev/null",
        "--acceptance",
        again.to_str().unwrap(),
    ];
    let out = boresight(&replay);
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert_eq!(
        std::fs::read(&first).unwrap(),
        std::fs::read(&again).unwrap(),
        "the same table"
    );
    // A changed limits file stops the session like any changed input.
    std::fs::write(
        &limits,
        "sensor,parameter,unit,bias_limit,precision_limit\n*,range,m,1,\n",
    )
    .unwrap();
    let out = boresight(&replay);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        common::stderr(&out).contains("limits.csv has changed"),
        "{}",
        common::stderr(&out)
    );
}

#[test]
fn a_limit_naming_the_reference_is_not_judged_and_the_summary_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let files = trial(dir.path());
    let limits = write_file(
        dir.path(),
        "limits.csv",
        "sensor,parameter,unit,bias_limit,precision_limit\nfcr,range,m,10,10\n*,range,m,100,\n",
    );
    let accepted = dir.path().join("acc.csv");
    let mut args: Vec<&str> = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    args.extend([
        "--limits",
        limits.to_str().unwrap(),
        "--acceptance",
        accepted.to_str().unwrap(),
        "--results",
        "/dev/null",
    ]);
    let out = boresight(&args);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let summary = common::stderr(&out);
    let line = summary.lines().find(|l| l.starts_with("  fcr: ")).unwrap();
    assert!(
        line.contains("bias: not judged: it is the reference the others are measured against"),
        "{line}"
    );
    // The reference's row has a limit but no verdict; the other sensors are judged.
    let rows = records(&accepted);
    let reference = rows.iter().find(|r| r["sensor"] == "fcr").unwrap();
    assert_eq!(reference["bias_verdict"], "");
    assert!(
        rows.iter()
            .any(|r| r["sensor"] != "fcr" && !r["bias_verdict"].is_empty())
    );
}
