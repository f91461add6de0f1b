//! The command line: exit statuses, messages, outputs (issue: analysis engine).

use crate::common::{self, boresight, simulated_files, stderr, write_file};

use std::path::{Path, PathBuf};
use std::process::Output;

const TRACKS_HEADER: &str = "time_s,range_m,azimuth_deg,elevation_deg\n";

/// Runs `analyze` on files and checks exit 2 with one line `FILE:LINE:COLUMN: ...`.
fn expect_load_error(files: &[(&str, &[u8])], at: (&str, u64, usize), fragment: &str) {
    let dir = tempfile::tempdir().unwrap();
    let paths: Vec<PathBuf> = files
        .iter()
        .map(|(name, text)| write_file(dir.path(), name, text))
        .collect();
    let args: Vec<String> = std::iter::once("analyze".to_owned())
        .chain(paths.iter().map(|p| p.display().to_string()))
        .collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = boresight(&args);
    let message = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{files:?}: {message}");
    assert_eq!(message.lines().count(), 1, "one line: {message}");
    let expected_prefix = format!("{}:{}:{}: ", dir.path().join(at.0).display(), at.1, at.2);
    assert!(
        message.starts_with(&expected_prefix),
        "expected `{expected_prefix}...`, got `{message}`"
    );
    assert!(
        message.contains(fragment),
        "`{message}` should mention `{fragment}`"
    );
}

/// Runs `analyze` on one existing file; exit 2 with one line `FILE:LINE:COLUMN: ...`.
fn expect_load_error_at(path: &Path, line: u64, column: usize, fragment: &str) {
    let out = boresight(&["analyze", &path.display().to_string()]);
    let message = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{}: {message}", path.display());
    assert_eq!(message.lines().count(), 1, "one line: {message}");
    let prefix = format!("{}:{line}:{column}: ", path.display());
    assert!(
        message.starts_with(&prefix),
        "expected `{prefix}...`, got `{message}`"
    );
    assert!(
        message.contains(fragment),
        "`{message}` should mention `{fragment}`"
    );
}

/// `tests/data/bad/`: one file per method §1 rule (and damage seen in real exports),
/// each with the line, column and message it must give (`expected.tsv`).
#[test]
fn every_malformed_file_in_the_corpus_gives_its_error() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad");
    let manifest = std::fs::read_to_string(dir.join("expected.tsv")).unwrap();
    let mut checked = 0;
    for entry in manifest.lines().filter(|l| !l.starts_with('#') && !l.is_empty()) {
        let fields: Vec<&str> = entry.split('\t').collect();
        let [name, line, column, fragment] = fields[..] else {
            panic!("bad manifest line `{entry}`");
        };
        expect_load_error_at(
            &dir.join(name),
            line.parse().unwrap(),
            column.parse().unwrap(),
            fragment,
        );
        checked += 1;
    }
    let files = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "csv"))
        .count();
    assert_eq!(checked, files, "every corpus file has an expected error");
}

#[test]
fn oversized_fields_lines_and_column_counts_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let huge_field = format!("{TRACKS_HEADER}1,100,2,3\n2,{},2,3\n", "9".repeat(5 << 20));
    let path = write_file(dir.path(), "huge-field.csv", huge_field.as_bytes());
    // The limit is crossed inside the second field, `range_m`.
    expect_load_error_at(&path, 3, 2, "longer than");
    let wide = format!("{TRACKS_HEADER}{}\n", vec!["1"; 100_000].join(","));
    let path = write_file(dir.path(), "wide.csv", wide.as_bytes());
    expect_load_error_at(&path, 2, 1025, "more than 1024 fields");
}

#[test]
fn an_unreadable_file_is_a_file_level_error() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = tempfile::tempdir().unwrap();
    let secret = write_file(
        dir.path(),
        "secret.csv",
        format!("{TRACKS_HEADER}1,2,3,4\n").as_bytes(),
    );
    // Files no one can read, root included (CI runs as root): one whose opening fails
    // (a path through a file, ENOTDIR) and one that opens but whose reading fails
    // (/proc/self/mem at offset 0, EIO).
    let mut unreadable = vec![secret.join("inside.csv"), "/proc/self/mem".into()];
    std::fs::set_permissions(&secret, std::fs::Permissions::from_mode(0o000)).unwrap();
    if std::fs::read(&secret).is_err() {
        // Not root: permissions stop reading too.
        unreadable.push(secret);
    }
    for path in unreadable {
        let out = boresight(&["analyze", &path.display().to_string()]);
        assert_eq!(out.status.code(), Some(2), "{}: {}", path.display(), stderr(&out));
        assert!(
            stderr(&out).starts_with(&format!("{}: cannot read file", path.display())),
            "{}",
            stderr(&out)
        );
    }
}

#[test]
fn duplicates_across_files_name_both_places() {
    let a = b"sensor,target,time_s,range_m,azimuth_deg,elevation_deg\nr,1,5,100,2,3\n";
    let b = b"sensor,target,time_s,range_m,azimuth_deg,elevation_deg\nr,2,5,100,2,3\nr,1,5,100,2,3\n";
    expect_load_error(&[("a.csv", a), ("b.csv", b)], ("b.csv", 3, 3), "a.csv:2:3");
    let sensors = b"sensor,x_m,y_m,z_m\nr,1,2,3\n";
    expect_load_error(
        &[("s1.csv", sensors), ("s2.csv", sensors)],
        ("s2.csv", 2, 1),
        "s1.csv:2:1",
    );
}

#[test]
fn missing_file_and_directory_are_file_level_errors() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.csv");
    let out = boresight(&["analyze", &missing.display().to_string()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with(&format!("{}: cannot read file", missing.display())));
    let out = boresight(&["analyze", &dir.path().display().to_string()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("is a directory"));
}

#[test]
fn paper_set1_prints_the_table_with_biased_verdicts() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["paper-set1", "--seed", "1"], &["csv"]);
    assert!(dir.path().join("truth.json").exists());
    let mut args = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    let out = boresight(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let (header, rows) = common::parse_table(&String::from_utf8(out.stdout.clone()).unwrap());
    assert_eq!(
        header.join(","),
        boresight_io::tables::model::column_names(&boresight_io::tables::export::RESULTS_COLUMNS).join(",")
    );
    let verdicts: Vec<(&str, &str, &str)> = rows
        .iter()
        .map(|r| (r[0].as_str(), r[1].as_str(), r[21].as_str()))
        .collect();
    assert_eq!(
        verdicts,
        vec![
            ("high", "range", "reference"),
            ("high", "azimuth", "reference"),
            ("high", "elevation", "reference"),
            ("low", "range", "biased"),
            ("low", "azimuth", "biased"),
            ("low", "elevation", "biased"),
        ]
    );
    let summary = stderr(&out);
    assert!(
        summary.contains("windows:") && summary.contains("reference fit"),
        "{summary}"
    );
}

#[test]
fn calibrated_table_is_written_and_the_summary_shows_both_modes() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["paper-set1", "--seed", "1"], &["csv"]);
    let out_dir = tempfile::tempdir().unwrap();
    let calibrated = out_dir.path().join("calibrated.csv").display().to_string();
    let mut args = vec!["analyze", "--calibrated", &calibrated];
    args.extend(files.iter().map(String::as_str));
    let out = boresight(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let (header, rows) = common::parse_table(&std::fs::read_to_string(&calibrated).unwrap());
    assert_eq!(
        header.join(","),
        boresight_io::tables::model::column_names(&boresight_io::tables::calibrated::CALIBRATED_COLUMNS)
            .join(",")
    );
    let verdict = header.iter().position(|h| h == "verdict_cal").unwrap();
    let verdicts: Vec<&str> = rows.iter().map(|r| r[verdict].as_str()).collect();
    assert_eq!(
        verdicts,
        [
            "reference",
            "reference",
            "reference",
            "biased",
            "biased",
            "biased"
        ]
    );
    let summary = stderr(&out);
    assert!(summary.contains("reference fit (calibrated):"), "{summary}");
    assert!(summary.contains("range biased / biased"), "{summary}");
}

#[test]
fn exports_are_written_and_consistent() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["ship-trial", "--seed", "1"], &["csv"]);
    let out_dir = tempfile::tempdir().unwrap();
    let path = |n: &str| out_dir.path().join(n).display().to_string();
    let (results, residuals, fit) = (path("results.csv"), path("residuals.csv"), path("fit.csv"));
    let mut args = vec![
        "analyze",
        "--results",
        &results,
        "--residuals",
        &residuals,
        "--fit",
        &fit,
    ];
    args.extend(files.iter().map(String::as_str));
    let out = boresight(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stdout.is_empty(), "with --results nothing goes to stdout");
    let (_, result_rows) = common::parse_table(&std::fs::read_to_string(&results).unwrap());
    let (header, residual_rows) = common::parse_table(&std::fs::read_to_string(&residuals).unwrap());
    assert_eq!(
        header.join(","),
        boresight_io::tables::export::RESIDUALS_COLUMNS.join(",")
    );
    // Every covered measurement once per window: the range rows' n add up to the residual rows.
    let total: usize = result_rows
        .iter()
        .filter(|r| r[1] == "range")
        .map(|r| r[3].parse::<usize>().unwrap())
        .sum();
    assert_eq!(total, residual_rows.len());
    let (_, fit_rows) = common::parse_table(&std::fs::read_to_string(&fit).unwrap());
    let reference_n: usize = result_rows[0][3].parse().unwrap();
    assert_eq!(fit_rows.len(), reference_n);
    assert!(
        fit_rows
            .iter()
            .all(|r| (0.0..360.0).contains(&r[4].parse::<f64>().unwrap()))
    );
    // No temporary files are left behind.
    assert_eq!(std::fs::read_dir(out_dir.path()).unwrap().count(), 3);
}

#[test]
fn analysis_errors_exit_3() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["paper-set1", "--seed", "1"], &["csv"]);
    let run = |extra: &[&str]| {
        let mut args = vec!["analyze"];
        args.extend_from_slice(extra);
        args.extend(files.iter().map(String::as_str));
        boresight(&args)
    };
    for (extra, fragment) in [
        (vec!["--reference", "nobody"], "unknown reference"),
        (vec!["--span", "cv:10:12"], "needs at least 9"),
        (vec!["--span", "zz:10:40"], "no measurements of target"),
        (vec!["--window", "4", "--order", "7"], "no usable window"),
    ] {
        let out = run(&extra);
        assert_eq!(out.status.code(), Some(3), "{extra:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(fragment), "{extra:?}: {}", stderr(&out));
    }
    let out = run(&["--span", "cv:10:40", "--span", "ca:0:30"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("windows: 2 used"), "{}", stderr(&out));
}

#[test]
fn a_failed_export_exits_4_and_leaves_existing_files_alone() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["paper-set1", "--seed", "1"], &["csv"]);
    let out_dir = tempfile::tempdir().unwrap();
    let existing = out_dir.path().join("results.csv");
    std::fs::write(&existing, "keep me").unwrap();
    let missing_folder = out_dir.path().join("no/such/folder/residuals.csv");
    let (results, residuals) = (
        existing.display().to_string(),
        missing_folder.display().to_string(),
    );
    let mut args = vec!["analyze", "--residuals", &residuals, "--results", &results];
    args.extend(files.iter().map(String::as_str));
    let out = boresight(&args);
    assert_eq!(out.status.code(), Some(4), "{}", stderr(&out));
    assert!(stderr(&out).contains("cannot write"), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(&existing).unwrap(),
        "keep me",
        "nothing written after the failure"
    );
    assert_eq!(
        std::fs::read_dir(out_dir.path()).unwrap().count(),
        1,
        "no temporary file left"
    );
}

/// The SHA-256-free fingerprint of every file in a folder: names and bytes.
fn folder_contents(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    files.sort();
    files
}

/// Runs `analyze` on the paper trial with `extra` arguments and expects the one-line
/// refusal, exit 4, naming the input, with every file of the folder unchanged.
fn expect_refusal(dir: &Path, files: &[String], extra: &[String], input: &str) {
    let before = folder_contents(dir);
    let mut args: Vec<String> = vec!["analyze".into()];
    args.extend(files.iter().cloned());
    args.extend(extra.iter().cloned());
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = boresight(&args);
    let message = stderr(&out);
    assert_eq!(out.status.code(), Some(4), "{extra:?}: {message}");
    assert_eq!(message.lines().count(), 1, "one line: {message}");
    assert!(message.contains("would write over the input"), "{message}");
    assert!(
        message.contains(input),
        "{extra:?} should name {input}: {message}"
    );
    assert!(out.stdout.is_empty(), "nothing analysed or printed");
    assert_eq!(folder_contents(dir), before, "{extra:?}: files unchanged");
}

#[test]
fn no_export_of_analyze_may_write_over_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["paper-set1", "--seed", "1"], &["csv"]);
    let tracks = files[0].clone();
    for flag in [
        "--results",
        "--residuals",
        "--fit",
        "--window-stats",
        "--per-target",
        "--calibrated",
        "--error-model",
        "--report",
        "--save-session",
    ] {
        expect_refusal(dir.path(), &files, &[flag.into(), tracks.clone()], &tracks);
    }
    // A Parquet export (chosen by its extension) goes through the same check.
    #[cfg(unix)]
    {
        let parquet = dir.path().join("results.parquet");
        std::os::unix::fs::symlink(&tracks, &parquet).unwrap();
        expect_refusal(
            dir.path(),
            &files,
            &["--per-target".into(), parquet.display().to_string()],
            &tracks,
        );
    }
}

#[test]
fn an_input_reached_through_dot_dot_or_a_symlink_is_refused_too() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["paper-set1", "--seed", "1"], &["csv"]);
    let first = PathBuf::from(&files[0]);
    let name = first.file_name().unwrap().to_string_lossy().into_owned();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    let through_dots = dir.path().join("sub").join("..").join(&name);
    expect_refusal(
        dir.path(),
        &files,
        &["--results".into(), through_dots.display().to_string()],
        &files[0],
    );
    #[cfg(unix)]
    {
        let link = dir.path().join("sub").join("link.csv");
        std::os::unix::fs::symlink(&first, &link).unwrap();
        expect_refusal(
            dir.path(),
            &files,
            &["--residuals".into(), link.display().to_string()],
            &files[0],
        );
    }
}

#[test]
fn profiles_renames_and_the_session_file_are_inputs_too() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["paper-set1", "--seed", "1"], &["csv"]);
    let profile = write_file(
        dir.path(),
        "profile.json",
        br#"{"name":"p","columns":{"t":"time_s"}}"#,
    )
    .display()
    .to_string();
    expect_refusal(
        dir.path(),
        &files,
        &[
            "--profile".into(),
            profile.clone(),
            "--save-session".into(),
            profile.clone(),
        ],
        &profile,
    );
    let rename = write_file(dir.path(), "rename.csv", b"sensor,target,as_sensor,as_target\n")
        .display()
        .to_string();
    expect_refusal(
        dir.path(),
        &files,
        &[
            "--rename".into(),
            rename.clone(),
            "--results".into(),
            rename.clone(),
        ],
        &rename,
    );
    // A session saved, then analysed with its own file as an output.
    let session = dir.path().join("trial.boresight.json").display().to_string();
    let mut args: Vec<&str> = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--save-session", &session, "--results", "-"]);
    let saved = boresight(&args);
    assert!(saved.status.success(), "{}", stderr(&saved));
    let before = folder_contents(dir.path());
    let out = boresight(&["analyze", "--session", &session, "--save-session", &session]);
    assert_eq!(out.status.code(), Some(4), "{}", stderr(&out));
    assert!(stderr(&out).contains("would write over the input"));
    assert_eq!(folder_contents(dir.path()), before);
}

#[test]
fn two_outputs_on_one_path_are_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["paper-set1", "--seed", "1"], &["csv"]);
    let out_path = dir.path().join("out.csv").display().to_string();
    let mut args: Vec<&str> = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--results", &out_path, "--fit", &out_path]);
    let out = boresight(&args);
    assert_eq!(out.status.code(), Some(4), "{}", stderr(&out));
    assert!(stderr(&out).contains("name the same file"), "{}", stderr(&out));
    assert!(!Path::new(&out_path).exists());
}

#[test]
fn convert_refuses_to_write_over_its_recording() {
    let dir = tempfile::tempdir().unwrap();
    let recording = write_file(dir.path(), "surv.ast", b"\x30\x00\x03");
    let before = std::fs::read(&recording).unwrap();
    let path = recording.display().to_string();
    let out = boresight(&["convert", &path, "--date", "2026-01-01", "--out", &path]);
    assert_eq!(out.status.code(), Some(4), "{}", stderr(&out));
    assert!(stderr(&out).contains("would write over the input"));
    assert_eq!(std::fs::read(&recording).unwrap(), before);
}

/// Runs the binary with its stdout a pipe that is closed after its first line (or at
/// once), and returns the status and stderr.
fn with_stdout_closed(args: &[&str], first_line: bool) -> Output {
    use std::io::BufRead as _;
    use std::process::Stdio;
    let mut child = common::binary()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    let stdout = child.stdout.take().expect("piped stdout");
    if first_line {
        let mut line = String::new();
        std::io::BufReader::new(stdout).read_line(&mut line).unwrap();
        assert!(!line.is_empty(), "a first line is written");
    } else {
        drop(stdout);
    }
    child.wait_with_output().expect("binary ends")
}

#[test]
fn a_closed_stdout_ends_the_command_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let files = simulated_files(dir.path(), dir.path(), &["ship-trial", "--seed", "1"], &["csv"]);
    let mut analyze: Vec<&str> = vec!["analyze"];
    analyze.extend(files.iter().map(String::as_str));
    analyze.extend(["--residuals", "-"]);
    let profile = ["profile", files[0].as_str()];
    // The residuals are more than a pipe holds (64 KiB on Linux), so the reader's going
    // away is seen.
    let residuals = boresight(&analyze);
    assert!(
        residuals.stdout.len() > 1 << 17,
        "{} bytes",
        residuals.stdout.len()
    );
    for (args, first_line) in [(&analyze[..], true), (&analyze[..], false), (&profile[..], false)] {
        let out = with_stdout_closed(args, first_line);
        let message = stderr(&out);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {message}");
        for said in ["Broken pipe", "cannot write", "panicked"] {
            assert!(!message.contains(said), "{args:?}: {message}");
        }
    }
}
