//! method §7 exports: the results table, residuals and fit (and the per-window and
//! per-target results tables).

use std::io::Write;

use super::model::{Cell, Column, column_names, format_number, write_table};
use boresight_core::quantity::RowKind;
use boresight_core::rangerate::RateMode;
use boresight_core::report::Report;
use boresight_core::residuals::SensorResiduals;
use boresight_core::stats::ParamStats;
use boresight_core::window_analysis::WindowAnalysis;

/// method §7 results-table columns, in order, with what each means.
pub const RESULTS_COLUMNS: [Column; 22] = [
    Column::new("sensor", "Sensor name; the reference sensor comes first"),
    Column::new("parameter", "Measured parameter: range, azimuth or elevation"),
    Column::new("unit", "Unit of bias, precision, standard error and interval"),
    Column::new("n", "Number of residuals pooled over all windows"),
    Column::new("bias", "Mean residual against the reference fit (paper Eq. 12)"),
    Column::new(
        "precision",
        "Sample standard deviation of the residuals, divisor n - 1 (Eq. 13)",
    ),
    Column::new("std_error", "Standard error of the bias: precision / sqrt(n)"),
    Column::new("ci95_low", CI95_HELP),
    Column::new("ci95_high", CI95_HELP),
    Column::new(
        "ks_d",
        "Kolmogorov-Smirnov distance D between the normalised residuals and N(0,1) (Eq. 15)",
    ),
    Column::new(
        "ks_threshold",
        "K-S threshold 1.36 / sqrt(n - 1), the paper's 95 % value",
    ),
    Column::new("ks_pass", "K-S normality check passes when D <= threshold"),
    Column::new(
        "chi2",
        "Chi-square statistic over k = min(20, n/5) equiprobable bins (Eq. 16); needs n >= 20",
    ),
    Column::new("chi2_dof", "Chi-square degrees of freedom k - 3"),
    Column::new("chi2_threshold", "0.99 quantile of chi-square(k - 3)"),
    Column::new(
        "chi2_pass",
        "Chi-square normality check passes when chi2 < threshold",
    ),
    Column::new(
        "t",
        "Two-sample Student t of this sensor's bias against the reference's (Eq. 17)",
    ),
    Column::new("t_dof", "Degrees of freedom n1 + n2 - 2"),
    Column::new(
        "t_crit_01",
        "T2 = t(0.995, dof): |t| <= T2 is unbiased (two-sided 0.01 level)",
    ),
    Column::new(
        "t_crit_001",
        "T1 = t(0.9995, dof): |t| > T1 is biased (two-sided 0.001 level)",
    ),
    Column::new("p_value", "Two-sided p-value of |t|"),
    Column::new(
        "verdict",
        "biased (|t| > T1), unbiased (|t| <= T2), undetermined in between; reference for the reference sensor",
    ),
];

const CI95_HELP: &str = "95 % interval of the bias: bias ± t(0.975, n-1) · std_error";

/// method §7 residuals-export columns.
pub const RESIDUALS_COLUMNS: [&str; 7] = [
    "window",
    "target",
    "sensor",
    "time_s",
    "range_residual_m",
    "azimuth_residual_deg",
    "elevation_residual_deg",
];

/// method §7 fit-export columns.
pub const FIT_COLUMNS: [&str; 9] = [
    "window",
    "target",
    "time_s",
    "range_m",
    "azimuth_deg",
    "elevation_deg",
    "range_rate_mps",
    "azimuth_rate_deg_s",
    "elevation_rate_deg_s",
];

/// The method §7 fields of one (sensor, parameter), in column order.
#[must_use]
pub fn results_cells<'a>(sensor: &'a str, parameter: RowKind, stats: &ParamStats) -> Vec<Cell<'a>> {
    let s = stats.summary;
    let measure = |f: fn(&boresight_core::stats::Summary) -> f64| {
        s.as_ref().map_or(Cell::Empty, |s| Cell::Measure(f(s)))
    };
    let number = |v: Option<f64>| v.map_or(Cell::Empty, Cell::Number);
    let count = |v: Option<usize>| v.map_or(Cell::Empty, Cell::Count);
    let flag = |v: Option<bool>| v.map_or(Cell::Empty, Cell::Pass);
    let (ks, chi2, t) = (stats.ks, stats.chi2, stats.t_test);
    vec![
        Cell::Text(sensor),
        Cell::Text(parameter.name()),
        Cell::Unit(parameter.unit()),
        Cell::Count(stats.n),
        measure(|s| s.bias),
        measure(|s| s.precision),
        measure(|s| s.std_error),
        measure(|s| s.ci95_low),
        measure(|s| s.ci95_high),
        number(ks.map(|k| k.d)),
        number(ks.map(|k| k.threshold)),
        flag(ks.map(|k| k.pass)),
        number(chi2.map(|c| c.statistic)),
        count(chi2.map(|c| c.dof)),
        number(chi2.map(|c| c.threshold)),
        flag(chi2.map(|c| c.pass)),
        number(t.map(|t| t.t)),
        count(t.map(|t| t.dof)),
        number(t.map(|t| t.crit_01)),
        number(t.map(|t| t.crit_001)),
        number(t.map(|t| t.p_value)),
        Cell::Verdict(stats.verdict),
    ]
}

/// One results-table row for a (sensor, parameter), formatted as method §7 says.
#[must_use]
pub(crate) fn results_row(sensor: &str, parameter: RowKind, stats: &ParamStats) -> Vec<String> {
    results_cells(sensor, parameter, stats)
        .into_iter()
        .map(Cell::to_csv)
        .collect()
}

/// All results-table rows (method §7 order: reference first, then name order).
#[must_use]
pub(crate) fn results_rows(report: &Report) -> Vec<Vec<String>> {
    report
        .sensors
        .iter()
        .flat_map(|s| {
            s.rows()
                .into_iter()
                .map(|(kind, stats)| results_row(&s.sensor, kind, stats))
        })
        .collect()
}

/// Writes the method §7 results table as CSV.
///
/// # Errors
/// The writer fails.
pub fn write_results<W: Write>(report: &Report, out: W) -> std::io::Result<()> {
    write_table(out, &column_names(&RESULTS_COLUMNS), results_rows(report))
}

/// Writes the per-window statistics: `window,target,` then the results columns.
///
/// # Errors
/// The writer fails.
pub fn write_window_stats<W: Write>(report: &Report, out: W) -> std::io::Result<()> {
    let header: Vec<&str> = ["window", "target"]
        .into_iter()
        .chain(column_names(&RESULTS_COLUMNS))
        .collect();
    let rows = report.windows.iter().flat_map(|w| {
        w.stats().into_iter().flat_map(move |s| {
            s.rows()
                .into_iter()
                .map(|(kind, stats)| {
                    let mut row = vec![w.window.number.to_string(), w.window.target.clone()];
                    row.extend(results_row(&s.sensor, kind, stats));
                    row
                })
                .collect::<Vec<_>>()
        })
    });
    write_table(out, &header, rows)
}

/// Writes the results table per target: `target,` then the results columns.
///
/// # Errors
/// The writer fails.
pub(crate) fn write_per_target<W: Write>(report: &Report, out: W) -> std::io::Result<()> {
    let header: Vec<&str> = std::iter::once("target")
        .chain(column_names(&RESULTS_COLUMNS))
        .collect();
    let rows = report.by_target().into_iter().flat_map(|(target, sensors)| {
        sensors
            .into_iter()
            .flat_map(|s| {
                s.rows()
                    .into_iter()
                    .map(|(kind, stats)| results_row(&s.sensor, kind, stats))
                    .collect::<Vec<_>>()
            })
            .map(move |row| std::iter::once(target.clone()).chain(row).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    });
    write_table(out, &header, rows)
}

/// A residual, or an empty field where the row did not measure it (NaN, method §12).
fn format_measured(value: f64) -> String {
    if value.is_nan() {
        String::new()
    } else {
        format_number(value)
    }
}

/// Writes the method §7 residuals export.
///
/// # Errors
/// The writer fails.
pub fn write_residuals<W: Write>(report: &Report, out: W) -> std::io::Result<()> {
    // method §10.4: the range-rate column only when the trial has range rates, so a
    // trial without them exports exactly the method §7 columns; §10.9: `excluded` last
    // with robust statistics, every covered measurement still listed.
    let with_rates = report.rate_mode != RateMode::Absent;
    let robust = report.robust.is_some();
    let mut header: Vec<&str> = RESIDUALS_COLUMNS.to_vec();
    if with_rates {
        header.push("range_rate_residual_mps");
    }
    if robust {
        header.push("excluded");
    }
    let rows = report.windows.iter().flat_map(|w| {
        window_rows(w)
            .into_iter()
            .map(move |(r, i, excluded)| {
                let mut row = vec![
                    w.window.number.to_string(),
                    w.window.target.clone(),
                    r.sensor.clone(),
                    format_number(r.time_s[i]),
                    format_measured(r.range_m[i]),
                    format_measured(r.azimuth_deg[i]),
                    format_measured(r.elevation_deg[i]),
                ];
                if with_rates {
                    row.push(format_measured(
                        r.range_rate_mps.get(i).copied().unwrap_or(f64::NAN),
                    ));
                }
                if robust {
                    row.push(excluded.to_string());
                }
                row
            })
            .collect::<Vec<_>>()
    });
    write_table(out, &header, rows)
}

/// A window's residual rows in export order: sensor (reference first, then name
/// order), then time, the excluded measurements among the kept ones.
fn window_rows(w: &WindowAnalysis) -> Vec<(&SensorResiduals, usize, bool)> {
    let mut order: Vec<&str> = w.residuals.iter().map(|r| r.sensor.as_str()).collect();
    for e in &w.excluded {
        if !order.contains(&e.sensor.as_str()) {
            order.push(&e.sensor);
        }
    }
    let reference = w.residuals.first().map(|r| r.sensor.as_str());
    order.sort_by_key(|s| (Some(*s) != reference, *s));
    let mut rows = Vec::new();
    for sensor in order {
        let mut part: Vec<(&SensorResiduals, usize, bool)> = Vec::new();
        for (set, excluded) in w
            .residuals
            .iter()
            .map(|r| (r, false))
            .chain(w.excluded.iter().map(|r| (r, true)))
            .filter(|(r, _)| r.sensor == sensor)
        {
            part.extend((0..set.len()).map(|i| (set, i, excluded)));
        }
        part.sort_by(|a, b| a.0.time_s[a.1].total_cmp(&b.0.time_s[b.1]));
        rows.extend(part);
    }
    rows
}

/// Writes the method §7 fit export, sampled at the reference measurement times.
///
/// # Errors
/// The writer fails.
pub fn write_fit<W: Write>(report: &Report, out: W) -> std::io::Result<()> {
    let rows = report.windows.iter().flat_map(|w| {
        // The reference's residuals sit exactly at the window's reference points.
        let times = w.residuals.first().map(|r| r.time_s.clone()).unwrap_or_default();
        times.into_iter().map(move |t| {
            let fit = &w.fit;
            let azimuth_deg = boresight_core::geometry::wrap_to_tau(fit.azimuth_rad.value(t)).to_degrees();
            vec![
                w.window.number.to_string(),
                w.window.target.clone(),
                format_number(t),
                format_number(fit.range_m.value(t)),
                // [0, 360): a value that rounds up to 360 is north.
                format_number(if azimuth_deg >= 360.0 { 0.0 } else { azimuth_deg }),
                format_number(fit.elevation_rad.value(t).to_degrees()),
                format_number(fit.range_m.rate(t)),
                format_number(fit.azimuth_rad.rate(t).to_degrees()),
                format_number(fit.elevation_rad.rate(t).to_degrees()),
            ]
        })
    });
    write_table(out, &FIT_COLUMNS, rows)
}
