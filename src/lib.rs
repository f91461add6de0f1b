//! Boresight's command line (`boresight analyze`, `batch`, `simulate`, `validate`, …):
//! the same functions the workbench calls, from `boresight-core`, `boresight-io` and
//! `boresight-sim`. The binary opens the workbench (`boresight-app`) when given no
//! subcommand.

pub mod cli;
