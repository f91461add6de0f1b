//! Every file format Boresight reads and writes: the CSV loader with its header
//! recognition, import profiles and renames, NMEA, ASTERIX, the exports (CSV and, with
//! the `parquet` feature, Parquet), session files, batch manifests and, with the
//! `report` feature, the trial report (HTML with SVG plots). The method itself is in
//! `boresight-core`.

pub mod acceptance_table;
pub mod asterix;
pub mod calibrated_table;
mod csv_rows;
pub mod error_model_table;
pub mod export;
mod header;
pub mod input_guard;
pub mod input_hash;
pub mod limits;
mod load;
pub mod manifest;
pub mod nmea;
pub mod palette;
#[cfg(feature = "parquet")]
pub mod parquet_table;
pub mod profile;
pub mod rename;
#[cfg(feature = "report")]
pub mod report_html;
#[cfg(feature = "report")]
pub mod report_plots;
#[cfg(feature = "report")]
pub mod report_svg;
mod rows;
pub mod session_file;
pub mod table;
pub mod table_export;
pub mod table_kind;
pub mod time_style;
mod truth_span;

pub use load::*;
