//! The workbench window: a side panel of controls and tabbed views over one trial.
//! The state and the frame are in [`workbench`]; what the user can ask for is an
//! [`action::Action`], carried out after the frame's drawing; the views are in
//! [`views`]. Everything slower than a frame (loads, analyses, exports, session files,
//! screenshots) runs through `job` on a thread.

pub mod action;
mod controls;
mod decimate;
mod density;
pub mod dialogs;
mod export_job;
mod history;
mod job;
pub mod live_trial;
mod long_list;
pub mod palette;
mod pending_dialog;
mod save_prompt;
mod saving;
mod screenshots;
mod session_dialog;
mod session_jobs;
pub mod settings;
pub mod views;
mod widgets;
mod window_pick;
pub mod workbench;

pub use live_trial::DEMO_SEED;
pub use workbench::{StatusMessage, Workbench};

use dialogs::RfdDialogs;

/// Persisted settings key in eframe storage.
const SETTINGS_KEY: &str = "boresight-settings";

struct EframeApp {
    workbench: Workbench,
}

impl eframe::App for EframeApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.workbench.ui(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, SETTINGS_KEY, &self.workbench.settings);
    }
}

/// Opens the window.
///
/// # Errors
/// No display or no OpenGL.
pub fn run() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1500.0, 920.0])
            .with_title("Boresight")
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        "Boresight",
        options,
        Box::new(|cc| {
            let settings = cc
                .storage
                .and_then(|s| eframe::get_value(s, SETTINGS_KEY))
                .unwrap_or_default();
            Ok(Box::new(EframeApp {
                workbench: Workbench::with(settings, Box::new(RfdDialogs)),
            }))
        }),
    )
}
