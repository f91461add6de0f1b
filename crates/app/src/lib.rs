//! The workbench window: a side panel of controls and tabbed views over one trial.
//! Drawing code returns [`Action`]s; the workbench carries them out afterwards.

pub mod controls;
pub mod decimate;
pub mod density;
pub mod dialogs;
pub mod error_view;
pub mod export_job;
pub mod history;
pub mod import_view;
pub mod job;
mod long_list;
pub mod palette;
pub mod plots;
pub mod results_view;
pub mod save_prompt;
pub mod session;
pub mod session_dialog;
pub mod settings;
pub mod sweep;
pub mod window_pick;

use std::path::PathBuf;
use std::sync::mpsc::Receiver;

use image::ImageEncoder as _;
use std::time::{Duration, Instant};

use controls::{Action, ExportKind, ShotKind, SpanForm};
use dialogs::{FileDialogs, RfdDialogs};
use session::{LoadEnd, Session};
use settings::{PlanView, UiSettings, View};

use boresight_io::output::input_guard::InputGuard;
use boresight_io::output::write_atomically;
use boresight_io::report::plots::PlotKind;

pub use session::DEMO_SEED;

/// A dialog answer this quick means no dialog was shown (no desktop portal).
const NO_DIALOG_WITHIN: Duration = Duration::from_millis(400);

enum PendingDialog {
    Open(Receiver<Option<Vec<PathBuf>>>, Instant),
    /// A rename or limits file (the first path picked).
    OneFile(Receiver<Option<Vec<PathBuf>>>, Instant, OneFile),
    Save(Receiver<Option<PathBuf>>, Instant, SaveTarget),
    Session(Receiver<Option<PathBuf>>, Instant),
}

/// What a single picked file is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum OneFile {
    Renames,
    Limits,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SaveTarget {
    Csv(ExportKind),
    Png(ShotKind),
    /// A sensor's plots as SVG.
    Svg(PlotKind),
    /// An import profile the import dialog made.
    Profile,
    /// A session file of the workbench's state.
    Session,
}

impl SaveTarget {
    /// The file name a save suggests, and its extension.
    fn default_name(self) -> (&'static str, &'static str) {
        match self {
            SaveTarget::Profile => ("profile.json", "json"),
            SaveTarget::Session => ("trial.boresight.json", "json"),
            SaveTarget::Csv(ExportKind::Report) => (ExportKind::Report.default_name(), "html"),
            SaveTarget::Csv(kind) => (kind.default_name(), "csv"),
            SaveTarget::Png(ShotKind::Window) => ("boresight.png", "png"),
            SaveTarget::Png(ShotKind::Plot) => ("plot.png", "png"),
            SaveTarget::Svg(PlotKind::Residuals) => ("residuals.svg", "svg"),
            SaveTarget::Svg(PlotKind::Histograms) => ("histograms.svg", "svg"),
        }
    }

    /// What is saved, for the prompt's title.
    fn what(self) -> &'static str {
        match self {
            SaveTarget::Profile => "the import profile",
            SaveTarget::Session => "the session",
            SaveTarget::Csv(ExportKind::Results) => "the results table",
            SaveTarget::Csv(ExportKind::Residuals) => "the residuals",
            SaveTarget::Csv(ExportKind::Fit) => "the reference fit",
            SaveTarget::Csv(ExportKind::Report) => "the trial report",
            SaveTarget::Png(ShotKind::Window) => "a screenshot of the window",
            SaveTarget::Png(ShotKind::Plot) => "a screenshot of the view",
            SaveTarget::Svg(PlotKind::Residuals) => "the residual plots (SVG)",
            SaveTarget::Svg(PlotKind::Histograms) => "the histograms (SVG)",
        }
    }
}

/// A message at the bottom of the window.
#[derive(Debug, Clone, PartialEq)]
pub struct Notice {
    pub text: String,
    pub is_error: bool,
}

/// The whole application state.
pub struct Workbench {
    pub settings: UiSettings,
    pub session: Session,
    pub notice: Option<Notice>,
    pub typed_paths: String,
    span_form: SpanForm,
    dialogs: Box<dyn FileDialogs>,
    pending_dialog: Option<PendingDialog>,
    track_points: plots::TrackCache,
    residual_points: plots::ViewCache<plots::ViewKey, plots::ResidualPoints>,
    histogram_data: plots::ViewCache<plots::ViewKey, plots::HistogramData>,
    ks_data: plots::ViewCache<(String, Option<String>), plots::KsData>,
    plan_points: Option<plots::PlanPoints>,
    /// Open while a file with an unknown header waits for a mapping.
    pub import: Option<import_view::ImportDialog>,
    /// The name of the session last saved or opened (Parquet exports carry it).
    pub session_name: Option<String>,
    /// A session whose inputs moved or changed, waiting in its dialog.
    pub opening: Option<session_dialog::OpeningSession>,
    /// A session whose files are loading, and the settings to give back if they fail.
    opening_load: Option<(session_dialog::OpeningSession, UiSettings)>,
    /// An export being written (a report takes seconds at a million rows).
    pub export: Option<export_job::ExportJob>,
    /// Where the track plot was last drawn: screen points to (time, value).
    pub track_transform: Option<egui_plot::PlotTransform>,
    /// Undo and redo of window edits and analysis settings.
    pub history: history::History,
    /// A save waiting for a typed path or for the word to replace a file.
    pub save_prompt: Option<save_prompt::SavePrompt<SaveTarget>>,
    /// The session file last saved or opened (no export may replace it).
    session_file: Option<PathBuf>,
    /// The profile a save dialog is choosing a path for.
    profile_to_save: Option<boresight_io::load::profile::ImportProfile>,
    /// Where the current view was drawn, for plot screenshots (points).
    view_rect: Option<egui::Rect>,
    pending_shot: Option<(PathBuf, ShotKind)>,
    shot_in_flight: Option<(Receiver<std::sync::Arc<egui::ColorImage>>, PathBuf, ShotKind)>,
    /// CPU time of the last frame and the slowest one, ms (shown in the status bar).
    frame_ms: (f64, f64),
}

impl Workbench {
    /// True while the current view's points are still being gathered off the UI
    /// thread (it shows a spinner meanwhile).
    #[must_use]
    pub fn preparing_view(&self) -> bool {
        match self.settings.view {
            View::Residuals => self.residual_points.is_building(),
            View::Histograms => self.histogram_data.is_building(),
            View::KsTest => self.ks_data.is_building(),
            View::Tracks => self.track_points.is_building(),
            _ => false,
        }
    }

    /// Nothing is under way: no load, analysis, export, dialog or view data pending.
    #[must_use]
    pub fn idle(&self) -> bool {
        self.export.is_none()
            && !self.session.busy()
            && !self.preparing_view()
            && self.pending_dialog.is_none()
            && self.shot_in_flight.is_none()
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
            session: Session::demo(),
            notice: None,
            typed_paths: String::new(),
            span_form: SpanForm::default(),
            dialogs,
            pending_dialog: None,
            track_points: plots::TrackCache::default(),
            residual_points: plots::ViewCache::default(),
            histogram_data: plots::ViewCache::default(),
            ks_data: plots::ViewCache::default(),
            plan_points: None,
            import: None,
            opening: None,
            session_name: None,
            profile_to_save: None,
            save_prompt: None,
            session_file: None,
            opening_load: None,
            history: history::History::default(),
            track_transform: None,
            export: None,
            view_rect: None,
            pending_shot: None,
            shot_in_flight: None,
            frame_ms: (0.0, 0.0),
        };
        workbench.refresh();
        workbench
    }

    /// Starts or collects the analysis for the current settings.
    pub fn refresh(&mut self) {
        self.session.poll();
        // Inline and background loads report the same way, once.
        let kept = if self.session.loaded.is_some() {
            " The trial already loaded stays."
        } else {
            ""
        };
        match self.session.take_load_outcome() {
            Some(LoadEnd::Loaded { files, new_trial }) => {
                if new_trial {
                    self.start_new_trial();
                }
                if let Some((opening, _)) = self.opening_load.take() {
                    session_dialog::apply_settings(&opening, &mut self.settings);
                    self.use_session_limits(&opening);
                    self.session_name = Some(boresight_io::user_files::session::session_name(&opening.path));
                    self.session_file = Some(opening.path);
                }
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
        if let Some(loaded) = &self.session.loaded {
            let sensors = loaded.corrected.trial.sensors();
            // A remembered reference that this trial lacks falls back to the default.
            if self
                .settings
                .reference
                .as_deref()
                .is_some_and(|r| !sensors.contains(&r))
            {
                self.settings.reference = None;
            }
            if self
                .settings
                .target_filter
                .as_deref()
                .is_some_and(|t| !loaded.corrected.trial.targets().contains(&t))
            {
                self.settings.target_filter = None;
            }
        }
        self.session.ensure_analysis(&self.settings.analysis());
    }

    /// The manual span behind the selected window: the report numbers manual windows
    /// in the side panel's order (target, then start), which the list keeps.
    fn selected_manual_span(&self) -> Option<usize> {
        if !self.settings.manual_windows {
            return None;
        }
        let number = self.settings.selected_window?;
        (1..=self.settings.manual_spans.len())
            .contains(&number)
            .then(|| number - 1)
    }

    /// Manual spans listed as the analysis numbers their windows (target, then time),
    /// so "window 2" on the plot is the second line in the side panel.
    fn keep_spans_in_window_order(&mut self) {
        let spans = &mut self.settings.manual_spans;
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
    fn start_new_trial(&mut self) {
        self.settings.manual_spans.clear();
        self.settings.manual_windows = false;
        self.settings.selected_window = None;
        self.settings.target_filter = None;
        self.settings.focus_sensor = None;
        self.span_form = SpanForm::default();
        self.track_points = plots::TrackCache::default();
        self.plan_points = None;
        self.residual_points = plots::ViewCache::default();
        self.histogram_data = plots::ViewCache::default();
        self.ks_data = plots::ViewCache::default();
        self.history = history::History::default();
        self.session_name = None;
        self.session_file = None;
    }

    /// A session whose files failed to load gives back the settings it replaced.
    fn restore_before_session(&mut self) {
        if let Some((_, before)) = self.opening_load.take() {
            self.settings = before;
        }
    }

    fn notify(&mut self, text: impl Into<String>, is_error: bool) {
        self.notice = Some(Notice {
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
            Action::OpenDialog => {
                self.pending_dialog =
                    Some(PendingDialog::Open(self.dialogs.pick_csv_files(), Instant::now()));
            }
            Action::OpenTypedPaths => {
                let paths = self.typed_path_list();
                if paths.is_empty() {
                    self.notify("Type one or more paths (separated by ;) first.", true);
                } else {
                    self.open_paths(paths);
                }
            }
            Action::PickRenames | Action::PickLimits => {
                let purpose = if matches!(action, Action::PickRenames) {
                    OneFile::Renames
                } else {
                    OneFile::Limits
                };
                self.pending_dialog = Some(PendingDialog::OneFile(
                    self.dialogs.pick_csv_files(),
                    Instant::now(),
                    purpose,
                ));
            }
            Action::Reload => {
                if self.apply_load_fields() {
                    self.session.reload();
                    self.refresh();
                }
            }
            Action::LoadDemo => self.session.load_demo(),
            Action::ClearTrial => {
                self.session.clear();
                self.start_new_trial();
                self.notify("Trial cleared.", false);
            }
            Action::Export(kind) => self.start_save(SaveTarget::Csv(kind)),
            Action::ExportSvg => {
                let kind = if self.settings.view == View::Histograms {
                    PlotKind::Histograms
                } else {
                    PlotKind::Residuals
                };
                self.start_save(SaveTarget::Svg(kind));
            }
            Action::Screenshot(kind) => self.start_save(SaveTarget::Png(kind)),
            Action::SaveSession => self.start_save(SaveTarget::Session),
            Action::OpenSessionDialog => match self.typed_path_list().into_iter().next() {
                Some(path) => self.open_session(&path),
                None => {
                    self.pending_dialog = Some(PendingDialog::Session(
                        self.dialogs.pick_session_file(),
                        Instant::now(),
                    ));
                }
            },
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
                    self.settings.manual_spans.remove(i);
                    self.settings.selected_window = None;
                }
            }
            Action::OpenRecentSession(i) => {
                if let Some(path) = self.settings.recent_sessions.get(i).cloned() {
                    self.open_session(std::path::Path::new(&path));
                }
            }
        }
    }

    /// Reads a session file and opens it, or shows its dialog when an input moved or
    /// changed. A damaged file is reported and nothing changes.
    pub fn open_session(&mut self, path: &std::path::Path) {
        match boresight_io::user_files::session::SessionFile::read(path) {
            Ok(file) => {
                let opening = session_dialog::OpeningSession::of(path.to_path_buf(), file);
                if opening.intact() {
                    self.open_opening(&opening);
                } else {
                    self.opening = Some(opening);
                }
            }
            Err(e) => self.notify(format!("Could not open the session: {e}"), true),
        }
    }

    /// Takes on the session's settings and loads its files in place of the trial's.
    /// The session's settings are applied when its files have loaded (a new trial
    /// starts clean, then takes the session's windows and view); a failed load gives
    /// back the settings as they were.
    fn open_opening(&mut self, opening: &session_dialog::OpeningSession) {
        let before = self.settings.clone();
        session_dialog::apply_settings(opening, &mut self.settings);
        session_dialog::remember(&mut self.settings.recent_sessions, &opening.path);
        self.session.profiles.clone_from(&self.settings.import_profiles);
        if self.apply_load_fields() {
            let mut kept = before;
            kept.recent_sessions.clone_from(&self.settings.recent_sessions);
            self.opening_load = Some((opening.clone(), kept));
            self.session.open_exactly(opening.files());
            self.refresh();
        } else {
            self.settings = before;
        }
    }

    fn start_save(&mut self, target: SaveTarget) {
        if self.export.is_some() && matches!(target, SaveTarget::Csv(_) | SaveTarget::Svg(_)) {
            self.notify("An export is being written; wait for it to finish.", true);
            return;
        }
        if self.session.report.is_none()
            && matches!(
                target,
                SaveTarget::Csv(_) | SaveTarget::Svg(_) | SaveTarget::Session
            )
        {
            self.notify("Nothing to export: no analysis results yet.", true);
            return;
        }
        let (name, extension) = target.default_name();
        self.pending_dialog = Some(PendingDialog::Save(
            self.dialogs.pick_save_path(name, extension),
            Instant::now(),
            target,
        ));
    }

    /// What the trial report of `report` is made from, gathered on the UI thread (all
    /// shared, nothing copied) so that the sweep, the drawing and the writing can run
    /// on a thread: at a million rows they take seconds.
    fn report_work(&self, report: &std::sync::Arc<boresight_core::Report>) -> Option<export_job::ReportWork> {
        let loaded = self.session.loaded.as_ref()?;
        Some(export_job::ReportWork {
            sources: loaded.sources.clone(),
            corrected: std::sync::Arc::clone(&loaded.corrected),
            report: std::sync::Arc::clone(report),
            sweep: self
                .session
                .sweep
                .clone()
                .filter(|sweep| sweep.settings == report.settings),
            error_models: self
                .session
                .error_models
                .as_ref()
                .filter(|m| std::sync::Arc::ptr_eq(&m.report, report))
                .map(|m| std::sync::Arc::clone(&m.models)),
            first: self.settings.method,
            context: boresight_core::load_context::LoadContext {
                trial: self.table_tag().trial,
                date_days: self.session.date,
                profiles: self
                    .session
                    .profiles
                    .iter()
                    .map(boresight_io::load::profile::ImportProfile::shown_name)
                    .collect(),
                rename_file: self.session.renames.as_ref().map(|r| r.file().to_owned()),
            },
            limits: self.session.limits.clone(),
        })
    }

    /// What Parquet exports carry: the session's name (else the folder of the first
    /// input file) and the trial's epoch.
    fn table_tag(&self) -> boresight_io::tables::TableTag {
        let loaded = self.session.loaded.as_ref();
        let first_file = loaded.and_then(|l| {
            l.sources.iter().find_map(|s| match s {
                session::Source::File(path) => Some(path.as_path()),
                session::Source::Memory { .. } => None,
            })
        });
        boresight_io::tables::TableTag {
            trial: self
                .session_name
                .clone()
                .unwrap_or_else(|| boresight_io::tables::export_file::trial_name_of(first_file)),
            epoch_unix_s: loaded.and_then(|l| l.corrected.trial.epoch_unix_s),
        }
    }

    /// A session's limits file, when it is still the file that was saved.
    fn use_session_limits(&mut self, opening: &session_dialog::OpeningSession) {
        let Some(input) = &opening.file.limits else {
            return;
        };
        let folder = boresight_io::user_files::session::session_folder(&opening.path);
        let resolved = input.resolve(&folder);
        if resolved.state == boresight_io::user_files::session::InputState::Same {
            self.use_limits(&resolved.path);
        } else {
            self.notify(
                format!(
                    "The session's limits file {} is missing or has changed since it was saved; pick it again with Limits…",
                    resolved.path.display()
                ),
                true,
            );
        }
    }

    /// Reads a limits file; a damaged one is reported and the limits in use stay.
    pub fn use_limits(&mut self, path: &std::path::Path) {
        match boresight_io::user_files::limits::read_limits(path) {
            Ok(limits) => {
                let message = format!("Tolerances from {}.", limits.file);
                self.session.limits = Some(std::sync::Arc::new(limits));
                self.notify(message, false);
            }
            Err(e) => self.notify(format!("Limits not read: {e}"), true),
        }
    }

    /// Opens paths the same way the dialog's answer does.
    pub fn open_paths(&mut self, paths: Vec<PathBuf>) {
        self.session.profiles.clone_from(&self.settings.import_profiles);
        if !self.apply_load_fields() {
            return;
        }
        self.session.open_files(paths);
        self.refresh();
    }

    /// Checks the side panel's date and rename file and hands them to the session for
    /// the next load; a bad one is reported and nothing loads.
    fn apply_load_fields(&mut self) -> bool {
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
        self.session.date = date;
        self.session.renames = renames;
        true
    }

    /// Every file the loaded trial came from, and the files that describe it (the
    /// renames, the session opened or saved, a file waiting in the import dialog): no
    /// save may replace one. A session may be saved over its own file once confirmed.
    #[must_use]
    pub fn input_guard(&self, target: SaveTarget) -> InputGuard {
        let loaded = self.session.loaded.iter().flat_map(|l| &l.sources);
        let mut guard =
            InputGuard::of(
                loaded
                    .chain(self.session.last_sources())
                    .filter_map(|source| match source {
                        session::Source::File(path) => Some(path.as_path()),
                        session::Source::Memory { .. } => None,
                    }),
            );
        let rename = self.settings.load.rename.trim();
        if !rename.is_empty() {
            guard.add(std::path::Path::new(rename));
        }
        if let Some(dialog) = &self.import {
            guard.add(&dialog.path);
        }
        if let Some(limits) = &self.session.limits {
            guard.add(std::path::Path::new(&limits.file));
        }
        if let Some(session) = self
            .session_file
            .as_ref()
            .filter(|_| target != SaveTarget::Session)
        {
            guard.add(session);
        }
        guard
    }

    /// Opens the typed-path prompt for a save, on a name in the first input's folder
    /// that replaces nothing.
    fn open_save_prompt(&mut self, target: SaveTarget) {
        let folder = self
            .input_guard(target)
            .inputs()
            .next()
            .and_then(std::path::Path::parent)
            .map_or_else(PathBuf::new, std::path::Path::to_path_buf);
        let suggested = save_prompt::suggested_path(&folder, target.default_name().0);
        self.save_prompt = Some(save_prompt::SavePrompt::choosing(
            target,
            target.what(),
            &suggested,
        ));
    }

    /// Saves to `path` unless it is an input (refused, with both named) or an existing
    /// file the user has not agreed to replace (then the prompt asks).
    fn choose_save_path(&mut self, target: SaveTarget, path: PathBuf, replace: bool) {
        if let Err(refused) = self.input_guard(target).check(&path) {
            let message = format!("Not saved: {refused}.");
            // The prompt stays open on the refused path, saying why, for another choice.
            let prompt = self
                .save_prompt
                .get_or_insert_with(|| save_prompt::SavePrompt::choosing(target, target.what(), &path));
            prompt.stage = save_prompt::Stage::Choosing;
            prompt.error = Some(message.clone());
            self.notify(message, true);
            return;
        }
        if !replace && path.exists() {
            let mut prompt = save_prompt::SavePrompt::choosing(target, target.what(), &path);
            prompt.stage = save_prompt::Stage::ConfirmReplace;
            self.save_prompt = Some(prompt);
            return;
        }
        self.save_prompt = None;
        self.save_to(target, path);
    }

    fn save_to(&mut self, target: SaveTarget, path: PathBuf) {
        match target {
            SaveTarget::Csv(kind) => {
                let Some(report) = self.session.report.clone() else {
                    return;
                };
                let work = match kind {
                    ExportKind::Report => match self.report_work(&report) {
                        Some(work) => export_job::Work::Report(Box::new(work)),
                        None => return,
                    },
                    table => export_job::Work::Table {
                        report,
                        kind: table,
                        tag: self.table_tag(),
                    },
                };
                self.export = Some(export_job::ExportJob::start(path, work, self.session.waker()));
            }
            SaveTarget::Png(kind) => self.pending_shot = Some((path, kind)),
            SaveTarget::Svg(kind) => {
                let Some(report) = self.session.report.clone() else {
                    return;
                };
                let sensor = self
                    .settings
                    .focus_sensor
                    .clone()
                    .filter(|s| report.sensors.iter().any(|r| &r.sensor == s))
                    .or_else(|| report.sensors.get(1).map(|s| s.sensor.clone()));
                let Some(sensor) = sensor else {
                    return;
                };
                let work = export_job::Work::Svg {
                    report,
                    trial: self.table_tag().trial,
                    sensor,
                    kind,
                    limits: self.session.limits.clone(),
                };
                self.export = Some(export_job::ExportJob::start(path, work, self.session.waker()));
            }
            SaveTarget::Session => {
                let result =
                    session_dialog::session_of(&self.settings, &self.session, &path).and_then(|file| {
                        write_atomically(&path, |out| out.write_all(file.to_json().as_bytes()))
                            .map_err(|e| e.to_string())
                    });
                match result {
                    Ok(()) => {
                        session_dialog::remember(&mut self.settings.recent_sessions, &path);
                        self.session_file = Some(path.clone());
                        self.session_name = Some(boresight_io::user_files::session::session_name(&path));
                        self.notify(format!("Wrote the session {}", path.display()), false);
                    }
                    Err(e) => self.notify(format!("Could not write {}: {e}", path.display()), true),
                }
            }
            SaveTarget::Profile => {
                let Some(profile) = self.profile_to_save.take() else {
                    return;
                };
                let result = serde_json::to_string_pretty(&profile)
                    .map_err(std::io::Error::other)
                    .and_then(|text| write_atomically(&path, |out| out.write_all(text.as_bytes())));
                match result {
                    Ok(()) => self.notify(format!("Wrote the import profile {}", path.display()), false),
                    Err(e) => self.notify(format!("Could not write {}: {e}", path.display()), true),
                }
            }
        }
    }

    /// Carries out what the import dialog asked for.
    fn apply_import(&mut self, action: import_view::ImportAction) {
        use import_view::ImportAction;
        match action {
            ImportAction::Cancel => self.import = None,
            ImportAction::Save(profile) => {
                self.profile_to_save = Some(profile);
                self.start_save(SaveTarget::Profile);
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
                    .session
                    .last_sources()
                    .iter()
                    .any(|s| matches!(s, session::Source::File(p) if *p == dialog.path));
                self.session.profiles.clone_from(&self.settings.import_profiles);
                if !asked {
                    self.open_paths(vec![dialog.path]);
                } else if self.apply_load_fields() {
                    self.session.reload();
                    self.refresh();
                }
            }
        }
    }

    fn poll_dialog(&mut self) {
        let Some(pending) = self.pending_dialog.take() else {
            return;
        };
        let no_dialog = "No file dialog could open here (no desktop portal?). Type the path in the box in the side panel and press the button again.";
        match pending {
            PendingDialog::Open(receiver, started) => match receiver.try_recv() {
                Ok(Some(paths)) => self.open_paths(paths),
                Ok(None) if started.elapsed() < NO_DIALOG_WITHIN => self.notify(no_dialog, true),
                Ok(None) | Err(std::sync::mpsc::TryRecvError::Disconnected) => {}
                Err(std::sync::mpsc::TryRecvError::Empty) => {
                    self.pending_dialog = Some(PendingDialog::Open(receiver, started));
                }
            },
            PendingDialog::OneFile(receiver, started, purpose) => match receiver.try_recv() {
                Ok(Some(paths)) => {
                    if let Some(path) = paths.into_iter().next() {
                        match purpose {
                            OneFile::Renames => {
                                self.settings.load.rename = path.display().to_string();
                                self.apply(&Action::Reload);
                            }
                            OneFile::Limits => self.use_limits(&path),
                        }
                    }
                }
                Ok(None) if started.elapsed() < NO_DIALOG_WITHIN => self.notify(no_dialog, true),
                Ok(None) | Err(std::sync::mpsc::TryRecvError::Disconnected) => {}
                Err(std::sync::mpsc::TryRecvError::Empty) => {
                    self.pending_dialog = Some(PendingDialog::OneFile(receiver, started, purpose));
                }
            },
            PendingDialog::Save(receiver, started, target) => match receiver.try_recv() {
                Ok(Some(path)) => self.choose_save_path(target, path, false),
                Ok(None) if started.elapsed() < NO_DIALOG_WITHIN => self.open_save_prompt(target),
                Ok(None) | Err(std::sync::mpsc::TryRecvError::Disconnected) => {}
                Err(std::sync::mpsc::TryRecvError::Empty) => {
                    self.pending_dialog = Some(PendingDialog::Save(receiver, started, target));
                }
            },
            PendingDialog::Session(receiver, started) => match receiver.try_recv() {
                Ok(Some(path)) => self.open_session(&path),
                Ok(None) if started.elapsed() < NO_DIALOG_WITHIN => self.notify(no_dialog, true),
                Ok(None) | Err(std::sync::mpsc::TryRecvError::Disconnected) => {}
                Err(std::sync::mpsc::TryRecvError::Empty) => {
                    self.pending_dialog = Some(PendingDialog::Session(receiver, started));
                }
            },
        }
    }

    fn handle_screenshots(&mut self, ctx: &egui::Context) {
        if let Some((path, kind)) = self.pending_shot.take() {
            let (sender, receiver) = std::sync::mpsc::channel();
            ctx.request_screenshot(move |image| {
                let _ = sender.send(image);
            });
            self.shot_in_flight = Some((receiver, path, kind));
        }
        let Some((receiver, path, kind)) = self.shot_in_flight.take() else {
            return;
        };
        let image = match receiver.try_recv() {
            Ok(image) => image,
            Err(std::sync::mpsc::TryRecvError::Empty) => {
                self.shot_in_flight = Some((receiver, path, kind));
                ctx.request_repaint();
                return;
            }
            Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                self.notify("The screenshot could not be taken here.", true);
                return;
            }
        };
        let image = match (kind, self.view_rect) {
            (ShotKind::Plot, Some(rect)) => image.region(&rect, Some(ctx.pixels_per_point())),
            _ => (*image).clone(),
        };
        match save_png(&path, &image) {
            Ok(()) => self.notify(format!("Wrote {}", path.display()), false),
            Err(e) => self.notify(format!("Could not write {}: {e}", path.display()), true),
        }
    }

    /// Draws the whole window and carries out what the user asked for.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let started = Instant::now();
        let ctx = ui.ctx().clone();
        self.session.set_waker(&ctx);
        self.poll_dialog();
        self.poll_export();
        self.handle_screenshots(&ctx);
        self.handle_dropped_files(&ctx);
        let mut actions = Vec::new();
        self.shortcuts(&ctx, &mut actions);
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Boresight");
                    controls::files_ui(ui, &mut self.typed_paths, &mut self.settings, &mut actions);
                    if let Some(progress) = self.session.load_progress() {
                        ui.horizontal(|ui| {
                            let cancelling = self.session.cancelling();
                            let text = if cancelling { "cancelling…" } else { "loading…" };
                            if ui
                                .add_enabled(!cancelling, egui::Button::new("Cancel"))
                                .on_hover_text("Stop this load; the trial already loaded stays")
                                .clicked()
                            {
                                self.session.cancel_load();
                            }
                            ui.add(egui::ProgressBar::new(progress).text(text).animate(true));
                        });
                    }
                    ui.separator();
                    controls::trial_ui(ui, &self.session);
                    ui.separator();
                    controls::analysis_ui(
                        ui,
                        &self.session,
                        &mut self.settings,
                        &mut self.span_form,
                        &self.history,
                        &mut actions,
                    );
                });
            });
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        egui::CentralPanel::default().show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                for view in View::ALL {
                    ui.selectable_value(&mut self.settings.view, view, view.label());
                }
            });
            ui.separator();
            self.view_rect = Some(ui.available_rect_before_wrap());
            self.view_ui(ui);
        });
        for action in &actions {
            self.apply(action);
        }
        if let Some(path) = self.session.unknown_header.take() {
            self.import = import_view::ImportDialog::open(path);
        }
        if let Some(dialog) = &mut self.import
            && let Some(action) = import_view::import_ui(&ctx, dialog)
        {
            self.apply_import(action);
        }
        if let Some(prompt) = &mut self.save_prompt
            && let Some(answer) = save_prompt::prompt_ui(&ctx, prompt)
        {
            let target = prompt.target;
            match answer {
                save_prompt::Answer::Save(path) => self.choose_save_path(target, path, false),
                save_prompt::Answer::Replace(path) => self.choose_save_path(target, path, true),
                save_prompt::Answer::Cancel => self.save_prompt = None,
            }
        }
        if let Some(opening) = &mut self.opening
            && let Some(action) = session_dialog::opening_ui(&ctx, opening)
            && let Some(opening) = self.opening.take()
            && action == session_dialog::OpeningAction::Open
        {
            self.open_opening(&opening);
        }
        self.keep_spans_in_window_order();
        if !ctx.input(|i| i.pointer.any_down()) {
            self.history.record(&self.settings);
        }
        self.refresh();
        let elapsed = started.elapsed().as_secs_f64() * 1000.0;
        self.frame_ms = (elapsed, self.frame_ms.1.max(elapsed));
        // Jobs on threads wake the UI when they end; a progress bar or spinner still
        // needs frames to move, and dialogs are polled.
        if self.session.busy()
            || self.pending_dialog.is_some()
            || self.shot_in_flight.is_some()
            || self.export.is_some()
        {
            ctx.request_repaint_after(Duration::from_millis(50));
        }
    }

    /// Collects a finished export and says how it went.
    fn poll_export(&mut self) {
        let Some(job) = &mut self.export else {
            return;
        };
        if let Some(outcome) = job.poll() {
            self.export = None;
            match outcome {
                Ok(path) => self.notify(format!("Wrote {}", path.display()), false),
                Err(message) => self.notify(message, true),
            }
        }
    }

    fn status_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            if let Some(job) = &self.export {
                ui.spinner();
                ui.label(job.status());
            }
            if self.session.analysing() {
                ui.spinner();
                ui.label("analysing…");
            }
            if self.awaiting_manual_window() {
                ui.colored_label(palette::WARNING, controls::NO_MANUAL_WINDOW_YET);
            } else if let Some(error) = &self.session.analysis_error {
                ui.colored_label(palette::ERROR, format!("Analysis error: {error}"));
            }
            if let Some(notice) = &self.notice {
                let colour = if notice.is_error {
                    palette::ERROR
                } else {
                    ui.visuals().text_color()
                };
                ui.colored_label(colour, &notice.text);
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
    fn awaiting_manual_window(&self) -> bool {
        self.settings.manual_windows && self.settings.manual_spans.is_empty()
    }

    fn view_ui(&mut self, ui: &mut egui::Ui) {
        let Some(loaded) = &self.session.loaded else {
            ui.label("No trial loaded.");
            return;
        };
        let corrected = std::sync::Arc::clone(&loaded.corrected);
        let report = if self.awaiting_manual_window() {
            None
        } else {
            self.session.report.clone()
        };
        if self.settings.view == View::Tracks {
            self.track_transform = plots::tracks_ui(
                ui,
                &corrected,
                report.as_deref(),
                &mut self.settings,
                &mut self.track_points,
            )
            .or(self.track_transform);
            return;
        }
        if self.settings.view == View::Plan {
            if let Some(plan) = self.session.geographic_plan.clone() {
                ui.horizontal(|ui| {
                    ui.radio_value(
                        &mut self.settings.plan_view,
                        PlanView::AroundShip,
                        "Around the ship",
                    );
                    ui.radio_value(
                        &mut self.settings.plan_view,
                        PlanView::Map,
                        "On the map (from the ownship)",
                    );
                });
                if self.settings.plan_view == PlanView::Map {
                    plots::geographic_plan_ui(ui, &plan, &corrected, &self.settings);
                    return;
                }
            }
            plots::plan_ui(ui, &corrected, &self.settings, &mut self.plan_points);
            return;
        }
        let Some(report) = report else {
            ui.label(if self.awaiting_manual_window() {
                controls::NO_MANUAL_WINDOW_YET
            } else {
                "No results: see the message below."
            });
            return;
        };
        for mismatch in &self.session.mismatches {
            ui.colored_label(palette::BIASED, format!("Inputs do not fit together: {mismatch}"));
        }
        let notices = self.session.notices(&corrected, &report);
        if self.settings.view != View::Results {
            results_view::warnings_ui(ui, &notices);
        }
        match self.settings.view {
            View::Results => {
                let limits = self.session.limits.clone();
                let asked =
                    results_view::results_ui(ui, &report, &notices, &mut self.settings, limits.as_deref());
                if asked.copy_table {
                    ui.ctx().copy_text(results_view::table_as_tsv(
                        &report,
                        self.settings.method,
                        self.settings.angle_unit,
                    ));
                    self.notify("Results table copied as tab-separated text.", false);
                }
                if asked.pick_limits {
                    self.apply(&Action::PickLimits);
                }
            }
            View::Residuals => {
                plots::residuals_ui(ui, &report, &mut self.settings, &mut self.residual_points);
            }
            View::Histograms => {
                plots::histograms_ui(ui, &report, &mut self.settings, &mut self.histogram_data);
            }
            View::KsTest => plots::ks_ui(ui, &report, &mut self.settings, &mut self.ks_data),
            View::OrderSweep => {
                self.session.ensure_sweep(&self.settings.analysis());
                if self.session.sweeping() {
                    ui.horizontal(|ui| {
                        ui.spinner();
                        ui.label("computing the order sweep…");
                    });
                }
                if let Some(sweep) = &self.session.sweep
                    && let Some(order) = sweep::sweep_ui(ui, sweep, self.settings.angle_unit)
                {
                    self.settings.order = order;
                }
            }
            View::ErrorModel => {
                self.session.ensure_error_models();
                if let Some(why) = self.session.error_models_failure(&report) {
                    ui.colored_label(palette::ERROR, format!("Error model: {why}"));
                } else {
                    let models = self
                        .session
                        .error_models
                        .as_ref()
                        .filter(|m| std::sync::Arc::ptr_eq(&m.report, &report))
                        .map(|m| m.models.as_slice());
                    error_view::error_model_ui(ui, &report, models, &mut self.settings);
                }
            }
            View::Tracks | View::Plan => {}
        }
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

fn save_png(path: &std::path::Path, image: &egui::ColorImage) -> std::io::Result<()> {
    let [width, height] = image.size;
    let rgba: Vec<u8> = image.pixels.iter().flat_map(egui::Color32::to_array).collect();
    let mut encoded = Vec::new();
    image::codecs::png::PngEncoder::new(&mut encoded)
        .write_image(
            &rgba,
            width as u32,
            height as u32,
            image::ExtendedColorType::Rgba8,
        )
        .map_err(std::io::Error::other)?;
    write_atomically(path, |out| out.write_all(&encoded))
}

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
