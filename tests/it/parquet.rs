//! Parquet exports (issue 16): every table export whose path ends in `.parquet` reads
//! back, through the parquet crate's reader, to the values of the CSV export, cell by
//! cell, with typed columns and the `trial` and `epoch` columns first.

use crate::common::{self, boresight_in, simulated_files};

use std::path::Path;

use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;

const EXPORTS: [&str; 7] = [
    "results",
    "residuals",
    "fit",
    "window-stats",
    "per-target",
    "calibrated",
    "error-model",
];

/// Runs `analyze` with every export as `<kind>.<extension>`.
fn analyze(dir: &Path, files: &[String], extra: &[&str], extension: &str) {
    let mut args: Vec<String> = std::iter::once("analyze".to_owned())
        .chain(files.iter().cloned())
        .chain(extra.iter().map(|s| (*s).to_owned()))
        .collect();
    for kind in EXPORTS {
        args.push(format!("--{kind}"));
        args.push(format!("{kind}.{extension}"));
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = boresight_in(dir, &args);
    assert!(out.status.success(), "{}", common::stderr(&out));
}

/// The CSV cell `text` and the Parquet field hold the same value.
fn same(text: &str, field: &Field) -> bool {
    match field {
        Field::Null => text.is_empty(),
        Field::Str(s) => s == text,
        Field::Long(v) => text.parse::<i64>() == Ok(*v),
        Field::Bool(v) => text == if *v { "true" } else { "false" },
        Field::Double(v) => text
            .parse::<f64>()
            .is_ok_and(|t| t.to_bits() == v.to_bits() || (t.is_nan() && v.is_nan())),
        _ => false,
    }
}

fn check_trial(scenario: &[&str], extra: &[&str], trial: &str, epoch_expected: bool) {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), "trial", scenario, &["csv", "ast"]);
    analyze(dir.path(), &files, extra, "csv");
    let mut with_name = extra.to_vec();
    with_name.extend(["--trial", trial]);
    analyze(dir.path(), &files, &with_name, "parquet");
    for kind in EXPORTS {
        let csv = std::fs::read_to_string(dir.path().join(format!("{kind}.csv"))).unwrap();
        let mut reader = csv::Reader::from_reader(csv.as_bytes());
        let header: Vec<String> = reader.headers().unwrap().iter().map(str::to_owned).collect();
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        let file = std::fs::File::open(dir.path().join(format!("{kind}.parquet"))).unwrap();
        let parquet = SerializedFileReader::new(file).unwrap();
        let read: Vec<parquet::record::Row> =
            parquet.get_row_iter(None).unwrap().map(Result::unwrap).collect();
        assert_eq!(read.len(), rows.len(), "{kind}: rows");
        assert!(!rows.is_empty(), "{kind}: a table to compare");
        let mut epoch = None;
        for (i, (csv_row, row)) in rows.iter().zip(&read).enumerate() {
            let columns: Vec<(&String, &Field)> = row.get_column_iter().collect();
            assert_eq!(columns.len(), header.len() + 2, "{kind}: columns");
            assert_eq!(columns[0], (&"trial".to_owned(), &Field::Str(trial.to_owned())));
            assert_eq!(columns[1].0, "epoch");
            epoch = Some(columns[1].1.clone());
            for ((name, field), (expected_name, text)) in
                columns[2..].iter().zip(header.iter().zip(csv_row.iter()))
            {
                assert_eq!(*name, expected_name, "{kind}");
                assert!(
                    same(text, field),
                    "{kind} row {} column {name}: CSV `{text}`, Parquet {field:?}",
                    i + 1
                );
            }
        }
        match epoch.unwrap() {
            Field::TimestampMillis(ms) => assert!(epoch_expected && ms > 1_500_000_000_000, "{kind}: {ms}"),
            Field::Null => assert!(!epoch_expected, "{kind}: the trial has clock time"),
            other => panic!("{kind}: epoch {other:?}"),
        }
        // Typed, not text: the counts are integers and the checks booleans.
        let schema = parquet.metadata().file_metadata().schema_descr();
        for column in schema.columns() {
            let expected = match column.name() {
                "n" | "windows" | "window" => Some(parquet::basic::Type::INT64),
                "bias" | "precision" | "time_s" => Some(parquet::basic::Type::DOUBLE),
                "ks_pass" | "ad_pass" => Some(parquet::basic::Type::BOOLEAN),
                _ => None,
            };
            if let Some(expected) = expected {
                assert_eq!(column.physical_type(), expected, "{kind}: {}", column.name());
            }
        }
    }
}

#[test]
fn every_parquet_export_reads_back_to_the_csv_values_with_range_rates_and_outliers() {
    check_trial(&["ship-rates", "--seed", "2"], &["--robust"], "rates-2", false);
}

#[test]
fn every_parquet_export_carries_the_trial_epoch_when_the_files_have_clock_time() {
    check_trial(
        &["ship-partial", "--asterix", "--seed", "4"],
        &["--date", "2026-05-01", "--rename", "trial/surv-rename.txt"],
        "asterix-4",
        true,
    );
}

#[test]
fn an_unwritable_parquet_path_exits_4_and_leaves_the_old_file() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(
        dir.path(),
        "trial",
        &["ship-trial", "--seed", "1"],
        &["csv", "ast"],
    );
    std::fs::create_dir(dir.path().join("out")).unwrap();
    std::fs::write(dir.path().join("out/results.parquet"), b"old").unwrap();
    let mut perms = std::fs::metadata(dir.path().join("out")).unwrap().permissions();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        perms.set_mode(0o555);
    }
    std::fs::set_permissions(dir.path().join("out"), perms).unwrap();
    let run = |target: &str| {
        let mut args = vec!["analyze"];
        args.extend(files.iter().map(String::as_str));
        args.extend(["--results", target]);
        boresight_in(dir.path(), &args)
    };
    let out = run("missing/results.parquet");
    assert_eq!(out.status.code(), Some(4), "{}", common::stderr(&out));
    assert!(common::stderr(&out).contains("missing/results.parquet"));
    // A folder it may not write to (unless this runs as root, who may).
    let out = run("out/results.parquet");
    let writable = std::fs::File::create(dir.path().join("out/probe")).is_ok();
    if !writable {
        assert_eq!(out.status.code(), Some(4), "{}", common::stderr(&out));
        assert!(common::stderr(&out).contains("out/results.parquet"));
        assert!(std::fs::read(dir.path().join("out/results.parquet")).unwrap() == b"old");
    }
}
