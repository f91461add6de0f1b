//! Session files on the command line (issue 16): `--save-session` then `--session`
//! reproduces the results to the byte, from another folder too; changed, missing and
//! damaged sessions are refused with exit 2.
#![allow(clippy::case_sensitive_file_extension_comparisons)] // names the simulator wrote

use crate::common::{boresight_in, stderr};

use std::path::Path;
use std::process::Command;

/// A ship-partial trial with its surveillance radar as ASTERIX: every kind of session
/// setting (date, renames, manual spans, robust) has something to do.
fn asterix_trial(dir: &Path) -> Vec<String> {
    let out = boresight_in(
        dir,
        &[
            "simulate",
            "ship-partial",
            "--asterix",
            "--out",
            "trial",
            "--seed",
            "5",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let mut files: Vec<String> = std::fs::read_dir(dir.join("trial"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".csv") || name.ends_with(".ast"))
        .map(|name| format!("trial/{name}"))
        .collect();
    files.sort();
    files
}

fn rename_file(dir: &Path) -> String {
    let name = std::fs::read_dir(dir.join("trial"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .find(|name| name.contains("rename"))
        .unwrap();
    format!("trial/{name}")
}

#[test]
fn a_saved_session_reproduces_its_results_to_the_byte_from_another_folder() {
    let dir = tempfile::tempdir().unwrap();
    let files = asterix_trial(dir.path());
    let rename = rename_file(dir.path());
    std::fs::create_dir(dir.path().join("sessions")).unwrap();
    let mut args: Vec<&str> = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    args.extend([
        "--date",
        "2026-05-01",
        "--rename",
        &rename,
        "--order",
        "5",
        "--window",
        "30",
        "--robust",
        "--method",
        "paper",
        "--span",
        "T1:20:140",
        "--span",
        "T2:10:90.5",
        "--results",
        "r1.csv",
        "--residuals",
        "res1.csv",
        "--save-session",
        "sessions/s.boresight.json",
    ]);
    let first = boresight_in(dir.path(), &args);
    assert!(first.status.success(), "{}", stderr(&first));
    let session = std::fs::read_to_string(dir.path().join("sessions/s.boresight.json")).unwrap();
    assert!(
        session.contains("\"../trial/"),
        "inputs relative to the session: {session}"
    );
    assert!(session.contains("\"date\": \"2026-05-01\""), "{session}");

    // The whole analysis moves: the session's relative paths still find its inputs.
    let moved = tempfile::tempdir().unwrap();
    let to = moved.path().join("copy");
    assert!(
        Command::new("cp")
            .arg("-r")
            .arg(dir.path())
            .arg(&to)
            .status()
            .unwrap()
            .success()
    );
    let again = boresight_in(
        &to,
        &[
            "analyze",
            "--session",
            "sessions/s.boresight.json",
            "--results",
            "r2.csv",
            "--residuals",
            "res2.csv",
        ],
    );
    assert!(again.status.success(), "{}", stderr(&again));
    for (a, b) in [("r1.csv", "r2.csv"), ("res1.csv", "res2.csv")] {
        let (a, b) = (
            std::fs::read(to.join(a)).unwrap(),
            std::fs::read(to.join(b)).unwrap(),
        );
        assert!(
            a == b,
            "the session's analysis differs from the one that saved it"
        );
    }
    let results = std::fs::read_to_string(to.join("r2.csv")).unwrap();
    assert!(results.lines().count() > 2, "{results}");

    // A flag typed beside the session wins over the session's value.
    let order_3 = boresight_in(
        &to,
        &[
            "analyze",
            "--session",
            "sessions/s.boresight.json",
            "--order",
            "3",
            "--results",
            "r3.csv",
        ],
    );
    assert!(order_3.status.success(), "{}", stderr(&order_3));
    assert_ne!(
        std::fs::read(to.join("r3.csv")).unwrap(),
        std::fs::read(to.join("r2.csv")).unwrap()
    );
}

#[test]
fn a_changed_or_missing_input_is_named_and_the_files_can_be_re_pointed() {
    let dir = tempfile::tempdir().unwrap();
    let files = asterix_trial(dir.path());
    let csvs: Vec<&str> = files
        .iter()
        .map(String::as_str)
        .filter(|f| f.ends_with(".csv"))
        .collect();
    let mut args = vec!["analyze"];
    args.extend(&csvs);
    args.extend(["--results", "r1.csv", "--save-session", "s.boresight.json"]);
    assert!(boresight_in(dir.path(), &args).status.success());

    let changed = csvs[csvs.len() - 1];
    let mut text = std::fs::read_to_string(dir.path().join(changed)).unwrap();
    text.push('\n');
    std::fs::write(dir.path().join(changed), text).unwrap();
    let out = boresight_in(dir.path(), &["analyze", "--session", "s.boresight.json"]);
    assert_eq!(out.status.code(), Some(2));
    let message = stderr(&out);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains(changed) && message.contains("has changed"),
        "{message}"
    );

    std::fs::rename(dir.path().join(changed), dir.path().join("moved.csv")).unwrap();
    let out = boresight_in(dir.path(), &["analyze", "--session", "s.boresight.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("is missing"), "{}", stderr(&out));

    // Re-pointed: the files given beside the session are analysed with its settings.
    let mut repointed = vec!["analyze", "--session", "s.boresight.json"];
    repointed.extend(&csvs[..csvs.len() - 1]);
    repointed.extend(["moved.csv", "--results", "r2.csv"]);
    let out = boresight_in(dir.path(), &repointed);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        std::fs::read(dir.path().join("r1.csv")).unwrap(),
        std::fs::read(dir.path().join("r2.csv")).unwrap()
    );
}

#[test]
fn a_damaged_or_newer_session_is_refused_with_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.json"),
        "{\n  \"schema_version\": 1,\n  \"inputs\": [\n}\n",
    )
    .unwrap();
    let out = boresight_in(dir.path(), &["analyze", "--session", "bad.json"]);
    assert_eq!(out.status.code(), Some(2));
    let message = stderr(&out);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(message.starts_with("bad.json:4:1: "), "{message}");

    std::fs::write(dir.path().join("new.json"), "{\"schema_version\": 99}").unwrap();
    let out = boresight_in(dir.path(), &["analyze", "--session", "new.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("newer Boresight"), "{}", stderr(&out));

    let out = boresight_in(dir.path(), &["analyze"]);
    assert_eq!(out.status.code(), Some(64), "files or a session are required");
}
