//! Every table an analysis exports, in one list: `analyze`'s export flags and the
//! batch's partitions both write through it, so a new table cannot reach one and not
//! the other.

use std::io::Write;

use super::calibrated::write_calibrated;
use super::error_model::write_error_model;
use super::export::{write_fit, write_per_target, write_residuals, write_results, write_window_stats};
use boresight_core::error_model::SensorErrorModel;
use boresight_core::report::Report;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableKind {
    Results,
    Calibrated,
    PerTarget,
    WindowStats,
    Residuals,
    Fit,
    ErrorModel,
}

impl TableKind {
    pub const ALL: [TableKind; 7] = [
        TableKind::Results,
        TableKind::Calibrated,
        TableKind::PerTarget,
        TableKind::WindowStats,
        TableKind::Residuals,
        TableKind::Fit,
        TableKind::ErrorModel,
    ];

    /// The table's folder in a batch's Hive partitions.
    #[must_use]
    pub fn partition_name(self) -> &'static str {
        match self {
            TableKind::Results => "results",
            TableKind::Calibrated => "calibrated",
            TableKind::PerTarget => "per_target",
            TableKind::WindowStats => "window_stats",
            TableKind::Residuals => "residuals",
            TableKind::Fit => "fit",
            TableKind::ErrorModel => "error_model",
        }
    }

    /// The name a save of this table suggests: its partition name as a CSV file.
    #[must_use]
    pub fn file_name(self) -> String {
        format!("{}.csv", self.partition_name())
    }

    /// The table in words, for a save's title ("the residuals").
    #[must_use]
    pub fn description(self) -> &'static str {
        match self {
            TableKind::Results => "the results table",
            TableKind::Calibrated => "the calibrated table",
            TableKind::PerTarget => "the per-target table",
            TableKind::WindowStats => "the window statistics",
            TableKind::Residuals => "the residuals",
            TableKind::Fit => "the reference fit",
            TableKind::ErrorModel => "the error-model table",
        }
    }

    /// Writes the table as CSV; `models` is only read by the error-model table.
    ///
    /// # Errors
    /// The writer fails.
    pub fn write(
        self,
        report: &Report,
        models: &[SensorErrorModel],
        out: &mut dyn Write,
    ) -> std::io::Result<()> {
        match self {
            TableKind::Results => write_results(report, out),
            TableKind::Calibrated => write_calibrated(report, out),
            TableKind::PerTarget => write_per_target(report, out),
            TableKind::WindowStats => write_window_stats(report, out),
            TableKind::Residuals => write_residuals(report, out),
            TableKind::Fit => write_fit(report, out),
            TableKind::ErrorModel => write_error_model(models, out),
        }
    }
}
