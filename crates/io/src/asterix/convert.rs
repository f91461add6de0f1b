//! `boresight convert`'s writer: ASTERIX CAT048 measurements as a tracks CSV (method
//! §13), which loads as any tracks file does.

use std::io::Write;

use super::TrackRow;
use crate::tables::model::{format_number, write_table};

/// method §13: ASTERIX measurements as a tracks CSV,
/// `time_utc,sensor,target,range_m,azimuth_deg`, times with the digits they need.
///
/// # Errors
/// The writer fails.
pub fn write_converted<W: Write>(rows: &[TrackRow], out: W) -> std::io::Result<()> {
    write_table(
        out,
        &["time_utc", "sensor", "target", "range_m", "azimuth_deg"],
        rows.iter().map(|r| {
            vec![
                boresight_core::clock::utc_text(r.utc_ns),
                r.sensor.clone(),
                r.target.clone(),
                format_number(r.range_m),
                format_number(r.azimuth_deg),
            ]
        }),
    )
}
