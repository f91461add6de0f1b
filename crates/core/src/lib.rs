//! Boresight's core: the trial model and the method, from position correction to the
//! verdicts (windows, the reference fit, residuals, both methods' statistics, the error
//! model, robust statistics, tolerances, and the notices of a result). It reads and
//! writes no file formats and knows nothing of a GUI or a command line;
//! `docs/method.md` describes the method and `ARCHITECTURE.md` maps it to these files.

pub mod acceptance;
pub mod analyze;
pub mod calibrated;
pub mod checks;
pub mod clock;
pub mod error;
pub mod error_model;
pub mod fit;
pub mod geodesy;
pub mod geometry;
pub mod input_match;
pub mod left_out;
pub mod load_context;
pub mod motion;
pub mod notices;
pub mod plausibility;
pub mod pooled;
pub mod quantity;
pub mod rangerate;
pub mod report;
pub mod residuals;
pub mod robust;
pub mod settings;
pub mod stats;
pub mod sweep;
#[cfg(test)]
pub(crate) mod test_support;
pub mod trial;
pub mod window;
pub mod window_analysis;

pub use analyze::{analyze, analyze_with_rule, reanalyze};
pub use error::{AnalysisError, LoadError};
pub use geometry::{CorrectedTrial, correct_trial};
pub use quantity::{Parameter, RowKind};
pub use report::Report;
pub use settings::{AnalysisChoice, ManualSpan, Settings, WindowMode};
pub use trial::Trial;
