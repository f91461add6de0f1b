//! The SHA-256 of an input file: the report's provenance and a session file name each
//! input by it, so a changed file is noticed.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::SystemTime;

use sha2::{Digest, Sha256};

/// The SHA-256 of `bytes`, in lower-case hex.
#[must_use]
pub(crate) fn sha256_of(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// The hashes of files read this run, shared between threads: a file whose length and
/// modification time are what they were when it was hashed is not read again. The
/// workbench keeps one, so checking a session's inputs when it opens and naming them
/// when it is saved again read a day's recordings once, not at every save.
#[derive(Debug, Clone, Default)]
pub struct KnownHashes(Arc<Mutex<HashMap<PathBuf, Hashed>>>);

/// A file's length and modification time when it was hashed, and its hash.
type Hashed = (u64, SystemTime, String);

impl KnownHashes {
    /// The SHA-256 of the file at `path`, read only if it is new or has changed.
    ///
    /// # Errors
    /// The file cannot be read.
    pub fn of_file(&self, path: &Path) -> std::io::Result<String> {
        let file = std::fs::canonicalize(path)?;
        let meta = std::fs::metadata(&file)?;
        let stamp = (meta.len(), meta.modified()?);
        // A poisoned lock (a panicked hasher) only costs reading the file again.
        if let Ok(known) = self.0.lock()
            && let Some((len, modified, sha)) = known.get(&file)
            && (*len, *modified) == stamp
        {
            return Ok(sha.clone());
        }
        let sha = sha256_of(&std::fs::read(&file)?);
        if let Ok(mut known) = self.0.lock() {
            known.insert(file, (stamp.0, stamp.1, sha.clone()));
        }
        Ok(sha)
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_file_is_not_read_again_until_its_length_or_time_changes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.csv");
        std::fs::write(&path, "time_s,range_m\n").unwrap();
        let known = KnownHashes::default();
        let first = known.of_file(&path).unwrap();
        assert_eq!(first, sha256_of(b"time_s,range_m\n"));
        // Other bytes of the same length, the old time put back: taken as known.
        let modified = std::fs::metadata(&path).unwrap().modified().unwrap();
        std::fs::write(&path, "time_s,range_x\n").unwrap();
        std::fs::File::options()
            .write(true)
            .open(&path)
            .unwrap()
            .set_modified(modified)
            .unwrap();
        assert_eq!(known.of_file(&path).unwrap(), first, "read again");
        // Another length: read again.
        std::fs::write(&path, "time_s,range_km\n").unwrap();
        assert_eq!(known.of_file(&path).unwrap(), sha256_of(b"time_s,range_km\n"));
        assert!(known.of_file(&dir.path().join("missing.csv")).is_err());
    }
}
