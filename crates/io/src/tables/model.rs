//! method §7 number format and the one table model behind every export and the
//! workbench's tables: columns with their meaning, typed cells, the CSV writer.
//! The CSV writes cells in full; the screen shortens numbers and converts angles.
//! Both read the same cells, so they agree by construction.

use std::io::Write;

use boresight_core::stats::Verdict;

/// One column of a table: its CSV header and what it means (the workbench's tooltip).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    pub name: &'static str,
    pub help: &'static str,
}

impl Column {
    #[must_use]
    pub const fn new(name: &'static str, help: &'static str) -> Self {
        Column { name, help }
    }
}

/// The headers of `columns`, in order.
#[must_use]
pub fn column_names(columns: &[Column]) -> Vec<&'static str> {
    columns.iter().map(|c| c.name).collect()
}

/// One field of a table row, before formatting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    Text(&'a str),
    /// The unit the row's measures are in (the screen shows the angle unit chosen).
    Unit(&'static str),
    Count(usize),
    /// A number in the row's unit (m or deg): bias, precision, SE, interval.
    Measure(f64),
    /// A unit-free number: test statistics, thresholds, p-values.
    Number(f64),
    /// A check that passes or fails.
    Pass(bool),
    Verdict(Verdict),
    Empty,
}

impl Cell<'_> {
    /// The field as method §7 writes it.
    #[must_use]
    pub fn to_csv(self) -> String {
        match self {
            Cell::Text(text) => text.to_owned(),
            Cell::Unit(unit) => unit.to_owned(),
            Cell::Count(n) => n.to_string(),
            Cell::Measure(v) | Cell::Number(v) => format_number(v),
            Cell::Pass(pass) => pass.to_string(),
            Cell::Verdict(verdict) => verdict.as_str().to_owned(),
            Cell::Empty => String::new(),
        }
    }
}

/// The shortest text that parses back to the same f64 (method §7). Rust's `Debug`
/// output is shortest round-trip and switches to exponent form for tiny and huge
/// values, so a p-value of 1e-300 stays short.
#[must_use]
pub fn format_number(value: f64) -> String {
    format!("{value:?}")
}

/// Writes a header and rows as CSV with `\n` line ends.
///
/// # Errors
/// The writer fails.
pub fn write_table<W: Write>(
    out: W,
    header: &[&str],
    rows: impl IntoIterator<Item = Vec<String>>,
) -> std::io::Result<()> {
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(out);
    writer.write_record(header)?;
    for row in rows {
        writer.write_record(&row)?;
    }
    writer.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for v in [
            0.1,
            -2.5e-300,
            1e21,
            123_456.789,
            f64::MIN_POSITIVE,
            7.025_115_284_102_794e-189,
        ] {
            assert_eq!(format_number(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(format_number(1e-7), "1e-7");
    }
}
