//! Boresight: how biased and how precise is each of a ship's sensors?
//!
//! - [`analysis`]: the logic layer (loading, position correction, windows, the
//!   polynomial reference fit, residuals, statistics, reports, exports, simulation).
//!   It follows `SPEC.md` and knows nothing of the GUI.
//! - [`cli`]: the headless commands.
//! - `app` (feature `gui`): the workbench window.

pub mod analysis;
pub mod cli;

#[cfg(feature = "gui")]
pub mod app;
