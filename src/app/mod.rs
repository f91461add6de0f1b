//! The workbench window. For now it opens on the built-in demo trial and shows the
//! results table; the interactive views follow.

use crate::analysis::io::export::{RESULTS_COLUMNS, results_rows};
use crate::analysis::simulate::{Scenario, simulate};
use crate::analysis::{Report, Settings, analyze, correct_trial};

/// The demo trial the window opens on.
pub const DEMO_SEED: u64 = 1;

/// What the window shows.
pub struct Workbench {
    title: String,
    outcome: Result<Report, String>,
}

impl Workbench {
    /// The workbench on the built-in simulated ship trial.
    #[must_use]
    pub fn demo() -> Self {
        let simulation = simulate(Scenario::ShipTrial, DEMO_SEED);
        let outcome = simulation.load().map_err(|e| e.to_string()).and_then(|trial| {
            analyze(&correct_trial(trial), &Settings::default()).map_err(|e| e.to_string())
        });
        Workbench {
            title: format!("demo trial: {} (seed {DEMO_SEED})", Scenario::ShipTrial.name()),
            outcome,
        }
    }

    /// Draws the whole window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Boresight");
        ui.label(&self.title);
        match &self.outcome {
            Err(message) => {
                ui.colored_label(egui::Color32::RED, message);
            }
            Ok(report) => results_ui(ui, report),
        }
    }
}

fn results_ui(ui: &mut egui::Ui, report: &Report) {
    ui.label(format!(
        "reference {}, order {}, {} windows; reference fit {}",
        report.reference,
        report.settings.order,
        report.windows.len(),
        if report.validity.valid {
            "valid"
        } else {
            "NOT valid"
        }
    ));
    egui::ScrollArea::both().show(ui, |ui| {
        egui::Grid::new("results").striped(true).show(ui, |ui| {
            for column in RESULTS_COLUMNS {
                ui.strong(column);
            }
            ui.end_row();
            for row in results_rows(report) {
                for cell in row {
                    ui.label(cell);
                }
                ui.end_row();
            }
        });
    });
}

impl eframe::App for Workbench {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::CentralPanel::default().show(ui, |ui| self.ui(ui));
    }
}

/// Opens the window.
///
/// # Errors
/// No display or no OpenGL.
pub fn run() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1400.0, 900.0])
            .with_title("Boresight"),
        ..Default::default()
    };
    eframe::run_native(
        "Boresight",
        options,
        Box::new(|_cc| Ok(Box::new(Workbench::demo()))),
    )
}
