//! The plausibility checks (docs/method.md, "Plausibility checks"): each mistake a real
//! trial folder makes, made on a simulated trial with one file changed, is caught by a
//! refusal or a warning that names its cause, and the clean trial has none of them.

use std::path::{Path, PathBuf};

use crate::common::{analyze_files, boresight, stderr, write_file};
// The geo trial (truth, NMEA navigation, a foreign export) in a folder, its files and flags.
use crate::real_trial::geo_trial_in as geo_trial;
use boresight_core::clock::{parse_rfc3339_ns, utc_text};
use boresight_sim::simulate::{Scenario, simulate};

/// What each check's warning says, and so what a clean trial must never print.
const CHECK_WORDS: [&str; 8] = [
    "of the zenith",
    "time bias",
    "another clock",
    "disagrees with the reference",
    "radar horizon",
    "no mounting position while",
    "times lie",
    "the ownship moves",
];

fn no_check_warns(text: &str) {
    for words in CHECK_WORDS {
        assert!(!text.contains(words), "`{words}` on a clean trial: {text}");
    }
}

/// The ship trial (sensor reference, attitude file, mounting positions) in `dir`.
fn ship_trial(dir: &Path) -> Vec<PathBuf> {
    simulate(Scenario::ShipTrial, 2).write_to(dir).unwrap();
    ["attitude.csv", "eo.csv", "fcr.csv", "sensors.csv", "srch.csv"]
        .iter()
        .map(|name| dir.join(name))
        .collect()
}

fn run(files: &[PathBuf], flags: &[String]) -> std::process::Output {
    let flags: Vec<&str> = flags.iter().map(String::as_str).collect();
    analyze_files(files, &flags)
}

/// Rewrites each data line of `path` with `edit` (its fields, split at `,`).
fn edit_rows(path: &Path, edit: impl Fn(&mut Vec<String>)) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let mut out = format!("{}\n", lines.next().unwrap());
    for line in lines {
        let mut fields: Vec<String> = line.split(',').map(str::to_owned).collect();
        edit(&mut fields);
        out += &fields.join(",");
        out.push('\n');
    }
    std::fs::write(path, out).unwrap();
}

/// Moves every `time_utc` (the first column) of `path` by `seconds`.
fn shift_times(path: &Path, seconds: f64) {
    edit_rows(path, |fields| {
        let ns = parse_rfc3339_ns(&fields[0]).unwrap() + (seconds * 1e9).round() as i64;
        fields[0] = utc_text(ns);
    });
}

#[test]
fn the_clean_trials_raise_no_check() {
    let dir = tempfile::tempdir().unwrap();
    let (files, flags) = geo_trial(dir.path());
    let out = run(&files, &flags);
    assert!(out.status.success(), "{}", stderr(&out));
    no_check_warns(&stderr(&out));
    let ship = tempfile::tempdir().unwrap();
    let out = run(&ship_trial(ship.path()), &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    no_check_warns(&stderr(&out));
    // What the tiled windows leave out is counted, per sensor.
    assert!(
        stderr(&out).contains(
            "note: measurements in no window (a window covers its first to its last reference point): `eo` "
        ) && stderr(&out).contains(" between consecutive windows); `srch` "),
        "{}",
        stderr(&out)
    );
}

#[test]
fn a_truth_on_gps_time_is_named_as_the_reference_on_another_clock() {
    let dir = tempfile::tempdir().unwrap();
    let (files, flags) = geo_trial(dir.path());
    shift_times(&dir.path().join("truth.csv"), 18.0);
    let out = run(&files, &flags);
    assert!(
        out.status.success(),
        "the numbers are still shown: {}",
        stderr(&out)
    );
    let text = stderr(&out);
    assert!(
        text.contains("warning: every sensor shows the same time bias against the reference `tspi`")
            && text.contains("GPS time, which runs 18 s ahead of UTC"),
        "{text}"
    );
    // One warning for the reference, not one per sensor.
    assert!(!text.contains("`fcr`: time bias"), "{text}");
}

#[test]
fn one_sensor_clock_a_quarter_second_early_is_said_beside_its_verdicts() {
    let dir = tempfile::tempdir().unwrap();
    let (files, flags) = geo_trial(dir.path());
    shift_times(&dir.path().join("fcr.csv"), -0.25);
    let out = run(&files, &flags);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stderr(&out);
    let lines: Vec<&str> = text.lines().collect();
    let fcr = lines.iter().position(|l| l.starts_with("  fcr: ")).expect(&text);
    let beside = lines[fcr + 1];
    assert!(
        beside.starts_with("    warning: `fcr`: time bias -0.2")
            && beside.contains("early against the reference"),
        "{text}"
    );
    assert!(!text.contains("`srch`: time bias"), "{text}");
    // The report to sign carries it too.
    let report = dir.path().join("report.html");
    let out = run(
        &files,
        &[
            flags.clone(),
            vec!["--report".into(), report.display().to_string()],
        ]
        .concat(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(html.contains("`fcr`: time bias -0.2"), "the report's first page");
    assert!(
        html.contains("warning: `fcr`: time bias -0.2"),
        "and among fcr's rows of the table to sign"
    );
}

#[test]
fn a_truth_in_feet_read_as_metres_disagrees_with_every_sensor() {
    let dir = tempfile::tempdir().unwrap();
    let (files, flags) = geo_trial(dir.path());
    edit_rows(&dir.path().join("truth.csv"), |fields| {
        let metres: f64 = fields[5].parse().unwrap();
        fields[5] = format!("{}", metres / 0.3048);
    });
    let out = run(&files, &flags);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stderr(&out);
    assert!(
        text.contains("warning: every sensor disagrees with the reference `tspi` in elevation")
            && text.contains("a wrong unit, a wrong column or a wrong file"),
        "{text}"
    );
}

#[test]
fn a_truth_thousands_of_kilometres_away_is_beyond_the_horizon() {
    let dir = tempfile::tempdir().unwrap();
    let (files, flags) = geo_trial(dir.path());
    edit_rows(&dir.path().join("truth.csv"), |fields| {
        let latitude: f64 = fields[3].parse().unwrap();
        fields[3] = format!("{}", latitude - 30.0);
    });
    let out = run(&files, &flags);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stderr(&out);
    assert!(
        text.contains("is never nearer than") && text.contains("beyond the radar horizon"),
        "{text}"
    );
}

#[test]
fn a_moving_ship_without_attitude_is_refused_unless_said_level() {
    let dir = tempfile::tempdir().unwrap();
    let (files, flags) = geo_trial(dir.path());
    let nav = dir.path().join("nav.nmea");
    let text = std::fs::read_to_string(&nav).unwrap();
    let positions_only: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with("$PASHR") && !l.contains("HDT,"))
        .collect();
    std::fs::write(&nav, positions_only.join("\n") + "\n").unwrap();
    let out = run(&files, &flags);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let message = stderr(&out);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains("the ownship moves at")
            && message.contains("no attitude file")
            && message.contains("--level-ship"),
        "{message}"
    );
    let level = run(&files, &[flags, vec!["--level-ship".into()]].concat());
    assert!(level.status.success(), "{}", stderr(&level));
}

#[test]
fn a_forgotten_mounting_row_beside_the_others_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let files = ship_trial(dir.path());
    let sensors = dir.path().join("sensors.csv");
    let text = std::fs::read_to_string(&sensors).unwrap();
    let without_eo: Vec<&str> = text.lines().filter(|l| !l.starts_with("eo,")).collect();
    std::fs::write(&sensors, without_eo.join("\n") + "\n").unwrap();
    let out = run(&files, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stderr(&out);
    assert!(
        text.contains("warning: `eo` has no mounting position while `fcr`, `srch` have one"),
        "{text}"
    );
}

#[test]
fn a_sensor_an_hour_off_is_given_the_offset_and_stays_on_the_page_to_sign() {
    let dir = tempfile::tempdir().unwrap();
    let (files, flags) = geo_trial(dir.path());
    shift_times(&dir.path().join("fcr.csv"), -3600.0);
    let limits = write_file(
        dir.path(),
        "limits.csv",
        "sensor,parameter,unit,bias_limit,precision_limit\nfcr,range,m,20,10\nsrch,range,m,100,80\n",
    );
    let report = dir.path().join("report.html");
    let extra = [
        "--limits".to_owned(),
        limits.display().to_string(),
        "--report".into(),
        report.display().to_string(),
    ];
    let out = run(&files, &[flags, extra.to_vec()].concat());
    assert!(out.status.success(), "srch is still compared: {}", stderr(&out));
    let text = stderr(&out);
    let offset = "its times lie 1 h 00 m before the reference's for the same targets";
    assert!(
        text.contains(offset) && text.contains("a wrong UTC offset"),
        "{text}"
    );
    assert!(!text.contains("rename them on load"), "the ids match: {text}");
    assert!(
        text.contains("  fcr: not assessed: its times lie 1 h 00 m before"),
        "{text}"
    );
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(
        html.contains("not assessed: its times lie 1 h 00 m before"),
        "the page to sign"
    );
}

#[test]
fn an_asterix_recording_on_the_wrong_date_is_a_day_off() {
    let dir = tempfile::tempdir().unwrap();
    let out = boresight(&[
        "simulate",
        "ship-partial",
        "--asterix",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv" || e == "ast"))
        .collect();
    files.sort();
    let names = dir.path().join("surv-rename.txt").display().to_string();
    let right = run(
        &files,
        &[
            "--rename".into(),
            names.clone(),
            "--date".into(),
            "2026-05-01".into(),
        ],
    );
    assert!(right.status.success(), "{}", stderr(&right));
    no_check_warns(&stderr(&right));
    let wrong = run(
        &files,
        &["--rename".into(), names, "--date".into(), "2026-05-02".into()],
    );
    let text = stderr(&wrong);
    assert!(
        text.contains("its times lie 24 h 00 m after the reference's") && text.contains("a wrong date"),
        "{text}"
    );
}

#[test]
fn reference_targets_near_the_zenith_are_named_and_no_other() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().display().to_string();
    let out = boresight(&["simulate", "large", "--rows", "300000", "--out", &folder]);
    assert!(out.status.success(), "{}", stderr(&out));
    // The peak elevation of each of the reference's targets, as the file gives it.
    let fcr = std::fs::read_to_string(dir.path().join("fcr.csv")).unwrap();
    let mut peaks: std::collections::BTreeMap<String, f64> = std::collections::BTreeMap::new();
    for line in fcr.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let elevation: f64 = fields[5].parse().unwrap();
        let peak = peaks.entry(fields[1].to_owned()).or_insert(f64::NEG_INFINITY);
        *peak = peak.max(elevation);
    }
    let files: Vec<PathBuf> = [
        "attitude.csv",
        "eo.csv",
        "fcr.csv",
        "nav.csv",
        "sensors.csv",
        "srch.csv",
    ]
    .iter()
    .map(|name| dir.path().join(name))
    .collect();
    let results = dir.path().join("results.csv").display().to_string();
    let out = run(&files, &["--results".into(), results]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stderr(&out);
    // The fcr's 0.05° of angle noise at up to 100 km is no jump (issue 42's 505–528 m).
    assert!(!text.contains(" jumps "), "{text}");
    let zenith = text
        .lines()
        .find(|l| l.contains("of the zenith"))
        .unwrap_or_else(|| panic!("no zenith notice: {text}"));
    // Corrected for the lever arm and the ship's motion the peaks move a little: a
    // target well inside 10° is named, one well outside is not.
    let overhead: Vec<&String> = peaks.iter().filter(|(_, p)| **p > 81.0).map(|(t, _)| t).collect();
    assert!(overhead.len() >= 2, "the trial has targets overhead: {peaks:?}");
    for (target, peak) in &peaks {
        let named = zenith.contains(&format!("`{target}` (peak elevation"));
        if *peak > 81.0 {
            assert!(named, "{target} at {peak}° not named: {zenith}");
        } else if *peak < 79.0 {
            assert!(!named, "{target} at {peak}° named: {zenith}");
        }
    }
    assert!(
        zenith.starts_with(&format!(
            "warning: {} targets of the reference `fcr` pass within 10° of the zenith",
            overhead.len()
        )),
        "{zenith}"
    );
}
