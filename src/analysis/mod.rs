//! The logic layer: loading, position correction, windows, fitting, residuals,
//! statistics, reports, exports and simulation. Nothing here knows about the GUI.
//! `ARCHITECTURE.md` maps each SPEC section to its file.

pub mod acceptance;
pub mod analyze;
pub mod calibrated;
pub mod checks;
pub mod clock;
pub mod distributions;
pub mod error;
pub mod error_model;
pub mod fit;
pub mod geodesy;
pub mod geometry;
pub mod input_match;
pub mod io;
pub mod load_context;
pub mod motion;
pub mod normality;
pub mod notices;
pub mod palette;
pub mod pooled;
pub mod quantity;
pub mod rangerate;
pub mod report;
pub mod residuals;
pub mod robust;
pub mod settings;
pub mod simulate;
pub mod simulate_geo;
pub mod simulate_large;
pub mod simulate_outliers;
pub mod stats;
pub mod sweep;
pub mod trial;
pub mod validate;
pub mod validate_outliers;
pub mod window;
pub mod window_analysis;

pub use analyze::{analyze, analyze_with_rule, reanalyze};
pub use error::{AnalysisError, LoadError};
pub use geometry::{CorrectedTrial, correct_trial};
pub use quantity::{Parameter, RowKind};
pub use report::Report;
pub use settings::{ManualSpan, Settings, WindowMode};
pub use trial::Trial;
