//! File dialogs the workbench is waiting on. A dialog runs on its own thread and its
//! answer is polled once a frame; an answer that comes back at once, empty, means no
//! dialog could open here, and the workbench says how to type the path instead.

use std::path::PathBuf;
use std::sync::mpsc::{Receiver, TryRecvError};
use std::time::{Duration, Instant};

use crate::action::{Action, SaveTarget};
use crate::workbench::Workbench;

/// A dialog answer this quick means no dialog was shown (no desktop portal).
const NO_DIALOG_WITHIN: Duration = Duration::from_millis(400);

const NO_DIALOG: &str = "No file dialog could open here (no desktop portal?). Type the path in the box in the side panel and press the button again.";

pub(crate) enum PendingDialog {
    Open(Receiver<Option<Vec<PathBuf>>>, Instant),
    /// A rename or limits file (the first path picked).
    OneFile(Receiver<Option<Vec<PathBuf>>>, Instant, OneFile),
    Save(Receiver<Option<PathBuf>>, Instant, SaveTarget),
    Session(Receiver<Option<PathBuf>>, Instant),
}

/// What a single picked file is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum OneFile {
    Renames,
    Limits,
}

/// What became of a dialog this frame.
enum Answer<T> {
    Picked(T),
    /// Closed at once without an answer: no dialog could open.
    NoDialog,
    /// Cancelled by the user, or its thread ended.
    Closed,
    Waiting(Receiver<Option<T>>),
}

fn answer<T>(receiver: Receiver<Option<T>>, started: Instant) -> Answer<T> {
    match receiver.try_recv() {
        Ok(Some(picked)) => Answer::Picked(picked),
        Ok(None) if started.elapsed() < NO_DIALOG_WITHIN => Answer::NoDialog,
        Ok(None) | Err(TryRecvError::Disconnected) => Answer::Closed,
        Err(TryRecvError::Empty) => Answer::Waiting(receiver),
    }
}

impl Workbench {
    pub(crate) fn pick_files_to_open(&mut self) {
        self.pending_dialog = Some(PendingDialog::Open(self.dialogs.pick_csv_files(), Instant::now()));
    }

    pub(crate) fn pick_one_file(&mut self, purpose: OneFile) {
        self.pending_dialog = Some(PendingDialog::OneFile(
            self.dialogs.pick_csv_files(),
            Instant::now(),
            purpose,
        ));
    }

    pub(crate) fn pick_session_to_open(&mut self) {
        self.pending_dialog = Some(PendingDialog::Session(
            self.dialogs.pick_session_file(),
            Instant::now(),
        ));
    }

    pub(crate) fn pick_save_path(&mut self, target: SaveTarget) {
        let (name, extension) = target.default_name();
        self.pending_dialog = Some(PendingDialog::Save(
            self.dialogs.pick_save_path(&name, extension),
            Instant::now(),
            target,
        ));
    }

    /// Carries out a dialog's answer once it is there.
    pub(crate) fn poll_dialog(&mut self) {
        let Some(pending) = self.pending_dialog.take() else {
            return;
        };
        match pending {
            PendingDialog::Open(receiver, started) => match answer(receiver, started) {
                Answer::Picked(paths) => self.open_paths(paths),
                Answer::NoDialog => self.notify(NO_DIALOG, true),
                Answer::Closed => {}
                Answer::Waiting(receiver) => {
                    self.pending_dialog = Some(PendingDialog::Open(receiver, started));
                }
            },
            PendingDialog::OneFile(receiver, started, purpose) => match answer(receiver, started) {
                Answer::Picked(paths) => {
                    if let Some(path) = paths.into_iter().next() {
                        self.use_one_file(purpose, &path);
                    }
                }
                Answer::NoDialog => self.notify(NO_DIALOG, true),
                Answer::Closed => {}
                Answer::Waiting(receiver) => {
                    self.pending_dialog = Some(PendingDialog::OneFile(receiver, started, purpose));
                }
            },
            PendingDialog::Save(receiver, started, target) => match answer(receiver, started) {
                Answer::Picked(path) => self.choose_save_path(target, path, false),
                Answer::NoDialog => self.open_save_prompt(target),
                Answer::Closed => {}
                Answer::Waiting(receiver) => {
                    self.pending_dialog = Some(PendingDialog::Save(receiver, started, target));
                }
            },
            PendingDialog::Session(receiver, started) => match answer(receiver, started) {
                Answer::Picked(path) => self.open_session(&path),
                Answer::NoDialog => self.notify(NO_DIALOG, true),
                Answer::Closed => {}
                Answer::Waiting(receiver) => {
                    self.pending_dialog = Some(PendingDialog::Session(receiver, started));
                }
            },
        }
    }

    fn use_one_file(&mut self, purpose: OneFile, path: &std::path::Path) {
        match purpose {
            OneFile::Renames => {
                self.settings.load.rename = path.display().to_string();
                self.apply(&Action::Reload);
            }
            OneFile::Limits => self.use_limits(path),
        }
    }
}
