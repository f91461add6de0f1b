//! method §10.9 robust statistics on the seeded ship-rates trial with outliers put in.

use crate::common::results_csv;

use boresight_core::Parameter;
use boresight_core::robust::ReferenceRule;
use boresight_core::{
    CorrectedTrial, ManualSpan, Report, Settings, WindowMode, analyze, analyze_with_rule, correct_trial,
};
use boresight_sim::simulate::{Scenario, Simulation, simulate};

/// Adds `delta` to field `column` of every `every`-th data row (from row `first`) of a
/// sensor's file; returns the data rows changed.
fn spoil(
    simulation: &mut Simulation,
    file: &str,
    column: usize,
    delta: f64,
    every: usize,
    first: usize,
) -> std::collections::BTreeSet<usize> {
    let (_, text) = simulation.files.iter_mut().find(|(n, _)| n == file).unwrap();
    let mut changed = std::collections::BTreeSet::new();
    let lines: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, line)| {
            if i == 0 || (i - 1) % every != first {
                return line.to_owned();
            }
            let mut fields: Vec<String> = line.split(',').map(str::to_owned).collect();
            let Ok(value) = fields[column].parse::<f64>() else {
                return line.to_owned();
            };
            fields[column] = format!("{:?}", value + delta);
            changed.insert(i - 1);
            fields.join(",")
        })
        .collect();
    *text = lines.join("\n") + "\n";
    changed
}

fn run(simulation: &Simulation, robust: bool) -> (CorrectedTrial, Report) {
    let corrected = correct_trial(simulation.load().unwrap());
    let settings = Settings {
        robust,
        ..Settings::default()
    };
    let report = analyze(&corrected, &settings).unwrap();
    (corrected, report)
}

#[test]
fn without_outliers_robust_statistics_change_nothing() {
    let simulation = simulate(Scenario::ShipRates, 3);
    let (_, plain) = run(&simulation, false);
    let (_, robust) = run(&simulation, true);
    assert_eq!(results_csv(&plain), results_csv(&robust));
    let summary = robust.robust.unwrap();
    assert!(
        summary.excluded.iter().all(|(_, n)| *n == 0),
        "{:?}",
        summary.excluded
    );
    assert!(summary.reference_per_window.is_empty() && summary.dropped_windows.is_empty());
}

#[test]
fn a_sensors_outliers_are_excluded_from_every_parameter_and_counted() {
    let clean = simulate(Scenario::ShipRates, 3);
    let mut spoiled = clean.clone();
    // srch: 20° azimuth errors and 40 m/s range-rate errors on different rows.
    let mut rows = spoil(&mut spoiled, "srch.csv", 4, 20.0, 23, 5);
    rows.extend(spoil(&mut spoiled, "srch.csv", 6, 40.0, 41, 7));
    let spoiled_rows = rows.len();
    let (corrected, report) = run(&spoiled, true);
    let summary = report.robust.clone().unwrap();
    assert_eq!(summary.excluded_of("fcr"), 0, "the reference is untouched");
    // Every srch measurement lies in some window here, so each spoiled row is excluded once.
    assert_eq!(
        report.stats("srch", Parameter::Range).unwrap().n + spoiled_rows,
        225
    );
    assert_eq!(summary.excluded_of("srch"), spoiled_rows);
    // Every parameter of srch lost the same measurements: n drops in range too.
    let (_, clean_report) = run(&clean, false);
    let n = |r: &Report, p| r.stats("srch", p).unwrap().n;
    assert_eq!(
        n(&report, Parameter::Range),
        n(&clean_report, Parameter::Range) - spoiled_rows
    );
    // The spoiled trial, cleaned, estimates what the clean one does, within its SE.
    let spoiled_bias = report.stats("srch", Parameter::Azimuth).unwrap().summary.unwrap();
    let clean_bias = clean_report
        .stats("srch", Parameter::Azimuth)
        .unwrap()
        .summary
        .unwrap();
    assert!((spoiled_bias.bias - clean_bias.bias).abs() < 2.0 * clean_bias.std_error);
    // The error model says how many it excluded; the residual export lists them all.
    let models = boresight_core::error_model::error_models(&corrected, &report);
    let srch = models.iter().find(|m| m.sensor == "srch").unwrap();
    assert_eq!(srch.excluded, Some(spoiled_rows));
    let mut out = Vec::new();
    boresight_io::tables::export::write_residuals(&report, &mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert!(
        text.lines()
            .next()
            .unwrap()
            .ends_with(",range_rate_residual_mps,excluded")
    );
    let flagged = text
        .lines()
        .filter(|l| l.contains(",srch,") && l.ends_with(",true"))
        .count();
    assert_eq!(flagged, spoiled_rows);
}

#[test]
fn a_reference_outlier_leaves_its_window_fit_and_is_reported_per_window() {
    let mut spoiled = simulate(Scenario::ShipRates, 3);
    let count = spoil(&mut spoiled, "fcr.csv", 3, 300.0, 500, 100).len();
    let (_, plain) = run(&spoiled, false);
    let (_, report) = run(&spoiled, true);
    let summary = report.robust.clone().unwrap();
    assert_eq!(
        summary.reference_per_window.len(),
        count,
        "{:?}",
        summary.reference_per_window
    );
    assert!(summary.excluded_of("fcr") >= count);
    // Window numbers are kept.
    let numbers: Vec<usize> = report.windows.iter().map(|w| w.window.number).collect();
    assert_eq!(
        numbers,
        plain.windows.iter().map(|w| w.window.number).collect::<Vec<_>>()
    );
    // Without the outlier the reference's range precision is its noise again (3 m),
    // not the spoiled fit's.
    let precision = |r: &Report| {
        r.stats("fcr", Parameter::Range)
            .unwrap()
            .summary
            .unwrap()
            .precision
    };
    assert!(precision(&report) < 3.5 && precision(&plain) > precision(&report) * 1.5);
}

/// Adds `delta` to the range of data row `row` of `file`; returns that row's time.
fn spoil_row(simulation: &mut Simulation, file: &str, row: usize, delta: f64) -> f64 {
    let (_, text) = simulation.files.iter_mut().find(|(n, _)| n == file).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut fields: Vec<String> = lines[row + 1].split(',').map(str::to_owned).collect();
    let time: f64 = fields[2].parse().unwrap();
    fields[3] = format!("{:?}", fields[3].parse::<f64>().unwrap() + delta);
    lines[row + 1] = fields.join(",");
    *text = lines.join("\n") + "\n";
    time
}

fn run_with(simulation: &Simulation, settings: &Settings, rule: ReferenceRule) -> Report {
    let corrected = correct_trial(simulation.load().unwrap());
    analyze_with_rule(&corrected, settings, rule).unwrap()
}

fn reference_exclusions(report: &Report) -> Vec<(f64, &'static str)> {
    let summary = report.robust.as_ref().unwrap();
    summary
        .exclusions
        .iter()
        .filter(|e| e.sensor == report.reference)
        .map(|e| (e.time_s, e.parameter))
        .collect()
}

#[test]
fn a_reference_outlier_among_good_points_leaves_alone_where_all_at_once_takes_its_neighbours() {
    let mut spoiled = simulate(Scenario::ShipRates, 3);
    let time = spoil_row(&mut spoiled, "fcr.csv", 101, 2000.0);
    let robust = Settings {
        robust: true,
        ..Settings::default()
    };
    let report = run_with(&spoiled, &robust, ReferenceRule::Studentized);
    assert_eq!(reference_exclusions(&report), [(time, "range")]);
    let summary = report.robust.clone().unwrap();
    assert_eq!(summary.excluded_of("fcr"), 1);
    assert_eq!(summary.reference_per_window.len(), 1);
    let score = summary.exclusions[0].score;
    assert!(score > 1.0, "{score}");
    // The first rule: the outlier pulls the fit, and good neighbours are flagged too.
    let first_rule = run_with(&spoiled, &robust, ReferenceRule::AllAtOnce);
    let flagged = reference_exclusions(&first_rule);
    assert!(
        flagged.contains(&(time, "range")) && flagged.len() > 1,
        "{flagged:?}"
    );
}

#[test]
fn two_outliers_in_one_window_both_leave_the_worst_first() {
    let mut spoiled = simulate(Scenario::ShipRates, 3);
    let smaller = spoil_row(&mut spoiled, "fcr.csv", 100, 400.0);
    let larger = spoil_row(&mut spoiled, "fcr.csv", 110, -900.0);
    let robust = Settings {
        robust: true,
        ..Settings::default()
    };
    let report = run_with(&spoiled, &robust, ReferenceRule::Studentized);
    assert_eq!(
        reference_exclusions(&report),
        [(larger, "range"), (smaller, "range")]
    );
    let summary = report.robust.unwrap();
    assert_eq!(
        summary.reference_per_window.len(),
        1,
        "one window: {:?}",
        summary.reference_per_window
    );
    assert!(summary.exclusions[0].score > summary.exclusions[1].score);
}

#[test]
fn a_window_that_would_keep_fewer_than_l_plus_2_points_is_dropped_and_reported() {
    let mut spoiled = simulate(Scenario::ShipRates, 3);
    // fcr measures every 0.25 s: 0 to 2 s is L + 2 = 9 points of target T1.
    let (_, text) = spoiled.files.iter().find(|(n, _)| n == "fcr.csv").unwrap();
    let first_row = text
        .lines()
        .skip(1)
        .position(|l| l.starts_with("fcr,T1,0.0,"))
        .unwrap();
    spoil_row(&mut spoiled, "fcr.csv", first_row + 4, 2000.0);
    let spans = vec![
        ManualSpan {
            target: "T1".into(),
            t0: 0.0,
            t1: 2.0,
        },
        ManualSpan {
            target: "T1".into(),
            t0: 20.0,
            t1: 40.0,
        },
    ];
    let settings = Settings {
        robust: true,
        windows: WindowMode::Manual(spans),
        ..Settings::default()
    };
    let report = run_with(&spoiled, &settings, ReferenceRule::Studentized);
    let summary = report.robust.clone().unwrap();
    assert_eq!(summary.dropped_windows, [1]);
    assert_eq!(
        report.windows.iter().map(|w| w.window.number).collect::<Vec<_>>(),
        [2]
    );
    assert!(
        report.robust_note().unwrap().contains("windows 1 were dropped"),
        "{:?}",
        report.robust_note()
    );
}

/// The data row of `file` measuring `target` at `time_s`.
fn row_of(simulation: &Simulation, file: &str, target: &str, time_s: f64) -> usize {
    let (_, text) = simulation.files.iter().find(|(n, _)| n == file).unwrap();
    text.lines()
        .skip(1)
        .position(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            fields[1] == target && fields[2].parse::<f64>().unwrap() == time_s
        })
        .unwrap()
}

#[test]
fn errors_on_a_windows_first_and_last_points_leave_alone() {
    let clean = simulate(Scenario::ShipRates, 3);
    let robust = Settings {
        robust: true,
        ..Settings::default()
    };
    let plain = run_with(&clean, &robust, ReferenceRule::Studentized);
    assert!(
        reference_exclusions(&plain).is_empty(),
        "a clean reference keeps every point"
    );
    // fcr's range noise is 5 m: 200 m is 40 σ, on the points the fit leans towards most.
    let (first, last) = (&plain.windows[2].window, &plain.windows[5].window);
    let mut spoiled = clean.clone();
    let at_first = spoil_row(
        &mut spoiled,
        "fcr.csv",
        row_of(&clean, "fcr.csv", &first.target, first.t_start),
        200.0,
    );
    let at_last = spoil_row(
        &mut spoiled,
        "fcr.csv",
        row_of(&clean, "fcr.csv", &last.target, last.t_end),
        -200.0,
    );
    let report = run_with(&spoiled, &robust, ReferenceRule::Studentized);
    let mut excluded = reference_exclusions(&report);
    excluded.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(excluded, [(at_first, "range"), (at_last, "range")]);
    // Scored by raw residuals, the end points' small variance hides them: the fit
    // follows each error and a neighbour, or nothing, leaves instead.
    let raw = reference_exclusions(&run_with(&spoiled, &robust, ReferenceRule::RawOneAtATime));
    assert!(
        !(raw.contains(&(at_first, "range")) && raw.contains(&(at_last, "range")) && raw.len() == 2),
        "{raw:?}"
    );
}
