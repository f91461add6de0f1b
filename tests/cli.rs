//! The command line: exit statuses, messages, outputs (issue: analysis engine).
#![allow(clippy::unwrap_used)] // test helpers outside #[test] fns

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const TRACKS_HEADER: &str = "time_s,range_m,azimuth_deg,elevation_deg\n";

fn boresight(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_boresight"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn write(dir: &Path, name: &str, contents: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs `analyze` on files and checks exit 2 with one line `FILE:LINE:COLUMN: ...`.
fn expect_load_error(files: &[(&str, &[u8])], at: (&str, u64, usize), fragment: &str) {
    let dir = tempfile::tempdir().unwrap();
    let paths: Vec<PathBuf> = files
        .iter()
        .map(|(name, text)| write(dir.path(), name, text))
        .collect();
    let args: Vec<String> = std::iter::once("analyze".to_owned())
        .chain(paths.iter().map(|p| p.display().to_string()))
        .collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = boresight(&args);
    let message = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{files:?}: {message}");
    assert_eq!(message.lines().count(), 1, "one line: {message}");
    let expected_prefix = format!("{}:{}:{}: ", dir.path().join(at.0).display(), at.1, at.2);
    assert!(
        message.starts_with(&expected_prefix),
        "expected `{expected_prefix}...`, got `{message}`"
    );
    assert!(
        message.contains(fragment),
        "`{message}` should mention `{fragment}`"
    );
}

fn tracks(rows: &str) -> Vec<u8> {
    format!("{TRACKS_HEADER}{rows}").into_bytes()
}

#[test]
fn every_spec_load_rule_exits_2_naming_file_line_and_column() {
    let cases: Vec<(Vec<u8>, u64, usize, &str)> = vec![
        (tracks("1,nan,2,3\n"), 2, 2, "not a number"),
        (tracks("1,inf,2,3\n"), 2, 2, "not a number"),
        (tracks("1,1e999,2,3\n"), 2, 2, "not a finite number"),
        (tracks("1,-5,2,3\n"), 2, 2, "negative"),
        (tracks("1,100,2,90.5\n"), 2, 4, "beyond"),
        (tracks("1,100,2,abc\n"), 2, 4, "not a number"),
        (tracks("1,100,0x10,3\n"), 2, 3, "not a number"),
        (tracks("1,1_000,2,3\n"), 2, 2, "not a number"),
        (tracks("1,\"1,5\",2,3\n"), 2, 2, "not a number"),
        (tracks("1,100,2\n"), 2, 4, "missing"),
        (tracks("1,,2,3\n"), 2, 2, "empty"),
        (tracks("1,100,2,3,4\n"), 2, 5, "more fields"),
        (tracks("1,100,2,3\n2,100,2,3\n3,100,2\n"), 4, 4, "missing"),
        (TRACKS_HEADER.as_bytes().to_vec(), 1, 1, "no data rows"),
        (Vec::new(), 1, 1, "empty"),
        (b"# only a comment\n\n".to_vec(), 1, 1, "empty"),
        (
            b"time_s,range_m,azimuth_deg\n1,2,3\n".to_vec(),
            1,
            1,
            "elevation_deg|elevation_rad",
        ),
        (
            b"time_s,range_m,range_km,azimuth_deg,elevation_deg\n1,2,3,4,5\n".to_vec(),
            1,
            3,
            "twice",
        ),
        (
            b"time_s,range_m,azimuth_deg,elevation_deg,elevation_deg\n1,2,3,4,5\n".to_vec(),
            1,
            5,
            "twice",
        ),
        (
            b"sensor,time_s,range_m,azimuth_deg,elevation_deg\n,1,100,2,3\n".to_vec(),
            2,
            1,
            "empty",
        ),
        (
            b"target,time_s,range_m,azimuth_deg,elevation_deg\n\"\",1,100,2,3\n".to_vec(),
            2,
            1,
            "empty",
        ),
        (
            b"time_s,range_m,azimuth_rad,elevation_rad\n1,100,2,1.6\n".to_vec(),
            2,
            4,
            "beyond",
        ),
        (
            b"# comment\n\ntime_s,range_m,azimuth_deg,elevation_deg\n# again\n1,100,2,x\n".to_vec(),
            5,
            4,
            "not a number",
        ),
        (
            b"time_s,range_m,azimuth_deg,elevation_deg\r\n1,100,2,3\r\n2,100,2,oops\r\n".to_vec(),
            3,
            4,
            "not a number",
        ),
        (
            b"\xEF\xBB\xBFtime_s,range_m,azimuth_deg,elevation_deg\n1,100,2,3\n1,100,2,3\n".to_vec(),
            3,
            1,
            "twice",
        ),
        (
            b"time_s,range_m,azimuth_deg,elevation_deg\n1,100,\xFF,3\n".to_vec(),
            2,
            3,
            "UTF-8",
        ),
        (
            b"time_s,range_m,azimuth_deg,elevation_deg\n1,100,\"2\n2,100,2,3\n".to_vec(),
            2,
            3,
            "not closed",
        ),
        (
            b"time_s,range_m,azimuth_deg,elevation_deg,range_rate_mps\n1,100,2,3,nan\n".to_vec(),
            2,
            5,
            "not a number",
        ),
        (
            b"time_s,range_m,azimuth_deg,elevation_deg,range_rate_mps\n1,100,2,3\n".to_vec(),
            2,
            5,
            "missing",
        ),
        (
            b"sensor,x_m,y_m,z_m\na,1,2,3\nb,1,2,3\na,4,5,6\n".to_vec(),
            4,
            1,
            "twice",
        ),
        (
            b"time_s,heading_deg,pitch_deg,roll_deg\n0,1,2,3\n1,1,2,3\n0,5,5,5\n".to_vec(),
            4,
            1,
            "twice",
        ),
        (
            b"time_s,heading_deg,pitch_deg,roll_deg\n0,1,nan,3\n".to_vec(),
            2,
            3,
            "not a number",
        ),
    ];
    for (text, line, column, fragment) in &cases {
        expect_load_error(&[("bad.csv", text)], ("bad.csv", *line, *column), fragment);
    }
}

#[test]
fn duplicates_across_files_name_both_places() {
    let a = b"sensor,target,time_s,range_m,azimuth_deg,elevation_deg\nr,1,5,100,2,3\n";
    let b = b"sensor,target,time_s,range_m,azimuth_deg,elevation_deg\nr,2,5,100,2,3\nr,1,5,100,2,3\n";
    expect_load_error(&[("a.csv", a), ("b.csv", b)], ("b.csv", 3, 3), "a.csv:2:3");
    let sensors = b"sensor,x_m,y_m,z_m\nr,1,2,3\n";
    expect_load_error(
        &[("s1.csv", sensors), ("s2.csv", sensors)],
        ("s2.csv", 2, 1),
        "s1.csv:2:1",
    );
}

#[test]
fn missing_file_and_directory_are_file_level_errors() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.csv");
    let out = boresight(&["analyze", &missing.display().to_string()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with(&format!("{}: cannot read file", missing.display())));
    let out = boresight(&["analyze", &dir.path().display().to_string()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("is a directory"));
}

fn simulate(scenario: &str, dir: &Path) -> Vec<String> {
    let out = boresight(&[
        "simulate",
        scenario,
        "--out",
        &dir.display().to_string(),
        "--seed",
        "1",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .map(|p| p.display().to_string())
        .collect();
    files.sort();
    files
}

#[test]
fn paper_set1_prints_the_table_with_biased_verdicts() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulate("paper-set1", dir.path());
    assert!(dir.path().join("truth.json").exists());
    let mut args = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    let out = boresight(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let (header, rows) = common::parse_table(&String::from_utf8(out.stdout.clone()).unwrap());
    assert_eq!(
        header.join(","),
        boresight::analysis::io::export::RESULTS_COLUMNS.join(",")
    );
    let verdicts: Vec<(&str, &str, &str)> = rows
        .iter()
        .map(|r| (r[0].as_str(), r[1].as_str(), r[21].as_str()))
        .collect();
    assert_eq!(
        verdicts,
        vec![
            ("high", "range", "reference"),
            ("high", "azimuth", "reference"),
            ("high", "elevation", "reference"),
            ("low", "range", "biased"),
            ("low", "azimuth", "biased"),
            ("low", "elevation", "biased"),
        ]
    );
    let summary = stderr(&out);
    assert!(
        summary.contains("windows:") && summary.contains("reference fit"),
        "{summary}"
    );
}

#[test]
fn exports_are_written_and_consistent() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulate("ship-trial", dir.path());
    let out_dir = tempfile::tempdir().unwrap();
    let path = |n: &str| out_dir.path().join(n).display().to_string();
    let (results, residuals, fit) = (path("results.csv"), path("residuals.csv"), path("fit.csv"));
    let mut args = vec![
        "analyze",
        "--results",
        &results,
        "--residuals",
        &residuals,
        "--fit",
        &fit,
    ];
    args.extend(files.iter().map(String::as_str));
    let out = boresight(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stdout.is_empty(), "with --results nothing goes to stdout");
    let (_, result_rows) = common::parse_table(&std::fs::read_to_string(&results).unwrap());
    let (header, residual_rows) = common::parse_table(&std::fs::read_to_string(&residuals).unwrap());
    assert_eq!(
        header.join(","),
        boresight::analysis::io::export::RESIDUALS_COLUMNS.join(",")
    );
    // Every covered measurement once per window: the range rows' n add up to the residual rows.
    let total: usize = result_rows
        .iter()
        .filter(|r| r[1] == "range")
        .map(|r| r[3].parse::<usize>().unwrap())
        .sum();
    assert_eq!(total, residual_rows.len());
    let (_, fit_rows) = common::parse_table(&std::fs::read_to_string(&fit).unwrap());
    let reference_n: usize = result_rows[0][3].parse().unwrap();
    assert_eq!(fit_rows.len(), reference_n);
    assert!(
        fit_rows
            .iter()
            .all(|r| (0.0..360.0).contains(&r[4].parse::<f64>().unwrap()))
    );
    // No temporary files are left behind.
    assert_eq!(std::fs::read_dir(out_dir.path()).unwrap().count(), 3);
}

#[test]
fn analysis_errors_exit_3() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulate("paper-set1", dir.path());
    let run = |extra: &[&str]| {
        let mut args = vec!["analyze"];
        args.extend_from_slice(extra);
        args.extend(files.iter().map(String::as_str));
        boresight(&args)
    };
    for (extra, fragment) in [
        (vec!["--reference", "nobody"], "unknown reference"),
        (vec!["--span", "cv:10:12"], "needs at least 9"),
        (vec!["--span", "zz:10:40"], "no measurements of target"),
        (vec!["--window", "4", "--order", "7"], "no usable window"),
    ] {
        let out = run(&extra);
        assert_eq!(out.status.code(), Some(3), "{extra:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(fragment), "{extra:?}: {}", stderr(&out));
    }
    let out = run(&["--span", "cv:10:40", "--span", "ca:0:30"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("windows: 2 used"), "{}", stderr(&out));
}
