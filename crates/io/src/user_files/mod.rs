//! The files a user writes and reads back: session files (`session.rs`), batch
//! manifests (`manifest.rs`) and acceptance limits (`limits.rs`), and the SHA-256 of
//! input files that sessions and reports name them by (`input_hash.rs`).

pub mod input_hash;
pub mod limits;
pub mod manifest;
pub mod session;
