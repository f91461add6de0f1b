//! method §10.10 error-model table: one row per sensor other than the reference.

use std::io::Write;

use super::model::{Cell, write_table};
use boresight_core::error_model::{SensorErrorModel, Term};

const TERM_FIELDS: [&str; 8] = [
    "",
    "_se",
    "_dof",
    "_ci95_low",
    "_ci95_high",
    "_t",
    "_p",
    "_verdict",
];
const TAIL: [&str; 8] = [
    "sigma_range",
    "sigma_azimuth",
    "sigma_elevation",
    "sigma_range_rate",
    "time_bias_ident",
    "range_gain_ident",
    "dropped",
    "dropped_why",
];

/// method §10.10 columns, in order.
#[must_use]
pub fn error_model_columns() -> Vec<String> {
    let mut columns: Vec<String> = ["sensor", "n", "n_range_rate", "windows", "excluded"]
        .map(str::to_owned)
        .to_vec();
    for term in Term::ALL {
        columns.extend(
            TERM_FIELDS
                .iter()
                .map(|suffix| format!("{}{suffix}", term.name())),
        );
    }
    columns.extend(TAIL.map(str::to_owned));
    columns
}

/// The fields of one sensor's row, in column order.
#[must_use]
pub fn error_model_cells(model: &SensorErrorModel) -> Vec<Cell<'_>> {
    let number = |v: Option<f64>| v.map_or(Cell::Empty, Cell::Number);
    let mut cells = vec![
        Cell::Text(&model.sensor),
        Cell::Count(model.n),
        Cell::Count(model.n_range_rate),
        Cell::Count(model.windows),
        model.excluded.map_or(Cell::Empty, Cell::Count),
    ];
    let fit = model.fit.as_ref();
    for term in Term::ALL {
        let estimate = fit.and_then(|f| f.term(term));
        let test = estimate.and_then(|e| e.test);
        cells.extend([
            number(estimate.map(|e| e.value)),
            number(test.map(|t| t.std_error)),
            number(test.map(|t| t.dof)),
            number(test.map(|t| t.ci95_low)),
            number(test.map(|t| t.ci95_high)),
            number(test.map(|t| t.t)),
            number(test.map(|t| t.p_value)),
            estimate.map_or(Cell::Empty, |e| Cell::Verdict(e.verdict)),
        ]);
    }
    for p in 0..4 {
        cells.push(number(fit.and_then(|f| f.sigma[p])));
    }
    cells.push(number(fit.and_then(|f| f.time_bias_ident)));
    cells.push(number(fit.and_then(|f| f.range_gain_ident)));
    cells
}

/// The `dropped` and `dropped_why` fields.
fn dropped_fields(model: &SensorErrorModel) -> [String; 2] {
    let Some(fit) = &model.fit else {
        return [String::new(), String::new()];
    };
    [
        fit.dropped
            .iter()
            .map(|d| d.term.name())
            .collect::<Vec<_>>()
            .join(";"),
        fit.dropped
            .iter()
            .map(|d| format!("{}: {}", d.term.name(), d.why))
            .collect::<Vec<_>>()
            .join("; "),
    ]
}

/// Writes the method §10.10 table as CSV.
///
/// # Errors
/// The writer fails.
pub fn write_error_model<W: Write>(models: &[SensorErrorModel], out: W) -> std::io::Result<()> {
    let columns = error_model_columns();
    let header: Vec<&str> = columns.iter().map(String::as_str).collect();
    let rows = models.iter().map(|m| {
        let mut row: Vec<String> = error_model_cells(m).into_iter().map(Cell::to_csv).collect();
        row.extend(dropped_fields(m));
        row
    });
    write_table(out, &header, rows)
}
