//! Saving and opening session files without freezing the window: both read every input
//! for its SHA-256, seconds for a day's recordings, so the hashing runs on a thread and
//! the status bar counts the files. Opening then loads the files like any other open,
//! and the session's settings are applied once they have loaded.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::job::Job;
use crate::session_dialog::{self, OpeningSession};
use crate::settings::UiSettings;
use crate::workbench::Workbench;
use boresight_io::output::write_atomically;
use boresight_io::user_files::input_hash::KnownHashes;
use boresight_io::user_files::session::{InputState, SessionFile, session_name};

/// How many of how many files a hashing job has read.
#[derive(Default)]
struct Count {
    done: AtomicUsize,
    total: AtomicUsize,
}

impl Count {
    fn set(&self, done: usize, total: usize) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(done, Ordering::Relaxed);
    }

    fn text(&self) -> String {
        format!(
            "{} of {} files",
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed)
        )
    }
}

/// A session file being hashed on a thread: `T` is what the job ends with.
struct Hashing<T> {
    /// Always there until the job's outcome is taken.
    job: Option<Job<PathBuf, T>>,
    count: Arc<Count>,
}

impl<T: Send + 'static> Hashing<T> {
    fn start(
        path: PathBuf,
        waker: Option<&egui::Context>,
        work: impl FnOnce(&dyn Fn(usize, usize)) -> T + Send + 'static,
    ) -> Self {
        let count = Arc::new(Count::default());
        let counted = Arc::clone(&count);
        let job = Job::start(path, false, waker, move || {
            work(&|done, total| counted.set(done, total))
        });
        Hashing {
            job: Some(job),
            count,
        }
    }
}

/// The session file in use, and the saves and opens of session files under way.
#[derive(Default)]
pub(crate) struct SessionFiles {
    /// The session file last saved or opened (no export may replace it).
    file: Option<PathBuf>,
    /// Its name (Parquet exports and the report carry it).
    name: Option<String>,
    /// A session whose files are loading, and the settings to give back if they fail.
    loading: Option<(OpeningSession, UiSettings)>,
    saving: Option<Hashing<Result<(), String>>>,
    /// The inputs' hashes, kept between saves and opens while the files are unchanged.
    known: KnownHashes,
    checking: Option<Hashing<Result<OpeningSession, String>>>,
}

impl SessionFiles {
    pub fn file(&self) -> Option<&Path> {
        self.file.as_deref()
    }

    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The trial changed: the session file no longer describes it.
    pub fn forget_current(&mut self) {
        self.file = None;
        self.name = None;
    }

    fn use_file(&mut self, path: PathBuf) {
        self.name = Some(session_name(&path));
        self.file = Some(path);
    }

    pub fn busy(&self) -> bool {
        self.saving.is_some() || self.checking.is_some()
    }

    /// What the status bar says while a session file is hashed.
    pub fn status(&self) -> Option<String> {
        if let Some(saving) = &self.saving {
            return Some(format!("saving the session: hashing {}…", saving.count.text()));
        }
        self.checking
            .as_ref()
            .map(|checking| format!("opening the session: checking {}…", checking.count.text()))
    }
}

impl Workbench {
    /// Writes the session file of what the workbench shows now to `path`, its inputs
    /// hashed on a thread.
    pub(crate) fn save_session(&mut self, path: PathBuf) {
        let parts = match session_dialog::session_parts(&self.settings, &self.trial) {
            Ok(parts) => parts,
            Err(e) => {
                self.notify(format!("Could not write {}: {e}", path.display()), true);
                return;
            }
        };
        let job_path = path.clone();
        let known = self.sessions.known.clone();
        self.sessions.saving = Some(Hashing::start(path, self.trial.waker(), move |hashed| {
            let file = SessionFile::of(&job_path, parts, &known, hashed).map_err(|unreadable| {
                format!(
                    "cannot read {} for its hash: {}",
                    unreadable.path.display(),
                    unreadable.error
                )
            })?;
            write_atomically(&job_path, |out| out.write_all(file.to_json().as_bytes()))
                .map_err(|e| e.to_string())
        }));
    }

    /// Reads a session file and checks its inputs on a thread; then opens it, or shows
    /// its dialog when an input moved or changed. A damaged file is reported and
    /// nothing changes.
    pub fn open_session(&mut self, path: &Path) {
        match SessionFile::read(path) {
            Ok(file) => {
                let session_path = path.to_path_buf();
                let known = self.sessions.known.clone();
                self.sessions.checking = Some(Hashing::start(
                    path.to_path_buf(),
                    self.trial.waker(),
                    move |hashed| Ok(OpeningSession::of(session_path, file, &known, hashed)),
                ));
            }
            Err(e) => self.notify(format!("Could not open the session: {e}"), true),
        }
    }

    /// Collects a session save or a session's check once it has ended.
    pub(crate) fn poll_session_jobs(&mut self) {
        if let Some((path, outcome)) = take_ended(&mut self.sessions.saving) {
            match outcome {
                Ok(()) => {
                    session_dialog::remember(&mut self.settings.recent_sessions, &path);
                    self.notify(format!("Wrote the session {}", path.display()), false);
                    self.sessions.use_file(path);
                }
                Err(e) => self.notify(format!("Could not write {}: {e}", path.display()), true),
            }
        }
        if let Some((path, outcome)) = take_ended(&mut self.sessions.checking) {
            match outcome {
                Ok(opening) if opening.intact() => self.open_opening(&opening),
                Ok(opening) => self.opening = Some(opening),
                Err(e) => self.notify(
                    format!("Could not open the session {}: {e}", path.display()),
                    true,
                ),
            }
        }
    }

    /// Takes on the session's settings and loads its files in place of the trial's.
    /// The session's settings are applied when its files have loaded (a new trial
    /// starts clean, then takes the session's windows and view); a failed load gives
    /// back the settings as they were.
    pub(crate) fn open_opening(&mut self, opening: &OpeningSession) {
        let before = self.settings.clone();
        session_dialog::apply_settings(opening, &mut self.settings);
        session_dialog::remember(&mut self.settings.recent_sessions, &opening.path);
        self.trial.profiles.clone_from(&self.settings.import_profiles);
        if self.apply_load_fields() {
            let mut kept = before;
            kept.recent_sessions.clone_from(&self.settings.recent_sessions);
            self.sessions.loading = Some((opening.clone(), kept));
            self.trial.open_exactly(opening.files());
            self.refresh();
        } else {
            self.settings = before;
        }
    }

    /// The files of a session being opened have loaded: its settings and limits apply.
    pub(crate) fn finish_opening_session(&mut self) {
        let Some((opening, _)) = self.sessions.loading.take() else {
            return;
        };
        session_dialog::apply_settings(&opening, &mut self.settings);
        self.use_session_limits(&opening);
        self.sessions.use_file(opening.path);
    }

    /// A session whose files failed to load gives back the settings it replaced.
    pub(crate) fn restore_before_session(&mut self) {
        if let Some((_, before)) = self.sessions.loading.take() {
            self.settings = before;
        }
    }

    /// A session's limits file, when it is still the file that was saved (checked
    /// with the inputs, on the thread).
    fn use_session_limits(&mut self, opening: &OpeningSession) {
        let Some(limits) = &opening.limits else {
            return;
        };
        if limits.state == InputState::Same {
            self.use_limits(Path::new(&limits.path));
        } else {
            self.notify(
                format!(
                    "The session's limits file {} is missing or has changed since it was saved; pick it again with Limits…",
                    limits.path
                ),
                true,
            );
        }
    }
}

/// The job's session path and outcome once it has ended; `None` while it runs.
fn take_ended<T: Send + 'static>(
    slot: &mut Option<Hashing<Result<T, String>>>,
) -> Option<(PathBuf, Result<T, String>)> {
    let (path, result) = Job::take_ended(&mut slot.as_mut()?.job)?;
    *slot = None;
    Some((
        path,
        result.unwrap_or_else(|| Err("the job stopped unexpectedly".to_owned())),
    ))
}
