//! Frame time of the workbench with a large trial in each plot view, headless.
//!
//! `cargo bench --bench gui_frames [-- ROWS | DIR]`: a simulated trial of ROWS
//! measurements (default 1 000 000), or the CSV files of DIR. Each frame runs the real
//! UI code (layout, plots with their per-pixel decimation) and tessellates its shapes
//! as a window would; only the GPU upload is missing. Lines starting `workbench` follow
//! the views, each with the slowest frame meanwhile: the load until results are on
//! screen, each view's points until drawn, the click on *Exclude outliers* until its
//! results are, the report export, a session's save and open; then the CLI's
//! `analyze` of the same files, and last the process's peak memory. With
//! `--sessions-only`, only the session's save and open are timed (a 17 M-row trial
//! loads once instead of once per view).
// A measurement run, as a test is: a failed step ends it with its message.
#![allow(clippy::expect_used, clippy::panic)]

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
    if std::env::args().any(|a| a == "--sessions-only") {
        for line in session_frames(&paths) {
            println!("{line}");
        }
        return;
    }
    println!("view,frames,mean_ms,slowest_ms,fps");
    // Printed after the views' table, which `scripts/bench.sh` reads line by line.
    let mut timed_lines = Vec::new();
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
            let session = &app.trial;
            session.loaded.as_ref().is_some_and(|l| !l.is_demo)
                && session.report.is_some()
                && !session.analysing()
        };
        let failed = |app: &Workbench| app.status.as_ref().filter(|n| n.is_error).map(|n| n.text.clone());
        let load_frames = frames_until(&mut harness, "the load", |app| {
            ready(app) || failed(app).is_some()
        });
        if let Some(error) = failed(harness.state()) {
            panic!("load failed: {error}");
        }
        if view == View::Tracks {
            timed_lines.push(timed_line(
                "load to results on screen",
                loaded.elapsed(),
                &load_frames,
            ));
        }
        // Warm the caches (decimated points, fonts) as the first frames on screen would.
        harness.run_steps(5);
        // A view whose points are gathered on a thread shows a spinner until then:
        // time its frames once they are drawn, and say how long that took.
        let shown = Instant::now();
        let preparing = frames_until(&mut harness, "the view's points", |app| !app.preparing_view());
        timed_lines.push(timed_line(
            &format!("{} points ready after the report", view.label()),
            shown.elapsed(),
            &preparing,
        ));
        harness.run_steps(2);
        let points: usize = harness
            .state()
            .trial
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
        if view == View::Tracks {
            timed_lines.push(exclude_outliers(&mut harness));
        }
    }
    timed_lines.extend(report_export_frames(&paths));
    timed_lines.extend(session_frames(&paths));
    for line in timed_lines {
        println!("{line}");
    }
    if let Some(peak) = peak_memory_kb() {
        println!("workbench peak memory,{:.0} MB", peak as f64 / 1024.0);
    }
}

/// `workbench WHAT,SECONDS,SLOWEST_FRAME_MS`: how long `what` took and its slowest frame.
fn timed_line(what: &str, took: Duration, frames: &[f64]) -> String {
    format!(
        "workbench {what},{:.3},{:.1}",
        took.as_secs_f64(),
        frames.iter().copied().fold(0.0, f64::max)
    )
}

/// Steps `harness` until `done`, sleeping between frames as an idle window would; the
/// frames' times in ms.
fn frames_until(
    harness: &mut Harness<'_, Workbench>,
    what: &str,
    done: impl Fn(&Workbench) -> bool,
) -> Vec<f64> {
    let started = Instant::now();
    let mut frames = Vec::new();
    while !done(harness.state()) {
        assert!(
            started.elapsed() < Duration::from_mins(10),
            "{what} never ended: notice {:?}, analysis error {:?}",
            harness.state().status,
            harness.state().trial.analysis_error
        );
        let frame = Instant::now();
        harness.step();
        frames.push(frame.elapsed().as_secs_f64() * 1e3);
        std::thread::sleep(Duration::from_millis(5));
    }
    frames
}

/// A click on *Exclude outliers* (the side panel's checkbox) until the robust results
/// are on screen, as the user waits for them.
fn exclude_outliers(harness: &mut Harness<'_, Workbench>) -> String {
    let checkbox = harness.get_by_label("Exclude outliers").rect();
    harness.get_by_label("Exclude outliers").click();
    let clicked = Instant::now();
    harness.step();
    assert!(
        harness.state().settings.choice.robust,
        "the click missed Exclude outliers at {checkbox:?}: off screen?"
    );
    let frames = frames_until(harness, "the robust re-analysis", |app| {
        let session = &app.trial;
        !session.analysing()
            && (session.analysis_error.is_some()
                || session.report.as_ref().is_some_and(|r| r.settings.robust))
    });
    let session = &harness.state().trial;
    assert!(session.analysis_error.is_none(), "{:?}", session.analysis_error);
    timed_line(
        "exclude outliers to results on screen",
        clicked.elapsed(),
        &frames,
    )
}

/// Frames while the trial report is exported (the export runs on a thread), and the
/// CLI's time for the same analysis, to set beside the workbench's load.
fn report_export_frames(paths: &[std::path::PathBuf]) -> [String; 2] {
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
    frames_until(&mut harness, "the load before the export", |app| {
        app.idle() && app.trial.report.is_some()
    });
    harness.get_by_label("report").click();
    let started = Instant::now();
    harness.step();
    harness.step();
    let frames = frames_until(&mut harness, "the report export", |app| {
        app.saving.export.is_none()
    });
    assert!(report.exists(), "{:?}", harness.state().status);
    let export = timed_line("report export", started.elapsed(), &frames);
    let cli = Instant::now();
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_boresight"))
        .arg("analyze")
        .args(paths)
        .args(["--results", out.path().join("r.csv").to_str().unwrap_or("r.csv")])
        .output()
        .expect("the CLI runs");
    assert!(status.status.success());
    [
        export,
        format!(
            "workbench CLI analyze of the same files,{:.3},",
            cli.elapsed().as_secs_f64()
        ),
    ]
}

/// Frames while a session of the loaded trial is saved (every input hashed), then
/// while it is opened again in a workbench on the demo (hashed again, then loaded).
fn session_frames(paths: &[std::path::PathBuf]) -> [String; 2] {
    let out = tempfile::tempdir().expect("temporary folder");
    let session = out.path().join("bench.boresight.json");
    let mut app = Workbench::with(
        UiSettings::default(),
        Box::new(FixedDialogs {
            open: None,
            save: Some(session.clone()),
        }),
    );
    app.open_paths(paths.to_vec());
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
    frames_until(&mut harness, "the load before the session save", |app| {
        app.idle() && app.trial.report.is_some()
    });
    harness.get_by_label("Save session…").click();
    let started = Instant::now();
    // The click is seen in the next frame: until then the workbench is idle.
    let mut frames = vec![timed_step(&mut harness)];
    frames.extend(frames_until(&mut harness, "the session save", Workbench::idle));
    assert!(session.exists(), "{:?}", harness.state().status);
    let save = timed_line("session save", started.elapsed(), &frames);
    // The trial leaves memory before the session loads it again (17 M rows twice
    // would measure the swap, not the workbench).
    drop(harness);

    let mut app = Workbench::with(
        UiSettings::default(),
        Box::new(FixedDialogs {
            open: Some(vec![session.clone()]),
            save: None,
        }),
    );
    app.refresh();
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1600.0, 1000.0))
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
    harness.run_steps(3);
    harness.get_by_label("Open session…").click();
    let started = Instant::now();
    frames = vec![timed_step(&mut harness)];
    frames.extend(frames_until(&mut harness, "the session open", |app| {
        app.idle() && app.trial.loaded.as_ref().is_some_and(|l| !l.is_demo) && app.trial.report.is_some()
    }));
    let open = timed_line("session open to results on screen", started.elapsed(), &frames);
    [save, open]
}

/// One frame, and its time in ms.
fn timed_step(harness: &mut Harness<'_, Workbench>) -> f64 {
    let frame = Instant::now();
    harness.step();
    frame.elapsed().as_secs_f64() * 1e3
}

/// The process's peak resident memory (Linux), in KB.
fn peak_memory_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
