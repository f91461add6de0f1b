//! A file's bytes as the loader reads them: mapped from the system's file cache where
//! it allows, else read into memory once.
//!
//! Reading a file copies it into memory the process has never used, and on the
//! machines we measured fresh memory costs more than the copy: reading a trial's
//! recordings into buffers was a quarter of its load. A mapping shares the cached
//! pages instead, and pages already parsed are handed back (`done_with`), so a large
//! file never counts whole against the process's memory.
#![allow(unsafe_code)]

use std::fs::File;
use std::io::Read;
use std::ops::Range;

/// Pages handed back are whole pages of this many bytes (the common size; on a system
/// with larger pages the hint covers less or is refused, which only costs memory).
const PAGE_BYTES: usize = 4096;

pub(super) enum FileBytes {
    Mapped(memmap2::Mmap),
    Read(Vec<u8>),
}

impl FileBytes {
    /// The contents of `file`: mapped when it is a regular, non-empty file the system
    /// can map, else read (pipes, special files).
    ///
    /// # Errors
    /// The file cannot be read.
    pub fn of(file: &mut File) -> std::io::Result<Self> {
        let metadata = file.metadata()?;
        if metadata.is_file() && metadata.len() > 0 {
            // SAFETY: the map is read-only, and the loader only reads it. Another
            // program truncating the file while it loads would make reads past the
            // new end fault (SIGBUS); that is the same contract every tool that maps
            // its inputs (ripgrep, linkers) accepts for a file being read.
            if let Ok(map) = unsafe { memmap2::Mmap::map(&*file) } {
                #[cfg(unix)]
                let _ = map.advise(memmap2::Advice::Sequential);
                return Ok(FileBytes::Mapped(map));
            }
        }
        let mut bytes = Vec::with_capacity(usize::try_from(metadata.len()).unwrap_or(0));
        file.read_to_end(&mut bytes)?;
        Ok(FileBytes::Read(bytes))
    }

    pub fn bytes(&self) -> &[u8] {
        match self {
            FileBytes::Mapped(map) => map,
            FileBytes::Read(bytes) => bytes,
        }
    }

    /// The loader will not read `range` again: a mapped file's whole pages in it leave
    /// the process's memory (they stay cached by the system).
    pub fn done_with(&self, range: Range<usize>) {
        #[cfg(unix)]
        if let FileBytes::Mapped(map) = self {
            let start = range.start.next_multiple_of(PAGE_BYTES);
            let end = range.end.min(map.len()) / PAGE_BYTES * PAGE_BYTES;
            if end > start {
                // SAFETY: dropping pages of a read-only shared file mapping only makes
                // the next read of them fault them in again from the file cache, with
                // the file's contents, which are what the map showed before; slices
                // into these pages stay valid.
                let _ = unsafe {
                    map.unchecked_advise_range(memmap2::UncheckedAdvice::DontNeed, start, end - start)
                };
            }
        }
        #[cfg(not(unix))]
        let _ = range;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mapped_file_reads_the_same_after_its_pages_are_handed_back() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("tracks.csv");
        let text: Vec<u8> = (0..10 * PAGE_BYTES).map(|i| b'0' + (i % 10) as u8).collect();
        std::fs::write(&path, &text).unwrap();
        let contents = FileBytes::of(&mut File::open(&path).unwrap()).unwrap();
        assert!(matches!(contents, FileBytes::Mapped(_)));
        assert_eq!(contents.bytes(), &text[..]);
        contents.done_with(100..7 * PAGE_BYTES + 5);
        assert_eq!(contents.bytes(), &text[..]);
        // An empty file is not mapped (a zero-length map is refused on some systems).
        let empty = dir.path().join("empty.csv");
        std::fs::write(&empty, b"").unwrap();
        let contents = FileBytes::of(&mut File::open(&empty).unwrap()).unwrap();
        assert!(matches!(contents, FileBytes::Read(ref b) if b.is_empty()));
    }
}
