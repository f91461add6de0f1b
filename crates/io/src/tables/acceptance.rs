//! The acceptance table: one row per (sensor, parameter) with a limit, in results
//! order, numbers as every other table writes them (shortest round trip), verdicts
//! `within`, `exceeds`, `not shown` or empty.

use std::io::Write;

use super::model::{format_number, write_table};
use boresight_core::acceptance::{AcceptanceRow, Tolerance};

pub(crate) const ACCEPTANCE_COLUMNS: [&str; 14] = [
    "sensor",
    "parameter",
    "unit",
    "n",
    "bias",
    "bias_limit",
    "bias_low_90",
    "bias_high_90",
    "bias_verdict",
    "precision_cal",
    "precision_limit",
    "precision_low_95",
    "precision_high_95",
    "precision_verdict",
];

fn number(value: Option<f64>) -> String {
    value.map(format_number).unwrap_or_default()
}

fn verdict(value: Option<Tolerance>) -> String {
    value.map(|v| v.as_str().to_owned()).unwrap_or_default()
}

/// The cells of one row, as the CSV writes them.
#[must_use]
pub(crate) fn acceptance_cells(row: &AcceptanceRow) -> Vec<String> {
    vec![
        row.sensor.clone(),
        row.kind.name().to_owned(),
        row.kind.unit().to_owned(),
        row.n.to_string(),
        number(row.bias),
        number(row.bias_limit),
        number(row.bias_90.map(|i| i.0)),
        number(row.bias_90.map(|i| i.1)),
        verdict(row.bias_verdict),
        number(row.precision),
        number(row.precision_limit),
        number(row.precision_95.map(|i| i.0)),
        number(row.precision_95.map(|i| i.1)),
        verdict(row.precision_verdict),
    ]
}

/// Writes the acceptance table as CSV.
///
/// # Errors
/// The writer fails.
pub fn write_acceptance(rows: &[AcceptanceRow], out: &mut dyn Write) -> std::io::Result<()> {
    write_table(out, &ACCEPTANCE_COLUMNS, rows.iter().map(acceptance_cells))
}
