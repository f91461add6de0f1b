//! The one table model of exports and the screen (`model.rs`: columns and typed cells,
//! the CSV writer and the number format) and every table Boresight exports: the method
//! §7 results, residuals and fit (`export.rs`), the calibrated, error-model and
//! acceptance tables, the list of tables `analyze` and `batch` write (`kind.rs`), and
//! where an export goes (`export_file.rs`: CSV, or with the `parquet` feature Parquet,
//! `parquet.rs`).

pub mod acceptance;
pub mod calibrated;
pub mod error_model;
pub mod export;
pub mod export_file;
pub mod kind;
pub mod model;
#[cfg(feature = "parquet")]
pub(crate) mod parquet;

/// What every row of a Parquet export carries besides its table's columns.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TableTag {
    /// The trial's name (a session's name, a manifest's `trial`, or `--trial`).
    pub trial: String,
    /// method §11.1 epoch: whole seconds since 1970 UTC, when the files carry clock time.
    pub epoch_unix_s: Option<i64>,
}
