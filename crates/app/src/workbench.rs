//! The workbench's state and its frame: the side panel, the status bar and the central
//! view are drawn, then the actions they pushed are carried out, then the analysis for
//! the settings now shown is started or collected.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use crate::action::Action;
use crate::controls::{self, SpanForm};
use crate::dialogs::{FileDialogs, RfdDialogs};
use crate::history::History;
use crate::live_trial::{LiveTrial, LoadEnd};
use crate::palette;
use crate::pending_dialog::PendingDialog;
use crate::saving::Saving;
use crate::screenshots::Screenshots;
use crate::session_dialog::OpeningSession;
use crate::session_jobs::SessionFiles;
use crate::settings::{UiSettings, View};
use crate::views::ViewCaches;
use crate::views::import::{self, ImportDialog};
use crate::{save_prompt, session_dialog, window_pick};

/// The message at the bottom of the window: what the last action did or why it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct StatusMessage {
    pub text: String,
    pub is_error: bool,
}

/// The whole application state.
pub struct Workbench {
    pub settings: UiSettings,
    /// The loaded trial and everything computed from it.
    pub trial: LiveTrial,
    pub status: Option<StatusMessage>,
    pub typed_paths: String,
    /// Undo and redo of window edits and analysis settings.
    pub history: History,
    /// Open while a file with an unknown header waits for a mapping.
    pub import: Option<ImportDialog>,
    /// A session whose inputs moved or changed, waiting in its dialog.
    pub opening: Option<OpeningSession>,
    /// Exports, the save prompt and what a save dialog is choosing a path for.
    pub saving: Saving,
    /// What the views keep between frames (their points, the track plot's transform).
    pub views: ViewCaches,
    /// The session file in use, and session saves and opens under way.
    pub(crate) sessions: SessionFiles,
    pub(crate) shots: Screenshots,
    pub(crate) span_form: SpanForm,
    pub(crate) dialogs: Box<dyn FileDialogs>,
    pub(crate) pending_dialog: Option<PendingDialog>,
    /// CPU time of the last frame and the slowest one, ms (shown in the status bar).
    frame_ms: (f64, f64),
}

impl Workbench {
    /// True while the current view's points are still being gathered off the UI
    /// thread (it shows a spinner meanwhile).
    #[must_use]
    pub fn preparing_view(&self) -> bool {
        self.views.preparing(self.settings.view)
    }

    /// Nothing is under way: no load, analysis, export, dialog, session file, screenshot
    /// or view data pending.
    #[must_use]
    pub fn idle(&self) -> bool {
        self.saving.export.is_none()
            && !self.trial.busy()
            && !self.preparing_view()
            && self.pending_dialog.is_none()
            && !self.shots.busy()
            && !self.sessions.busy()
    }

    /// The workbench on the built-in simulated ship trial.
    #[must_use]
    pub fn demo() -> Self {
        Self::with(UiSettings::default(), Box::new(RfdDialogs))
    }

    /// A workbench with given settings and dialogs (tests inject both).
    #[must_use]
    pub fn with(settings: UiSettings, dialogs: Box<dyn FileDialogs>) -> Self {
        let mut workbench = Workbench {
            settings,
            trial: LiveTrial::demo(),
            status: None,
            typed_paths: String::new(),
            history: History::default(),
            import: None,
            opening: None,
            saving: Saving::default(),
            views: ViewCaches::default(),
            sessions: SessionFiles::default(),
            shots: Screenshots::default(),
            span_form: SpanForm::default(),
            dialogs,
            pending_dialog: None,
            frame_ms: (0.0, 0.0),
        };
        workbench.refresh();
        workbench
    }

    /// Starts or collects the analysis for the current settings.
    pub fn refresh(&mut self) {
        self.trial.poll();
        self.collect_load();
        if let Some(loaded) = &self.trial.loaded {
            let trial = &loaded.corrected.trial;
            // A remembered reference or target that this trial lacks falls back to the default.
            if self
                .settings
                .choice
                .reference
                .as_deref()
                .is_some_and(|r| !trial.sensors().contains(&r))
            {
                self.settings.choice.reference = None;
            }
            if self
                .settings
                .target_filter
                .as_deref()
                .is_some_and(|t| !trial.targets().contains(&t))
            {
                self.settings.target_filter = None;
            }
        }
        self.trial.ensure_analysis(&self.settings.analysis());
    }

    /// Says how a load ended, once, whether it ran inline or in the background.
    fn collect_load(&mut self) {
        let kept = if self.trial.loaded.is_some() {
            " The trial already loaded stays."
        } else {
            ""
        };
        match self.trial.take_load_outcome() {
            Some(LoadEnd::Loaded { files, new_trial }) => {
                if new_trial {
                    self.start_new_trial();
                }
                self.finish_opening_session();
                self.notify(format!("Loaded {files} file(s)."), false);
            }
            Some(LoadEnd::Failed(error)) => {
                self.restore_before_session();
                self.notify(format!("Load failed: {error}.{kept}"), true);
            }
            Some(LoadEnd::Cancelled) => {
                self.restore_before_session();
                self.notify(format!("Loading cancelled.{kept}"), false);
            }
            None => {}
        }
    }

    /// The manual span behind the selected window: the report numbers manual windows
    /// in the side panel's order (target, then start), which the list keeps.
    pub(crate) fn selected_manual_span(&self) -> Option<usize> {
        if !self.settings.choice.manual_windows {
            return None;
        }
        let number = self.settings.selected_window?;
        (1..=self.settings.choice.manual_spans.len())
            .contains(&number)
            .then(|| number - 1)
    }

    /// Manual spans listed as the analysis numbers their windows (target, then time),
    /// so "window 2" on the plot is the second line in the side panel.
    fn keep_spans_in_window_order(&mut self) {
        let spans = &mut self.settings.choice.manual_spans;
        let in_order = spans
            .windows(2)
            .all(|pair| window_pick::span_order(&pair[0], &pair[1]).is_le());
        if !in_order {
            spans.sort_by(window_pick::span_order);
            self.settings.selected_window = None;
        }
    }

    /// Keyboard shortcuts, unless a text field has the keyboard (it has its own undo).
    fn shortcuts(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let redo = KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
        let redo_y = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
        let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
        ctx.input_mut(|i| {
            // The longer shortcut first: Ctrl+Z would also match Ctrl+Shift+Z.
            if i.consume_shortcut(&redo) || i.consume_shortcut(&redo_y) {
                actions.push(Action::Redo);
            } else if i.consume_shortcut(&undo) {
                actions.push(Action::Undo);
            }
            if i.key_pressed(Key::Delete) && self.selected_manual_span().is_some() {
                actions.push(Action::DeleteSelectedWindow);
            }
        });
    }

    /// Forgets what belonged to the trial before: its manual windows, the selected
    /// window, the target filter, the edit history and every view's cached points.
    /// The reference stays only if the new trial has it (see [`Workbench::refresh`]).
    pub(crate) fn start_new_trial(&mut self) {
        self.settings.choice.manual_spans.clear();
        self.settings.choice.manual_windows = false;
        self.settings.selected_window = None;
        self.settings.target_filter = None;
        self.settings.focus_sensor = None;
        self.span_form = SpanForm::default();
        self.views = ViewCaches::default();
        self.history = History::default();
        self.sessions.forget_current();
    }

    pub(crate) fn notify(&mut self, text: impl Into<String>, is_error: bool) {
        self.status = Some(StatusMessage {
            text: text.into(),
            is_error,
        });
    }

    fn typed_path_list(&self) -> Vec<PathBuf> {
        self.typed_paths
            .split(';')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(PathBuf::from)
            .collect()
    }

    /// Carries out one action.
    pub fn apply(&mut self, action: &Action) {
        match *action {
            Action::OpenDialog => self.pick_files_to_open(),
            Action::OpenTypedPaths => {
                let paths = self.typed_path_list();
                if paths.is_empty() {
                    self.notify("Type one or more paths (separated by ;) first.", true);
                } else {
                    self.open_paths(paths);
                }
            }
            Action::PickRenames => self.pick_one_file(crate::pending_dialog::OneFile::Renames),
            Action::PickLimits => self.pick_one_file(crate::pending_dialog::OneFile::Limits),
            Action::Reload => {
                if self.apply_load_fields() {
                    self.trial.reload();
                    self.refresh();
                }
            }
            Action::LoadDemo => self.trial.load_demo(),
            Action::ClearTrial => {
                self.trial.clear();
                self.start_new_trial();
                self.notify("Trial cleared.", false);
            }
            Action::ExportTable(kind) => self.start_save(crate::action::SaveTarget::Table(kind)),
            Action::ExportReport => self.start_save(crate::action::SaveTarget::Report),
            Action::ExportSvg => self.start_svg_save(),
            Action::Screenshot(kind) => self.start_save(crate::action::SaveTarget::Png(kind)),
            Action::SaveSession => self.start_save(crate::action::SaveTarget::Session),
            Action::OpenSessionDialog => match self.typed_path_list().into_iter().next() {
                Some(path) => self.open_session(&path),
                None => self.pick_session_to_open(),
            },
            Action::OpenRecentSession(i) => {
                if let Some(path) = self.settings.recent_sessions.get(i).cloned() {
                    self.open_session(std::path::Path::new(&path));
                }
            }
            Action::Undo => {
                if !self.history.undo(&mut self.settings) {
                    self.notify("Nothing to undo.", false);
                }
            }
            Action::Redo => {
                if !self.history.redo(&mut self.settings) {
                    self.notify("Nothing to redo.", false);
                }
            }
            Action::DeleteSelectedWindow => {
                if let Some(i) = self.selected_manual_span() {
                    self.settings.choice.manual_spans.remove(i);
                    self.settings.selected_window = None;
                }
            }
            Action::CopyResultsTable => self.copy_results_table(),
        }
    }

    /// The leading method's results table on the clipboard, as tab-separated text.
    fn copy_results_table(&mut self) {
        let (Some(report), Some(ctx)) = (self.trial.report.clone(), self.trial.waker().cloned()) else {
            return;
        };
        ctx.copy_text(crate::views::results::table_as_tsv(
            &report,
            self.settings.method,
            self.settings.angle_unit,
        ));
        self.notify("Results table copied as tab-separated text.", false);
    }

    /// Reads a limits file; a damaged one is reported and the limits in use stay.
    pub fn use_limits(&mut self, path: &std::path::Path) {
        match boresight_io::user_files::limits::read_limits(path) {
            Ok(limits) => {
                let message = format!("Tolerances from {}.", limits.file);
                self.trial.limits = Some(std::sync::Arc::new(limits));
                self.notify(message, false);
            }
            Err(e) => self.notify(format!("Limits not read: {e}"), true),
        }
    }

    /// Opens paths the same way the dialog's answer does.
    pub fn open_paths(&mut self, paths: Vec<PathBuf>) {
        self.trial.profiles.clone_from(&self.settings.import_profiles);
        if !self.apply_load_fields() {
            return;
        }
        self.trial.open_files(paths);
        self.refresh();
    }

    /// Checks the side panel's date and rename file and hands them to the trial for
    /// the next load; a bad one is reported and nothing loads.
    pub(crate) fn apply_load_fields(&mut self) -> bool {
        let fields = &self.settings.load;
        let date = match fields.date.trim() {
            "" => None,
            text => match boresight_core::clock::parse_date_days(text) {
                Ok(days) => Some(days),
                Err(e) => {
                    self.notify(format!("Date: {e}"), true);
                    return false;
                }
            },
        };
        let renames = match fields.rename.trim() {
            "" => None,
            path => match boresight_io::load::rename::Renames::from_path(std::path::Path::new(path)) {
                Ok(renames) => Some(renames),
                Err(e) => {
                    self.notify(format!("Renames: {e}"), true);
                    return false;
                }
            },
        };
        self.trial.date = date;
        self.trial.renames = renames;
        true
    }

    /// Carries out what the import dialog asked for.
    fn apply_import(&mut self, action: import::ImportAction) {
        use import::ImportAction;
        match action {
            ImportAction::Cancel => self.import = None,
            ImportAction::Save(profile) => {
                self.saving.profile_to_save = Some(profile);
                self.start_save(crate::action::SaveTarget::Profile);
            }
            ImportAction::Apply(profile) => {
                let Some(dialog) = self.import.take() else {
                    return;
                };
                // A profile of the same name is replaced: the newest mapping wins.
                self.settings.import_profiles.retain(|p| p.name != profile.name);
                self.settings.import_profiles.push(profile);
                // The files opened with it load too: the whole Open asked for them.
                let asked = self
                    .trial
                    .last_sources()
                    .iter()
                    .any(|s| matches!(s, crate::live_trial::Source::File(p) if *p == dialog.path));
                self.trial.profiles.clone_from(&self.settings.import_profiles);
                if !asked {
                    self.open_paths(vec![dialog.path]);
                } else if self.apply_load_fields() {
                    self.trial.reload();
                    self.refresh();
                }
            }
        }
    }

    /// Draws the whole window and carries out what the user asked for.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let started = Instant::now();
        let ctx = ui.ctx().clone();
        self.trial.set_waker(&ctx);
        self.poll_dialog();
        self.poll_export();
        self.poll_session_jobs();
        self.handle_screenshots(&ctx);
        self.handle_dropped_files(&ctx);
        let mut actions = Vec::new();
        self.shortcuts(&ctx, &mut actions);
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.side_panel_ui(ui, &mut actions));
            });
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        egui::CentralPanel::default().show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                for view in View::ALL {
                    ui.selectable_value(&mut self.settings.view, view, view.label());
                }
            });
            ui.separator();
            self.views.view_rect = Some(ui.available_rect_before_wrap());
            self.view_ui(ui, &mut actions);
        });
        for action in &actions {
            self.apply(action);
        }
        self.modal_dialogs_ui(&ctx);
        self.keep_spans_in_window_order();
        if !ctx.input(|i| i.pointer.any_down()) {
            self.history.record(&self.settings);
        }
        self.refresh();
        let elapsed = started.elapsed().as_secs_f64() * 1000.0;
        self.frame_ms = (elapsed, self.frame_ms.1.max(elapsed));
        // Jobs on threads wake the UI when they end; a progress bar or spinner still
        // needs frames to move, and dialogs are polled.
        if !self.idle() {
            ctx.request_repaint_after(Duration::from_millis(50));
        }
    }

    fn side_panel_ui(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading("Boresight");
        controls::files_ui(ui, &mut self.typed_paths, &mut self.settings, actions);
        if let Some(progress) = self.trial.load_progress() {
            ui.horizontal(|ui| {
                let cancelling = self.trial.cancelling();
                let text = if cancelling { "cancelling…" } else { "loading…" };
                if ui
                    .add_enabled(!cancelling, egui::Button::new("Cancel"))
                    .on_hover_text("Stop this load; the trial already loaded stays")
                    .clicked()
                {
                    self.trial.cancel_load();
                }
                ui.add(egui::ProgressBar::new(progress).text(text).animate(true));
            });
        }
        ui.separator();
        controls::trial_ui(ui, &self.trial);
        ui.separator();
        controls::analysis_ui(
            ui,
            &self.trial,
            &mut self.settings,
            &mut self.span_form,
            &self.history,
            actions,
        );
    }

    /// The windows over the views: the import dialog, the save prompt and the dialog
    /// of a session whose inputs moved.
    fn modal_dialogs_ui(&mut self, ctx: &egui::Context) {
        if let Some(path) = self.trial.unknown_header.take() {
            self.import = ImportDialog::open(path);
        }
        if let Some(dialog) = &mut self.import
            && let Some(action) = import::import_ui(ctx, dialog)
        {
            self.apply_import(action);
        }
        if let Some(prompt) = &mut self.saving.prompt
            && let Some(answer) = save_prompt::prompt_ui(ctx, prompt)
        {
            let target = prompt.target;
            match answer {
                save_prompt::Answer::Save(path) => self.choose_save_path(target, path, false),
                save_prompt::Answer::Replace(path) => self.choose_save_path(target, path, true),
                save_prompt::Answer::Cancel => self.saving.prompt = None,
            }
        }
        if let Some(opening) = &mut self.opening
            && let Some(action) = session_dialog::opening_ui(ctx, opening)
            && let Some(opening) = self.opening.take()
            && action == session_dialog::OpeningAction::Open
        {
            self.open_opening(&opening);
        }
    }

    fn status_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            if let Some(job) = &self.saving.export {
                ui.spinner();
                ui.label(job.status());
            }
            if let Some(status) = self.sessions.status() {
                ui.spinner();
                ui.label(status);
            }
            if self.shots.busy() {
                ui.spinner();
                ui.label("writing the screenshot…");
            }
            if self.trial.analysing() {
                ui.spinner();
                ui.label("analysing…");
            }
            if self.awaiting_manual_window() {
                ui.colored_label(palette::WARNING, controls::NO_MANUAL_WINDOW_YET);
            } else if let Some(error) = &self.trial.analysis_error {
                ui.colored_label(palette::ERROR, format!("Analysis error: {error}"));
            }
            if let Some(status) = &self.status {
                let colour = if status.is_error {
                    palette::ERROR
                } else {
                    ui.visuals().text_color()
                };
                ui.colored_label(colour, &status.text);
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.weak(format!(
                    "frame {:.1} ms (slowest {:.0} ms)",
                    self.frame_ms.0, self.frame_ms.1
                ))
                .on_hover_text("Time the last frame took to build, and the slowest frame so far");
            });
        });
    }

    /// Manual windows asked for and none picked yet: nothing to analyse, and the last
    /// report (of other windows) is not shown as if it were this one's.
    pub(crate) fn awaiting_manual_window(&self) -> bool {
        self.settings.choice.manual_windows && self.settings.choice.manual_spans.is_empty()
    }

    fn handle_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if !dropped.is_empty() {
            self.open_paths(dropped);
        }
    }
}
