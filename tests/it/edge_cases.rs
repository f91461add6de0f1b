//! Numeric edge cases: each gives a correct result or a clear message, never NaN in
//! the table and never a panic.

use crate::common::load_texts;

use std::fmt::Write as _;

use boresight_core::Parameter;
use boresight_core::stats::Verdict;
use boresight_core::{AnalysisError, CorrectedTrial, Report, Settings, analyze, correct_trial};
use boresight_io::load::TrialLoader;
use boresight_io::tables::export::results_cells;
use boresight_io::tables::model::Cell;

const HEADER: &str = "sensor,target,time_s,range_m,azimuth_deg,elevation_deg\n";

/// Rows of one sensor on one target: (t, r, az, el) from a function of the index.
fn rows(sensor: &str, target: &str, n: usize, f: impl Fn(usize) -> (f64, f64, f64, f64)) -> String {
    let mut text = String::new();
    for i in 0..n {
        let (t, r, az, el) = f(i);
        let _ = writeln!(text, "{sensor},{target},{t},{r},{az},{el}");
    }
    text
}

/// Deterministic small noise in [-0.5, 0.5).
fn wiggle(i: usize, salt: usize) -> f64 {
    (((i * 7919 + salt * 104_729) % 1000) as f64) / 1000.0 - 0.5
}

fn assert_finite_table(report: &Report) {
    for sensor in &report.sensors {
        for (kind, stats) in sensor.rows() {
            for cell in results_cells(&sensor.sensor, kind, stats) {
                if let Cell::Measure(v) | Cell::Number(v) = cell {
                    assert!(v.is_finite(), "{} {}: {v}", sensor.sensor, kind.name());
                }
            }
        }
    }
}

fn two_sensor_trial(n: usize, f: impl Fn(usize) -> (f64, f64, f64, f64) + Copy) -> CorrectedTrial {
    let reference = rows("ref", "1", n, f);
    let other = rows("other", "1", n / 2, |i| {
        let (t, r, az, el) = f(2 * i);
        (
            t + 0.01,
            r + 5.0 + wiggle(i, 9),
            az + 0.1 * wiggle(i, 8),
            (el + 0.1 * wiggle(i, 7)).clamp(-90.0, 90.0),
        )
    });
    correct_trial(load_texts(&[("a.csv", format!("{HEADER}{reference}{other}"))]))
}

#[test]
fn a_target_at_zenith_and_at_zero_range_give_finite_results() {
    let corrected = two_sensor_trial(80, |i| {
        (
            i as f64,
            5000.0 + wiggle(i, 1),
            10.0 + wiggle(i, 2),
            90.0 - 0.2 * wiggle(i, 3).abs(),
        )
    });
    let report = analyze(&corrected, &Settings::default()).unwrap();
    assert_finite_table(&report);
    // Zero range with a lever arm: the corrected point is the lever arm itself.
    let text = format!("{HEADER}{}", rows("ref", "1", 60, |i| (i as f64, 0.0, 0.0, 0.0)));
    let mut loader = TrialLoader::default();
    loader.add_bytes("t.csv", "t", text.as_bytes()).unwrap();
    loader
        .add_bytes("s.csv", "s", b"sensor,x_m,y_m,z_m\nref,0,0,0\n")
        .unwrap();
    let report = analyze(&correct_trial(loader.finish().unwrap()), &Settings::default()).unwrap();
    assert_finite_table(&report);
}

#[test]
fn elevation_exactly_plus_and_minus_90_loads_and_analyses() {
    let text = format!(
        "{HEADER}{}",
        rows("ref", "1", 60, |i| (
            i as f64,
            3000.0 + wiggle(i, 4),
            0.0,
            if i % 2 == 0 { 90.0 } else { -90.0 }
        ))
    );
    let report = analyze(
        &correct_trial(load_texts(&[("a.csv", text)])),
        &Settings::default(),
    )
    .unwrap();
    assert_finite_table(&report);
}

#[test]
fn epoch_scale_times_with_millisecond_steps_match_times_near_zero() {
    let f = |offset: f64| {
        move |i: usize| {
            (
                offset + i as f64 * 0.001,
                8000.0 + 3.0 * i as f64 + wiggle(i, 5),
                45.0 + wiggle(i, 6) * 0.01,
                3.0,
            )
        }
    };
    let near_zero = analyze(&two_sensor_trial(400, f(0.0)), &Settings::default()).unwrap();
    let epoch = analyze(&two_sensor_trial(400, f(1.7e9)), &Settings::default()).unwrap();
    assert_finite_table(&epoch);
    for p in Parameter::ALL {
        let (a, b) = (
            near_zero.stats("other", p).unwrap(),
            epoch.stats("other", p).unwrap(),
        );
        assert_eq!(a.n, b.n);
        let (sa, sb) = (a.summary.unwrap(), b.summary.unwrap());
        // Times at 1.7e9 s keep about 2e-7 s of resolution: results agree to 1e-4 of σ.
        assert!(
            (sa.bias - sb.bias).abs() <= 1e-4 * sa.precision,
            "{}: {} vs {}",
            p.name(),
            sa.bias,
            sb.bias
        );
    }
}

#[test]
fn a_window_of_exactly_l_plus_2_points_is_used() {
    let corrected = two_sensor_trial(9, |i| {
        (
            i as f64,
            1000.0 + wiggle(i, 1),
            5.0 + 0.01 * wiggle(i, 2),
            1.0 + 0.01 * wiggle(i, 3),
        )
    });
    let report = analyze(&corrected, &Settings::default()).unwrap();
    assert_eq!(report.windows.len(), 1);
    assert_eq!(report.windows[0].window.len(), 9);
    assert_finite_table(&report);
    let too_short = two_sensor_trial(8, |i| (i as f64, 1000.0, 5.0, 1.0));
    assert!(matches!(
        analyze(&too_short, &Settings::default()),
        Err(AnalysisError::NoUsableWindow { .. })
    ));
}

#[test]
fn a_sensor_with_one_measurement_gets_only_n() {
    let reference = rows("ref", "1", 50, |i| {
        (
            i as f64,
            2000.0 + wiggle(i, 1),
            30.0 + 0.01 * wiggle(i, 2),
            2.0 + 0.01 * wiggle(i, 3),
        )
    });
    let single = "lone,1,10.5,2003,30,2\n".to_owned();
    let report = analyze(
        &correct_trial(load_texts(&[("a.csv", format!("{HEADER}{reference}{single}"))])),
        &Settings::default(),
    )
    .unwrap();
    let lone = report.stats("lone", Parameter::Range).unwrap();
    assert_eq!(lone.n, 1);
    assert!(lone.summary.is_none() && lone.t_test.is_none());
    assert_eq!(lone.verdict, Verdict::Undetermined);
    assert_finite_table(&report);
}

#[test]
fn constant_measurements_leave_the_tests_empty() {
    let reference = rows("ref", "1", 50, |i| (i as f64, 2000.0, 30.0, 2.0));
    let other = rows("other", "1", 20, |i| (i as f64 * 2.0 + 0.5, 2000.0, 30.0, 2.0));
    let report = analyze(
        &correct_trial(load_texts(&[("a.csv", format!("{HEADER}{reference}{other}"))])),
        &Settings::default(),
    )
    .unwrap();
    assert_finite_table(&report);
    for p in Parameter::ALL {
        let s = report.stats("other", p).unwrap();
        // The fit of constants is exact up to rounding: σ is 0 or at rounding level.
        assert!(s.summary.unwrap().precision < 1e-6, "{}", p.name());
    }
}

#[test]
fn a_window_across_north_has_small_azimuth_residuals() {
    let corrected = two_sensor_trial(80, |i| {
        (
            i as f64,
            9000.0 + wiggle(i, 1),
            (359.0 + 0.05 * i as f64) % 360.0 + 0.01 * wiggle(i, 2),
            4.0,
        )
    });
    let report = analyze(&corrected, &Settings::default()).unwrap();
    let azimuth = report.stats("ref", Parameter::Azimuth).unwrap().summary.unwrap();
    assert!(
        azimuth.precision < 0.01,
        "residuals stay small across 0°: {}",
        azimuth.precision
    );
    assert_finite_table(&report);
}

#[test]
fn a_reference_with_gaps_everywhere_is_cut_into_short_windows_or_reported() {
    // Bursts of 12 points 1 s apart, separated by 60 s gaps.
    let f = |i: usize| {
        let t = (i / 12) as f64 * 72.0 + (i % 12) as f64;
        (
            t,
            4000.0 + t + wiggle(i, 1),
            20.0 + 0.01 * t,
            3.0 + 0.001 * wiggle(i, 3),
        )
    };
    let report = analyze(&two_sensor_trial(120, f), &Settings::default()).unwrap();
    assert_eq!(report.windows.len(), 10, "one window per burst");
    assert!(report.windows.iter().all(|w| w.window.len() == 12));
    assert_finite_table(&report);
    let strict = Settings {
        order: 11,
        ..Settings::default()
    };
    let err = analyze(&two_sensor_trial(120, f), &strict).unwrap_err();
    assert!(err.to_string().contains("skipped"), "{err}");
}
