//! Session files in the workbench: what *Save session* writes from the workbench's
//! state, and the dialog *Open session* shows when an input moved or changed, where
//! each can be re-pointed before the session opens.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::live_trial::{LiveTrial, Source};
use crate::palette;
use crate::settings::{AngleUnit, PlanView, UiSettings, View};
use boresight_io::user_files::input_hash::KnownHashes;
use boresight_io::user_files::session::{
    InputState, SessionFile, SessionInput, SessionParts, session_folder,
};

/// How many sessions the *Recent* menu keeps.
pub(crate) const RECENT_SESSIONS: usize = 8;

/// The part of the view a session keeps: where the engineer was looking.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub(crate) struct SessionView {
    pub view: View,
    pub angle_unit: AngleUnit,
    pub target_filter: Option<String>,
    pub focus_sensor: Option<String>,
    pub track_parameter: usize,
    pub plan_view: PlanView,
}

/// What a session file of the workbench's state is made of: the loaded trial's files,
/// the settings, the profiles, renames, limits and date it loaded with, and the view.
///
/// # Errors
/// No trial from files is loaded (the demo has none).
pub(crate) fn session_parts(settings: &UiSettings, trial: &LiveTrial) -> Result<SessionParts, String> {
    let Some(loaded) = trial.loaded.as_ref().filter(|l| !l.is_demo) else {
        return Err("no trial from files is loaded: a session refers to its input files".into());
    };
    let rename = settings.load.rename.trim();
    let view = SessionView {
        view: settings.view,
        angle_unit: settings.angle_unit,
        target_filter: settings.target_filter.clone(),
        focus_sensor: settings.focus_sensor.clone(),
        track_parameter: settings.track_parameter,
        plan_view: settings.plan_view,
    };
    Ok(SessionParts {
        inputs: loaded
            .sources
            .iter()
            .filter_map(Source::path)
            .map(Path::to_path_buf)
            .collect(),
        settings: settings.analysis(),
        method: settings.method,
        profiles: trial.profiles.clone(),
        renames: (!rename.is_empty()).then(|| PathBuf::from(rename)),
        limits: trial.limits.as_ref().map(|limits| PathBuf::from(&limits.file)),
        date: trial.date,
        view: serde_json::to_value(view).unwrap_or_default(),
    })
}

/// One input of a session being opened: where it is now, what became of it, and the
/// path typed to re-point it.
#[derive(Debug, Clone)]
pub struct PendingInput {
    pub saved_as: String,
    pub state: InputState,
    pub path: String,
}

/// A session read but not opened yet, because an input moved or changed.
#[derive(Debug, Clone)]
pub struct OpeningSession {
    pub path: PathBuf,
    pub file: SessionFile,
    pub inputs: Vec<PendingInput>,
    /// The renames file, when the session has one.
    pub renames: Option<PendingInput>,
    /// The limits file, when the session has one (used once the files load, if unchanged).
    pub limits: Option<PendingInput>,
}

impl OpeningSession {
    /// Resolves the session's inputs against its folder, reading each for its hash
    /// unless `known` has it; `hashed` is told how many of how many files are done.
    #[must_use]
    pub fn of(
        path: PathBuf,
        file: SessionFile,
        known: &KnownHashes,
        mut hashed: impl FnMut(usize, usize),
    ) -> Self {
        let folder = session_folder(&path);
        let total =
            file.inputs.len() + usize::from(file.renames.is_some()) + usize::from(file.limits.is_some());
        let mut done = 0;
        let mut pending = |input: &SessionInput| {
            let resolved = input.resolve(&folder, known);
            done += 1;
            hashed(done, total);
            PendingInput {
                saved_as: input.path.clone(),
                state: resolved.state,
                path: resolved.path.display().to_string(),
            }
        };
        OpeningSession {
            inputs: file.inputs.iter().map(&mut pending).collect(),
            renames: file.renames.as_ref().map(&mut pending),
            limits: file.limits.as_ref().map(&mut pending),
            path,
            file,
        }
    }

    /// Every input is where it was, as it was: the session can open without asking.
    #[must_use]
    pub fn intact(&self) -> bool {
        self.inputs
            .iter()
            .chain(&self.renames)
            .all(|i| i.state == InputState::Same)
    }

    /// The files to load, as now pointed to.
    #[must_use]
    pub fn files(&self) -> Vec<PathBuf> {
        self.inputs.iter().map(|i| PathBuf::from(i.path.trim())).collect()
    }
}

/// Puts the session's settings and view into the workbench's settings.
pub(crate) fn apply_settings(opening: &OpeningSession, settings: &mut UiSettings) {
    settings.choice.take(&opening.file.settings);
    settings.method = opening.file.method;
    settings.import_profiles.clone_from(&opening.file.profiles);
    settings.load.date = opening
        .file
        .date
        .map(|days| {
            let text = boresight_core::clock::epoch_text(days * 86_400);
            text.get(..10).unwrap_or(&text).to_owned()
        })
        .unwrap_or_default();
    settings.load.rename = opening
        .renames
        .as_ref()
        .map(|r| r.path.trim().to_owned())
        .unwrap_or_default();
    // A view saved by a later Boresight may not read: the settings still apply.
    if let Ok(view) = serde_json::from_value::<SessionView>(opening.file.view.clone()) {
        settings.view = view.view;
        settings.angle_unit = view.angle_unit;
        settings.target_filter = view.target_filter;
        settings.focus_sensor = view.focus_sensor;
        settings.track_parameter = view.track_parameter;
        settings.plan_view = view.plan_view;
    }
}

/// Puts `path` first in the recent sessions, without repeats.
pub(crate) fn remember(recent: &mut Vec<String>, path: &Path) {
    let text = std::path::absolute(path)
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string();
    recent.retain(|p| *p != text);
    recent.insert(0, text);
    recent.truncate(RECENT_SESSIONS);
}

/// What the user chose in the dialog.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum OpeningAction {
    Open,
    Cancel,
}

/// The dialog of a session whose inputs moved or changed: each input with what became
/// of it and its path, which can be edited to re-point it.
pub(crate) fn opening_ui(ctx: &egui::Context, opening: &mut OpeningSession) -> Option<OpeningAction> {
    let mut action = None;
    egui::Window::new("Open session")
        .collapsible(false)
        .default_width(700.0)
        .show(ctx, |ui| {
            ui.label(format!(
                "{}: some inputs are not as the session saved them. Type where each is now, or open the session with them as they are.",
                opening.path.display()
            ));
            egui::Grid::new("session-inputs").striped(true).show(ui, |ui| {
                for (i, input) in opening.inputs.iter_mut().chain(opening.renames.as_mut()).enumerate() {
                    let state = match input.state {
                        InputState::Same => ui.label("as saved"),
                        InputState::Missing => ui.colored_label(palette::ERROR, "missing"),
                        InputState::Changed => ui
                            .colored_label(palette::WARNING, "changed")
                            .on_hover_text("Its SHA-256 differs from the one saved: the results may differ"),
                    };
                    ui.label(&input.saved_as);
                    ui.add(egui::TextEdit::singleline(&mut input.path).desired_width(380.0).id_salt(("session-input", i)))
                        .labelled_by(state.id);
                    ui.end_row();
                }
            });
            ui.horizontal(|ui| {
                if ui.button("Open with these files").clicked() {
                    action = Some(OpeningAction::Open);
                }
                if ui.button("Cancel").clicked() {
                    action = Some(OpeningAction::Cancel);
                }
            });
        });
    action
}
