//! `boresight batch` (issue 16): three simulated trials, one broken. The good ones are
//! written as Hive partitions whose results equal `analyze`'s for the same settings,
//! the broken one is reported in the summary and does not stop the others, and a
//! damaged manifest is refused with its line and column.

use crate::common::{boresight_in, simulated_files, stderr};

use std::path::Path;

use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;

/// The `bias` and `verdict` of every results row, in order, from a Parquet partition.
fn parquet_results(path: &Path) -> Vec<(String, String, f64, String)> {
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    reader
        .get_row_iter(None)
        .unwrap()
        .map(|row| {
            let row = row.unwrap();
            let get = |name: &str| row.get_column_iter().find(|(n, _)| *n == name).unwrap().1.clone();
            let text = |name: &str| match get(name) {
                Field::Str(s) => s,
                other => panic!("{name}: {other:?}"),
            };
            let Field::Double(bias) = get("bias") else {
                panic!("bias")
            };
            assert_eq!(get("trial"), Field::Str(text("trial")));
            (text("sensor"), text("parameter"), bias, text("verdict"))
        })
        .collect()
}

fn csv_results(text: &str) -> Vec<(String, String, f64, String)> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().unwrap().clone();
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            (
                r[at("sensor")].to_owned(),
                r[at("parameter")].to_owned(),
                r[at("bias")].parse().unwrap(),
                r[at("verdict")].to_owned(),
            )
        })
        .collect()
}

#[test]
fn a_batch_of_three_trials_with_one_broken_writes_the_two_others_and_reports_the_third() {
    let dir = tempfile::tempdir().unwrap();
    let ship = simulated_files(dir.path(), "t1", &["ship-trial", "--seed", "1"], &["csv"]);
    let rates = simulated_files(dir.path(), "t2", &["ship-rates", "--seed", "2"], &["csv"]);
    let broken = simulated_files(dir.path(), "t3", &["ship-partial", "--seed", "3"], &["csv"]);
    let fcr = broken.iter().find(|f| f.ends_with("fcr.csv")).unwrap();
    let mut damaged = std::fs::read_to_string(dir.path().join(fcr)).unwrap();
    damaged.push_str("fcr,T1,not-a-time,1,2,3\n");
    std::fs::write(dir.path().join(fcr), damaged).unwrap();
    // The second trial comes from a session saved with order 5 and its own reference.
    let mut save = vec!["analyze"];
    save.extend(rates.iter().map(String::as_str));
    save.extend([
        "--order",
        "5",
        "--reference",
        "eo",
        "--save-session",
        "t2/rates.boresight.json",
    ]);
    let saved = boresight_in(dir.path(), &save);
    assert!(saved.status.success(), "{}", stderr(&saved));
    let manifest = format!(
        "trial,files,order,session\nsea-1,{},9,\nsea-2,,,t2/rates.boresight.json\nsea-3,{},,\n",
        ship.join(";"),
        broken.join(";")
    );
    std::fs::create_dir(dir.path().join("fleet")).unwrap();
    std::fs::write(
        dir.path().join("fleet/manifest.csv"),
        manifest
            .replace("t1/", "../t1/")
            .replace("t2/", "../t2/")
            .replace("t3/", "../t3/"),
    )
    .unwrap();

    let out = boresight_in(
        dir.path(),
        &["batch", "fleet/manifest.csv", "--out", "out", "--jobs", "2"],
    );
    assert_eq!(out.status.code(), Some(5), "{}", stderr(&out));
    let log = stderr(&out);
    assert!(
        log.contains("sea-3 FAILED") && log.contains("2 of 3 trials analysed"),
        "{log}"
    );

    let summary = std::fs::read_to_string(dir.path().join("out/summary.csv")).unwrap();
    let lines: Vec<&str> = summary.lines().collect();
    assert_eq!(lines.len(), 4, "{summary}");
    assert!(lines[0].starts_with("trial,status,"));
    assert!(
        lines[1].starts_with("sea-1,ok,") && lines[2].starts_with("sea-2,ok,"),
        "{summary}"
    );
    assert!(
        lines[3].starts_with("sea-3,failed,") && lines[3].contains("fcr.csv"),
        "{summary}"
    );
    assert!(lines[1].contains("eo range biased/biased"), "{summary}");

    for (trial, files, extra) in [
        ("sea-1", &ship, vec!["--order", "9"]),
        ("sea-2", &rates, vec!["--order", "5", "--reference", "eo"]),
    ] {
        let mut args = vec!["analyze"];
        args.extend(files.iter().map(String::as_str));
        args.extend(extra);
        let alone = boresight_in(dir.path(), &args);
        assert!(alone.status.success(), "{}", stderr(&alone));
        let expected = csv_results(&String::from_utf8(alone.stdout).unwrap());
        let partition = dir
            .path()
            .join(format!("out/results/trial={trial}/part-0.parquet"));
        assert_eq!(parquet_results(&partition), expected, "{trial}");
        for table in [
            "calibrated",
            "per_target",
            "window_stats",
            "residuals",
            "fit",
            "error_model",
        ] {
            assert!(
                dir.path()
                    .join(format!("out/{table}/trial={trial}/part-0.parquet"))
                    .exists(),
                "{table}"
            );
        }
    }
    assert!(
        !dir.path().join("out/results/trial=sea-3").exists(),
        "no partition for the failed trial"
    );
}

#[test]
fn a_damaged_manifest_names_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.csv"), "trial,files,order\nsea-1,a.csv,seven\n").unwrap();
    let out = boresight_in(dir.path(), &["batch", "m.csv", "--out", "out"]);
    assert_eq!(out.status.code(), Some(2));
    let message = stderr(&out);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.starts_with("m.csv:2:3: "), "{message}");
    assert!(
        !dir.path().join("out").exists(),
        "nothing is written for a damaged manifest"
    );
}

#[test]
fn a_batch_never_writes_over_or_empties_away_an_input() {
    let dir = tempfile::tempdir().unwrap();
    // The trial's recordings sit where its results partition would go.
    let files = simulated_files(
        dir.path(),
        "out/results/trial=sea-1",
        &["paper-set1", "--seed", "1"],
        &["csv"],
    );
    let manifest = format!("trial,files\nsea-1,{}\n", files.join(";"));
    std::fs::write(dir.path().join("m.csv"), &manifest).unwrap();
    let before: Vec<Vec<u8>> = files
        .iter()
        .map(|f| std::fs::read(dir.path().join(f)).unwrap())
        .collect();
    let out = boresight_in(dir.path(), &["batch", "m.csv", "--out", "out"]);
    assert_eq!(out.status.code(), Some(5), "the trial fails: {}", stderr(&out));
    let summary = std::fs::read_to_string(dir.path().join("out/summary.csv")).unwrap();
    assert!(summary.contains("holds the input"), "{summary}");
    let after: Vec<Vec<u8>> = files
        .iter()
        .map(|f| std::fs::read(dir.path().join(f)).unwrap())
        .collect();
    assert_eq!(before, after, "the inputs are where they were, unchanged");
    // The summary may not replace the manifest.
    let out = boresight_in(
        dir.path(),
        &["batch", "m.csv", "--out", "out", "--summary", "m.csv"],
    );
    assert_eq!(out.status.code(), Some(4), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("would write over the input m.csv"),
        "{}",
        stderr(&out)
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("m.csv")).unwrap(),
        manifest
    );
}
