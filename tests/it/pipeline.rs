//! The whole analysis on simulated trials: agreement with an independent
//! implementation, recovery of the set biases, invariances.

use crate::common;

use boresight_core::Parameter;
use boresight_core::stats::Verdict;
use boresight_core::{Settings, analyze, correct_trial};
use boresight_sim::simulate::{Scenario, simulate};
use common::{assert_tables_agree, corrected, report, results_csv};

/// Golden tables from `bench/peer/analyze.py` (numpy/scipy, written from the method's description
/// alone); each file's first line is the command that produced it.
#[test]
fn results_agree_with_the_independent_numpy_implementation() {
    let cases = [
        (
            Scenario::ShipTrial,
            1,
            7,
            40,
            include_str!("../data/peer/ship-trial-seed1-L7-W40.csv"),
        ),
        (
            Scenario::ShipTrial,
            1,
            5,
            25,
            include_str!("../data/peer/ship-trial-seed1-L5-W25.csv"),
        ),
        (
            Scenario::ShipTrial,
            2,
            3,
            12,
            include_str!("../data/peer/ship-trial-seed2-L3-W12.csv"),
        ),
        // method §12: a 2-D radar (azimuth in radians) and an intermittent laser, both
        // on lever arms.
        (
            Scenario::ShipPartial,
            1,
            7,
            40,
            include_str!("../data/peer/ship-partial-seed1-L7-W40.csv"),
        ),
        (
            Scenario::ShipPartial,
            2,
            5,
            25,
            include_str!("../data/peer/ship-partial-seed2-L5-W25.csv"),
        ),
        (
            Scenario::PaperSet1,
            1,
            7,
            40,
            include_str!("../data/peer/paper-set1-seed1-L7-W40.csv"),
        ),
        (
            Scenario::PaperSet2,
            3,
            9,
            50,
            include_str!("../data/peer/paper-set2-seed3-L9-W50.csv"),
        ),
    ];
    for (scenario, seed, order, window, expected) in cases {
        let ours = results_csv(&report(scenario, seed, order, window));
        assert_tables_agree(
            &ours,
            expected,
            &format!("{} seed {seed} L{order} W{window}", scenario.name()),
        );
    }
}

/// method §12's residual export against `bench/peer/analyze.py --residuals`: the rows of
/// the intermittent laser (`eo`) and the 2-D radar (`surv`), empty fields included.
#[test]
fn partial_sensor_residuals_agree_with_the_independent_numpy_implementation() {
    let expected = include_str!("../data/peer/ship-partial-seed1-L7-W40-residuals.csv");
    let mut out = Vec::new();
    boresight_io::tables::export::write_residuals(&report(Scenario::ShipPartial, 1, 7, 40), &mut out)
        .unwrap();
    let ours = String::from_utf8(out).unwrap();
    let mut lines = ours.lines();
    let mut filtered = format!("{}\n", lines.next().unwrap());
    for line in lines.filter(|l| {
        let sensor = l.split(',').nth(2).unwrap();
        sensor == "eo" || sensor == "surv"
    }) {
        filtered.push_str(line);
        filtered.push('\n');
    }
    assert!(
        filtered.contains(",surv,") && filtered.contains(",,"),
        "empty fields are exported"
    );
    assert_tables_agree(&filtered, expected, "ship-partial seed 1 residuals");
}

/// Bias within 4 standard errors of the set value (sensor's and reference's SE
/// combined), precision within 15 % of the set noise.
fn check_recovery(scenario: Scenario, seed: u64) -> Vec<Verdict> {
    let simulation = simulate(scenario, seed);
    let report = analyze(&correct_trial(simulation.load().unwrap()), &Settings::default()).unwrap();
    let low = simulation.truth.sensors.iter().find(|s| s.name == "low").unwrap();
    let mut verdicts = Vec::new();
    for (i, p) in Parameter::ALL.into_iter().enumerate() {
        let ours = report.stats("low", p).unwrap();
        let reference = report.stats("high", p).unwrap();
        let (s, r) = (ours.summary.unwrap(), reference.summary.unwrap());
        let combined_se = s.std_error.hypot(r.std_error);
        assert!(
            (s.bias - low.bias[i]).abs() <= 4.0 * combined_se,
            "{} {}: bias {} vs set {} (SE {combined_se})",
            scenario.name(),
            p.name(),
            s.bias,
            low.bias[i]
        );
        assert!(
            (s.precision / low.noise[i] - 1.0).abs() <= 0.15,
            "{} {}: precision {} vs set {}",
            scenario.name(),
            p.name(),
            s.precision,
            low.noise[i]
        );
        verdicts.push(ours.verdict);
    }
    verdicts
}

#[test]
fn paper_set1_finds_the_large_bias_in_every_parameter() {
    assert_eq!(check_recovery(Scenario::PaperSet1, 1), vec![Verdict::Biased; 3]);
}

#[test]
fn paper_set2_estimates_the_small_bias() {
    check_recovery(Scenario::PaperSet2, 1);
}

#[test]
fn shifting_all_times_changes_no_result() {
    let base = report(Scenario::ShipTrial, 1, 7, 40);
    let mut trial = simulate(Scenario::ShipTrial, 1).load().unwrap();
    for series in &mut trial.series {
        for s in &mut series.samples {
            s.time_s += 5000.0;
        }
    }
    for a in &mut trial.attitude {
        a.time_s += 5000.0;
    }
    let shifted = analyze(&correct_trial(trial), &Settings::default()).unwrap();
    assert_eq!(base.windows.len(), shifted.windows.len());
    for (a, b) in base.sensors.iter().zip(&shifted.sensors) {
        for p in Parameter::ALL {
            let (x, y) = (a.param(p), b.param(p));
            assert_eq!(x.n, y.n);
            assert_eq!(x.verdict, y.verdict);
            let (sx, sy) = (x.summary.unwrap(), y.summary.unwrap());
            // Times lose about 1e-12 s of resolution at 5000 s; results move far less than 1e-6.
            assert!(
                (sx.bias - sy.bias).abs() <= 1e-6 * sx.precision,
                "{} {}",
                a.sensor,
                p.name()
            );
            assert!((sx.precision - sy.precision).abs() <= 1e-6 * sx.precision);
        }
    }
}

#[test]
fn simulated_files_reload_to_the_same_trial_from_disk() {
    let simulation = simulate(Scenario::ShipTrial, 4);
    let dir = tempfile::tempdir().unwrap();
    let paths = simulation.write_to(dir.path()).unwrap();
    let csvs: Vec<_> = paths
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    let from_disk = boresight_io::load::load_paths(&csvs).unwrap();
    let in_memory = simulation.load().unwrap();
    assert_eq!(from_disk.series, in_memory.series);
    assert_eq!(from_disk.mounts, in_memory.mounts);
    assert_eq!(from_disk.attitude, in_memory.attitude);
}

/// Largest |estimated − set bias| in combined standard errors, over sensors and parameters.
fn worst_bias_error(report: &boresight_core::Report, truth: &boresight_sim::simulate::Truth) -> f64 {
    let mut worst = 0.0f64;
    for sensor in truth.sensors.iter().filter(|s| s.name != report.reference) {
        for (i, p) in Parameter::ALL.into_iter().enumerate() {
            let s = report.stats(&sensor.name, p).unwrap().summary.unwrap();
            let r = report.stats(&report.reference, p).unwrap().summary.unwrap();
            worst = worst.max((s.bias - sensor.bias[i]).abs() / s.std_error.hypot(r.std_error));
        }
    }
    worst
}

#[test]
fn lever_arm_correction_recovers_the_ship_trial_biases() {
    let simulation = simulate(Scenario::ShipTrial, 1);
    let recorded = simulation.load().unwrap();
    let mut unmounted = recorded.clone();
    unmounted.mounts.clear();
    let with = correct_trial(recorded);
    let settings = Settings::default();
    let corrected_error = worst_bias_error(&analyze(&with, &settings).unwrap(), &simulation.truth);
    let uncorrected_error = worst_bias_error(
        &analyze(&correct_trial(unmounted), &settings).unwrap(),
        &simulation.truth,
    );
    assert!(
        corrected_error <= 4.0,
        "corrected: worst bias error {corrected_error} SE"
    );
    assert!(
        uncorrected_error > 10.0,
        "without lever arms the biases should be off: {uncorrected_error} SE"
    );
}

#[test]
fn one_window_reanalysed_alone_matches_the_full_run() {
    let trial = corrected(Scenario::ShipTrial, 1);
    let full = report(Scenario::ShipTrial, 1, 7, 40);
    let third = &full.windows[2];
    let alone = boresight_core::window_analysis::analyze_window(
        &trial,
        &full.reference,
        &third.window,
        7,
        full.rate_mode,
    )
    .unwrap();
    assert_eq!(alone.residuals, third.residuals);
    assert_eq!(alone.stats(), third.stats());
}

fn window_stats_csv(report: &boresight_core::Report) -> String {
    let mut out = Vec::new();
    boresight_io::tables::export::write_window_stats(report, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn reanalysis_after_editing_one_manual_window_matches_a_fresh_analysis() {
    use boresight_core::ManualSpan;
    use boresight_core::WindowMode;
    use boresight_core::reanalyze;
    let trial = corrected(Scenario::ShipTrial, 1);
    let tiled = report(Scenario::ShipTrial, 1, 7, 40);
    let spans: Vec<ManualSpan> = tiled
        .windows
        .iter()
        .step_by(3)
        .map(|w| ManualSpan {
            target: w.window.target.clone(),
            t0: w.window.t_start,
            t1: w.window.t_end,
        })
        .collect();
    let manual = |spans: Vec<ManualSpan>, order| Settings {
        order,
        windows: WindowMode::Manual(spans),
        ..Settings::default()
    };
    let before = analyze(&trial, &manual(spans.clone(), 7)).unwrap();
    let mut edited = spans;
    // Widen one window so it takes in more reference points, and move another's start
    // before the first window of its target so the numbering changes.
    edited[1].t1 += 30.0;
    edited[4].t0 -= 500.0;
    for order in [7, 5] {
        let settings = manual(edited.clone(), order);
        let fresh = analyze(&trial, &settings).unwrap();
        let reused = reanalyze(&trial, &settings, Some(&before)).unwrap();
        assert_eq!(results_csv(&reused), results_csv(&fresh), "order {order}");
        assert_eq!(
            window_stats_csv(&reused),
            window_stats_csv(&fresh),
            "order {order}"
        );
        let numbers: Vec<usize> = reused.windows.iter().map(|w| w.window.number).collect();
        assert_eq!(numbers, (1..=fresh.windows.len()).collect::<Vec<_>>());
    }
}

/// Golden method §9 tables from `bench/peer/calibrated.py` (numpy/scipy triangular
/// solves, scipy's log_ndtr and distributions); the file name gives the case.
#[test]
fn calibrated_tables_agree_with_the_independent_numpy_implementation() {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/peer/calibrated");
    let mut checked = 0;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let (trial, settings) = golden_trial(&name);
        let mut ours = Vec::new();
        boresight_io::tables::calibrated::write_calibrated(&analyze(&trial, &settings).unwrap(), &mut ours)
            .unwrap();
        let expected = std::fs::read_to_string(&path).unwrap();
        assert_tables_agree(&String::from_utf8(ours).unwrap(), &expected, &name);
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} golden calibrated tables");
}

#[test]
fn the_recommended_order_is_the_smallest_sound_one() {
    use boresight_core::report::recommended_order;
    use boresight_core::settings::SWEEP_ORDERS as RECOMMENDABLE_ORDERS;
    let trial = corrected(Scenario::ShipTrial, 1);
    let reports: Vec<(usize, boresight_core::Report)> = RECOMMENDABLE_ORDERS
        .map(|order| {
            let settings = Settings {
                order,
                ..Settings::default()
            };
            (order, analyze(&trial, &settings).unwrap())
        })
        .collect();
    let recommended = recommended_order(reports.iter().map(|(o, r)| (*o, r))).unwrap();
    let (_, chosen) = &reports[recommended - 1];
    assert!(chosen.calibrated_validity.valid && chosen.calibrated_validity.lack_of_fit.is_empty());
    for (order, report) in &reports[..recommended - 1] {
        assert!(
            !report.calibrated_fit_sound(),
            "order {order} is sound and smaller"
        );
    }
    // The ship trial's targets turn: a straight line (L = 1) leaves structure behind.
    assert!(recommended > 1);
    assert!(!reports[0].1.calibrated_validity.lack_of_fit.is_empty());
}

/// The simulated trial and settings of a golden case named
/// `<scenario>-seed<S>-L<order>-W<window>[-partial]`; `-partial` empties every 17th
/// range rate of the reference `fcr` (0-based data rows), so the reference has no
/// range rate (§10.3).
fn golden_trial(name: &str) -> (boresight_core::CorrectedTrial, Settings) {
    let (base, partial) = match name.strip_suffix("-partial") {
        Some(base) => (base, true),
        None => (name, false),
    };
    let parts: Vec<&str> = base.rsplitn(4, '-').collect();
    let [window, order, seed, scenario] = parts[..] else {
        panic!("unexpected golden file name {name}");
    };
    let scenario = Scenario::from_name(scenario).unwrap();
    let seed: u64 = seed.trim_start_matches("seed").parse().unwrap();
    let settings = Settings {
        order: order.trim_start_matches('L').parse().unwrap(),
        window_len: window.trim_start_matches('W').parse().unwrap(),
        ..Settings::default()
    };
    let mut simulation = simulate(scenario, seed);
    if partial {
        let (_, text) = simulation.files.iter_mut().find(|(n, _)| n == "fcr.csv").unwrap();
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        for line in lines.iter_mut().skip(1).step_by(17) {
            let cut = line.rfind(',').unwrap();
            line.truncate(cut + 1);
        }
        *text = lines.join("\n") + "\n";
    }
    (correct_trial(simulation.load().unwrap()), settings)
}

/// Golden method §10 tables and range_rate rows from `bench/peer/error_model.py` (SVD
/// least squares, explicit inverses); the file name gives the case.
#[test]
fn error_model_tables_and_range_rate_rows_agree_with_the_independent_numpy_implementation() {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/peer/error_model");
    let mut checked = 0;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let expected = std::fs::read_to_string(&path).unwrap();
        let (trial, settings) = golden_trial(&name);
        let report = analyze(&trial, &settings).unwrap();
        let ours = if path.extension().is_some_and(|e| e == "range_rate_rows") {
            let table = results_csv(&report);
            let mut lines = table.lines();
            let header = lines.next().unwrap().to_owned();
            let rows: Vec<&str> = lines
                .filter(|l| l.split(',').nth(1) == Some("range_rate"))
                .collect();
            assert!(!rows.is_empty(), "{name}: no range_rate rows");
            format!("{header}\n{}\n", rows.join("\n"))
        } else {
            let models = boresight_core::error_model::error_models(&trial, &report);
            let mut out = Vec::new();
            boresight_io::tables::error_model::write_error_model(&models, &mut out).unwrap();
            String::from_utf8(out).unwrap()
        };
        assert_tables_agree(&ours, &expected, &name);
        checked += 1;
    }
    assert!(checked >= 8, "only {checked} golden error-model files");
}

/// Robust statistics against `bench/peer/robust.py` on `ship-outliers` trials (three
/// gross errors planted in every sensor, two more on the reference's window end
/// points): the results tables, the residual export with its `excluded` column, and the
/// excluded rows of three more trials (`scripts/regenerate_golden.sh` writes them).
#[test]
fn robust_statistics_agree_with_the_independent_numpy_implementation() {
    fn robust_report(
        seed: u64,
        reference: Option<&str>,
        order: usize,
        window_len: usize,
    ) -> boresight_core::Report {
        let settings = Settings {
            reference: reference.map(str::to_owned),
            order,
            window_len,
            robust: true,
            ..Settings::default()
        };
        analyze(&corrected(Scenario::ShipOutliers, seed), &settings).unwrap()
    }
    fn residuals_csv(report: &boresight_core::Report) -> String {
        let mut out = Vec::new();
        boresight_io::tables::export::write_residuals(report, &mut out).unwrap();
        String::from_utf8(out).unwrap()
    }
    fn excluded_rows(csv: &str) -> String {
        let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
        let mut out = format!("{}\n", lines.next().unwrap());
        for line in lines.filter(|l| l.ends_with(",true")) {
            out.push_str(line);
            out.push('\n');
        }
        out
    }
    let seed1 = robust_report(1, Some("eo"), 7, 40);
    assert_tables_agree(
        &results_csv(&seed1),
        include_str!("../data/peer/robust/ship-outliers-seed1-L7-W40-eo.csv"),
        "ship-outliers seed 1, reference eo",
    );
    assert_tables_agree(
        &residuals_csv(&seed1),
        include_str!("../data/peer/robust/ship-outliers-seed1-L7-W40-eo-residuals.csv"),
        "ship-outliers seed 1 residuals",
    );
    for (seed, reference, order, window_len, results, excluded) in [
        (
            2,
            Some("eo"),
            7,
            40,
            include_str!("../data/peer/robust/ship-outliers-seed2-L7-W40-eo.csv"),
            include_str!("../data/peer/robust/ship-outliers-seed2-L7-W40-eo-excluded.csv"),
        ),
        (
            3,
            None,
            5,
            25,
            include_str!("../data/peer/robust/ship-outliers-seed3-L5-W25.csv"),
            include_str!("../data/peer/robust/ship-outliers-seed3-L5-W25-excluded.csv"),
        ),
        // The scenario's own reference, with its errors on window end points.
        (
            4,
            None,
            7,
            40,
            include_str!("../data/peer/robust/ship-outliers-seed4-L7-W40.csv"),
            include_str!("../data/peer/robust/ship-outliers-seed4-L7-W40-excluded.csv"),
        ),
    ] {
        let report = robust_report(seed, reference, order, window_len);
        let context = format!("ship-outliers seed {seed}");
        assert_tables_agree(&results_csv(&report), results, &context);
        let ours = excluded_rows(&residuals_csv(&report));
        assert_eq!(
            ours.lines().count(),
            excluded_rows(excluded).lines().count(),
            "{context}: excluded rows"
        );
        assert_tables_agree(&ours, excluded, &context);
    }
}

/// Every planted gross error covered by a window is excluded, and nothing else, with
/// the finest sensor as the reference (issue 17's acceptance, on seeds 1 to 5).
#[test]
fn robust_statistics_exclude_exactly_the_planted_gross_errors() {
    for seed in 1..=5 {
        let simulation = simulate(Scenario::ShipOutliers, seed);
        let settings = Settings {
            reference: Some("eo".into()),
            robust: true,
            ..Settings::default()
        };
        let report = analyze(&correct_trial(simulation.load().unwrap()), &settings).unwrap();
        let covered = |target: &str, t: f64| {
            report
                .windows
                .iter()
                .any(|w| w.window.target == target && w.window.t_start <= t && t <= w.window.t_end)
        };
        let mut planted: Vec<(String, String, u64)> = simulation
            .truth
            .gross_errors
            .iter()
            .filter(|g| covered(&g.target, g.time_s))
            .map(|g| (g.sensor.clone(), g.target.clone(), g.time_s.to_bits()))
            .collect();
        let mut excluded: Vec<(String, String, u64)> = report
            .robust
            .as_ref()
            .unwrap()
            .exclusions
            .iter()
            .map(|e| (e.sensor.clone(), e.target.clone(), e.time_s.to_bits()))
            .collect();
        planted.sort();
        excluded.sort();
        assert!(planted.len() >= 6, "seed {seed}: most planted errors are covered");
        assert_eq!(excluded, planted, "seed {seed}");
    }
}

#[test]
fn window_biases_are_each_windows_own_calibrated_rows() {
    let simulation = simulate(Scenario::ShipPartial, 2);
    let corrected = correct_trial(simulation.load().unwrap());
    let report = analyze(&corrected, &Settings::default()).unwrap();
    for sensor in corrected.sensors() {
        let biases = report.window_biases(sensor, None);
        let covering: Vec<_> = report
            .windows
            .iter()
            .filter(|w| w.residuals_of(sensor).is_some())
            .collect();
        assert_eq!(biases.len(), covering.len(), "{sensor}");
        for (bias, window) in biases.iter().zip(covering) {
            let rows = window.calibrated_stats();
            let row = rows.iter().find(|s| s.sensor == sensor).unwrap();
            let expected = Parameter::ALL.map(|p| {
                let param = row.param(p);
                Some((param.bias?, param.test?.ci95_low, param.test?.ci95_high))
            });
            let bits =
                |v: [Option<(f64, f64, f64)>; 3]| v.map(|o| o.map(|(a, b, c)| [a, b, c].map(f64::to_bits)));
            assert_eq!(
                bits(bias.per_parameter),
                bits(expected),
                "{sensor} window {}",
                window.window.number
            );
            assert_eq!(
                (bias.t_start, bias.t_end),
                (window.window.t_start, window.window.t_end)
            );
        }
        if sensor != report.reference {
            assert!(
                biases.iter().any(|b| b.per_parameter.iter().any(Option::is_some)),
                "{sensor}"
            );
        }
    }
}
