//! Frame time of the workbench with a large trial in each plot view, headless.
//!
//! `cargo bench --bench gui_frames [-- ROWS | DIR]`: a simulated trial of ROWS
//! measurements (default 1 000 000), or the CSV files of DIR. Each frame runs the real
//! UI code (layout, plots with their per-pixel decimation) and tessellates its shapes
//! as a window would; only the GPU upload is missing. The last line is the process's
//! peak memory, the workbench's with the trial loaded and analysed.

use std::time::{Duration, Instant};

use boresight_app::Workbench;
use boresight_app::dialogs::FixedDialogs;
use boresight_app::settings::{UiSettings, View};
use boresight_sim::simulate_large::write_large_trial;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

const FRAMES: usize = 60;

fn main() {
    let argument = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let given = argument
        .as_deref()
        .map(std::path::Path::new)
        .filter(|p| p.is_dir());
    let simulated = tempfile::tempdir().expect("temporary folder");
    let files: Vec<std::path::PathBuf> = if let Some(dir) = given {
        std::fs::read_dir(dir)
            .expect("trial folder readable")
            .map(|e| e.expect("folder entry").path())
            .collect()
    } else {
        let rows = argument.and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
        write_large_trial(simulated.path(), rows, 1).expect("simulated trial written")
    };
    let mut paths: Vec<_> = files
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    paths.sort();
    println!("view,frames,mean_ms,slowest_ms,fps");
    for view in [
        View::Tracks,
        View::Residuals,
        View::Histograms,
        View::KsTest,
        View::Plan,
    ] {
        let settings = UiSettings {
            view,
            ..UiSettings::default()
        };
        let mut app = Workbench::with(
            settings,
            Box::new(FixedDialogs {
                open: None,
                save: None,
            }),
        );
        app.open_paths(paths.clone());
        let mut harness = Harness::builder()
            .with_size(egui::vec2(1600.0, 1000.0))
            .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
        let loaded = Instant::now();
        let ready = |app: &Workbench| {
            let session = &app.session;
            session.loaded.as_ref().is_some_and(|l| !l.is_demo)
                && session.report.is_some()
                && !session.analysing()
        };
        let mut load_frames = Vec::new();
        while !ready(harness.state()) {
            let frame = Instant::now();
            if let Some(notice) = harness.state().notice.as_ref().filter(|n| n.is_error) {
                panic!("load failed: {}", notice.text);
            }
            assert!(
                loaded.elapsed() < Duration::from_mins(10),
                "trial never finished loading"
            );
            harness.step();
            load_frames.push(frame.elapsed().as_secs_f64() * 1e3);
            std::thread::sleep(Duration::from_millis(5));
        }
        if view == View::Tracks {
            eprintln!(
                "load to results on screen: {:.2} s, {} frames meanwhile, slowest {:.1} ms",
                loaded.elapsed().as_secs_f64(),
                load_frames.len(),
                load_frames.iter().copied().fold(0.0, f64::max)
            );
        }
        // Warm the caches (decimated points, fonts) as the first frames on screen would.
        harness.run_steps(5);
        // A view whose points are gathered on a thread shows a spinner until then:
        // time its frames once they are drawn, and say how long that took.
        let shown = Instant::now();
        while harness.state().preparing_view() {
            assert!(shown.elapsed() < Duration::from_mins(10), "view never ready");
            harness.step();
            std::thread::sleep(Duration::from_millis(5));
        }
        harness.run_steps(2);
        if shown.elapsed() > Duration::from_millis(50) {
            eprintln!(
                "{}: points ready {:.2} s after the report",
                view.label(),
                shown.elapsed().as_secs_f64()
            );
        }
        let points: usize = harness
            .state()
            .session
            .loaded
            .as_ref()
            .map_or(0, |l| l.corrected.measurement_count());
        assert!(points > 0, "the large trial is on screen");
        let mut times = Vec::with_capacity(FRAMES);
        for _ in 0..FRAMES {
            let start = Instant::now();
            harness.step();
            let output = harness.output();
            let primitives = harness
                .ctx
                .tessellate(output.shapes.clone(), output.pixels_per_point);
            std::hint::black_box(primitives);
            times.push(start.elapsed().as_secs_f64() * 1e3);
        }
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        let slowest = times.iter().copied().fold(0.0, f64::max);
        println!(
            "{},{FRAMES},{mean:.2},{slowest:.2},{:.0}",
            view.label(),
            1e3 / mean
        );
    }
    report_export_frames(&paths);
    if let Some(peak) = peak_memory_kb() {
        println!("workbench peak memory,{:.0} MB", peak as f64 / 1024.0);
    }
}

/// Frames while the trial report is exported (the export runs on a thread), and the
/// CLI's time for the same analysis, to set beside the workbench's load.
fn report_export_frames(paths: &[std::path::PathBuf]) {
    let out = tempfile::tempdir().expect("temporary folder");
    let report = out.path().join("report.html");
    let mut app = Workbench::with(
        UiSettings::default(),
        Box::new(FixedDialogs {
            open: None,
            save: Some(report.clone()),
        }),
    );
    app.open_paths(paths.to_vec());
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
    while !(harness.state().idle() && harness.state().session.report.is_some()) {
        harness.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    harness.get_by_label("report").click();
    let started = Instant::now();
    let mut frames = Vec::new();
    harness.step();
    harness.step();
    while harness.state().export.is_some() {
        let frame = Instant::now();
        harness.step();
        frames.push(frame.elapsed().as_secs_f64() * 1e3);
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(report.exists(), "{:?}", harness.state().notice);
    eprintln!(
        "report export: {:.2} s, {} frames meanwhile, slowest {:.1} ms",
        started.elapsed().as_secs_f64(),
        frames.len(),
        frames.iter().copied().fold(0.0, f64::max)
    );
    let cli = Instant::now();
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_boresight"))
        .arg("analyze")
        .args(paths)
        .args(["--results", out.path().join("r.csv").to_str().unwrap_or("r.csv")])
        .output()
        .expect("the CLI runs");
    assert!(status.status.success());
    eprintln!("CLI analyze, same files: {:.2} s", cli.elapsed().as_secs_f64());
}

/// The process's peak resident memory (Linux), in KB.
fn peak_memory_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
