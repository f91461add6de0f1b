//! The loaded trial and every result derived from it (report, order sweep, error
//! models), each computed by a `Job`: inline when it fits in a frame, else on a thread.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use crate::job::{INLINE_MEASUREMENTS, Job, drop_off_thread};
use boresight_core::checks::{TrialWarning, trial_warnings};
use boresight_core::error_model::{SensorErrorModel, error_models};
use boresight_core::geodesy::GeographicPlan;
use boresight_core::notices::{Notice, result_notices, trial_notices_with};
use boresight_core::settings::SWEEP_ORDERS;
use boresight_core::sweep::{Sweep, SweepColumn, compute_sweep, orders_with_current};
use boresight_core::{CorrectedTrial, LoadError, Report, Settings, WindowMode, correct_trial, reanalyze};
use boresight_io::load::profile::ImportProfile;
use boresight_io::load::rename::Renames;
use boresight_io::load::{LoadOptions, TrialLoader};
use boresight_sim::simulate::{Scenario, simulate};

/// The seed of the demo trial the window opens on.
pub const DEMO_SEED: u64 = 1;

/// Files below this size load within a frame.
const INLINE_LOAD_BYTES: u64 = 4 << 20;

/// Whether an analysis finishes within a frame: a small trial, or hand-picked windows
/// holding few reference points (however large the trial, only they are fitted and pooled).
fn is_quick(corrected: &CorrectedTrial, settings: &Settings) -> bool {
    let trial_size = corrected.measurement_count();
    if trial_size <= INLINE_MEASUREMENTS {
        return true;
    }
    let WindowMode::Manual(spans) = &settings.windows else {
        return false;
    };
    let Some(reference) = settings
        .reference
        .as_deref()
        .or_else(|| corrected.trial.default_reference())
    else {
        return true;
    };
    let in_spans: usize = spans
        .iter()
        .filter_map(|span| {
            let series = corrected.series_of(reference, &span.target)?;
            Some(series.index_range(span.t0, span.t1).len())
        })
        .sum();
    // Other sensors add a fraction of the reference's points: keep well inside a frame.
    in_spans <= INLINE_MEASUREMENTS / 8
}

/// One input of the trial: a file on disk or bytes held in memory (the demo).
#[derive(Debug, Clone)]
pub enum Source {
    File(PathBuf),
    Memory { name: String, bytes: Arc<[u8]> },
}

impl Source {
    /// The file's path, for a source read from a file.
    #[must_use]
    pub fn path(&self) -> Option<&std::path::Path> {
        match self {
            Source::File(path) => Some(path),
            Source::Memory { .. } => None,
        }
    }

    #[must_use]
    pub fn name(&self) -> String {
        match self {
            Source::File(path) => path.display().to_string(),
            Source::Memory { name, .. } => name.clone(),
        }
    }

    fn size(&self) -> u64 {
        match self {
            Source::File(path) => std::fs::metadata(path).map_or(0, |m| m.len()),
            Source::Memory { bytes, .. } => bytes.len() as u64,
        }
    }
}

/// The loaded trial.
pub struct Loaded {
    pub sources: Vec<Source>,
    pub corrected: Arc<CorrectedTrial>,
    pub is_demo: bool,
    /// Each sensor's median data rate, in name order: the median of every time step,
    /// found once on the loading thread rather than on every frame.
    pub data_rates: Vec<(String, Option<f64>)>,
    /// What the trial itself must warn about, found on the loading thread (the first
    /// part of every result's notices).
    pub trial_notices: Vec<Notice>,
}

impl Loaded {
    /// The sensor's median data rate (Hz), if it has two measurements a step apart.
    #[must_use]
    pub fn data_rate_hz(&self, sensor: &str) -> Option<f64> {
        self.data_rates
            .iter()
            .find(|(s, _)| s == sensor)
            .and_then(|(_, r)| *r)
    }
}

/// Progress of a background load: bytes read out of all, and the flag that stops it.
pub(crate) struct LoadProgress {
    pub done: Arc<AtomicU64>,
    pub total: u64,
    pub cancel: Arc<AtomicBool>,
}

/// How the last load ended, for a message in the UI.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LoadEnd {
    /// This many files loaded; `new_trial` when they replaced another trial (not when
    /// they extend or repeat it: files added, the same files reloaded).
    Loaded {
        files: usize,
        new_trial: bool,
    },
    Failed(String),
    /// The user stopped it.
    Cancelled,
}

/// Loads sources into a corrected trial (method §1–§2).
///
/// # Errors
/// The first source that breaks a method §1 rule.
pub fn load_sources(
    sources: &[Source],
    bytes_read: &Arc<AtomicU64>,
    cancel: &Arc<AtomicBool>,
    options: &LoadOptions,
) -> Result<CorrectedTrial, LoadError> {
    let mut loader = TrialLoader::with_progress(Arc::clone(bytes_read));
    loader.cancel_on(Arc::clone(cancel));
    loader.use_profiles(options.profiles.clone());
    loader.set_date(options.date);
    if let Some(renames) = &options.renames {
        loader.use_renames(renames.clone());
    }
    for source in sources {
        match source {
            Source::File(path) => loader.add_path(path)?,
            Source::Memory { name, bytes } => {
                let stem = name.strip_suffix(".csv").unwrap_or(name);
                loader.add_bytes(name, stem, bytes)?;
            }
        }
    }
    loader.check_cancelled()?;
    let trial = loader.finish()?;
    let corrected = correct_trial(trial);
    // Correction is the last long step: a cancel during it still counts.
    if cancel.load(Ordering::Relaxed) {
        return Err(LoadError::Cancelled);
    }
    Ok(corrected)
}

/// What a finished load gives: the sources and their corrected trial, or the error.
type LoadOutcome = Result<LoadedParts, LoadError>;

/// What a load computes besides the trial, on the loading thread: both scan every
/// measurement, which a large trial cannot afford on the UI thread.
struct LoadedParts {
    sources: Vec<Source>,
    corrected: CorrectedTrial,
    warnings: Vec<String>,
    mismatches: Vec<String>,
    trial_notices: Vec<Notice>,
    plan: Option<GeographicPlan>,
    data_rates: Vec<(String, Option<f64>)>,
}

impl LoadedParts {
    fn of(sources: Vec<Source>, corrected: CorrectedTrial) -> Self {
        let all = trial_warnings(&corrected);
        let trial_notices = trial_notices_with(&corrected, &all);
        // Mismatched inputs go above every view; the other warnings to the side panel.
        let (mismatches, warnings): (Vec<_>, Vec<_>) = all
            .into_iter()
            .partition(|w| matches!(w, TrialWarning::Mismatch(_)));
        let text = |list: Vec<TrialWarning>| list.iter().map(ToString::to_string).collect();
        LoadedParts {
            warnings: text(warnings),
            mismatches: text(mismatches),
            trial_notices,
            plan: GeographicPlan::of(&corrected),
            data_rates: corrected
                .trial
                .sensors()
                .into_iter()
                .map(|sensor| (sensor.to_owned(), corrected.trial.data_rate_hz(sensor)))
                .collect(),
            sources,
            corrected,
        }
    }
}

/// The error models of one report (method §10), keyed by the report they belong to.
pub struct ErrorModels {
    pub report: Arc<Report>,
    pub models: Arc<Vec<SensorErrorModel>>,
}

/// The trial, every result derived from it, and the jobs computing them.
#[derive(Default)]
pub struct LiveTrial {
    pub loaded: Option<Loaded>,
    /// The last report; stays on screen until a new one replaces it.
    pub report: Option<Arc<Report>>,
    /// Settings of `report` (or of the failed analysis).
    analysed: Option<Settings>,
    pub analysis_error: Option<String>,
    /// What the loaded trial must warn about (it loaded, but an answer could be wrong).
    pub load_warnings: Vec<String>,
    /// Tolerances to judge each sensor against (kept from trial to trial, like a
    /// tolerance sheet).
    pub limits: Option<Arc<boresight_core::acceptance::Limits>>,
    /// Inputs of the loaded trial that do not fit together (a mounting position under
    /// another name, navigation on another clock): shown in red above every view.
    pub mismatches: Vec<String>,
    /// The order sweep of the current trial and settings, once computed.
    pub sweep: Option<Arc<Sweep>>,
    /// The error models of `report`, once computed.
    pub error_models: Option<ErrorModels>,
    /// Why the error models of the report with this key could not be computed.
    models_error: Option<(usize, String)>,
    /// The trial on the map, when it has an ownship series.
    pub geographic_plan: Option<Arc<GeographicPlan>>,
    /// Import profiles every load tries (the workbench keeps them in its settings).
    pub profiles: Vec<ImportProfile>,
    /// A file whose header fitted no kind in the last load, for the import dialog.
    pub unknown_header: Option<PathBuf>,
    /// The date of times of day (ASTERIX, NMEA without a date) for every load.
    pub date: Option<i64>,
    /// Sensor and target renames for every load.
    pub renames: Option<Renames>,
    /// The files of the last load asked for, loaded or not, for [`LiveTrial::reload`].
    last_sources: Vec<Source>,
    /// Keyed by whether it loads the demo.
    loading: Option<Job<bool, LoadOutcome>>,
    load_progress: Option<LoadProgress>,
    analysing: Option<Job<Settings, Result<Report, String>>>,
    sweeping: Option<Job<Settings, Sweep>>,
    modelling: Option<Job<usize, Vec<SensorErrorModel>>>,
    /// How the last load ended (files loaded, or the error), until the UI takes it.
    load_outcome: Option<LoadEnd>,
    /// Repainted when a job on a thread ends.
    waker: Option<egui::Context>,
    /// The notices of the last report with the limits of the time, keyed by both.
    notices: Option<(NoticesKey, Arc<Vec<Notice>>)>,
}

/// What a job that panicked leaves on screen in place of its result.
fn stopped(what: &str) -> String {
    format!(
        "{what} stopped on an internal error (a fault in Boresight, not in the files; \
         please report it with them); the results shown are the last complete ones"
    )
}

/// The sweep of `settings` when its job panicked: every order says so.
fn failed_sweep(settings: Settings) -> Sweep {
    Sweep {
        columns: orders_with_current(&settings, SWEEP_ORDERS)
            .into_iter()
            .map(|order| SweepColumn {
                order,
                outcome: Err(stopped("the order sweep")),
            })
            .collect(),
        settings,
        recommended: None,
    }
}

/// A report, a limits file (0 for none), each by its address, and whether the
/// report's error models were in.
type NoticesKey = (usize, usize, bool);

/// Identifies a report for as long as it lives.
fn report_key(report: &Arc<Report>) -> usize {
    Arc::as_ptr(report) as usize
}

impl LiveTrial {
    /// What the user must be told about `report` on `corrected` with the current limits
    /// (the list the CLI summary and the report show): the trial's notices, found at
    /// load, then the result's, found once per report and limits. The time-bias checks
    /// need the report's error models: they are started here, and the notices are
    /// found again once they are in.
    pub fn notices(&mut self, corrected: &CorrectedTrial, report: &Arc<Report>) -> Arc<Vec<Notice>> {
        self.ensure_error_models();
        let models = self
            .error_models
            .as_ref()
            .filter(|m| Arc::ptr_eq(&m.report, report))
            .map(|m| Arc::clone(&m.models));
        let limits = self.limits.as_ref().map_or(0, |l| Arc::as_ptr(l) as usize);
        let key = (report_key(report), limits, models.is_some());
        match &self.notices {
            Some((cached, notices)) if *cached == key => Arc::clone(notices),
            _ => {
                let mut all = self
                    .loaded
                    .as_ref()
                    .map(|loaded| loaded.trial_notices.clone())
                    .unwrap_or_default();
                all.extend(result_notices(
                    corrected,
                    report,
                    self.limits.as_deref(),
                    models.as_ref().map(|m| m.as_slice()),
                ));
                let notices = Arc::new(all);
                self.notices = Some((key, Arc::clone(&notices)));
                notices
            }
        }
    }

    /// A session on the built-in simulated ship trial.
    #[must_use]
    pub fn demo() -> Self {
        let mut session = LiveTrial::default();
        session.load_demo();
        session
    }

    /// The UI repainted when background work ends (once the window has drawn).
    #[must_use]
    pub fn waker(&self) -> Option<&egui::Context> {
        self.waker.as_ref()
    }

    /// The UI to repaint when background work ends.
    pub fn set_waker(&mut self, ctx: &egui::Context) {
        if self.waker.is_none() {
            self.waker = Some(ctx.clone());
        }
    }

    /// Replaces the trial with the demo trial.
    pub fn load_demo(&mut self) {
        // The ship trial with a 2-D radar and an intermittent laser: a newcomer sees
        // partial sensors too.
        let simulation = simulate(Scenario::ShipPartial, DEMO_SEED);
        self.last_sources.clear();
        let sources = simulation
            .files
            .into_iter()
            .map(|(name, text)| Source::Memory {
                name,
                bytes: Arc::from(text.into_bytes()),
            })
            .collect();
        self.start_load(sources, true);
    }

    /// Empties the trial.
    pub fn clear(&mut self) {
        let waker = self.waker.take();
        let profiles = std::mem::take(&mut self.profiles);
        let (date, renames) = (self.date, self.renames.take());
        *self = LiveTrial {
            profiles,
            date,
            renames,
            waker,
            ..LiveTrial::default()
        };
    }

    /// Loads the files of the last load asked for again (a failed one too), with the
    /// date and renames now set; the demo when that was the last.
    pub fn reload(&mut self) {
        match &self.loaded {
            Some(loaded) if loaded.is_demo && self.last_sources.is_empty() => self.load_demo(),
            _ if !self.last_sources.is_empty() => {
                let sources = self.last_sources.clone();
                self.start_load(sources, false);
            }
            _ => {}
        }
    }

    /// Adds files to the trial (replacing the demo). On failure the trial stays as it was.
    pub fn open_files(&mut self, paths: Vec<PathBuf>) {
        let mut sources: Vec<Source> = match &self.loaded {
            Some(loaded) if !loaded.is_demo => loaded.sources.clone(),
            _ => Vec::new(),
        };
        for path in paths {
            let already = sources.iter().any(|s| matches!(s, Source::File(p) if *p == path));
            if !already {
                sources.push(Source::File(path));
            }
        }
        self.last_sources.clone_from(&sources);
        self.start_load(sources, false);
    }

    /// Loads exactly these files in place of the trial (a session's inputs). On
    /// failure the trial stays as it was.
    pub fn open_exactly(&mut self, paths: Vec<PathBuf>) {
        let sources: Vec<Source> = paths.into_iter().map(Source::File).collect();
        self.last_sources.clone_from(&sources);
        self.start_load(sources, false);
    }

    fn start_load(&mut self, sources: Vec<Source>, is_demo: bool) {
        let total_bytes: u64 = sources.iter().map(Source::size).sum();
        let progress = LoadProgress {
            done: Arc::new(AtomicU64::new(0)),
            total: total_bytes,
            cancel: Arc::new(AtomicBool::new(false)),
        };
        let done = Arc::clone(&progress.done);
        let cancel = Arc::clone(&progress.cancel);
        let options = LoadOptions {
            profiles: self.profiles.clone(),
            date: self.date,
            renames: self.renames.clone(),
        };
        let job = Job::start(
            is_demo,
            total_bytes <= INLINE_LOAD_BYTES,
            self.waker.as_ref(),
            move || load_sources(&sources, &done, &cancel, &options).map(|c| LoadedParts::of(sources, c)),
        );
        self.loading = Some(job);
        self.load_progress = Some(progress);
        self.poll_load();
    }

    fn finish_load(&mut self, outcome: LoadOutcome, is_demo: bool) {
        match outcome {
            Ok(LoadedParts {
                sources,
                corrected,
                warnings,
                mismatches,
                trial_notices,
                plan,
                data_rates,
            }) => {
                // The first trial (at start, or after Clear, which starts clean itself)
                // keeps the settings it was given.
                let new_trial = self.loaded.as_ref().is_some_and(|old| {
                    old.is_demo
                        || is_demo
                        || !old
                            .sources
                            .iter()
                            .all(|o| sources.iter().any(|s| s.name() == o.name()))
                });
                self.load_outcome = Some(LoadEnd::Loaded {
                    files: sources.len(),
                    new_trial,
                });
                self.load_warnings = warnings;
                self.mismatches = mismatches;
                // A new trial's notices start with its own, whatever report comes next.
                self.notices = None;
                self.geographic_plan = plan.map(Arc::new);
                let replaced = self.loaded.replace(Loaded {
                    sources,
                    corrected: Arc::new(corrected),
                    is_demo,
                    data_rates,
                    trial_notices,
                });
                self.analysed = None;
                self.models_error = None;
                drop_off_thread((
                    replaced,
                    self.report.take(),
                    self.sweep.take(),
                    self.error_models.take(),
                ));
            }
            Err(LoadError::Cancelled) => self.load_outcome = Some(LoadEnd::Cancelled),
            Err(e) => {
                self.unknown_header = e.unknown_header_file().map(PathBuf::from);
                self.load_outcome = Some(LoadEnd::Failed(e.to_string()));
            }
        }
    }

    /// How the last load ended, once: for a message in the UI.
    pub fn take_load_outcome(&mut self) -> Option<LoadEnd> {
        self.load_outcome.take()
    }

    /// The files of the last load asked for, loaded or not.
    #[must_use]
    pub fn last_sources(&self) -> &[Source] {
        &self.last_sources
    }

    /// Stops the load under way; what was loaded before stays.
    pub fn cancel_load(&self) {
        if let Some(progress) = &self.load_progress {
            progress.cancel.store(true, Ordering::Relaxed);
        }
    }

    /// A cancel was asked for and the load has not stopped yet.
    #[must_use]
    pub fn cancelling(&self) -> bool {
        self.load_progress
            .as_ref()
            .is_some_and(|p| p.cancel.load(Ordering::Relaxed))
    }

    /// Progress of a load under way, as a fraction.
    #[must_use]
    pub fn load_progress(&self) -> Option<f32> {
        self.load_progress
            .as_ref()
            .map(|p| p.done.load(Ordering::Relaxed) as f32 / p.total.max(1) as f32)
    }

    /// True while an analysis runs in the background.
    #[must_use]
    pub fn analysing(&self) -> bool {
        self.analysing.is_some()
    }

    /// True while the order sweep runs.
    #[must_use]
    pub fn sweeping(&self) -> bool {
        self.sweeping.is_some()
    }

    /// True while the error models are computed.
    #[must_use]
    pub fn modelling(&self) -> bool {
        self.modelling.is_some()
    }

    /// True while any job runs.
    #[must_use]
    pub fn busy(&self) -> bool {
        self.loading.is_some() || self.analysing() || self.sweeping() || self.modelling()
    }

    fn poll_load(&mut self) {
        let Some((is_demo, outcome)) = Job::take_ended(&mut self.loading) else {
            return;
        };
        self.load_progress = None;
        match outcome {
            Some(outcome) => self.finish_load(outcome, is_demo),
            None => self.load_outcome = Some(LoadEnd::Failed("loading stopped unexpectedly".into())),
        }
    }

    /// Collects finished background work; call once per frame.
    pub fn poll(&mut self) {
        self.poll_load();
        // A job that ends without a result panicked: it is said, and kept as that
        // inputs' outcome, so it is not started again every frame.
        if let Some((settings, outcome)) = Job::take_ended(&mut self.analysing) {
            let outcome = outcome.unwrap_or_else(|| Err(stopped("the analysis")));
            self.finish_analysis(outcome, settings);
        }
        if let Some((settings, sweep)) = Job::take_ended(&mut self.sweeping) {
            let sweep = sweep.unwrap_or_else(|| failed_sweep(settings));
            self.sweep = Some(Arc::new(sweep));
        }
        if let Some((key, models)) = Job::take_ended(&mut self.modelling) {
            match (models, self.report.as_ref().filter(|r| report_key(r) == key)) {
                (Some(models), Some(report)) => {
                    self.error_models = Some(ErrorModels {
                        report: Arc::clone(report),
                        models: Arc::new(models),
                    });
                }
                (None, _) => self.models_error = Some((key, stopped("the error models"))),
                (Some(_), None) => {}
            }
        }
    }

    /// Why the error models of `report` could not be computed, if they could not.
    #[must_use]
    pub fn error_models_failure(&self, report: &Arc<Report>) -> Option<&str> {
        self.models_error
            .as_ref()
            .filter(|(key, _)| *key == report_key(report))
            .map(|(_, why)| why.as_str())
    }

    fn finish_analysis(&mut self, outcome: Result<Report, String>, settings: Settings) {
        match outcome {
            Ok(report) => {
                // The failure was keyed by the old report's address, which the new
                // report may come to have.
                self.models_error = None;
                if let Some(old) = self.report.replace(Arc::new(report)) {
                    drop_off_thread(old);
                }
                self.analysis_error = None;
            }
            // The last good results stay on screen beside the message.
            Err(message) => self.analysis_error = Some(message),
        }
        self.analysed = Some(settings);
    }

    /// Starts an analysis when the settings differ from the last one's.
    pub fn ensure_analysis(&mut self, settings: &Settings) {
        let Some(loaded) = &self.loaded else {
            return;
        };
        let busy_with_same = self.analysing.as_ref().is_some_and(|job| job.is_for(settings));
        if self.analysed.as_ref() == Some(settings) || busy_with_same {
            return;
        }
        let corrected = Arc::clone(&loaded.corrected);
        // The report always belongs to the loaded trial (a load clears it), so its
        // unchanged windows can be reused.
        let previous = self.report.clone();
        let job_settings = settings.clone();
        // A newer request replaces an older one; the older result is dropped unseen.
        self.analysing = Some(Job::start(
            settings.clone(),
            is_quick(&corrected, settings),
            self.waker.as_ref(),
            move || reanalyze(&corrected, &job_settings, previous.as_deref()).map_err(|e| e.to_string()),
        ));
        self.poll();
    }

    /// Starts the order sweep for `settings` unless it is there or under way: five and
    /// more analyses can take seconds on a big trial.
    pub fn ensure_sweep(&mut self, settings: &Settings) {
        let Some(loaded) = &self.loaded else {
            return;
        };
        let current = self.sweep.as_ref().is_some_and(|s| s.settings == *settings);
        let under_way = self.sweeping.as_ref().is_some_and(|job| job.is_for(settings));
        if current || under_way {
            return;
        }
        let trial = Arc::clone(&loaded.corrected);
        let job_settings = settings.clone();
        // The report on screen is the sweep's column for its order when it matches.
        let report = self.report.clone();
        self.sweeping = Some(Job::start(
            settings.clone(),
            false,
            self.waker.as_ref(),
            move || compute_sweep(&trial, &job_settings, report.as_ref()),
        ));
    }

    /// Starts the error models of the current report unless they are there or under way.
    pub fn ensure_error_models(&mut self) {
        let (Some(loaded), Some(report)) = (&self.loaded, &self.report) else {
            return;
        };
        let key = report_key(report);
        let current = self
            .error_models
            .as_ref()
            .is_some_and(|m| Arc::ptr_eq(&m.report, report));
        let under_way = self.modelling.as_ref().is_some_and(|job| job.is_for(&key));
        if current || under_way || self.error_models_failure(report).is_some() {
            return;
        }
        let corrected = Arc::clone(&loaded.corrected);
        let job_report = Arc::clone(report);
        self.modelling = Some(Job::start(
            key,
            corrected.measurement_count() <= INLINE_MEASUREMENTS,
            self.waker.as_ref(),
            move || error_models(&corrected, &job_report),
        ));
        self.poll();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Polls until no job of `running` is left, as frames would.
    fn poll_until(session: &mut LiveTrial, running: impl Fn(&LiveTrial) -> bool) {
        for _ in 0..1000 {
            session.poll();
            if !running(session) {
                return;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        panic!("the job never ended");
    }

    #[test]
    fn a_job_that_panics_is_said_and_not_started_again_every_frame() {
        let mut session = LiveTrial::demo();
        let shown = Settings::default();
        session.ensure_analysis(&shown);
        poll_until(&mut session, LiveTrial::analysing);
        let last_good = Arc::clone(session.report.as_ref().expect("the demo analysed"));
        let asked = Settings {
            order: 5,
            ..shown.clone()
        };
        session.analysing = Some(Job::start(
            asked.clone(),
            false,
            None,
            || -> Result<Report, String> { panic!("a fault in the analysis") },
        ));
        poll_until(&mut session, LiveTrial::analysing);
        let error = session.analysis_error.clone().unwrap_or_default();
        assert!(error.contains("internal error"), "{error}");
        assert!(
            session
                .report
                .as_ref()
                .is_some_and(|r| Arc::ptr_eq(r, &last_good)),
            "the last good results stay"
        );
        session.ensure_analysis(&asked);
        assert!(!session.analysing(), "the same settings are not analysed again");

        session.sweeping = Some(Job::start(asked.clone(), false, None, || -> Sweep {
            panic!("a fault in the sweep")
        }));
        poll_until(&mut session, LiveTrial::sweeping);
        let sweep = session.sweep.clone().expect("the failed sweep is shown");
        assert!(sweep.columns.iter().all(|c| c.outcome.is_err()));
        assert!(sweep.columns.iter().any(|c| c.order == asked.order));
        session.ensure_sweep(&asked);
        assert!(!session.sweeping(), "the sweep is not started again");

        let report = Arc::clone(&last_good);
        session.modelling = Some(Job::start(
            report_key(&report),
            false,
            None,
            || -> Vec<SensorErrorModel> { panic!("a fault in the error models") },
        ));
        poll_until(&mut session, LiveTrial::modelling);
        assert!(
            session
                .error_models_failure(&report)
                .is_some_and(|why| why.contains("internal error"))
        );
        session.ensure_error_models();
        assert!(!session.modelling(), "the error models are not started again");
    }
}
