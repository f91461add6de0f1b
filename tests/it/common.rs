//! Helpers shared by the integration tests.
#![allow(dead_code)]

use boresight_core::{CorrectedTrial, Report, Settings, analyze, correct_trial};
use boresight_sim::simulate::{Scenario, simulate};

pub fn corrected(scenario: Scenario, seed: u64) -> CorrectedTrial {
    correct_trial(simulate(scenario, seed).load().expect("simulated files load"))
}

pub fn report(scenario: Scenario, seed: u64, order: usize, window_len: usize) -> Report {
    let settings = Settings {
        order,
        window_len,
        ..Settings::default()
    };
    analyze(&corrected(scenario, seed), &settings).expect("analysis runs")
}

/// A simulated trial's CSV files written into `dir`, as paths for a command line.
pub fn csv_files(scenario: Scenario, seed: u64, dir: &std::path::Path) -> Vec<String> {
    simulate(scenario, seed)
        .write_to(dir)
        .expect("simulated files write")
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .map(|p| p.display().to_string())
        .collect()
}

pub fn results_csv(report: &Report) -> String {
    let mut out = Vec::new();
    boresight_io::tables::export::write_results(report, &mut out).expect("write to memory");
    String::from_utf8(out).expect("utf-8")
}

/// Parses a CSV text (skipping `#` comment lines) into header + rows.
pub fn parse_table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let body = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .fold(String::new(), |mut acc, l| {
            acc.push_str(l);
            acc.push('\n');
            acc
        });
    let mut reader = csv::ReaderBuilder::new().from_reader(body.as_bytes());
    let header = reader
        .headers()
        .expect("header")
        .iter()
        .map(str::to_owned)
        .collect();
    let rows = reader
        .records()
        .map(|r| r.expect("record").iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

/// method §7 agreement: numbers within 1e-9 relative + 1e-9 absolute, the rest exact.
pub fn assert_tables_agree(ours: &str, theirs: &str, context: &str) {
    let (h1, r1) = parse_table(ours);
    let (h2, r2) = parse_table(theirs);
    assert_eq!(h1, h2, "{context}: headers");
    assert_eq!(r1.len(), r2.len(), "{context}: row count");
    for (a, b) in r1.iter().zip(&r2) {
        for ((column, x), y) in h1.iter().zip(a).zip(b) {
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => assert!(
                    (x - y).abs() <= 1e-9 * y.abs() + 1e-9,
                    "{context}: {} {} {column}: {x} vs {y}",
                    a[0],
                    a[1]
                ),
                _ => assert_eq!(x, y, "{context}: {} {} {column}", a[0], a[1]),
            }
        }
    }
}
