//! The workbench's tests, headless (egui_kittest), as modules of one test binary.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test] fns

mod monkey;
mod workbench;

/// The `boresight` command beside this test binary: three tests check that the
/// workbench's exports and sessions are what the command line makes of the same input.
/// `cargo test` from the workspace builds it first (its own tests need it).
fn boresight_binary() -> std::path::PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().and_then(std::path::Path::parent).unwrap();
    let binary = profile_dir.join(format!("boresight{}", std::env::consts::EXE_SUFFIX));
    assert!(
        binary.exists(),
        "{} is missing: run `cargo test` from the workspace root (or `cargo build`) first",
        binary.display()
    );
    binary
}
