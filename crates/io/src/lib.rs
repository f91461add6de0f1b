//! Every file format Boresight reads and writes. `load/`: the trial loader with its CSV
//! rows, header recognition, import profiles, renames and NMEA; `asterix/`: ASTERIX
//! CAT048 recordings (and `boresight convert`'s writer); `tables/`: the table model and
//! every table export (CSV and, with the `parquet` feature, Parquet); `report/` (the
//! `report` feature): the trial report, HTML with SVG plots; `user_files/`: the files a
//! user writes and reads back (sessions, batch manifests, limits) and the input hashes
//! they name files by; `output/`: how every file is written (atomically, never over an
//! input); `manual_span.rs`: a manual window from the text a user types. The method
//! itself is in `boresight-core`.

pub mod asterix;
pub mod load;
pub mod manual_span;
pub mod output;
pub mod palette;
#[cfg(feature = "report")]
pub mod report;
pub mod tables;
pub mod time_style;
pub mod user_files;
