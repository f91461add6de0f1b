//! The SPEC §9 calibrated table: columns, cells and the CSV writer.

use std::io::Write;

use crate::analysis::calibrated::{AD_CRIT_01, AD_CRIT_05, CalibratedParam};
use crate::analysis::io::export::{Cell, write_table};
use crate::analysis::report::Report;
use crate::analysis::residuals::Parameter;

/// SPEC §9 calibrated-table columns, in order.
pub const CALIBRATED_COLUMNS: [&str; 30] = [
    "sensor",
    "parameter",
    "unit",
    "n",
    "windows",
    "bias",
    "precision_cal",
    "se_own",
    "se_fit",
    "std_error_cal",
    "ci95_low_cal",
    "ci95_high_cal",
    "t_cal",
    "t_cal_dof",
    "t_crit_01",
    "t_crit_001",
    "p_value_cal",
    "verdict_cal",
    "se_windows",
    "se_windows_dof",
    "ad_a2",
    "ad_a2_star",
    "ad_crit_05",
    "ad_crit_01",
    "ad_p",
    "ad_pass",
    "lof_x2",
    "lof_dof",
    "lof_p",
    "lof_pass",
];

/// The SPEC §9 fields of one (sensor, parameter), in column order.
#[must_use]
pub fn calibrated_cells<'a>(sensor: &'a str, parameter: Parameter, row: &CalibratedParam) -> Vec<Cell<'a>> {
    let measure = |v: Option<f64>| v.map_or(Cell::Empty, Cell::Measure);
    let number = |v: Option<f64>| v.map_or(Cell::Empty, Cell::Number);
    let count = |v: Option<usize>| v.map_or(Cell::Empty, Cell::Count);
    let flag = |v: Option<bool>| v.map_or(Cell::Empty, Cell::Flag);
    let test = row.test;
    let ad = row.anderson_darling;
    let lof = row.lack_of_fit;
    let reference_only = |v: f64| {
        if row.is_reference {
            Cell::Number(v)
        } else {
            Cell::Empty
        }
    };
    vec![
        Cell::Text(sensor),
        Cell::Text(parameter.name()),
        Cell::Text(parameter.unit()),
        Cell::Count(row.n),
        Cell::Count(row.windows),
        measure(row.bias),
        measure(row.precision_cal),
        measure(test.map(|t| t.se_own)),
        measure(test.map(|t| t.se_fit)),
        measure(test.map(|t| t.std_error)),
        measure(test.map(|t| t.ci95_low)),
        measure(test.map(|t| t.ci95_high)),
        number(test.map(|t| t.t)),
        number(test.map(|t| t.dof)),
        number(test.map(|t| t.crit_01)),
        number(test.map(|t| t.crit_001)),
        number(test.map(|t| t.p_value)),
        Cell::Text(row.verdict.as_str()),
        measure(row.se_windows.map(|(se, _)| se)),
        count(row.se_windows.map(|(_, dof)| dof)),
        number(ad.map(|a| a.a2)),
        number(ad.map(|a| a.a2_star)),
        reference_only(AD_CRIT_05),
        reference_only(AD_CRIT_01),
        number(ad.map(|a| a.p_value)),
        flag(ad.map(|a| a.pass)),
        number(lof.and_then(|l| l.statistic).map(|(x, _)| x)),
        count(lof.map(|l| l.dof)),
        number(lof.and_then(|l| l.p_value())),
        flag(lof.and_then(|l| l.pass())),
    ]
}

/// All calibrated-table rows in SPEC §7's order.
#[must_use]
pub fn calibrated_rows(report: &Report) -> Vec<Vec<String>> {
    report
        .calibrated
        .iter()
        .flat_map(|s| {
            Parameter::ALL.map(|p| {
                calibrated_cells(&s.sensor, p, s.param(p))
                    .into_iter()
                    .map(Cell::to_csv)
                    .collect()
            })
        })
        .collect()
}

/// Writes the SPEC §9 calibrated table as CSV.
///
/// # Errors
/// The writer fails.
pub fn write_calibrated<W: Write>(report: &Report, out: W) -> std::io::Result<()> {
    write_table(out, &CALIBRATED_COLUMNS, calibrated_rows(report))
}
