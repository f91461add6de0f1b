//! The workbench's tests, headless (egui_kittest), as modules of one test binary.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test] fns

mod harness;
mod monkey;
mod workbench;
