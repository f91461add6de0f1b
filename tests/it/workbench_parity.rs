//! The workbench against the command line: its exports and saved sessions are what
//! `boresight` makes of the same input. Here rather than in the workbench's own tests
//! because they run the binary, which only this package builds.

use egui_kittest::kittest::Queryable;

#[path = "../../crates/app/tests/ui/harness.rs"]
mod harness;
use harness::{add_manual_window, demo_files, finish_jobs, harness, workbench};

#[test]
fn exporting_the_results_writes_the_same_bytes_as_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let exported = dir.path().join("gui-results.csv");
    let mut h = harness(workbench(None, Some(exported.clone())));
    h.get_by_label("results").click();
    finish_jobs(&mut h);
    let gui_bytes = std::fs::read(&exported).unwrap();

    let simulation = boresight_sim::simulate::simulate(
        boresight_sim::simulate::Scenario::ShipPartial,
        boresight_app::DEMO_SEED,
    );
    let inputs = simulation.write_to(&dir.path().join("inputs")).unwrap();
    let cli_results = dir.path().join("cli-results.csv");
    let mut args = vec![
        "analyze".to_owned(),
        "--results".to_owned(),
        cli_results.display().to_string(),
    ];
    args.extend(
        inputs
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e == "csv"))
            .map(|p| p.display().to_string()),
    );
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_boresight"))
        .args(&args)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    assert_eq!(gui_bytes, std::fs::read(&cli_results).unwrap());
}

#[test]
fn the_workbench_report_is_the_cli_report_of_the_same_settings() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = demo_files(&dir.path().join("inputs"));
    let exported = dir.path().join("gui-report.html");
    let mut h = harness(workbench(Some(inputs.clone()), Some(exported.clone())));
    h.get_by_label("Open…").click();
    h.run();
    h.get_by_label("report").click();
    finish_jobs(&mut h);
    let gui = std::fs::read_to_string(&exported).unwrap();
    assert!(gui.contains("the workbench"));

    let cli_report = dir.path().join("cli-report.html");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_boresight"))
        .arg("analyze")
        .args(&inputs)
        .args([
            "--method",
            "paper",
            "--results",
            dir.path().join("r.csv").to_str().unwrap(),
        ])
        .args(["--report", cli_report.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let cli = std::fs::read_to_string(&cli_report).unwrap();
    assert_eq!(report_without_run_fields(&gui), report_without_run_fields(&cli));
}

#[test]
fn a_saved_session_opens_again_with_its_settings_and_the_cli_reproduces_it() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = demo_files(&dir.path().join("inputs"));
    let session_path = dir.path().join("s.boresight.json");
    let mut h = harness(workbench(Some(inputs.clone()), Some(session_path.clone())));
    h.get_by_label("Open…").click();
    h.run();
    h.state_mut().settings.choice.order = 5;
    add_manual_window(&mut h, "20", "140");
    h.get_by_label("Histograms").click();
    h.run();
    h.get_by_label("Save session…").click();
    finish_jobs(&mut h);
    let saved = h.state().trial.report.clone().unwrap();
    assert_eq!(saved.settings.order, 5);
    assert!(matches!(
        saved.settings.windows,
        boresight_core::WindowMode::Manual(_)
    ));
    let saved_csv = results_csv(&saved);
    assert!(session_path.exists(), "{:?}", h.state().status);
    assert_eq!(h.state().settings.recent_sessions.len(), 1);

    // The CLI reproduces the workbench's table from the session alone.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_boresight"))
        .args(["analyze", "--session", session_path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8(out.stdout).unwrap(), saved_csv);

    // Another workbench (on the demo) opens it: the same settings, view and table.
    let mut h = harness(workbench(Some(vec![session_path.clone()]), None));
    h.get_by_label("Open session…").click();
    finish_jobs(&mut h);
    let settings = &h.state().settings;
    assert_eq!((settings.choice.order, settings.choice.manual_windows), (5, true));
    assert_eq!(settings.view, boresight_app::settings::View::Histograms);
    assert_eq!(results_csv(&h.state().trial.report.clone().unwrap()), saved_csv);

    // A changed input: the dialog says so, and the session opens with it on request.
    let changed = &inputs[inputs.len() - 1];
    let mut text = std::fs::read_to_string(changed).unwrap();
    text.push('\n');
    std::fs::write(changed, text).unwrap();
    let mut h = harness(workbench(Some(vec![session_path]), None));
    h.get_by_label("Open session…").click();
    finish_jobs(&mut h);
    assert!(h.state().opening.is_some());
    assert!(h.query_by_label("changed").is_some());
    assert!(
        h.state().trial.loaded.as_ref().unwrap().is_demo,
        "nothing loads before the user says"
    );
    h.get_by_label("Open with these files").click();
    h.run();
    assert!(h.state().opening.is_none());
    assert_eq!(results_csv(&h.state().trial.report.clone().unwrap()), saved_csv);
}

/// A report with its two run-specific fields (when, and by what) blanked.
fn report_without_run_fields(html: &str) -> String {
    let mut out = html.to_owned();
    for marker in [
        "Generated ",
        "<th class=\"text\">generated</th><td class=\"text\">",
    ] {
        if let Some(at) = out.find(marker) {
            let start = at + marker.len();
            out.replace_range(start..start + "2026-01-01T00:00:00Z".len(), "WHEN");
        }
    }
    let marker = "<th class=\"text\">produced by</th><td class=\"text\"><code>";
    let start = out.find(marker).unwrap() + marker.len();
    let end = start + out[start..].find("</code>").unwrap();
    out.replace_range(start..end, "WHO");
    out
}

fn results_csv(report: &boresight_core::Report) -> String {
    let mut out = Vec::new();
    boresight_io::tables::export::write_results(report, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}
