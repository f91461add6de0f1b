//! The logic layer: loading, position correction, windows, fitting, residuals,
//! statistics, reports, exports and simulation. Nothing here knows about the GUI.

pub mod analyze;
pub mod calibrated;
pub mod distributions;
pub mod error;
pub mod error_model;
pub mod fit;
pub mod geometry;
pub mod io;
pub mod motion;
pub mod rangerate;
pub mod report;
pub mod residuals;
pub mod robust;
pub mod simulate;
pub mod simulate_large;
pub mod stats;
pub mod trial;
pub mod validate;
pub mod window;

pub use analyze::{Settings, WindowMode, analyze};
pub use error::{AnalysisError, LoadError};
pub use geometry::{CorrectedTrial, correct_trial};
pub use report::Report;
pub use trial::Trial;
