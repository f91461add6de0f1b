//! The loaded trial and its analysis, with loading and analysis off the UI thread
//! when they could take longer than a frame.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use crate::analysis::analyze::{WindowMode, reanalyze};
use crate::analysis::io::TrialLoader;
use crate::analysis::simulate::{Scenario, simulate};
use crate::analysis::{CorrectedTrial, LoadError, Report, Settings, correct_trial};

/// Work below these sizes runs inline: it finishes within a frame.
const INLINE_LOAD_BYTES: u64 = 4 << 20;
const INLINE_ANALYSIS_MEASUREMENTS: usize = 200_000;

/// Whether an analysis finishes within a frame: a small trial, or hand-picked windows
/// holding few reference points (however large the trial, only they are fitted and pooled).
fn is_quick(corrected: &CorrectedTrial, settings: &Settings) -> bool {
    let trial_size = corrected.measurement_count();
    if trial_size <= INLINE_ANALYSIS_MEASUREMENTS {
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
    in_spans <= INLINE_ANALYSIS_MEASUREMENTS / 8
}

/// One input of the trial: a file on disk or bytes held in memory (the demo).
#[derive(Debug, Clone)]
pub enum Source {
    File(PathBuf),
    Memory { name: String, bytes: Arc<[u8]> },
}

impl Source {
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
}

/// Progress of a background load: bytes read out of all.
pub struct LoadProgress {
    pub done: Arc<AtomicU64>,
    pub total: u64,
}

type LoadOutcome = Result<(Vec<Source>, CorrectedTrial), LoadError>;

/// Loads sources into a corrected trial (SPEC §1–§2).
///
/// # Errors
/// The first source that breaks a SPEC §1 rule.
pub fn load_sources(sources: &[Source], bytes_read: &Arc<AtomicU64>) -> Result<CorrectedTrial, LoadError> {
    let mut loader = TrialLoader::with_progress(Arc::clone(bytes_read));
    for source in sources {
        match source {
            Source::File(path) => loader.add_path(path)?,
            Source::Memory { name, bytes } => {
                let stem = name.strip_suffix(".csv").unwrap_or(name);
                loader.add_bytes(name, stem, bytes)?;
            }
        }
    }
    Ok(correct_trial(loader.finish()?))
}

/// The trial, its current report and the jobs under way.
#[derive(Default)]
pub struct Session {
    pub loaded: Option<Loaded>,
    /// The last report; stays on screen until a new one replaces it.
    pub report: Option<Arc<Report>>,
    /// Settings of `report` (or of the failed analysis).
    analysed: Option<Settings>,
    pub analysis_error: Option<String>,
    pub load_error: Option<String>,
    pub load_warning: Option<String>,
    pending_load: Option<(Receiver<LoadOutcome>, LoadProgress, bool)>,
    pending_analysis: Option<(Receiver<Result<Report, String>>, Settings)>,
    /// How the last load ended (files loaded, or the error), until the UI takes it.
    load_outcome: Option<Result<usize, String>>,
}

impl Session {
    /// A session on the built-in simulated ship trial.
    #[must_use]
    pub fn demo() -> Self {
        let mut session = Session::default();
        session.load_demo();
        session
    }

    /// Replaces the trial with the demo trial.
    pub fn load_demo(&mut self) {
        let simulation = simulate(Scenario::ShipTrial, super::DEMO_SEED);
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
        *self = Session::default();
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
        self.start_load(sources, false);
    }

    fn start_load(&mut self, sources: Vec<Source>, is_demo: bool) {
        self.load_error = None;
        let total_bytes: u64 = sources.iter().map(Source::size).sum();
        let progress = LoadProgress {
            done: Arc::new(AtomicU64::new(0)),
            total: total_bytes,
        };
        if total_bytes <= INLINE_LOAD_BYTES {
            let outcome = load_sources(&sources, &progress.done).map(|c| (sources, c));
            self.finish_load(outcome, is_demo);
            return;
        }
        let (sender, receiver) = channel();
        let done = Arc::clone(&progress.done);
        std::thread::spawn(move || {
            let outcome = load_sources(&sources, &done).map(|c| (sources, c));
            let _ = sender.send(outcome);
        });
        self.pending_load = Some((receiver, progress, is_demo));
    }

    fn finish_load(&mut self, outcome: LoadOutcome, is_demo: bool) {
        match outcome {
            Ok((sources, corrected)) => {
                self.load_outcome = Some(Ok(sources.len()));
                self.load_warning = (corrected.outside_attitude > 0).then(|| {
                    format!(
                        "{} measurements lie outside the attitude series; the nearest attitude sample was used",
                        corrected.outside_attitude
                    )
                });
                self.loaded = Some(Loaded {
                    sources,
                    corrected: Arc::new(corrected),
                    is_demo,
                });
                self.analysed = None;
                self.report = None;
            }
            Err(e) => {
                self.load_error = Some(e.to_string());
                self.load_outcome = Some(Err(e.to_string()));
            }
        }
    }

    /// How the last load ended, once: for a message in the UI.
    pub fn take_load_outcome(&mut self) -> Option<Result<usize, String>> {
        self.load_outcome.take()
    }

    /// Progress of a load under way, as a fraction.
    #[must_use]
    pub fn load_progress(&self) -> Option<f32> {
        self.pending_load
            .as_ref()
            .map(|(_, p, _)| p.done.load(Ordering::Relaxed) as f32 / p.total.max(1) as f32)
    }

    /// True while an analysis runs in the background.
    #[must_use]
    pub fn analysing(&self) -> bool {
        self.pending_analysis.is_some()
    }

    /// Collects finished background work; call once per frame.
    pub fn poll(&mut self) {
        if let Some((receiver, _, is_demo)) = &self.pending_load {
            let is_demo = *is_demo;
            match receiver.try_recv() {
                Ok(outcome) => {
                    self.pending_load = None;
                    self.finish_load(outcome, is_demo);
                }
                Err(TryRecvError::Disconnected) => {
                    self.pending_load = None;
                    self.load_error = Some("loading stopped unexpectedly".into());
                    self.load_outcome = Some(Err("loading stopped unexpectedly".into()));
                }
                Err(TryRecvError::Empty) => {}
            }
        }
        if let Some((receiver, settings)) = &self.pending_analysis {
            match receiver.try_recv() {
                Ok(outcome) => {
                    let settings = settings.clone();
                    self.pending_analysis = None;
                    self.finish_analysis(outcome, settings);
                }
                Err(TryRecvError::Disconnected) => self.pending_analysis = None,
                Err(TryRecvError::Empty) => {}
            }
        }
    }

    fn finish_analysis(&mut self, outcome: Result<Report, String>, settings: Settings) {
        match outcome {
            Ok(report) => {
                self.report = Some(Arc::new(report));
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
        let busy_with_same = self.pending_analysis.as_ref().is_some_and(|(_, s)| s == settings);
        if self.analysed.as_ref() == Some(settings) || busy_with_same {
            return;
        }
        let corrected = Arc::clone(&loaded.corrected);
        // The report always belongs to the loaded trial (a load clears it), so its
        // unchanged windows can be reused.
        let previous = self.report.clone();
        if is_quick(&corrected, settings) {
            let outcome = reanalyze(&corrected, settings, previous.as_deref()).map_err(|e| e.to_string());
            self.pending_analysis = None;
            self.finish_analysis(outcome, settings.clone());
            return;
        }
        let (sender, receiver) = channel();
        let job_settings = settings.clone();
        std::thread::spawn(move || {
            let outcome = reanalyze(&corrected, &job_settings, previous.as_deref());
            let _ = sender.send(outcome.map_err(|e| e.to_string()));
        });
        // A newer request replaces an older one; the older result is dropped unseen.
        self.pending_analysis = Some((receiver, settings.clone()));
    }
}
