//! What a new user hits in the first hour: ordinary mistakes and spreadsheet files
//! must give a warning, an error, or the same trial as the clean file (issue: no
//! silent wrong answers).

use crate::common::{analyze_files, boresight, stderr, stdout};

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The ship trial's files, written by `simulate`.
fn ship_trial(dir: &Path) -> Vec<PathBuf> {
    let out = boresight(&[
        "simulate",
        "ship-trial",
        "--out",
        dir.to_str().unwrap(),
        "--seed",
        "1",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    files.sort();
    files
}

/// A straight track seen from the origin, sampled every `step_s` from `t0`.
fn track_rows(
    t0: f64,
    step_s: f64,
    n: usize,
    start_m: [f64; 3],
    velocity_mps: [f64; 3],
) -> Vec<(f64, [f64; 3])> {
    (0..n)
        .map(|i| {
            let t = t0 + step_s * i as f64;
            let p = [0, 1, 2].map(|k| start_m[k] + velocity_mps[k] * t);
            let range = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            let azimuth = p[0].atan2(p[2]).to_degrees().rem_euclid(360.0);
            let elevation = (p[1] / range).asin().to_degrees();
            (t, [range, azimuth, elevation])
        })
        .collect()
}

#[test]
fn an_interleaved_log_without_a_target_column_is_warned_about_and_placed() {
    let dir = tempfile::tempdir().unwrap();
    // The reference sees both aircraft as tracks 1 and 2; the radar log calls its track
    // id `trk`, so both tracks load as target 1, interleaved.
    let a = track_rows(0.0, 1.0, 60, [-6000.0, 800.0, 9000.0], [120.0, 0.0, 0.0]);
    let b = track_rows(0.5, 1.0, 60, [4000.0, 1500.0, 11_000.0], [0.0, 0.0, -90.0]);
    let mut reference = String::from("sensor,target,time_s,range_m,azimuth_deg,elevation_deg\n");
    for (target, rows) in [("1", &a), ("2", &b)] {
        for (t, [r, az, el]) in rows {
            writeln!(reference, "ref,{target},{t},{r},{az},{el}").unwrap();
        }
    }
    let mut radar = String::from("time_s,trk,range_m,azimuth_deg,elevation_deg\n");
    let mut rows: Vec<(f64, &str, [f64; 3])> = a
        .iter()
        .map(|(t, m)| (*t + 0.2, "1", *m))
        .chain(b.iter().map(|(t, m)| (*t + 0.2, "2", *m)))
        .collect();
    rows.sort_by(|x, y| x.0.total_cmp(&y.0));
    for (t, trk, [r, az, el]) in rows {
        writeln!(radar, "{t},{trk},{r},{az},{el}").unwrap();
    }
    let files = [dir.path().join("reference.csv"), dir.path().join("radar.csv")];
    std::fs::write(&files[0], reference).unwrap();
    std::fs::write(&files[1], radar).unwrap();
    let out = analyze_files(&files, &["--reference", "ref", "--window", "20"]);
    let text = stderr(&out);
    assert!(
        text.contains("radar.csv: no target column: every row is target 1; ignored columns: trk"),
        "{text}"
    );
    assert!(
        text.contains("sensor `radar` target `1` jumps") && text.contains("two tracks merged into one?"),
        "{text}"
    );
    // The simulated trial, whose tracks are clean, has no such warning.
    let clean = tempfile::tempdir().unwrap();
    let out = analyze_files(&ship_trial(clean.path()), &[]);
    assert!(!stderr(&out).contains("jumps"), "{}", stderr(&out));
}

#[test]
fn lever_arms_without_attitude_are_named_in_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let files: Vec<PathBuf> = ship_trial(dir.path())
        .into_iter()
        .filter(|p| !p.ends_with("attitude.csv"))
        .collect();
    let out = analyze_files(&files, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("warning: no attitude: level ship, heading 0; 3 sensors have lever arms"),
        "{}",
        stderr(&out)
    );
    let with_attitude = analyze_files(&ship_trial(dir.path()), &[]);
    assert!(!stderr(&with_attitude).contains("no attitude"));
}

#[test]
fn targets_that_match_nothing_are_listed_and_nothing_compared_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    let files = ship_trial(dir.path());
    // srch's targets renamed: they share no id with fcr's.
    let srch = files.iter().find(|p| p.ends_with("srch.csv")).unwrap();
    let text = std::fs::read_to_string(srch).unwrap().replace(",T", ",S");
    std::fs::write(srch, text).unwrap();
    let out = analyze_files(&files, &[]);
    assert!(out.status.success(), "eo is still compared: {}", stderr(&out));
    let text = stderr(&out);
    assert!(
        text.contains("no window of the reference `fcr` covers any measurement of one sensor")
            && text.contains("`srch`: its targets `S1`, `S2`, `S3`, `S4` match none of the reference's (`T1`, `T2`, `T3`, `T4`)")
            && text.contains("whose id matches"),
        "{text}"
    );
    // With eo renamed too, no sensor is compared: there is no result.
    let eo = files.iter().find(|p| p.ends_with("eo.csv")).unwrap();
    let text = std::fs::read_to_string(eo).unwrap().replace(",T", ",E");
    std::fs::write(eo, text).unwrap();
    let out = analyze_files(&files, &[]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stdout(&out).is_empty());
    let text = stderr(&out);
    assert_eq!(text.lines().count(), 1, "one line: {text}");
    assert!(
        text.contains("no sensor other than the reference could be compared") && text.contains("`E1`"),
        "{text}"
    );
}

/// The results table of `files`, which must load and analyse.
fn results_of(files: &[PathBuf]) -> String {
    let out = analyze_files(files, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    stdout(&out)
}

#[test]
fn spreadsheet_exports_give_the_results_of_the_clean_files() {
    let dir = tempfile::tempdir().unwrap();
    let files = ship_trial(dir.path());
    let clean = results_of(&files);
    let rewrite = |name: &str, convert: &dyn Fn(&str) -> Vec<u8>| -> Vec<PathBuf> {
        let out = tempfile::tempdir().unwrap().keep();
        files
            .iter()
            .map(|p| {
                let text = std::fs::read_to_string(p).unwrap();
                let target = out.join(p.file_name().unwrap());
                let bytes = if p.ends_with(name) {
                    convert(&text)
                } else {
                    text.into_bytes()
                };
                std::fs::write(&target, bytes).unwrap();
                target
            })
            .collect()
    };
    // Trailing rows of empty fields, as a spreadsheet leaves them.
    let padded = rewrite("eo.csv", &|t| format!("{t},,,,,\n,,,,,\n").into_bytes());
    assert_eq!(results_of(&padded), clean);
    assert!(stderr(&analyze_files(&padded, &[])).contains("eo.csv: skipped 2 lines of only empty fields"));
    // "CSV (Macintosh)": CR alone ends each line.
    let mac = rewrite("fcr.csv", &|t| t.replace('\n', "\r").into_bytes());
    assert_eq!(results_of(&mac), clean);
    // "Unicode text": UTF-16 LE with a byte-order mark, tab-separated.
    let unicode = rewrite("srch.csv", &|t| {
        let tabbed = t.replace(',', "\t");
        let mut bytes = vec![0xFF, 0xFE];
        bytes.extend(tabbed.encode_utf16().flat_map(u16::to_le_bytes));
        bytes
    });
    assert_eq!(results_of(&unicode), clean);
    // The same, big-endian.
    let big_endian = rewrite("srch.csv", &|t| {
        let mut bytes = vec![0xFE, 0xFF];
        bytes.extend(t.encode_utf16().flat_map(u16::to_be_bytes));
        bytes
    });
    assert_eq!(results_of(&big_endian), clean);
    // `;` with decimal commas, as a European spreadsheet writes them.
    let european = rewrite("eo.csv", &|t| t.replace(',', ";").replace('.', ",").into_bytes());
    assert_eq!(results_of(&european), clean);
}

#[test]
fn a_header_with_two_delimiters_says_what_it_seems_to_be() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mixed.csv");
    std::fs::write(&path, "time_s;range_m;azimuth_deg,elevation_deg\n1;2;3,4\n").unwrap();
    let out = analyze_files(&[path], &[]);
    assert_eq!(out.status.code(), Some(2));
    let text = stderr(&out);
    assert!(
        text.contains("mixed.csv:1:1: ") && text.contains("seems to be separated by `;`"),
        "{text}"
    );
    assert!(!text.contains("missing: time_s"), "{text}");
}

#[test]
fn the_command_line_follows_the_usual_conventions() {
    // A usage error has a status of its own.
    let out = boresight(&["analyze", "--no-such-flag", "x.csv"]);
    assert_eq!(out.status.code(), Some(64), "{}", stderr(&out));
    assert_eq!(boresight(&["--help"]).status.code(), Some(0));
    // `-` is stdout, for every export.
    let dir = tempfile::tempdir().unwrap();
    let files = ship_trial(dir.path());
    let out = analyze_files(&files, &["--results", "-", "--calibrated", "-"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!Path::new("-").exists(), "no file named -");
    let text = stdout(&out);
    assert!(
        text.starts_with("sensor,parameter,unit,n,windows,bias,precision_cal"),
        "calibrated first"
    );
    assert!(
        text.contains("\nsensor,parameter,unit,n,bias,precision,"),
        "then the results table"
    );
    // Every scenario the simulator has is listed in both commands' help.
    for command in ["simulate", "validate"] {
        let help = stdout(&boresight(&[command, "--help"]));
        for scenario in boresight_sim::simulate::Scenario::ALL {
            assert!(
                help.contains(scenario.name()),
                "{command} --help lacks {}",
                scenario.name()
            );
        }
    }
    // The same file twice.
    let fcr = files.iter().find(|p| p.ends_with("fcr.csv")).unwrap();
    let again = fcr.parent().unwrap().join(".").join("fcr.csv");
    let out = analyze_files(&[fcr.clone(), again], &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("is given twice"), "{}", stderr(&out));
    // A failed write names the file asked for, not a temporary one.
    let target = dir.path().join("no-such-folder").join("r.csv");
    let out = analyze_files(&files, &["--results", target.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(4));
    let text = stderr(&out);
    assert!(
        text.contains(&format!("cannot write {}", target.display())),
        "{text}"
    );
    assert!(!text.contains(".boresight-"), "{text}");
}

#[test]
fn the_summary_labels_its_numbers_and_summarises_every_method() {
    let dir = tempfile::tempdir().unwrap();
    let files = ship_trial(dir.path());
    let model = dir.path().join("model.csv");
    let out = analyze_files(&files, &["--error-model", model.to_str().unwrap(), "--robust"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stderr(&out);
    assert!(
        text.contains("(bias -14.876 m, 95 % interval ± 0.525 m (paper), ± 0.574 m (calibrated))"),
        "{text}"
    );
    assert!(
        text.contains("error model (offsets, range gain, range-rate offset, time bias):"),
        "{text}"
    );
    assert!(
        text.contains("  eo: range offset ") && text.contains("(95 %): biased"),
        "{text}"
    );
    assert!(text.contains("outliers: none found"), "{text}");
    assert!(!text.contains("robust:"), "{text}");
}
