//! What the workbench's headless tests share: a workbench with fixed dialogs, its
//! harness, stepping until every job has ended, and the demo trial as files. Also
//! compiled into the root package's tests (`tests/it/workbench_parity.rs`), which run
//! the command line beside the workbench.
#![allow(dead_code)] // each test binary uses its own part

use std::path::PathBuf;

use boresight_app::Workbench;
use boresight_app::dialogs::FixedDialogs;
use boresight_app::settings::UiSettings;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

pub fn workbench(open: Option<Vec<PathBuf>>, save: Option<PathBuf>) -> Workbench {
    Workbench::with(UiSettings::default(), Box::new(FixedDialogs { open, save }))
}

pub fn harness(app: Workbench) -> Harness<'static, Workbench> {
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1500.0, 950.0))
        .build_ui_state(|ui, app: &mut Workbench| app.ui(ui), app);
    harness.run();
    harness
}

/// Steps frames until every export and job has ended (they run on threads).
pub fn finish_jobs(h: &mut Harness<'_, Workbench>) {
    for _ in 0..2000 {
        h.step();
        if h.state().idle() {
            h.run_steps(3);
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    panic!("jobs still running");
}

/// The ship-partial demo trial written as files, and their paths.
pub fn demo_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let simulation = boresight_sim::simulate::simulate(
        boresight_sim::simulate::Scenario::ShipPartial,
        boresight_app::DEMO_SEED,
    );
    csv_files_of(&simulation, dir)
}

/// `simulation` written to `dir`, and the paths of its CSV files.
pub fn csv_files_of(
    simulation: &boresight_sim::simulation::Simulation,
    dir: &std::path::Path,
) -> Vec<PathBuf> {
    simulation
        .write_to(dir)
        .unwrap()
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect()
}

/// A simulated trial's CSV files written to `dir`, with `edit` applied to the fields of
/// each line of `file` that `lines` picks (0 is the header).
pub fn simulated_with_edits(
    dir: &std::path::Path,
    scenario: boresight_sim::simulate::Scenario,
    seed: u64,
    file: &str,
    lines: impl Fn(usize) -> bool,
    edit: impl Fn(&mut Vec<String>),
) -> Vec<PathBuf> {
    let mut simulation = boresight_sim::simulate::simulate(scenario, seed);
    let (_, text) = simulation.files.iter_mut().find(|(n, _)| n == file).unwrap();
    let edited: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, line)| {
            if !lines(i) {
                return line.to_owned();
            }
            let mut fields: Vec<String> = line.split(',').map(str::to_owned).collect();
            edit(&mut fields);
            fields.join(",")
        })
        .collect();
    *text = edited.join("\n") + "\n";
    csv_files_of(&simulation, dir)
}

/// Switches to manual windows and adds one from `from` to `to` (s) through the side
/// panel's form, as a user types it.
pub fn add_manual_window(h: &mut Harness<'_, Workbench>, from: &str, to: &str) {
    h.get_by_label("Manual").click();
    h.run();
    for (field, value) in [("from", from), ("to", to)] {
        type_into(h, field, value);
    }
    h.get_by_label("Add window").click();
    h.run();
}

/// Types `value` into the text field labelled `field`, as a user clicks into it and types.
pub fn type_into(h: &mut Harness<'_, Workbench>, field: &str, value: &str) {
    h.get_by_role_and_label(Role::TextInput, field).focus();
    h.run();
    h.get_by_role_and_label(Role::TextInput, field).type_text(value);
    h.run();
}
