//! File dialogs behind a trait, so tests can inject paths and a machine without a
//! desktop portal falls back to typed paths. Dialogs run on their own thread: the
//! window keeps drawing while one is open.

use std::path::PathBuf;
use std::sync::mpsc::{Receiver, channel};

/// Opens file dialogs; each answer arrives on the returned channel (`None`: cancelled
/// or no dialog could open).
pub trait FileDialogs {
    fn pick_csv_files(&self) -> Receiver<Option<Vec<PathBuf>>>;
    fn pick_save_path(&self, default_name: &str, extension: &str) -> Receiver<Option<PathBuf>>;
    /// One session file (`.boresight.json`) to open.
    fn pick_session_file(&self) -> Receiver<Option<PathBuf>>;
}

/// The desktop's dialogs through rfd (xdg-portal on Linux).
pub(crate) struct RfdDialogs;

impl FileDialogs for RfdDialogs {
    fn pick_csv_files(&self) -> Receiver<Option<Vec<PathBuf>>> {
        let (sender, receiver) = channel();
        std::thread::spawn(move || {
            let picked = rfd::FileDialog::new()
                .add_filter(
                    "Trial files",
                    &[
                        "csv", "txt", "tsv", "nmea", "log", "ast", "asterix", "pcap", "cap",
                    ],
                )
                .add_filter("All files", &["*"])
                .pick_files();
            let _ = sender.send(picked);
        });
        receiver
    }

    fn pick_save_path(&self, default_name: &str, extension: &str) -> Receiver<Option<PathBuf>> {
        let (sender, receiver) = channel();
        let name = default_name.to_owned();
        let extension = extension.to_owned();
        std::thread::spawn(move || {
            let picked = rfd::FileDialog::new()
                .set_file_name(name)
                .add_filter(extension.to_uppercase(), &[extension.as_str()])
                .save_file();
            let _ = sender.send(picked);
        });
        receiver
    }

    fn pick_session_file(&self) -> Receiver<Option<PathBuf>> {
        let (sender, receiver) = channel();
        std::thread::spawn(move || {
            let picked = rfd::FileDialog::new()
                .add_filter("Boresight session", &["json"])
                .add_filter("All files", &["*"])
                .pick_file();
            let _ = sender.send(picked);
        });
        receiver
    }
}

/// Answers every dialog at once with fixed paths (tests, scripted use).
pub struct FixedDialogs {
    pub open: Option<Vec<PathBuf>>,
    pub save: Option<PathBuf>,
}

impl FileDialogs for FixedDialogs {
    fn pick_csv_files(&self) -> Receiver<Option<Vec<PathBuf>>> {
        let (sender, receiver) = channel();
        let _ = sender.send(self.open.clone());
        receiver
    }

    fn pick_save_path(&self, _default_name: &str, _extension: &str) -> Receiver<Option<PathBuf>> {
        let (sender, receiver) = channel();
        let _ = sender.send(self.save.clone());
        receiver
    }

    /// The first of the files to open.
    fn pick_session_file(&self) -> Receiver<Option<PathBuf>> {
        let (sender, receiver) = channel();
        let _ = sender.send(self.open.as_ref().and_then(|paths| paths.first().cloned()));
        receiver
    }
}
