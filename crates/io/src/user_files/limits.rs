//! The limits file of acceptance against tolerances: a CSV of
//! `sensor,parameter,unit,bias_limit,precision_limit`, in the same dialects as every
//! other input (`;` with decimal commas, tabs, spreadsheet encodings).
//!
//! ```csv
//! sensor,parameter,unit,bias_limit,precision_limit
//! *,range,m,20,15
//! *,azimuth,mrad,0.5,
//! fcr,azimuth,deg,0.03,0.05
//! ```
//!
//! `*` is every sensor but the reference; a row naming a sensor wins over `*`. Limits
//! are converted to the results' units (m, deg, m/s) on reading.

use std::path::Path;

use crate::load::csv_rows::{CsvRows, RowReader, spreadsheet_bytes};
use boresight_core::acceptance::{Limit, Limits};
use boresight_core::error::LoadError;
use boresight_core::quantity::{Parameter, RowKind};

const COLUMNS: [&str; 5] = ["sensor", "parameter", "unit", "bias_limit", "precision_limit"];

/// Metres per unit of range.
fn range_unit(unit: &str) -> Option<f64> {
    match unit {
        "m" => Some(1.0),
        "km" => Some(1000.0),
        "nmi" => Some(1852.0),
        "ft" => Some(0.3048),
        _ => None,
    }
}

/// Degrees per unit of angle (a mil is 1/6400 of a turn).
fn angle_unit(unit: &str) -> Option<f64> {
    match unit {
        "deg" => Some(1.0),
        "rad" => Some(180.0 / std::f64::consts::PI),
        "mrad" => Some(0.18 / std::f64::consts::PI),
        "mil" => Some(360.0 / 6400.0),
        _ => None,
    }
}

/// Reads a limits file.
///
/// # Errors
/// The file cannot be read, or breaks a rule of the format: at file, line and column.
pub fn read_limits(path: &Path) -> Result<Limits, LoadError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| LoadError::file(&name, format!("cannot read: {e}")))?;
    limits_from_bytes(&name, &bytes)
}

/// [`read_limits`] on bytes already read.
///
/// # Errors
/// As [`read_limits`].
pub(crate) fn limits_from_bytes(name: &str, bytes: &[u8]) -> Result<Limits, LoadError> {
    let bytes = spreadsheet_bytes(name, bytes)?;
    let mut rows = CsvRows::new(name, &bytes[..]);
    let Some(header_row) = rows.next_row()? else {
        return Err(LoadError::at(name, 1, 1, "the limits file is empty"));
    };
    let header: Vec<String> = header_row
        .fields()
        .iter()
        .map(|f| f.trim().to_ascii_lowercase())
        .collect();
    let header_line = header_row.line;
    let mut index = [0usize; 5];
    for (slot, wanted) in index.iter_mut().zip(COLUMNS) {
        *slot = header.iter().position(|h| h == wanted).ok_or_else(|| {
            LoadError::at(
                name,
                header_line,
                1,
                format!(
                    "a limits file has the columns {}; `{wanted}` is missing",
                    COLUMNS.join(",")
                ),
            )
        })?;
    }
    let [sensor, parameter, unit, bias, precision] = index;
    let mut limits = Limits {
        file: name.to_owned(),
        rows: Vec::new(),
    };
    while let Some(row) = rows.next_row()? {
        let reader = RowReader {
            file: name,
            row,
            header: &header,
        };
        reader.check_width()?;
        let sensor_name = reader.text(sensor)?.trim();
        let kind = match reader.text(parameter)?.trim() {
            "range" => RowKind::Position(Parameter::Range),
            "azimuth" => RowKind::Position(Parameter::Azimuth),
            "elevation" => RowKind::Position(Parameter::Elevation),
            "range_rate" => RowKind::RangeRate,
            _ => {
                return Err(reader.invalid(
                    parameter,
                    "is not a parameter: range, azimuth, elevation or range_rate",
                ));
            }
        };
        let unit_text = reader.text(unit)?.trim();
        let scale = match kind {
            RowKind::Position(Parameter::Range) => range_unit(unit_text),
            RowKind::Position(_) => angle_unit(unit_text),
            RowKind::RangeRate => (unit_text == "m/s").then_some(1.0),
        };
        let Some(scale) = scale else {
            let units = match kind {
                RowKind::Position(Parameter::Range) => "m, km, nmi or ft",
                RowKind::Position(_) => "deg, rad, mrad or mil",
                RowKind::RangeRate => "m/s",
            };
            return Err(reader.invalid(unit, &format!("is not a unit of {}: {units}", kind.name())));
        };
        let limit = |column: usize| -> Result<Option<f64>, LoadError> {
            match reader.optional_number(column)? {
                Some(value) if value <= 0.0 => {
                    Err(reader.invalid(column, "is not positive; leave it empty for no limit"))
                }
                value => Ok(value.map(|v| v * scale)),
            }
        };
        let (bias_limit, precision_limit) = (limit(bias)?, limit(precision)?);
        if bias_limit.is_none() && precision_limit.is_none() {
            return Err(reader.error(
                bias,
                "both limits are empty: give a bias limit, a precision limit or both".to_owned(),
            ));
        }
        let sensor_key = (sensor_name != "*").then(|| sensor_name.to_owned());
        if let Some(first) = limits
            .rows
            .iter()
            .find(|l| l.sensor == sensor_key && l.kind == kind)
        {
            return Err(reader.error(
                sensor,
                format!(
                    "{sensor_name} {} has limits twice (first on line {})",
                    kind.name(),
                    first.line
                ),
            ));
        }
        limits.rows.push(Limit {
            sensor: sensor_key,
            kind,
            bias: bias_limit,
            precision: precision_limit,
            unit: unit_text.to_owned(),
            scale,
            line: row.line,
        });
    }
    Ok(limits)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_read_in_the_results_units() {
        let limits = limits_from_bytes(
            "limits.csv",
            b"sensor;parameter;unit;bias_limit;precision_limit\n*;range;nmi;0,01;\nfcr;azimuth;mil;1;2\n*;range_rate;m/s;;0,5\n",
        )
        .unwrap();
        assert_eq!(limits.rows.len(), 3);
        assert!((limits.rows[0].bias.unwrap() - 18.52).abs() < 1e-12);
        assert_eq!(limits.rows[0].precision, None);
        assert!((limits.rows[1].bias.unwrap() - 0.056_25).abs() < 1e-15);
        assert_eq!(limits.rows[1].sensor.as_deref(), Some("fcr"));
        let range = RowKind::Position(Parameter::Range);
        let azimuth = RowKind::Position(Parameter::Azimuth);
        assert_eq!(
            limits.of("fcr", range, "fcr").map(|l| l.line),
            None,
            "`*` is not for the reference"
        );
        assert_eq!(limits.of("eo", range, "fcr").map(|l| l.line), Some(2));
        assert_eq!(limits.of("fcr", azimuth, "srch").map(|l| l.line), Some(3));
        assert_eq!(limits.of("eo", azimuth, "fcr"), None);
        assert_eq!(limits.sensors_not_in(&["eo", "srch"]), vec!["fcr".to_owned()]);
        let mrad = limits_from_bytes(
            "l.csv",
            b"sensor,parameter,unit,bias_limit,precision_limit\neo,elevation,mrad,1,\n",
        )
        .unwrap();
        assert!((mrad.rows[0].bias.unwrap() - 0.001_f64.to_degrees()).abs() < 1e-15);
    }

    #[test]
    fn every_fault_names_its_line_and_column() {
        let fault = |body: &str| {
            let text = format!("sensor,parameter,unit,bias_limit,precision_limit\n{body}");
            limits_from_bytes("l.csv", text.as_bytes())
                .unwrap_err()
                .to_string()
        };
        assert!(fault("*,range,m,,\n").starts_with("l.csv:2:4: both limits are empty"));
        assert!(fault("*,range,m,0,\n").starts_with("l.csv:2:4: "));
        assert!(fault("*,range,m,1,-2\n").starts_with("l.csv:2:5: "));
        assert!(fault("*,bearing,deg,1,\n").starts_with("l.csv:2:2: "));
        assert!(
            fault("*,range,deg,1,\n").starts_with("l.csv:2:3: "),
            "{}",
            fault("*,range,deg,1,\n")
        );
        assert!(fault("*,azimuth,furlong,1,\n").starts_with("l.csv:2:3: "));
        assert!(
            fault("*,range,m,1,\nfcr,range,m,1,\n*,range,km,1,\n")
                .starts_with("l.csv:4:1: * range has limits twice (first on line 2)")
        );
        assert!(fault("*,range,m,x,\n").starts_with("l.csv:2:4: "));
        assert!(fault("*,range,m,1\n").starts_with("l.csv:2:"));
        let header = limits_from_bytes("l.csv", b"sensor,parameter,unit,bias\n").unwrap_err();
        assert!(header.to_string().starts_with("l.csv:1:1: "), "{header}");
    }
}
