//! Every save of the workbench: it asks for its own path (a dialog, else the typed-path
//! prompt), refuses any path that is one of the trial's inputs, asks before replacing
//! a file, then writes off the UI thread (exports, sessions, screenshots) or at once (an
//! import profile, a few hundred bytes).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::action::SaveTarget;
use crate::export_job::{self, ExportJob, ReportWork};
use crate::live_trial::Source;
use crate::save_prompt::{self, SavePrompt};
use crate::settings::View;
use crate::workbench::Workbench;
use boresight_core::Report;
use boresight_io::load::profile::ImportProfile;
use boresight_io::output::input_guard::InputGuard;
use boresight_io::output::write_atomically;
use boresight_io::report::plots::PlotKind;
use boresight_io::tables::{TableTag, export_file::trial_name_of};

/// The saves in flight and the save prompt.
#[derive(Default)]
pub struct Saving {
    /// A save waiting for a typed path or for the word to replace a file.
    pub prompt: Option<SavePrompt<SaveTarget>>,
    /// An export being written (a report takes seconds at a million rows).
    pub export: Option<ExportJob>,
    /// The profile a save dialog is choosing a path for.
    pub(crate) profile_to_save: Option<ImportProfile>,
}

impl Workbench {
    /// Asks where to save `target`, unless it cannot be saved now (an export is being
    /// written, or there are no results to export).
    pub(crate) fn start_save(&mut self, target: SaveTarget) {
        if self.saving.export.is_some() && target.is_export() {
            self.notify("An export is being written; wait for it to finish.", true);
            return;
        }
        if self.trial.report.is_none() && target.needs_results() {
            self.notify("Nothing to export: no analysis results yet.", true);
            return;
        }
        self.pick_save_path(target);
    }

    /// The SVG of the plots on screen: the histograms in their view, else the residuals.
    pub(crate) fn start_svg_save(&mut self) {
        let kind = if self.settings.view == View::Histograms {
            PlotKind::Histograms
        } else {
            PlotKind::Residuals
        };
        self.start_save(SaveTarget::Svg(kind));
    }

    /// Every file the loaded trial came from, and the files that describe it (the
    /// renames, the session opened or saved, a file waiting in the import dialog): no
    /// save may replace one. A session may be saved over its own file once confirmed.
    #[must_use]
    pub fn input_guard(&self, target: SaveTarget) -> InputGuard {
        let loaded = self.trial.loaded.iter().flat_map(|l| &l.sources);
        let mut guard = InputGuard::of(loaded.chain(self.trial.last_sources()).filter_map(Source::path));
        let rename = self.settings.load.rename.trim();
        if !rename.is_empty() {
            guard.add(Path::new(rename));
        }
        if let Some(dialog) = &self.import {
            guard.add(&dialog.path);
        }
        if let Some(limits) = &self.trial.limits {
            guard.add(Path::new(&limits.file));
        }
        if let Some(session) = self.sessions.file().filter(|_| target != SaveTarget::Session) {
            guard.add(session);
        }
        guard
    }

    /// Opens the typed-path prompt for a save, on a name in the first input's folder
    /// that replaces nothing.
    pub(crate) fn open_save_prompt(&mut self, target: SaveTarget) {
        let folder = self
            .input_guard(target)
            .inputs()
            .next()
            .and_then(Path::parent)
            .map_or_else(PathBuf::new, Path::to_path_buf);
        let suggested = save_prompt::suggested_path(&folder, &target.default_name().0);
        self.saving.prompt = Some(SavePrompt::choosing(target, target.what(), &suggested));
    }

    /// Saves to `path` unless it is an input (refused, with both named) or an existing
    /// file the user has not agreed to replace (then the prompt asks).
    pub(crate) fn choose_save_path(&mut self, target: SaveTarget, path: PathBuf, replace: bool) {
        if let Err(refused) = self.input_guard(target).check(&path) {
            let message = format!("Not saved: {refused}.");
            // The prompt stays open on the refused path, saying why, for another choice.
            let prompt = self
                .saving
                .prompt
                .get_or_insert_with(|| SavePrompt::choosing(target, target.what(), &path));
            prompt.stage = save_prompt::Stage::Choosing;
            prompt.error = Some(message.clone());
            self.notify(message, true);
            return;
        }
        if !replace && path.exists() {
            let mut prompt = SavePrompt::choosing(target, target.what(), &path);
            prompt.stage = save_prompt::Stage::ConfirmReplace;
            self.saving.prompt = Some(prompt);
            return;
        }
        self.saving.prompt = None;
        self.save_to(target, path);
    }

    fn save_to(&mut self, target: SaveTarget, path: PathBuf) {
        match target {
            SaveTarget::Table(kind) => {
                let Some(report) = self.trial.report.clone() else {
                    return;
                };
                let tag = self.table_tag();
                self.start_export(path, export_job::Work::Table { report, kind, tag });
            }
            SaveTarget::Report => {
                let Some(work) = self.trial.report.clone().and_then(|r| self.report_work(&r)) else {
                    return;
                };
                self.start_export(path, export_job::Work::Report(Box::new(work)));
            }
            SaveTarget::Svg(kind) => self.save_svg(kind, path),
            SaveTarget::Png(kind) => self.shots.take(path, kind),
            SaveTarget::Session => self.save_session(path),
            SaveTarget::Profile => self.save_profile(&path),
        }
    }

    fn start_export(&mut self, path: PathBuf, work: export_job::Work) {
        self.saving.export = Some(ExportJob::start(path, work, self.trial.waker()));
    }

    /// The focused sensor's plots (else the first sensor measured against the reference).
    fn save_svg(&mut self, kind: PlotKind, path: PathBuf) {
        let Some(report) = self.trial.report.clone() else {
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
            limits: self.trial.limits.clone(),
        };
        self.start_export(path, work);
    }

    fn save_profile(&mut self, path: &Path) {
        let Some(profile) = self.saving.profile_to_save.take() else {
            return;
        };
        let result = serde_json::to_string_pretty(&profile)
            .map_err(std::io::Error::other)
            .and_then(|text| write_atomically(path, |out| out.write_all(text.as_bytes())));
        match result {
            Ok(()) => self.notify(format!("Wrote the import profile {}", path.display()), false),
            Err(e) => self.notify(format!("Could not write {}: {e}", path.display()), true),
        }
    }

    /// What the trial report of `report` is made from, gathered on the UI thread (all
    /// shared, nothing copied) so that the sweep, the drawing and the writing can run
    /// on a thread: at a million rows they take seconds.
    fn report_work(&self, report: &Arc<Report>) -> Option<ReportWork> {
        let loaded = self.trial.loaded.as_ref()?;
        Some(ReportWork {
            sources: loaded.sources.clone(),
            corrected: Arc::clone(&loaded.corrected),
            report: Arc::clone(report),
            sweep: self
                .trial
                .sweep
                .clone()
                .filter(|sweep| sweep.settings == report.settings),
            error_models: self
                .trial
                .error_models
                .as_ref()
                .filter(|m| Arc::ptr_eq(&m.report, report))
                .map(|m| Arc::clone(&m.models)),
            first: self.settings.method,
            context: boresight_core::load_context::LoadContext {
                trial: self.table_tag().trial,
                date_days: self.trial.date,
                profiles: self
                    .trial
                    .profiles
                    .iter()
                    .map(ImportProfile::shown_name)
                    .collect(),
                rename_file: self.trial.renames.as_ref().map(|r| r.file().to_owned()),
            },
            limits: self.trial.limits.clone(),
        })
    }

    /// What Parquet exports carry: the session's name (else the folder of the first
    /// input file) and the trial's epoch.
    fn table_tag(&self) -> TableTag {
        let loaded = self.trial.loaded.as_ref();
        let first_file = loaded.and_then(|l| l.sources.iter().find_map(Source::path));
        TableTag {
            trial: self
                .sessions
                .name()
                .map_or_else(|| trial_name_of(first_file), str::to_owned),
            epoch_unix_s: loaded.and_then(|l| l.corrected.trial.epoch_unix_s),
        }
    }

    /// Collects a finished export and says how it went.
    pub(crate) fn poll_export(&mut self) {
        let Some(job) = &mut self.saving.export else {
            return;
        };
        if let Some(outcome) = job.poll() {
            self.saving.export = None;
            match outcome {
                Ok(path) => self.notify(format!("Wrote {}", path.display()), false),
                Err(message) => self.notify(message, true),
            }
        }
    }
}
