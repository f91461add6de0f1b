//! Sensors that measure part of (r, θ, φ) (method §12): loading, the reference rule,
//! per-parameter statistics and exports, and the summary.

use crate::common::{self, load_texts};

use std::path::Path;

use boresight_core::error::AnalysisError;
use boresight_core::error_model::error_models;
use boresight_core::{Parameter, Settings, analyze, correct_trial};
use boresight_sim::simulate::{SURVEILLANCE_RADAR, Scenario, simulate};

#[test]
fn absent_columns_and_empty_fields_are_not_measured() {
    let trial = load_texts(&[
        (
            "ref.csv",
            "time_s,range_m,azimuth_deg,elevation_deg\n1,1000,10,2\n2,1001,10,2\n",
        ),
        // A 2-D radar: no elevation column at all.
        (
            "radar.csv",
            "time_s,range_m,azimuth_deg\n1,1000,10\n2,1002,10.1\n",
        ),
        // A tracker whose laser fired once, and an azimuth-only row.
        (
            "eo.csv",
            "time_s,range_m,azimuth_deg,elevation_deg\n1,1000,10,2\n2,,10,2\n3,,10,\n",
        ),
    ]);
    assert!(trial.coverage("ref").is_none(), "complete sensors are not listed");
    let radar = trial.coverage("radar").unwrap();
    assert_eq!((radar.rows, radar.missing), (2, [0, 0, 2]));
    assert_eq!(radar.first_incomplete, "radar.csv:2");
    let eo = trial.coverage("eo").unwrap();
    assert_eq!((eo.rows, eo.missing), (3, [2, 0, 1]));
    assert_eq!(eo.first_incomplete, "eo.csv:3", "the header is line 1");
    assert_eq!(
        trial.coverage_lines(),
        vec![
            "eo: 2 of 3 rows without range; 1 of 3 rows without elevation".to_owned(),
            "radar: elevation not measured (2-D)".to_owned(),
        ]
    );
    assert!(!trial.measures("radar", Parameter::Elevation));
    assert!(trial.measures("eo", Parameter::Elevation));
    // The complete sensor is the default reference even with fewer rows than eo.
    assert_eq!(trial.default_reference(), Some("ref"));
}

#[test]
fn a_partial_reference_is_refused_naming_its_first_incomplete_row_in_load_order() {
    let trial = load_texts(&[
        (
            "ref.csv",
            "time_s,range_m,azimuth_deg,elevation_deg\n1,1000,10,2\n2,1001,10,2\n",
        ),
        (
            "b.csv",
            "sensor,time_s,range_m,azimuth_deg,elevation_deg\neo,5,1000,10,2\neo,6,,10,2\n",
        ),
        (
            "a.csv",
            "sensor,time_s,range_m,azimuth_deg,elevation_deg\neo,1,,10,2\n",
        ),
    ]);
    let settings = Settings {
        reference: Some("eo".into()),
        ..Settings::default()
    };
    let error = analyze(&correct_trial(trial), &settings).unwrap_err();
    // a.csv's row is earlier in time, but b.csv was loaded first.
    assert_eq!(
        error,
        AnalysisError::PartialReference {
            name: "eo".into(),
            first_incomplete: "b.csv:3".into(),
        }
    );
    let only_partial = load_texts(&[("radar.csv", "time_s,range_m,azimuth_deg\n1,1000,10\n")]);
    let error = analyze(&correct_trial(only_partial), &Settings::default()).unwrap_err();
    assert!(matches!(error, AnalysisError::NoCompleteSensor { .. }), "{error}");
}

#[test]
fn statistics_are_per_parameter_and_unmeasured_parameters_have_no_rows() {
    let simulation = simulate(Scenario::ShipPartial, 4);
    let trial = simulation.load().unwrap();
    let eo_rows = trial.measurement_count("eo");
    let corrected = correct_trial(trial);
    let report = analyze(&corrected, &Settings::default()).unwrap();
    let surv = report
        .sensors
        .iter()
        .find(|s| s.sensor == SURVEILLANCE_RADAR)
        .unwrap();
    assert_eq!(surv.parameters(), vec![Parameter::Range, Parameter::Azimuth]);
    let eo = report.sensors.iter().find(|s| s.sensor == "eo").unwrap();
    let (range_n, azimuth_n) = (eo.param(Parameter::Range).n, eo.param(Parameter::Azimuth).n);
    // One row in four has range; all covered rows have azimuth.
    assert!(azimuth_n <= eo_rows);
    assert!(
        range_n * 4 >= azimuth_n && range_n * 4 <= azimuth_n + 4 * report.windows.len(),
        "{range_n} vs {azimuth_n}"
    );
    // The set biases are recovered within 4 standard errors: the incomplete rows are
    // corrected for their lever arms (uncorrected, surv's 15 m aft offset and eo's
    // 40 m forward one would move the azimuth by several standard errors).
    for (sensor, p, set) in [
        ("eo", Parameter::Range, -15.0),
        ("eo", Parameter::Azimuth, 0.08),
        (SURVEILLANCE_RADAR, Parameter::Range, -25.0),
        (SURVEILLANCE_RADAR, Parameter::Azimuth, 0.3),
    ] {
        let calibrated = report.calibrated_of(sensor).unwrap().param(p);
        let se = calibrated.test.unwrap().std_error;
        let bias = calibrated.bias.unwrap();
        assert!(
            (bias - set).abs() <= 4.0 * se,
            "{sensor} {}: {bias} vs {set} (SE {se})",
            p.name()
        );
    }
    // The tables: no surv elevation row in either method.
    let mut results = Vec::new();
    boresight_io::tables::export::write_results(&report, &mut results).unwrap();
    let results = String::from_utf8(results).unwrap();
    assert!(results.contains("\nsurv,azimuth,"));
    assert!(!results.contains("\nsurv,elevation,"));
    let mut calibrated = Vec::new();
    boresight_io::tables::calibrated::write_calibrated(&report, &mut calibrated).unwrap();
    let calibrated = String::from_utf8(calibrated).unwrap();
    assert!(calibrated.contains("\nsurv,azimuth,") && !calibrated.contains("\nsurv,elevation,"));
    // The residual export: empty fields where a row did not measure; as many range
    // residuals as the results' n.
    let mut residuals = Vec::new();
    boresight_io::tables::export::write_residuals(&report, &mut residuals).unwrap();
    let residuals = String::from_utf8(residuals).unwrap();
    let rows: Vec<Vec<&str>> = residuals
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let surv_rows: Vec<&Vec<&str>> = rows.iter().filter(|r| r[2] == SURVEILLANCE_RADAR).collect();
    assert!(!surv_rows.is_empty() && surv_rows.iter().all(|r| r[6].is_empty() && !r[5].is_empty()));
    let eo_ranges = rows.iter().filter(|r| r[2] == "eo" && !r[4].is_empty()).count();
    assert_eq!(eo_ranges, range_n);
    // method §10: the error model of a sensor without elevation has no elevation offset.
    let models = error_models(&corrected, &report);
    let surv_model = models.iter().find(|m| m.sensor == SURVEILLANCE_RADAR).unwrap();
    assert_eq!(surv_model.not_measured, vec![Parameter::Elevation]);
    let fit = surv_model.fit.as_ref().unwrap();
    assert!(
        fit.term(boresight_core::error_model::Term::ElevationOffset)
            .is_none()
    );
    assert!(
        fit.term(boresight_core::error_model::Term::AzimuthOffset)
            .is_some()
    );
    assert_eq!(fit.sigma[2], None);
}

#[test]
fn the_command_line_refuses_a_partial_reference_with_exit_3_and_reports_coverage() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulate(Scenario::ShipPartial, 1).write_to(dir.path()).unwrap();
    let csvs: Vec<String> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .map(|p| p.display().to_string())
        .collect();
    let run = |extra: &[&str]| {
        common::binary()
            .arg("analyze")
            .args(&csvs)
            .args(extra)
            .output()
            .unwrap()
    };
    let out = run(&["--reference", "eo"]);
    let message = common::stderr(&out);
    assert_eq!(out.status.code(), Some(3), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    let eo = Path::new(&csvs[0]).parent().unwrap().join("eo.csv");
    // eo's first row has its laser range; the second (line 3) does not.
    assert!(message.contains(&format!("{}:3", eo.display())), "{message}");
    let out = run(&[]);
    let summary = common::stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{summary}");
    assert!(
        summary.contains("surv: elevation not measured (2-D)"),
        "{summary}"
    );
    assert!(
        summary.contains("eo: ") && summary.contains("rows without range"),
        "{summary}"
    );
}
