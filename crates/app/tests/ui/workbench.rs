//! The workbench driven through its real widgets, headless (egui_kittest).

use std::fmt::Write as _;
use std::path::PathBuf;

use boresight_app::Workbench;
use boresight_app::dialogs::FixedDialogs;
use boresight_app::settings::UiSettings;
use boresight_core::Parameter;
use boresight_core::stats::Verdict;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};

use crate::harness::{
    add_manual_window, demo_files, finish_jobs, harness, simulated_with_edits, type_into, workbench,
};

/// SHA-256 of each file.
fn hashes(paths: &[PathBuf]) -> Vec<String> {
    use sha2::Digest as _;
    paths
        .iter()
        .map(|p| format!("{:x}", sha2::Sha256::digest(std::fs::read(p).unwrap())))
        .collect()
}

fn stats(h: &Harness<'_, Workbench>, sensor: &str, p: Parameter) -> boresight_core::stats::ParamStats {
    h.state()
        .trial
        .report
        .as_ref()
        .unwrap()
        .stats(sensor, p)
        .unwrap()
        .clone()
}

fn verdict(h: &Harness<'_, Workbench>, sensor: &str, p: Parameter) -> Verdict {
    stats(h, sensor, p).verdict
}

fn bias(h: &Harness<'_, Workbench>, sensor: &str, p: Parameter) -> f64 {
    stats(h, sensor, p).summary.unwrap().bias
}

#[test]
fn demo_trial_shows_the_results_table_with_its_verdicts() {
    let h = harness(workbench(None, None));
    for sensor in ["eo", "srch"] {
        for p in Parameter::ALL {
            assert_eq!(verdict(&h, sensor, p), Verdict::Biased, "{sensor} {}", p.name());
        }
    }
    let report = h.state().trial.report.clone().unwrap();
    for sensor in ["eo", "srch", "surv"] {
        let calibrated = report.calibrated.iter().find(|c| c.sensor == sensor).unwrap();
        for p in calibrated.parameters() {
            assert_eq!(
                calibrated.param(p).verdict,
                Verdict::Biased,
                "{sensor} {}",
                p.name()
            );
        }
    }
    // The 2-D radar `surv` has no elevation row.
    let surv = report.calibrated.iter().find(|c| c.sensor == "surv").unwrap();
    assert_eq!(surv.parameters(), vec![Parameter::Range, Parameter::Azimuth]);
    // The verdicts are on screen, not only in the state: both methods side by side
    // (2 x 8: eo and srch 3 each, surv 2) and the leading method's full table (8).
    assert_eq!(h.get_all_by_label("biased").count(), 24);
    // The sensors table says what each measures.
    assert!(
        h.query_by_label("r θ").is_some(),
        "surv measures range and azimuth"
    );
    assert!(
        h.query_by_label_contains("θ φ, r in 25 %").is_some(),
        "eo's laser"
    );
    assert_eq!(h.get_all_by_label("reference").count(), 3);
    assert!(
        h.query_by_label_contains("Reference fit: valid (K-S and chi-square")
            .is_some()
    );
    assert!(h.query_by_label("verdict, paper").is_some());
    assert!(h.query_by_label("verdict, calibrated").is_some());
}

#[test]
fn the_method_switch_puts_the_calibrated_verdicts_first_and_says_why_they_differ() {
    let mut h = harness(workbench(None, None));
    assert!(
        h.query_by_label_contains("ignores that all residuals of a window share")
            .is_some()
    );
    assert!(h.query_by_label("Full table, Paper").is_some());
    h.get_by_label("Calibrated").click();
    h.run();
    assert_eq!(
        h.state().settings.method,
        boresight_app::settings::Method::Calibrated
    );
    assert!(h.query_by_label("Full table, Calibrated").is_some());
    assert!(
        h.query_by_label_contains("Reference fit (calibrated): valid")
            .is_some()
    );
    // The leading verdict column is now the calibrated one; the full table is §9's.
    let headers: Vec<String> = h
        .get_all_by_label_contains("verdict, ")
        .map(|n| n.accesskit_node().value().unwrap_or_default())
        .collect();
    assert_eq!(headers, ["verdict, calibrated", "verdict, paper"]);
    assert!(h.query_by_label("verdict_cal").is_some());
    assert!(h.query_by_label("se_fit").is_some());
}

#[test]
fn moving_the_order_slider_changes_the_table() {
    let mut h = harness(workbench(None, None));
    let before = bias(&h, "eo", Parameter::Range);
    h.get_by_role_and_label(Role::Slider, "Order L")
        .set_value_accesskit(4.0);
    h.run();
    let report = h.state().trial.report.clone().unwrap();
    assert_eq!(report.settings.order, 4);
    assert_ne!(bias(&h, "eo", Parameter::Range), before);
}

#[test]
fn choosing_another_reference_changes_the_reference_row() {
    let mut h = harness(workbench(None, None));
    h.get_by_role_and_label(Role::ComboBox, "Reference").click();
    h.run();
    // eo's laser fires now and then: it cannot be the reference, and is not offered.
    h.get_by_role_and_label(Role::Button, "eo").click();
    h.run();
    assert_eq!(h.state().trial.report.clone().unwrap().reference, "fcr");
    if h.query_by_role_and_label(Role::Button, "srch").is_none() {
        h.get_by_role_and_label(Role::ComboBox, "Reference").click();
        h.run();
    }
    h.get_by_role_and_label(Role::Button, "srch").click();
    h.run();
    let report = h.state().trial.report.clone().unwrap();
    assert_eq!(report.reference, "srch");
    assert_eq!(report.sensors[0].sensor, "srch");
    assert_eq!(verdict(&h, "srch", Parameter::Range), Verdict::Reference);
}

#[test]
fn typing_a_manual_window_changes_n() {
    let mut h = harness(workbench(None, None));
    let tiled_n = h
        .state()
        .trial
        .report
        .as_ref()
        .unwrap()
        .stats("fcr", Parameter::Range)
        .unwrap()
        .n;
    add_manual_window(&mut h, "20", "40");
    let report = h.state().trial.report.clone().unwrap();
    assert_eq!(report.windows.len(), 1);
    let window = &report.windows[0].window;
    assert!(window.t_start >= 20.0 && window.t_end <= 40.0);
    let n = report.stats("fcr", Parameter::Range).unwrap().n;
    assert_eq!(n, window.len());
    assert!(n < tiled_n);
}

#[test]
fn a_malformed_file_shows_the_error_and_keeps_the_trial() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(
        &bad,
        "time_s,range_m,azimuth_deg,elevation_deg\n1,100,2,3\n2,oops,2,3\n",
    )
    .unwrap();
    let mut h = harness(workbench(Some(vec![bad.clone()]), None));
    let before = h.state().trial.loaded.as_ref().unwrap().corrected.series().len();
    h.get_by_label("Open…").click();
    h.run();
    let notice = h.state().status.clone().unwrap();
    assert!(notice.is_error);
    assert!(
        notice.text.contains(&format!("{}:3:2:", bad.display())),
        "{}",
        notice.text
    );
    assert!(
        h.query_by_label_contains("bad.csv:3:2").is_some(),
        "the message is on screen"
    );
    assert_eq!(
        h.state().trial.loaded.as_ref().unwrap().corrected.series().len(),
        before
    );
    assert!(h.state().trial.report.is_some(), "results stay");
}

#[test]
fn every_view_draws_without_panicking() {
    let mut h = harness(workbench(None, None));
    for view in [
        "Tracks",
        "Residuals",
        "Histograms",
        "K-S",
        "Order sweep",
        "Plan view",
        "Results",
    ] {
        h.get_by_label(view).click();
        // The sweep shows a spinner while it runs, so step instead of running to rest.
        h.run_steps(5);
    }
    assert!(
        h.query_by_label_contains("L = 9").is_none(),
        "back on the results view"
    );
}

#[test]
fn dragging_across_the_track_plot_adds_a_manual_window() {
    let settings = UiSettings {
        choice: boresight_core::AnalysisChoice {
            manual_windows: true,
            ..Default::default()
        },
        drag_adds_window: true,
        view: boresight_app::settings::View::Tracks,
        ..UiSettings::default()
    };
    let mut h = harness(Workbench::with(
        settings,
        Box::new(FixedDialogs {
            open: None,
            save: None,
        }),
    ));
    // No target filter: the window goes to the track under the press.
    drag(&mut h, egui::pos2(650.0, 500.0), egui::pos2(850.0, 500.0));
    let spans = h.state().settings.choice.manual_spans.clone();
    assert_eq!(spans.len(), 1, "{spans:?}");
    assert!(spans[0].t0 < spans[0].t1);
    let report = h.state().trial.report.clone().unwrap();
    assert_eq!(report.windows.len(), 1);
    assert_eq!(report.windows[0].window.target, spans[0].target);
}

#[test]
fn the_order_sweep_shows_each_order_with_its_validity() {
    let mut h = harness(workbench(None, None));
    h.get_by_label("Order sweep").click();
    // The sweep runs off the UI thread; keep drawing until it arrives.
    for _ in 0..200 {
        h.step();
        if h.query_by_label_contains("L = 9").is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let recommended = loop {
        if let Some(sweep) = &h.state().trial.sweep {
            break sweep.recommended.unwrap();
        }
        h.step();
    };
    for order in 1..=12 {
        let title = match (order == 7, order == recommended) {
            (true, true) => "L = 7 (current, recommended)".to_owned(),
            (true, false) => "L = 7 (current)".to_owned(),
            (false, true) => format!("L = {order} (recommended)"),
            (false, false) => format!("L = {order}"),
        };
        assert!(h.query_by_label(&title).is_some(), "{title}");
    }
    // Paper and calibrated fit validity for each of the 12 orders.
    let verdicts = h.get_all_by_label("valid").count() + h.get_all_by_label("NOT valid").count();
    assert_eq!(verdicts, 24, "fit validity per order and method");
    assert!(h.query_by_label_contains("Recommended order: L = ").is_some());
    // Each other order can be taken from its column: the analysis moves to it.
    h.get_all_by_label("use").next().unwrap().click();
    h.run_steps(3);
    assert_eq!(h.state().settings.choice.order, 1, "the first column's order");
}

#[test]
fn loading_reports_progress_in_bytes() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicU64, Ordering};
    let dir = tempfile::tempdir().unwrap();
    let simulation = boresight_sim::simulate::simulate(boresight_sim::simulate::Scenario::PaperSet1, 2);
    let paths: Vec<PathBuf> = simulation
        .write_to(dir.path())
        .unwrap()
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    let total: u64 = paths.iter().map(|p| std::fs::metadata(p).unwrap().len()).sum();
    let sources: Vec<_> = paths
        .into_iter()
        .map(boresight_app::live_trial::Source::File)
        .collect();
    let read = Arc::new(AtomicU64::new(0));
    let cancel = Arc::new(std::sync::atomic::AtomicBool::new(false));
    let options = boresight_io::load::LoadOptions::default();
    boresight_app::live_trial::load_sources(&sources, &read, &cancel, &options).unwrap();
    assert_eq!(read.load(Ordering::Relaxed), total);
    cancel.store(true, Ordering::Relaxed);
    let cancelled = boresight_app::live_trial::load_sources(&sources, &read, &cancel, &options);
    assert_eq!(cancelled.unwrap_err(), boresight_core::LoadError::Cancelled);
}

#[test]
fn cancelling_a_load_keeps_the_trial_already_loaded() {
    let dir = tempfile::tempdir().unwrap();
    // Large enough to load off the UI thread.
    let paths = boresight_sim::simulate_large::write_large_trial(dir.path(), 200_000, 1).unwrap();
    let mut h = harness(workbench(Some(paths), None));
    let before = h
        .state()
        .trial
        .loaded
        .as_ref()
        .unwrap()
        .corrected
        .measurement_count();
    h.get_by_label("Open…").click();
    // The dialog answers on a later frame, then the load starts.
    for _ in 0..10 {
        h.step();
        if h.state().trial.load_progress().is_some() {
            break;
        }
    }
    assert!(
        h.state().trial.load_progress().is_some(),
        "the load runs on a thread"
    );
    h.get_by_label("Cancel").click();
    for _ in 0..500 {
        h.step();
        if !h.state().trial.busy() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    h.step();
    let notice = h.state().status.clone().unwrap();
    assert!(!notice.is_error);
    assert_eq!(notice.text, "Loading cancelled. The trial already loaded stays.");
    assert!(h.query_by_label_contains("Loading cancelled").is_some());
    let after = h
        .state()
        .trial
        .loaded
        .as_ref()
        .unwrap()
        .corrected
        .measurement_count();
    assert_eq!(after, before, "the demo trial stays");
    assert!(h.state().trial.report.is_some(), "and its results");
}

/// Opens files through the typed-path-free dialog stub and waits for the results.
fn open_trial(paths: Vec<PathBuf>) -> Harness<'static, Workbench> {
    let mut h = harness(workbench(Some(paths), None));
    h.get_by_label("Open…").click();
    h.run();
    h
}

#[test]
fn the_error_model_view_shows_each_term_and_the_robust_toggle_marks_outliers() {
    let dir = tempfile::tempdir().unwrap();
    // Three gross azimuth errors in srch's track of T1 (its first rows, all covered).
    let paths = simulated_with_edits(
        dir.path(),
        boresight_sim::simulate::Scenario::ShipRates,
        1,
        "srch.csv",
        |line| line >= 5 && (line - 5) % 15 == 0 && line < 50,
        |fields| fields[4] = format!("{:?}", fields[4].parse::<f64>().unwrap() + 30.0),
    );
    let mut h = open_trial(paths);
    h.get_by_label("Error model").click();
    h.run();
    for term in [
        "range offset",
        "range gain",
        "azimuth offset",
        "elevation offset",
        "time bias",
    ] {
        assert!(h.query_by_label(term).is_some(), "{term}");
    }
    assert!(
        h.query_by_label_contains("Residual scatter after the model")
            .is_some()
    );
    assert!(h.query_by_label_contains("Outliers are kept").is_some(), "before");
    h.get_by_label("Exclude outliers").click();
    h.run();
    assert!(h.state().settings.choice.robust);
    let report = h.state().trial.report.clone().unwrap();
    let robust = report.robust.as_ref().expect("robust statistics ran");
    assert_eq!(robust.excluded_of("srch"), 3);
    let shown = h
        .query_by_label_contains("Outliers excluded (set in the side panel): ")
        .and_then(|node| node.accesskit_node().value());
    assert!(
        shown.as_deref().is_some_and(|l| l.contains("srch 3")),
        "{shown:?}"
    );
}

#[test]
fn one_window_that_cannot_separate_time_bias_says_so() {
    use std::fmt::Write as _;
    // 4 s of a target 30 km away at 100 m/s: one window, rates nearly constant.
    let mut text = String::from("sensor,target,time_s,range_m,azimuth_deg,elevation_deg\n");
    for (sensor, rate, wobble) in [("ref", 10.0, 0.3), ("s", 5.0, -0.5)] {
        for i in 0..=(4.0 * rate) as usize {
            let t = i as f64 / rate;
            let p = [-200.0 + 100.0 * t, 2000.0, 30_000.0];
            let (r, az, el) = boresight_core::geometry::polar_from_cartesian(p);
            let jitter = wobble * ((i * 7919 % 13) as f64 / 13.0 - 0.5);
            writeln!(
                text,
                "{sensor},T,{t:?},{:?},{:?},{:?}",
                r + 10.0 * jitter,
                az.to_degrees() + 0.01 * jitter,
                el.to_degrees() + 0.01 * jitter
            )
            .unwrap();
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tracks.csv");
    std::fs::write(&path, text).unwrap();
    let mut h = open_trial(vec![path]);
    h.get_by_label("Error model").click();
    h.run();
    assert!(
        h.query_by_label_contains("time bias dropped: rates nearly constant")
            .is_some()
    );
    assert!(
        h.query_by_label_contains("One window cannot separate a time bias from the offsets")
            .is_some()
    );
}

#[test]
fn the_side_panel_warns_about_lever_arms_without_attitude() {
    let dir = tempfile::tempdir().unwrap();
    let simulation = boresight_sim::simulate::simulate(boresight_sim::simulate::Scenario::ShipTrial, 1);
    let paths: Vec<PathBuf> = simulation
        .write_to(dir.path())
        .unwrap()
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv") && !p.ends_with("attitude.csv"))
        .collect();
    let h = open_trial(paths);
    assert!(
        h.query_by_label_contains("Warning: no attitude: level ship, heading 0; 3 sensors have lever arms")
            .is_some()
    );
    // The demo trial has its attitude: no such warning.
    let demo = harness(workbench(None, None));
    assert!(demo.query_by_label_contains("Warning: no attitude").is_none());
}

#[test]
fn a_mounting_position_under_another_name_shows_in_red_above_the_results() {
    let dir = tempfile::tempdir().unwrap();
    let paths: Vec<PathBuf> =
        boresight_sim::simulate::simulate(boresight_sim::simulate::Scenario::ShipTrial, 1)
            .write_to(dir.path())
            .unwrap()
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "csv"))
            .collect();
    let sensors = dir.path().join("sensors.csv");
    let text = std::fs::read_to_string(&sensors).unwrap();
    std::fs::write(&sensors, text.replace("\nfcr,", "\nFCR-1,")).unwrap();
    let h = open_trial(paths);
    let label = "Inputs do not fit together: mounting position for `FCR-1` matches no sensor; `fcr` has none";
    assert!(h.query_by_label_contains(label).is_some());
    assert!(h.state().trial.report.is_some(), "the results are still shown");
    // The demo's names match: no such line.
    let demo = harness(workbench(None, None));
    assert!(
        demo.query_by_label_contains("Inputs do not fit together")
            .is_none()
    );
}

#[test]
fn limits_put_a_tolerance_verdict_beside_each_row_and_a_damaged_file_keeps_them() {
    let dir = tempfile::tempdir().unwrap();
    let limits = dir.path().join("limits.csv");
    std::fs::write(
        &limits,
        "sensor,parameter,unit,bias_limit,precision_limit\n*,range,m,1000,1000\n*,azimuth,mrad,0.001,\n",
    )
    .unwrap();
    // The demo trial, and the open dialog answering with the limits file.
    let mut h = harness(workbench(Some(vec![limits.clone()]), None));
    assert!(h.query_by_label("tolerance").is_some(), "the column is there");
    assert!(h.query_by_label_contains("bias within").is_none());
    h.get_by_label("Limits…").click();
    h.run();
    h.run();
    let shown = h.state().trial.limits.clone().expect("the limits were read");
    assert_eq!(shown.rows.len(), 2);
    assert!(h.query_all_by_label_contains("Tolerances from").count() >= 1);
    // Every sensor's range is within a kilometre; no azimuth is within a microradian.
    let report = h.state().trial.report.clone().unwrap();
    let rows = boresight_core::acceptance::acceptance(&report, &shown);
    assert!(
        rows.iter()
            .any(|r| r.bias_verdict == Some(boresight_core::acceptance::Tolerance::Within))
    );
    assert!(h.query_all_by_label("bias within").count() >= 1);
    assert!(h.query_all_by_label("bias exceeds").count() >= 1);
    assert!(h.query_all_by_label("precision within").count() >= 1);
    assert!(
        h.query_all_by_label("no limit").count() >= 1,
        "elevation has none"
    );
    // A damaged file is reported; the limits in use stay.
    std::fs::write(
        &limits,
        "sensor,parameter,unit,bias_limit,precision_limit\n*,range,deg,1,\n",
    )
    .unwrap();
    h.get_by_label("Limits…").click();
    h.run();
    h.run();
    assert!(h.query_by_label_contains("Limits not read:").is_some());
    assert!(h.query_by_label_contains("limits.csv:2:3").is_some());
    assert_eq!(h.state().trial.limits.as_ref().map(|l| l.rows.len()), Some(2));
}

#[test]
fn the_shown_sensors_plots_export_as_svg_with_the_trial_sensor_and_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let limits = dir.path().join("limits.csv");
    std::fs::write(
        &limits,
        "sensor,parameter,unit,bias_limit,precision_limit\n*,range,m,25,\n",
    )
    .unwrap();
    let residuals = dir.path().join("plots.svg");
    let mut h = harness(workbench(Some(vec![limits]), Some(residuals.clone())));
    h.get_by_label("Limits…").click();
    h.run();
    h.run();
    h.get_by_label("Residuals").click();
    h.run();
    h.get_by_label("SVG plots").click();
    finish_jobs(&mut h);
    let svg = std::fs::read_to_string(&residuals).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
    let sensor = h.state().settings.focus_sensor.clone().unwrap();
    let report = h.state().trial.report.clone().unwrap();
    assert!(
        svg.contains(&format!(
            ": {sensor}, residuals against the reference fit (reference {})",
            report.reference
        )),
        "the title names the trial, the sensor and the reference"
    );
    for label in ["range", "azimuth", "tolerance ± limit", "each window", "time (s)"] {
        assert!(svg.contains(label), "{label} missing");
    }
    assert!(
        svg.contains("fill=\"#FFFFFF\"") || svg.contains("fill=\"#ffffff\""),
        "a light background"
    );
    // In the Histograms view the same button writes the histograms.
    h.get_by_label("Histograms").click();
    h.run();
    std::fs::remove_file(&residuals).unwrap();
    h.get_by_label("SVG plots").click();
    finish_jobs(&mut h);
    let svg = std::fs::read_to_string(&residuals).unwrap();
    assert!(svg.contains("histograms of the residuals") && svg.contains("count"));
}

#[test]
fn a_trial_with_ownship_shows_its_epoch_truth_and_the_map() {
    let dir = tempfile::tempdir().unwrap();
    let simulation = boresight_sim::simulate::simulate(boresight_sim::simulate::Scenario::GeoTrial, 1);
    // The radar in another tool's dialect needs its profile; the rest opens as it is.
    let paths: Vec<PathBuf> = simulation
        .write_to(dir.path())
        .unwrap()
        .into_iter()
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            name.ends_with(".nmea") || (name.ends_with(".csv") && !name.starts_with("srch"))
        })
        .collect();
    let mut h = open_trial(paths);
    assert!(h.query_by_label_contains("Epoch: 2026-05-01T10:00:00Z").is_some());
    assert!(h.query_by_label("Truth: tspi").is_some());
    assert!(h.query_by_label_contains("Ownship: ").is_some());
    assert!(
        h.query_by_label_contains("Reference fit (truth): adequate")
            .is_some()
    );
    assert_eq!(
        h.query_all_by_label_contains("not valid").count()
            + h.query_all_by_label_contains("NOT valid").count(),
        0,
        "a truth reference is judged by adequacy only"
    );
    h.get_by_label("Plan view").click();
    h.run();
    h.get_by_label("On the map (from the ownship)").click();
    h.run();
    assert_eq!(
        h.state().settings.plan_view,
        boresight_app::settings::PlanView::Map
    );
    assert!(h.state().trial.geographic_plan.is_some());
}

#[test]
fn a_file_with_foreign_column_names_opens_through_the_import_dialog() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("radar-export.csv");
    let mut text = String::from("T;Entfernung;Peilung;Hoehe\n");
    for i in 0..60 {
        let t = f64::from(i);
        text.push_str(&format!("{t};{};{};2,5\n", 10_000.0 + 50.0 * t, 30.0 + 0.1 * t).replace('.', ","));
    }
    std::fs::write(&path, text).unwrap();
    let mut h = open_trial(vec![path.clone()]);
    assert!(
        h.state().import.is_some(),
        "the dialog opens instead of only an error"
    );
    assert!(
        h.query_by_label_contains("Not yet: header fits no file kind")
            .is_some()
    );
    h.state_mut().import.as_mut().unwrap().roles = ["time_s", "range_m", "azimuth_deg", "elevation_deg"]
        .map(str::to_owned)
        .to_vec();
    h.run();
    assert!(h.query_by_label("Reads as a tracks file.").is_some());
    h.get_by_label("Open with this mapping").click();
    h.run();
    assert!(h.state().import.is_none());
    let loaded = h
        .state()
        .trial
        .loaded
        .as_ref()
        .expect("the file loaded through the profile");
    assert_eq!(loaded.corrected.trial.sensors(), vec!["radar-export"]);
    let sample = loaded.corrected.trial.series[0].samples[1];
    assert_eq!(
        (sample.time_s, sample.range_m),
        (1.0, 10_050.0),
        "decimal commas read"
    );
    assert_eq!(h.state().settings.import_profiles.len(), 1, "kept for next time");
}

#[test]
fn the_import_dialog_names_the_sensor_and_the_utc_offset_a_file_does_not_give() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("export-0427.csv");
    let mut text = String::from("Zeit;Entfernung;Peilung;Hoehe\n");
    for i in 0..60 {
        writeln!(text, "01.05.2026 12:00:{i:02};{};30,5;2,5", 10_000 + 50 * i).unwrap();
    }
    std::fs::write(&path, text).unwrap();
    let mut h = open_trial(vec![path.clone()]);
    h.state_mut().import.as_mut().unwrap().roles = ["time_utc", "range_m", "azimuth_deg", "elevation_deg"]
        .map(str::to_owned)
        .to_vec();
    h.state_mut().import.as_mut().unwrap().time_format = 1;
    h.run();
    assert!(
        h.query_by_label_contains("Not yet: utc offset: these times carry no offset")
            .is_some(),
        "the offset is asked for, never assumed"
    );
    for (field, value) in [
        ("Sensor (no sensor column)", "fcr"),
        ("UTC offset of times without one", "+02:00"),
    ] {
        type_into(&mut h, field, value);
    }
    assert!(h.query_by_label("Reads as a tracks file.").is_some());
    h.get_by_label("Open with this mapping").click();
    h.run();
    let loaded = h
        .state()
        .trial
        .loaded
        .as_ref()
        .expect("loaded through the profile");
    assert_eq!(loaded.corrected.trial.sensors(), vec!["fcr"]);
    assert_eq!(
        loaded.corrected.trial.epoch_unix_s,
        Some(boresight_core::clock::parse_rfc3339_ns("2026-05-01T10:00:00Z").unwrap() / 1_000_000_000),
        "12:00 at +02:00 is 10:00 UTC"
    );
    assert_eq!(
        h.state().settings.import_profiles[0].sensor.as_deref(),
        Some("fcr")
    );
}

/// method §13 in the workbench: a CAT048 recording fails to load without a date (the
/// message says so and asks for it), then loads with the date and the rename file typed
/// in the side panel; the Error model view explains what a 2-D radar cannot have.
#[test]
fn a_cat048_recording_loads_with_the_date_and_renames_from_the_side_panel() {
    let dir = tempfile::tempdir().unwrap();
    let options = boresight_sim::simulate::SimulationOptions {
        asterix: true,
        ..boresight_sim::simulate::SimulationOptions::default()
    };
    let written =
        boresight_sim::simulate::simulate_with(boresight_sim::simulate::Scenario::ShipPartial, 2, options)
            .write_to(dir.path())
            .unwrap();
    let paths: Vec<PathBuf> = written
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv" || e == "ast"))
        .collect();
    let mut h = open_trial(paths);
    let notice = h.state().status.clone().unwrap();
    assert!(
        notice.is_error && notice.text.contains("surv.ast"),
        "{}",
        notice.text
    );
    assert!(notice.text.contains("date"), "{}", notice.text);
    assert!(h.state().trial.loaded.as_ref().unwrap().is_demo, "the demo stays");
    let rename = dir.path().join("surv-rename.txt").display().to_string();
    for (field, value) in [("Date", "2026-05-01"), ("Renames", rename.as_str())] {
        type_into(&mut h, field, value);
    }
    h.get_by_label("Reload").click();
    h.run();
    let state = h.state();
    let loaded = state.trial.loaded.as_ref().unwrap();
    assert!(!loaded.is_demo, "{:?}", state.status);
    let trial = &loaded.corrected.trial;
    assert!(
        trial.sensors().contains(&"surv"),
        "renamed from 25-201: {:?}",
        trial.sensors()
    );
    assert_eq!(trial.asterix.len(), 1);
    assert!(trial.asterix[0].duplicates > 0);
    // In the side panel and among the results' notes.
    assert_eq!(h.query_all_by_label_contains("surv.ast: ASTERIX:").count(), 2);
    assert!(
        h.query_all_by_label_contains("surv: elevation not measured (2-D)")
            .count()
            >= 1
    );
    h.get_by_label("Error model").click();
    h.run();
    h.get_by_role_and_label(Role::ComboBox, "Sensor").click();
    h.run();
    h.get_by_role_and_label(Role::Button, "surv").click();
    h.run();
    assert!(
        h.query_by_label_contains("No elevation offset: surv does not measure elevation")
            .is_some()
    );
    h.get_by_label("Histograms").click();
    h.run();
    assert!(h.query_by_label("elevation: not measured by surv").is_some());
}

#[test]
fn excluded_outliers_show_in_the_track_and_residual_views() {
    let dir = tempfile::tempdir().unwrap();
    let simulation = boresight_sim::simulate::simulate(boresight_sim::simulate::Scenario::ShipOutliers, 1);
    let paths: Vec<PathBuf> = simulation
        .write_to(dir.path())
        .unwrap()
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    let mut h = open_trial(paths);
    h.get_by_label("Residuals").click();
    h.run();
    assert!(
        h.query_by_label_contains("excluded outliers").is_none(),
        "robust statistics are off"
    );
    h.get_by_label("Exclude outliers").click();
    h.run();
    let report = h.state().trial.report.clone().unwrap();
    let covered = simulation
        .truth
        .gross_errors
        .iter()
        .filter(|g| {
            report.windows.iter().any(|w| {
                w.window.target == g.target && w.window.t_start <= g.time_s && g.time_s <= w.window.t_end
            })
        })
        .count();
    assert!(covered >= 9, "{covered}");
    assert_eq!(
        report.robust.as_ref().unwrap().exclusions.len(),
        covered,
        "the planted errors inside a window (three per sensor, two more on the reference's window ends)"
    );
    // The residual view's colour key (above its three plots) names the crosses.
    assert!(
        h.query_by_label("excluded outliers (crosses)").is_some(),
        "residual view"
    );
    h.get_by_label("Tracks").click();
    h.run();
    assert!(h.query_by_label("excluded (outliers)").is_some(), "track view");
}

#[test]
fn no_save_button_writes_over_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = demo_files(dir.path());
    // Every save dialog answers with the first input recording.
    let mut h = harness(workbench(Some(inputs.clone()), Some(inputs[0].clone())));
    h.get_by_label("Open…").click();
    finish_jobs(&mut h);
    let before = hashes(&inputs);
    for button in [
        "results",
        "residuals",
        "fit",
        "report",
        "Save session…",
        "PNG window",
        "PNG plot",
        "SVG plots",
    ] {
        h.get_by_label(button).click();
        finish_jobs(&mut h);
        let notice = h.state().status.clone().unwrap();
        assert!(notice.is_error, "{button}: {notice:?}");
        assert!(
            notice.text.contains("would write over the input"),
            "{button}: {}",
            notice.text
        );
        assert!(h.get_all_by_label_contains("would write over the input").count() >= 1);
        h.get_by_label("Cancel").click();
        h.run();
        assert!(h.state().saving.prompt.is_none());
        assert_eq!(hashes(&inputs), before, "{button}");
    }
    // Typed into the save prompt (no dialog here): refused the same way.
    let mut h = harness(workbench(Some(inputs.clone()), None));
    h.get_by_label("Open…").click();
    finish_jobs(&mut h);
    h.get_by_label("results").click();
    h.run();
    let suggested = PathBuf::from(h.state().saving.prompt.as_ref().unwrap().path.clone());
    assert!(
        !suggested.exists(),
        "the suggestion replaces nothing: {}",
        suggested.display()
    );
    assert_eq!(suggested.parent(), inputs[0].parent(), "beside the inputs");
    let through_dots = inputs[0]
        .parent()
        .unwrap()
        .join(".")
        .join(inputs[0].file_name().unwrap());
    h.state_mut().saving.prompt.as_mut().unwrap().path = through_dots.display().to_string();
    h.get_by_label("Save").click();
    h.run();
    assert!(
        h.state()
            .saving
            .prompt
            .as_ref()
            .unwrap()
            .error
            .as_ref()
            .unwrap()
            .contains("would write over the input"),
        "{:?}",
        h.state().saving.prompt.as_ref().map(|p| p.error.clone())
    );
    assert_eq!(hashes(&inputs), before);
    // An existing file that is not an input is replaced only when the user says so.
    let existing = dir.path().join("old-results.csv");
    std::fs::write(&existing, "keep me").unwrap();
    h.state_mut().saving.prompt.as_mut().unwrap().path = existing.display().to_string();
    h.get_by_label("Save").click();
    h.run();
    assert!(h.query_by_label_contains("already exists").is_some());
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "keep me");
    h.get_by_label("Replace").click();
    finish_jobs(&mut h);
    assert!(std::fs::read_to_string(&existing).unwrap().starts_with("sensor,"));
    // The Open paths field only opens: Enter there opens, and saves never read it.
    assert_eq!(hashes(&inputs), before);
}

#[test]
fn clear_demo_and_a_new_load_start_a_new_trial_clean() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = demo_files(dir.path());
    let mut h = harness(workbench(Some(inputs), None));
    let leave_state = |h: &mut Harness<'_, Workbench>| {
        let settings = &mut h.state_mut().settings;
        settings.choice.manual_windows = true;
        settings.choice.manual_spans = vec![boresight_core::ManualSpan {
            target: "T3".into(),
            t0: 20.0,
            t1: 140.0,
        }];
        settings.selected_window = Some(1);
        settings.target_filter = Some("T3".into());
        settings.choice.reference = Some("srch".into());
        h.run();
    };
    let assert_clean = |h: &Harness<'_, Workbench>, what: &str| {
        let settings = &h.state().settings;
        assert!(settings.choice.manual_spans.is_empty(), "{what}: windows");
        assert!(!settings.choice.manual_windows, "{what}: tiled again");
        assert_eq!(settings.selected_window, None, "{what}: selection");
        assert_eq!(settings.target_filter, None, "{what}: target filter");
        assert!(!h.state().history.can_undo(), "{what}: history");
        assert!(
            h.state().trial.analysis_error.is_none(),
            "{what}: {:?}",
            h.state().trial.analysis_error
        );
    };
    leave_state(&mut h);
    h.get_by_label("Clear").click();
    h.run();
    assert_clean(&h, "Clear");
    h.get_by_label("Demo").click();
    finish_jobs(&mut h);
    leave_state(&mut h);
    h.get_by_label("Demo").click();
    finish_jobs(&mut h);
    assert_clean(&h, "Demo");
    // The demo has srch: the reference stays.
    assert_eq!(h.state().settings.choice.reference.as_deref(), Some("srch"));
    leave_state(&mut h);
    h.get_by_label("Open…").click();
    finish_jobs(&mut h);
    assert_clean(&h, "a new load");
    assert!(!h.state().trial.loaded.as_ref().unwrap().is_demo);
    assert!(h.state().trial.report.is_some());
}

/// The demo on the track plot, manual windows picked by dragging.
fn picking_harness() -> Harness<'static, Workbench> {
    let settings = UiSettings {
        choice: boresight_core::AnalysisChoice {
            manual_windows: true,
            ..Default::default()
        },
        drag_adds_window: true,
        target_filter: Some("T1".into()),
        view: boresight_app::settings::View::Tracks,
        ..UiSettings::default()
    };
    harness(Workbench::with(
        settings,
        Box::new(FixedDialogs {
            open: None,
            save: None,
        }),
    ))
}

/// Presses at `from`, moves to `to` in steps, releases.
fn drag(h: &mut Harness<'_, Workbench>, from: egui::Pos2, to: egui::Pos2) {
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for k in 1..=10 {
        h.hover_at(from + (to - from) * (k as f32 / 10.0));
        h.step();
    }
    h.drop_at(to);
    h.run();
}

#[test]
fn a_drag_starts_the_window_at_the_first_reference_point_after_the_press() {
    let mut h = picking_harness();
    let (from, to) = (egui::pos2(640.0, 500.0), egui::pos2(860.0, 500.0));
    let transform = h.state().views.track_transform.unwrap();
    let t_press = transform.value_from_position(from).x;
    let t_release = transform.value_from_position(to).x;
    drag(&mut h, from, to);
    let spans = h.state().settings.choice.manual_spans.clone();
    assert_eq!(spans.len(), 1, "{spans:?}");
    let loaded = h.state().trial.loaded.as_ref().unwrap();
    let reference = loaded.corrected.trial.default_reference().unwrap().to_owned();
    let series = loaded.corrected.series_of(&reference, "T1").unwrap();
    let first_after = series
        .samples
        .iter()
        .find(|s| s.time_s >= t_press)
        .unwrap()
        .time_s;
    let last_before = series
        .samples
        .iter()
        .rev()
        .find(|s| s.time_s <= t_release)
        .unwrap()
        .time_s;
    assert_eq!(spans[0].target, "T1");
    assert_eq!(spans[0].t0, first_after, "pressed at {t_press}");
    assert_eq!(spans[0].t1, last_before, "released at {t_release}");
    let report = h.state().trial.report.clone().unwrap();
    assert_eq!(report.windows.len(), 1);
    assert_eq!(report.windows[0].window.t_start, first_after);
    // The new window is selected, under the number the side panel lists it by.
    assert_eq!(h.state().settings.selected_window, Some(1));
    assert!(h.query_by_label_contains("window 1: T1").is_some());
}

#[test]
fn undo_and_redo_restore_the_windows() {
    let mut h = picking_harness();
    drag(&mut h, egui::pos2(640.0, 500.0), egui::pos2(760.0, 500.0));
    drag(&mut h, egui::pos2(900.0, 500.0), egui::pos2(1100.0, 500.0));
    let two = h.state().settings.choice.manual_spans.clone();
    assert_eq!(two.len(), 2, "{two:?}");
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().settings.choice.manual_spans, two[..1].to_vec());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert!(h.state().settings.choice.manual_spans.is_empty());
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.run();
    assert_eq!(h.state().settings.choice.manual_spans, two[..1].to_vec());
    h.get_by_label("Redo").click();
    h.run();
    assert_eq!(h.state().settings.choice.manual_spans, two);
    // Delete removes the selected window; undo brings it back.
    h.state_mut().settings.selected_window = Some(2);
    h.run();
    h.key_press(egui::Key::Delete);
    h.run();
    assert_eq!(h.state().settings.choice.manual_spans, two[..1].to_vec());
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().settings.choice.manual_spans, two);
}

#[test]
fn manual_mode_without_a_window_says_how_to_add_one() {
    let mut h = harness(workbench(None, None));
    h.get_by_label("Manual").click();
    h.run();
    assert!(h.query_by_label_contains("Analysis error").is_none());
    assert!(
        h.get_all_by_label_contains("drag on the track plot, or type a span")
            .count()
            >= 1
    );
}

#[test]
fn the_report_export_runs_as_a_job_while_the_window_keeps_drawing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("report.html");
    let mut h = harness(workbench(None, Some(path.clone())));
    h.get_by_label("report").click();
    // A frame for the click, one for the dialog's answer: then the export is running.
    for _ in 0..3 {
        if h.state().saving.export.is_some() {
            break;
        }
        h.step();
    }
    assert!(
        h.state().saving.export.is_some(),
        "the export runs off the UI thread"
    );
    let mut frames = 0;
    let mut saw_status = false;
    while h.state().saving.export.is_some() && frames < 20_000 {
        saw_status |= h.query_by_label_contains("exporting").is_some();
        h.step();
        frames += 1;
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    assert!(h.state().saving.export.is_none(), "the export ended");
    assert!(frames >= 1, "frames were drawn while it ran");
    assert!(saw_status || frames == 1, "the status bar said what it was doing");
    assert!(std::fs::read_to_string(&path).unwrap().contains("the workbench"));
    assert!(h.state().status.as_ref().unwrap().text.contains("Wrote"));
}

#[test]
fn the_import_dialog_loads_the_other_files_of_the_same_open_and_says_what_is_missing() {
    use std::fmt::Write as _;
    let dir = tempfile::tempdir().unwrap();
    let foreign = dir.path().join("radar-export.csv");
    let plain = dir.path().join("laser.csv");
    let mut foreign_text = String::from("Zeit;Entfernung;Peilung;Hoehe\n");
    let mut plain_text = String::from("time_s,range_m,azimuth_deg,elevation_deg\n");
    for i in 0..60 {
        let t = f64::from(i);
        foreign_text
            .push_str(&format!("{t};{};{};2,5\n", 10_000.0 + 50.0 * t, 30.0 + 0.1 * t).replace('.', ","));
        let _ = writeln!(plain_text, "{t},{},{},2.5", 10_010.0 + 50.0 * t, 30.05 + 0.1 * t);
    }
    std::fs::write(&foreign, foreign_text).unwrap();
    std::fs::write(&plain, plain_text).unwrap();
    let mut h = open_trial(vec![foreign, plain]);
    assert!(h.state().import.is_some());
    // Only a time given: the missing measurement is said in words, not as a|b|c.
    h.state_mut().import.as_mut().unwrap().roles = ["time_s", "", "", ""].map(str::to_owned).to_vec();
    h.run();
    assert!(
        h.query_by_label_contains("a range column (range_m, range_km, range_nmi or range_ft)")
            .is_some()
    );
    h.state_mut().import.as_mut().unwrap().roles = ["time_s", "range_m", "azimuth_deg", "elevation_deg"]
        .map(str::to_owned)
        .to_vec();
    h.run();
    h.get_by_label("Open with this mapping").click();
    finish_jobs(&mut h);
    assert!(h.state().import.is_none());
    let sensors = h.state().trial.loaded.as_ref().unwrap().corrected.trial.sensors();
    assert_eq!(
        sensors,
        vec!["laser", "radar-export"],
        "both files of the Open loaded"
    );
}

#[test]
fn a_sensor_clock_off_is_warned_about_above_the_views_and_beside_its_rows() {
    let dir = tempfile::tempdir().unwrap();
    // eo's time stamps 0.25 s early (time_s is its third column).
    let paths = simulated_with_edits(
        dir.path(),
        boresight_sim::simulate::Scenario::ShipTrial,
        2,
        "eo.csv",
        |line| line > 0,
        |fields| fields[2] = format!("{:?}", fields[2].parse::<f64>().unwrap() - 0.25),
    );
    let mut h = open_trial(paths);
    finish_jobs(&mut h);
    // The time-bias check needs the error models, computed off the UI thread.
    h.run_steps(3);
    finish_jobs(&mut h);
    assert!(
        h.query_all_by_label_contains("`eo`: time bias -0.2").count() >= 1,
        "the warning among the notices"
    );
    // eo's three rows, and no other sensor's.
    assert_eq!(h.query_all_by_label("see the warning above").count(), 3);
}
