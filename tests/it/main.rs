//! Every integration test of the command line and the library crates, as modules of one
//! test binary: one link instead of one per file. The workbench's tests are in
//! `crates/app/tests/`, but for the three that compare it with the command line
//! (`workbench_parity.rs`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test] fns

mod acceptance;
mod architecture;
mod asterix;
mod batch;
mod cli;
mod common;
mod docs;
mod edge_cases;
mod error_model;
mod first_hour;
mod loader_props;
mod parallel_load;
mod parquet;
mod partial;
mod pipeline;
mod plausibility;
mod real_exports;
mod real_trial;
mod report;
mod robust;
mod session;
mod validation;
#[cfg(feature = "gui")]
mod workbench_parity;
