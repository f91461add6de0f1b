//! method §9 calibrated table: columns, cells and the CSV writer.

use std::io::Write;

use super::model::{Cell, Column, column_names, write_table};
use boresight_core::calibrated::{AD_CRIT_01, AD_CRIT_05, CalibratedParam};
use boresight_core::quantity::Parameter;
use boresight_core::report::Report;

/// method §9 calibrated-table columns, in order, with what each means.
pub const CALIBRATED_COLUMNS: [Column; 30] = [
    Column::new("sensor", "Sensor name; the reference sensor comes first"),
    Column::new("parameter", "Measured parameter: range, azimuth or elevation"),
    Column::new("unit", "Unit of bias, precision, standard errors and interval"),
    Column::new("n", "Number of residuals pooled over all windows"),
    Column::new(
        "windows",
        "Windows covering this sensor (K_s), or all windows for the reference",
    ),
    Column::new("bias", "Mean residual against the reference fit"),
    Column::new(
        "precision_cal",
        "The sensor's own noise: the sample sd with the reference fit's share taken out",
    ),
    Column::new(
        "se_own",
        "Standard error from the sensor's own scatter: s / sqrt(N)",
    ),
    Column::new(
        "se_fit",
        "Standard error the reference fit's error adds to the bias (propagated through each window's fit)",
    ),
    Column::new(
        "std_error_cal",
        "Calibrated standard error of the bias: sqrt(se_own^2 + se_fit^2)",
    ),
    Column::new("ci95_low_cal", CI95_CAL_HELP),
    Column::new("ci95_high_cal", CI95_CAL_HELP),
    Column::new("t_cal", "bias / std_error_cal"),
    Column::new(
        "t_cal_dof",
        "Welch-Satterthwaite degrees of freedom (real, not rounded)",
    ),
    Column::new(
        "t_crit_01",
        "T2 = t(0.995, dof): |t_cal| <= T2 is unbiased (two-sided 0.01 level)",
    ),
    Column::new(
        "t_crit_001",
        "T1 = t(0.9995, dof): |t_cal| > T1 is biased (two-sided 0.001 level)",
    ),
    Column::new("p_value_cal", "Two-sided p-value of |t_cal|"),
    Column::new(
        "verdict_cal",
        "Calibrated verdict: biased (|t_cal| > T1), unbiased (<= T2), undetermined in between",
    ),
    Column::new(
        "se_windows",
        "Window-clustered standard error, model-free: trust it over std_error_cal for filtered (correlated) tracks",
    ),
    Column::new("se_windows_dof", "K_s - 1"),
    Column::new("ad_a2", AD_HELP),
    Column::new("ad_a2_star", AD_HELP),
    Column::new("ad_crit_05", AD_CRIT_HELP),
    Column::new("ad_crit_01", AD_CRIT_HELP),
    Column::new("ad_p", "Approximate p-value of A*^2 (D'Agostino & Stephens)"),
    Column::new(
        "ad_pass",
        "The calibrated fit is valid for this parameter when A*^2 <= 1.035",
    ),
    Column::new("lof_x2", LOF_HELP),
    Column::new("lof_dof", LOF_HELP),
    Column::new("lof_p", LOF_HELP),
    Column::new(
        "lof_pass",
        "Passes when p >= 0.01; a failure is a warning to try a higher order",
    ),
];

const CI95_CAL_HELP: &str = "Calibrated 95 % interval: bias ± t(0.975, t_cal_dof) · std_error_cal";
const AD_HELP: &str =
    "Anderson-Darling A^2 (and A*^2 corrected for n) of the reference's studentized residuals";
const AD_CRIT_HELP: &str = "Critical values of A*^2 at 5 % and 1 %";
const LOF_HELP: &str =
    "Lack of fit: does order L+2 fit the reference clearly better? Chi-square over windows with m >= L+4";

/// The method §9 fields of one (sensor, parameter), in column order.
#[must_use]
pub fn calibrated_cells<'a>(sensor: &'a str, parameter: Parameter, row: &CalibratedParam) -> Vec<Cell<'a>> {
    let measure = |v: Option<f64>| v.map_or(Cell::Empty, Cell::Measure);
    let number = |v: Option<f64>| v.map_or(Cell::Empty, Cell::Number);
    let count = |v: Option<usize>| v.map_or(Cell::Empty, Cell::Count);
    let flag = |v: Option<bool>| v.map_or(Cell::Empty, Cell::Pass);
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
        Cell::Unit(parameter.unit()),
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
        Cell::Verdict(row.verdict),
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

/// All calibrated-table rows in method §7's order.
#[must_use]
pub(crate) fn calibrated_rows(report: &Report) -> Vec<Vec<String>> {
    report
        .calibrated
        .iter()
        .flat_map(|s| {
            // method §12: a parameter without residuals has no row.
            s.parameters().into_iter().map(|p| {
                calibrated_cells(&s.sensor, p, s.param(p))
                    .into_iter()
                    .map(Cell::to_csv)
                    .collect()
            })
        })
        .collect()
}

/// Writes the method §9 calibrated table as CSV.
///
/// # Errors
/// The writer fails.
pub fn write_calibrated<W: Write>(report: &Report, out: W) -> std::io::Result<()> {
    write_table(out, &column_names(&CALIBRATED_COLUMNS), calibrated_rows(report))
}
