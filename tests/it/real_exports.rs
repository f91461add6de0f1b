//! Real vendor exports loaded with import profiles only (issue 41): a preamble before
//! the header, decimal-comma seconds, Windows-1252, two pod files with one header, a
//! profile that claims only its own files; and every profile field kept by a session.

use crate::common::{self, analyze_files, boresight, stderr, stdout, write_file};
use crate::real_trial::truth_trial;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The radar file of [`truth_trial`] (`time_utc,target,range_m,azimuth_deg,elevation_deg`)
/// rewritten line by line: `header` in place of its header, each row's fields through
/// `row`, joined with `delimiter`.
fn rewrite(radar: &Path, header: &str, delimiter: &str, row: &dyn Fn(Vec<String>) -> Vec<String>) -> String {
    let text = std::fs::read_to_string(radar).unwrap();
    let mut out = format!("{header}\n");
    for line in text.lines().skip(1) {
        let fields = line.split(',').map(str::to_owned).collect();
        out += &row(fields).join(delimiter);
        out.push('\n');
    }
    out
}

/// `2026-05-01T10:mm:ss.fffZ` as local time (UTC+2): `(mm:ss, fff)` handed to `layout`.
fn local(time: &str, layout: &dyn Fn(&str, &str) -> String) -> String {
    let clock = time.trim_start_matches("2026-05-01T10:").trim_end_matches('Z');
    let (minutes_seconds, millis) = clock.split_once('.').unwrap();
    layout(minutes_seconds, millis)
}

/// The clean trial's results table and summary.
fn clean(files: &[PathBuf]) -> String {
    let out = analyze_files(files, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    stdout(&out)
}

#[test]
fn a_preamble_export_loads_with_skip_lines_and_boresight_profile_finds_its_header() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let expected = clean(&files);
    let export = rewrite(
        &files[2],
        "Zeit,target,range_m,azimuth_deg,elevation_deg",
        ",",
        &|f| f,
    );
    std::fs::write(
        &files[2],
        format!("ACME FCR export; operator: X; 01.05.2026\n{export}"),
    )
    .unwrap();
    // Without a profile the preamble is read as the header.
    assert_eq!(analyze_files(&files, &[]).status.code(), Some(2));
    let skeleton = boresight(&["profile", files[2].to_str().unwrap()]);
    assert!(skeleton.status.success(), "{}", stderr(&skeleton));
    let text = stdout(&skeleton);
    assert!(text.contains("\"skip_lines\": 1,"), "{text}");
    assert!(text.contains("\"Zeit\": \"\""), "{text}");
    assert!(
        stderr(&skeleton).contains("the header is taken to be line 2"),
        "{}",
        stderr(&skeleton)
    );
    let forced = boresight(&["profile", files[2].to_str().unwrap(), "--skip-lines", "0"]);
    assert!(
        !stdout(&forced).contains("\"skip_lines\": "),
        "{}",
        stdout(&forced)
    );
    let profile = write_file(
        dir.path(),
        "acme.json",
        r#"{"name": "acme", "skip_lines": 1, "columns": {"Zeit": "time_utc"}}"#,
    );
    let out = analyze_files(&files, &["--profile", profile.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stdout(&out), expected, "the same table, byte for byte");
    // Errors still name the file's own lines: row 3 of the data is line 5.
    let damaged: Vec<String> = std::fs::read_to_string(&files[2])
        .unwrap()
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 4 {
                l.replacen(",A1,", ",A1,x", 1)
            } else {
                l.to_owned()
            }
        })
        .collect();
    std::fs::write(&files[2], damaged.join("\n") + "\n").unwrap();
    let out = analyze_files(&files, &["--profile", profile.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("radar.csv:5:3: "), "{}", stderr(&out));
}

#[test]
fn a_semicolon_export_may_write_its_seconds_with_a_decimal_comma() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let expected = clean(&files);
    let export = rewrite(
        &files[2],
        "Zeit;target;range_m;azimuth_deg;elevation_deg",
        ";",
        &|f| {
            let mut out = vec![local(&f[0], &|ms, fff| format!("01.05.2026 12:{ms},{fff}"))];
            out.extend(f[1..].iter().map(|v| v.replace('.', ",")));
            out
        },
    );
    assert!(export.contains("\n01.05.2026 12:00:05,500;A1;"), "{export}");
    std::fs::write(&files[2], &export).unwrap();
    let profile = write_file(
        dir.path(),
        "acme.json",
        r#"{"name": "acme", "columns": {"Zeit": "time_utc"}, "time_format": "%d.%m.%Y %H:%M:%S", "utc_offset": "+02:00"}"#,
    );
    let out = analyze_files(&files, &["--profile", profile.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stdout(&out), expected, "the same table, byte for byte");
    // In a comma-separated file the comma is no decimal mark, in a time either.
    let quoted =
        export
            .replace(';', ",")
            .replacen("01.05.2026 12:00:05,500", "\"01.05.2026 12:00:05,500\"", 1);
    std::fs::write(&files[2], quoted).unwrap();
    assert_eq!(
        analyze_files(&files, &["--profile", profile.to_str().unwrap()])
            .status
            .code(),
        Some(2)
    );
}

/// The radar as a German tool exports it in Windows-1252: its elevation column
/// `Höhenwinkel_mil`, in mils.
fn cp1252_export(radar: &Path) -> Vec<u8> {
    let text = rewrite(
        radar,
        "Zeit;Spur;Entfernung_m;Seitenwinkel_grad;Höhenwinkel_mil",
        ";",
        &|mut f| {
            let elevation: f64 = f[4].parse().unwrap();
            f[4] = format!("{:?}", elevation * 6400.0 / 360.0);
            let mut out = vec![f[0].clone()];
            out.extend(f[1..].iter().map(|v| v.replace('.', ",")));
            out
        },
    );
    text.chars()
        .map(|c| match c {
            'ö' => 0xF6,
            c if c.is_ascii() => c as u8,
            c => panic!("{c} is not in this test's Windows-1252"),
        })
        .collect()
}

const CP1252_PROFILE: &str = r#"{
  "name": "bundeswehr radar",
  "encoding": "windows-1252",
  "columns": {
    "Zeit": "time_utc",
    "Spur": "target",
    "Entfernung_m": "range_m",
    "Seitenwinkel_grad": "azimuth_deg",
    "Höhenwinkel_mil": "elevation_mil"
  }
}
"#;

#[test]
fn a_windows_1252_export_loads_through_a_profile_that_names_its_encoding() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let expected = clean(&files);
    std::fs::write(&files[2], cp1252_export(&files[2])).unwrap();
    let profile = write_file(dir.path(), "bw.json", CP1252_PROFILE);
    let out = analyze_files(&files, &["--profile", profile.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    common::assert_tables_agree(&stdout(&out), &expected, "Windows-1252 and mils");
    // Without the encoding, the error says how to read the file.
    let utf8 = write_file(
        dir.path(),
        "utf8.json",
        CP1252_PROFILE.replace("  \"encoding\": \"windows-1252\",\n", ""),
    );
    let out = analyze_files(&files, &["--profile", utf8.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("radar.csv:1:5: field is not valid UTF-8; a file in another encoding (Windows-1252, Latin-1, ...) loads through an import profile that names it in `encoding`"),
        "{}",
        stderr(&out)
    );
    // An encoding Boresight does not know is an error naming the profile and field.
    let klingon = write_file(
        dir.path(),
        "k.json",
        CP1252_PROFILE.replace("windows-1252", "klingon"),
    );
    let out = analyze_files(&files, &["--profile", klingon.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("k.json:3:1: `encoding`: `klingon` is not an encoding Boresight knows"),
        "{}",
        stderr(&out)
    );
    // `boresight profile` reads it as Windows-1252 and says so.
    let skeleton = boresight(&["profile", files[2].to_str().unwrap()]);
    assert!(skeleton.status.success(), "{}", stderr(&skeleton));
    assert!(
        stdout(&skeleton).contains("\"encoding\": \"windows-1252\""),
        "{}",
        stdout(&skeleton)
    );
    assert!(
        stdout(&skeleton).contains("\"Höhenwinkel_mil\": \"\""),
        "{}",
        stdout(&skeleton)
    );
}

/// The truth of [`truth_trial`] as two pods' files with one header and no target
/// column: pod A is the aircraft the radar tracks, pod B another 5.5 km north of it.
fn two_pods(dir: &Path, truth: &Path) -> [PathBuf; 2] {
    let text = std::fs::read_to_string(truth).unwrap();
    let (mut a, mut b) = (
        String::from("time_utc,lat_deg,lon_deg,alt_ft\n"),
        String::from("time_utc,lat_deg,lon_deg,alt_ft\n"),
    );
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        writeln!(a, "{},{},{},{}", f[0], f[2], f[3], f[4]).unwrap();
        let north: f64 = f[2].parse::<f64>().unwrap() + 0.05;
        writeln!(b, "{},{north},{},{}", f[0], f[3], f[4]).unwrap();
    }
    std::fs::create_dir_all(dir.join("pod-a")).unwrap();
    std::fs::create_dir_all(dir.join("pod-b")).unwrap();
    [
        write_file(&dir.join("pod-a"), "track.csv", a),
        write_file(&dir.join("pod-b"), "track.csv", b),
    ]
}

#[test]
fn two_pod_files_with_one_header_get_their_own_targets() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let pods = two_pods(dir.path(), &files[0]);
    // What the two pods say, written as one truth file with Boresight's names.
    let mut named = String::from("time_utc,target,lat_deg,lon_deg,alt_ft\n");
    for (pod, target) in pods.iter().zip(["A1", "B7"]) {
        for line in std::fs::read_to_string(pod).unwrap().lines().skip(1) {
            let (time, rest) = line.split_once(',').unwrap();
            writeln!(named, "{time},{target},{rest}").unwrap();
        }
    }
    std::fs::write(&files[0], named).unwrap();
    let expected = clean(&files);
    std::fs::remove_file(&files[0]).unwrap();
    let trial_files = [&pods[..], &files[1..]].concat();
    let targets_of = |profiles: Vec<boresight_io::load::profile::ImportProfile>| {
        let options = boresight_io::load::LoadOptions {
            profiles,
            ..Default::default()
        };
        let trial = boresight_io::load::load_paths_with(&trial_files, options).unwrap();
        trial
            .series
            .iter()
            .filter(|s| s.sensor == "truth")
            .map(|s| s.target.clone())
            .collect::<Vec<_>>()
    };
    // By the `files` of each profile: the ends of their paths.
    let a = write_file(
        dir.path(),
        "a.json",
        r#"{"name": "pod A", "files": ["pod-a/track.csv"], "target": "A1"}"#,
    );
    let b = write_file(
        dir.path(),
        "b.json",
        r#"{"name": "pod B", "files": ["pod-b/track.csv"], "target": "B7"}"#,
    );
    let read = |p: &Path| boresight_io::load::profile::ImportProfile::from_path(p).unwrap();
    assert_eq!(targets_of(vec![read(&a), read(&b)]), ["A1", "B7"]);
    let args = ["--profile", a.to_str().unwrap(), "--profile", b.to_str().unwrap()];
    let out = analyze_files(&trial_files, &args);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stdout(&out), expected, "the same table, byte for byte");
    // Bound on the command line: profiles that name no file.
    let a1 = write_file(dir.path(), "a1.json", r#"{"name": "pod A", "target": "A1"}"#);
    let b7 = write_file(dir.path(), "b7.json", r#"{"name": "pod B", "target": "B7"}"#);
    let bound = [
        "--profile".to_owned(),
        format!("{}={}", pods[0].display(), a1.display()),
        "--profile".to_owned(),
        format!("{}={}", pods[1].display(), b7.display()),
    ];
    let bound: Vec<&str> = bound.iter().map(String::as_str).collect();
    let out = analyze_files(&trial_files, &bound);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stdout(&out), expected);
    // Unbound, such a profile would apply to no file: said, not ignored.
    let out = analyze_files(&trial_files, &["--profile", a1.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("a1.json: import profile `pod A` would apply to no file"),
        "{}",
        stderr(&out)
    );
    // A binding to a file that is not analysed is refused.
    let stray = format!("{}={}", dir.path().join("other.csv").display(), a1.display());
    let out = analyze_files(&trial_files, &["--profile", &stray]);
    assert_eq!(out.status.code(), Some(64), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("other.csv is not one of the files analysed"),
        "{}",
        stderr(&out)
    );
    // Two profiles for one file: an error naming both and the file.
    let both = write_file(
        dir.path(),
        "both.json",
        r#"{"name": "pods", "files": ["track.csv"], "target": "X"}"#,
    );
    let out = analyze_files(
        &trial_files,
        &[
            "--profile",
            a.to_str().unwrap(),
            "--profile",
            both.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let message = stderr(&out);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains(&format!(
            "{}: import profiles `pod A` ({}) (which names it in `files`) and `pods` ({}) (which names it in `files`) both apply to this file",
            pods[0].display(),
            a.display(),
            both.display()
        )),
        "{message}"
    );
}

#[test]
fn a_profile_with_an_ordinary_column_claims_only_files_with_its_own_columns() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let expected = clean(&files);
    // It maps `Target` (already Boresight's name) and its own `Zeit`, and gives a
    // sensor: were it to claim radar.csv by `target`, the load would fail on the
    // missing `Zeit`.
    let profile = write_file(
        dir.path(),
        "eo.json",
        r#"{"name": "eo", "columns": {"Zeit": "time_utc", "Target": "target"}, "sensor": "eo"}"#,
    );
    let out = analyze_files(&files, &["--profile", profile.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stdout(&out), expected);
}

/// `analyze FILES PROFILE-ARGS --save-session`, then `analyze --session`: the same
/// results table byte for byte, the same profiles in the summary, and the table the
/// clean trial gives (a profile changes no number).
fn round_trip(dir: &Path, files: &[PathBuf], profile_args: &[String], expected: &str) {
    let session = dir.join("s.boresight.json").display().to_string();
    let mut args: Vec<String> = vec!["analyze".into()];
    args.extend(files.iter().map(|f| f.display().to_string()));
    args.extend(profile_args.iter().cloned());
    args.extend(["--save-session".into(), session.clone()]);
    let first = boresight(&args);
    assert!(first.status.success(), "{}", stderr(&first));
    let again = boresight(&["analyze", "--session", &session]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(
        stdout(&again),
        stdout(&first),
        "the session's table, byte for byte"
    );
    common::assert_tables_agree(&stdout(&first), expected, "through the profile");
    let profiles_line = |out: &std::process::Output| {
        stderr(out)
            .lines()
            .find(|l| l.starts_with("import profiles:"))
            .map(str::to_owned)
    };
    assert_eq!(profiles_line(&again), profiles_line(&first));
    std::fs::remove_file(&session).unwrap();
}

/// A trial whose radar file is `export` (bytes) read through the profile `json`.
fn through_profile(export: impl AsRef<[u8]>, json: &str) {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let expected = clean(&files);
    std::fs::write(&files[2], export).unwrap();
    let profile = write_file(dir.path(), "p.json", json);
    round_trip(
        dir.path(),
        &files,
        &["--profile".into(), profile.display().to_string()],
        &expected,
    );
}

/// The clean radar file of a fresh trial, rewritten (for the session tests, which
/// need it before their trial is written).
fn radar_as(header: &str, delimiter: &str, row: &dyn Fn(Vec<String>) -> Vec<String>) -> String {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    rewrite(&files[2], header, delimiter, row)
}

const OURS: &str = "time_utc,target,range_m,azimuth_deg,elevation_deg";

#[test]
fn a_session_keeps_a_profiles_name_note_and_columns() {
    let export = radar_as("Zeit,Spur,Entfernung (m),Peilung,Hoehe", ",", &|f| f);
    through_profile(
        export,
        r#"{"name": "acme radar", "note": "from the ACME manual", "columns": {"Zeit": "time_utc", "Spur": "target", "Entfernung (m)": "range_m", "Peilung": "azimuth_deg", "Hoehe": "elevation_deg"}}"#,
    );
}

#[test]
fn a_session_keeps_a_profiles_delimiter() {
    let export = radar_as("Zeit|target|range_m|azimuth_deg|elevation_deg", "|", &|f| f);
    through_profile(
        export,
        r#"{"name": "pipe", "delimiter": "|", "columns": {"Zeit": "time_utc"}}"#,
    );
}

#[test]
fn a_session_keeps_a_decimal_comma_file_read_through_a_profile() {
    let export = radar_as("Zeit;target;range_m;azimuth_deg;elevation_deg", ";", &|f| {
        let mut out = vec![f[0].clone()];
        out.extend(f[1..].iter().map(|v| v.replace('.', ",")));
        out
    });
    through_profile(
        export,
        r#"{"name": "semicolons", "columns": {"Zeit": "time_utc"}}"#,
    );
}

#[test]
fn a_session_keeps_a_profiles_sensor() {
    // Another file name: the sensor would be `radar-export` without the profile.
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let expected = clean(&files);
    let export = rewrite(
        &files[2],
        "Zeit,target,range_m,azimuth_deg,elevation_deg",
        ",",
        &|f| f,
    );
    std::fs::remove_file(&files[2]).unwrap();
    let renamed = write_file(dir.path(), "radar-export.csv", export);
    let files = [&files[..2], &[renamed], &files[3..]].concat();
    let profile = write_file(
        dir.path(),
        "p.json",
        r#"{"name": "named", "columns": {"Zeit": "time_utc"}, "sensor": "radar"}"#,
    );
    round_trip(
        dir.path(),
        &files,
        &["--profile".into(), profile.display().to_string()],
        &expected,
    );
}

#[test]
fn a_session_keeps_a_profiles_target() {
    let export = radar_as("Zeit,range_m,azimuth_deg,elevation_deg", ",", &|mut f| {
        f.remove(1);
        f
    });
    through_profile(
        export,
        r#"{"name": "one target", "columns": {"Zeit": "time_utc"}, "target": "A1"}"#,
    );
}

#[test]
fn a_session_keeps_a_profiles_time_format_and_utc_offset() {
    let export = radar_as("Zeit,target,range_m,azimuth_deg,elevation_deg", ",", &|mut f| {
        f[0] = local(&f[0], &|ms, fff| format!("01.05.2026 12:{ms}.{fff}"));
        f
    });
    through_profile(
        export,
        r#"{"name": "local", "columns": {"Zeit": "time_utc"}, "time_format": "%d.%m.%Y %H:%M:%S", "utc_offset": "+02:00"}"#,
    );
}

#[test]
fn a_session_keeps_a_profiles_utc_offset_alone() {
    let export = radar_as("Zeit,target,range_m,azimuth_deg,elevation_deg", ",", &|mut f| {
        f[0] = local(&f[0], &|ms, fff| format!("2026-05-01T12:{ms}.{fff}"));
        f
    });
    through_profile(
        export,
        r#"{"name": "offset", "columns": {"Zeit": "time_utc"}, "utc_offset": "+02:00"}"#,
    );
}

#[test]
fn a_session_keeps_a_profiles_date_of_seconds_of_the_day() {
    let export = radar_as(
        "Sekunden,target,range_m,azimuth_deg,elevation_deg",
        ",",
        &|mut f| {
            f[0] = local(&f[0], &|ms, fff| {
                let (m, s) = ms.split_once(':').unwrap();
                let seconds = 10 * 3600 + m.parse::<u32>().unwrap() * 60 + s.parse::<u32>().unwrap();
                format!("{seconds}.{fff}")
            });
            f
        },
    );
    through_profile(
        export,
        r#"{"name": "seconds", "columns": {"Sekunden": "time_utc"}, "time_format": "seconds_of_day", "date": "2026-05-01", "utc_offset": "UTC"}"#,
    );
}

#[test]
fn a_session_keeps_a_profiles_skip_lines() {
    let export = radar_as("Zeit,target,range_m,azimuth_deg,elevation_deg", ",", &|f| f);
    through_profile(
        format!("ACME export\nof 01.05.2026\n{export}"),
        r#"{"name": "preamble", "skip_lines": 2, "columns": {"Zeit": "time_utc"}}"#,
    );
}

#[test]
fn a_session_keeps_a_profiles_encoding() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let expected = clean(&files);
    std::fs::write(&files[2], cp1252_export(&files[2])).unwrap();
    let profile = write_file(dir.path(), "p.json", CP1252_PROFILE);
    round_trip(
        dir.path(),
        &files,
        &["--profile".into(), profile.display().to_string()],
        &expected,
    );
}

#[test]
fn a_session_keeps_a_profiles_files_and_a_command_line_binding() {
    // Boresight's own names, local times without an offset: only `files` (or a
    // binding) can bring the profile to this file.
    let export = radar_as(OURS, ",", &|mut f| {
        f[0] = local(&f[0], &|ms, fff| format!("2026-05-01T12:{ms}.{fff}"));
        f
    });
    through_profile(
        &export,
        r#"{"name": "by name", "files": ["radar.csv"], "utc_offset": "+02:00"}"#,
    );
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let expected = clean(&files);
    std::fs::write(&files[2], &export).unwrap();
    let profile = write_file(
        dir.path(),
        "p.json",
        r#"{"name": "bound", "utc_offset": "+02:00"}"#,
    );
    let binding = format!("{}={}", files[2].display(), profile.display());
    round_trip(dir.path(), &files, &["--profile".into(), binding], &expected);
}
