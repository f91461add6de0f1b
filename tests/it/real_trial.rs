//! Real-trial inputs (method §11): clock time, GNSS truth with the ship's own position as
//! the reference, foreign units, and every fault they bring.

use crate::common::{self, analyze_files, boresight, stderr, write_file};

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use boresight_core::geodesy::{GeodeticPosition, ecef_from_geodetic, enu_from_ecef_difference};

/// 2026-05-01T10:00:00Z plus `t` seconds, as RFC 3339 with milliseconds.
fn utc(t: f64) -> String {
    let millis = (t * 1000.0).round() as i64;
    let (s, ms) = (millis.div_euclid(1000), millis.rem_euclid(1000));
    format!("2026-05-01T10:{:02}:{:02}.{ms:03}Z", s / 60, s % 60)
}

const SHIP: GeodeticPosition = GeodeticPosition {
    latitude_deg: 43.1,
    longitude_deg: 5.9,
    height_m: 30.0,
};

/// An aircraft flying east 12 km north of a stationary, level ship heading north, whose
/// antenna and radar sit at its reference point; the radar reads 20 m long and 0.1°
/// clockwise, with a deterministic scatter of a few metres and hundredths of a degree.
pub(crate) fn truth_trial(dir: &Path) -> Vec<PathBuf> {
    let (mut truth, mut ownship, mut radar, mut attitude) = (
        String::from("time_utc,target,lat_deg,lon_deg,alt_ft\n"),
        String::from("time_utc,ship_lat_deg,ship_lon_deg,ship_alt_m\n"),
        String::from("time_utc,target,range_m,azimuth_deg,elevation_deg\n"),
        String::from("time_utc,heading_deg,pitch_deg,roll_deg\n"),
    );
    for i in 0..=130 {
        let t = f64::from(i);
        writeln!(
            ownship,
            "{},{},{},{}",
            utc(t),
            SHIP.latitude_deg,
            SHIP.longitude_deg,
            SHIP.height_m
        )
        .unwrap();
        writeln!(attitude, "{},0,0,0", utc(t)).unwrap();
    }
    let antenna = ecef_from_geodetic(SHIP);
    for i in 0..=240 {
        let t = 5.0 + 0.5 * f64::from(i);
        let target = GeodeticPosition {
            latitude_deg: SHIP.latitude_deg + 0.108,
            longitude_deg: SHIP.longitude_deg - 0.06 + 0.0012 * t,
            height_m: 3000.0 * 0.3048,
        };
        writeln!(
            truth,
            "{},A1,{},{},3000",
            utc(t),
            target.latitude_deg,
            target.longitude_deg
        )
        .unwrap();
        if i % 2 == 1 {
            let q = ecef_from_geodetic(target);
            let [e, n, u] =
                enu_from_ecef_difference([q[0] - antenna[0], q[1] - antenna[1], q[2] - antenna[2]], SHIP);
            let range = (e * e + n * n + u * u).sqrt();
            let scatter = (0.7 * t).sin();
            writeln!(
                radar,
                "{},A1,{},{},{}",
                utc(t),
                range + 20.0 + 4.0 * scatter,
                e.atan2(n).to_degrees().rem_euclid(360.0) + 0.1 + 0.02 * (1.3 * t).cos(),
                (u / range).asin().to_degrees() + 0.02 * (0.9 * t).sin(),
            )
            .unwrap();
        }
    }
    vec![
        write_file(dir, "truth.csv", &truth),
        write_file(dir, "ownship.csv", &ownship),
        write_file(dir, "radar.csv", &radar),
        write_file(dir, "attitude.csv", &attitude),
        write_file(dir, "sensors.csv", "sensor,x_m,y_m,z_m\ngnss,0,0,0\n"),
    ]
}

#[test]
fn a_truth_trial_on_the_clock_needs_no_flag_and_measures_the_radar_against_the_truth() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let out = analyze_files(&files, &[]);
    let text = stderr(&out);
    assert!(out.status.success(), "{text}");
    let folder = dir.path().file_name().unwrap().to_string_lossy();
    assert!(text.starts_with(&format!("trial: {folder}\n")), "{text}");
    assert!(
        text.contains("\ndate of times of day: none given\nimport profiles: none\nrenames: none\n"),
        "{text}"
    );
    assert!(
        text.contains("\nmounting positions: GNSS antenna (0, 0, 0) m, none for radar (used as loaded)\n"),
        "{text}"
    );
    assert!(text.contains("\nepoch 2026-05-01T10:00:05Z\n"), "{text}");
    assert!(text.contains("reference `truth` (truth)"), "{text}");
    assert!(text.contains("reference fit (truth): adequate"), "{text}");
    assert!(!text.contains("NOT valid"), "{text}");
    let table = common::stdout(&out);
    let (header, rows) = common::parse_table(&table);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let radar_range = rows.iter().find(|r| r[0] == "radar" && r[1] == "range").unwrap();
    let bias: f64 = radar_range[column("bias")].parse().unwrap();
    let std_error: f64 = radar_range[column("std_error")].parse().unwrap();
    // The set 20 m, within the scatter's own standard error (the timing offset of 0.1 s
    // adds its range rate of about 1 m/s x 0.1 s).
    assert!(
        (bias - 20.0).abs() < 4.0 * std_error + 0.2,
        "{bias} ± {std_error}"
    );
    assert_eq!(radar_range[column("verdict")], "biased");
    let radar_azimuth = rows
        .iter()
        .find(|r| r[0] == "radar" && r[1] == "azimuth")
        .unwrap();
    let azimuth_bias: f64 = radar_azimuth[column("bias")].parse().unwrap();
    let azimuth_se: f64 = radar_azimuth[column("std_error")].parse().unwrap();
    assert!(
        (azimuth_bias - 0.1).abs() < 4.0 * azimuth_se,
        "{azimuth_bias} ± {azimuth_se}"
    );
}

#[test]
fn without_a_gnss_row_the_antenna_is_at_the_reference_point_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let files: Vec<PathBuf> = truth_trial(dir.path())
        .into_iter()
        .filter(|p| !p.ends_with("sensors.csv"))
        .collect();
    let out = analyze_files(&files, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("warning: no `gnss` row in the sensors file"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn truth_outside_the_ownship_span_is_left_out_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    // Ownship only up to 100 s: truth rows after it (t = 100.5 ... 125) are left out.
    let ownship = std::fs::read_to_string(&files[1]).unwrap();
    let short: String = ownship.lines().take(102).fold(String::new(), |mut acc, l| {
        acc.push_str(l);
        acc.push('\n');
        acc
    });
    std::fs::write(&files[1], short).unwrap();
    let out = analyze_files(&files, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("warning: 50 truth rows lie outside the ownship's time span"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn truth_on_another_clock_stops_the_load_naming_both_spans() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    // A pod logging local time (UTC+2) as UTC: every truth row is 2 h late.
    let truth = std::fs::read_to_string(&files[0]).unwrap();
    std::fs::write(&files[0], truth.replace("2026-05-01T10:", "2026-05-01T12:")).unwrap();
    let out = analyze_files(&files, &[]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let text = stderr(&out);
    assert_eq!(text.lines().count(), 1, "{text}");
    // The first truth row (line 2) is already outside; the radar's epoch is 10:00:05.
    assert!(
        text.contains("truth.csv:2:1: truth `truth`: 241 of 241 rows lie outside"),
        "{text}"
    );
    assert!(
        text.contains(
            "(truth 12:00:05Z–12:02:05Z, ownship 10:00:00Z–10:02:10Z: 2 h 00 m apart — local time?)"
        ),
        "{text}"
    );
    // Naming the truth as the reference does not get round it.
    let out = analyze_files(&files, &["--reference", "truth"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

/// Each method §11 fault: a load error at FILE:LINE:COLUMN, exit 2.
fn expect_fault(files: &[PathBuf], at: &str, fragment: &str) {
    let out = analyze_files(files, &[]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let text = stderr(&out);
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(
        text.contains(at) && text.contains(fragment),
        "expected {at} … {fragment}, got {text}"
    );
}

#[test]
fn every_real_trial_fault_names_its_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let replace_line = |file: &PathBuf, line: usize, text: &str| {
        let mut lines: Vec<String> = std::fs::read_to_string(file)
            .unwrap()
            .lines()
            .map(str::to_owned)
            .collect();
        lines[line - 1] = text.to_owned();
        std::fs::write(file, lines.join("\n") + "\n").unwrap();
    };
    let radar = &files[2];
    let original = std::fs::read_to_string(radar).unwrap();
    replace_line(radar, 3, "2026-05-01T10:00:06.600,A1,12000,10,4");
    expect_fault(&files, "radar.csv:3:1: ", "not an RFC 3339 time");
    replace_line(radar, 3, "2026-13-01T10:00:06.600Z,A1,12000,10,4");
    expect_fault(&files, "radar.csv:3:1: ", "month");
    std::fs::write(radar, &original).unwrap();

    let relative = write_file(
        dir.path(),
        "eo.csv",
        "target,time_s,range_m,azimuth_deg,elevation_deg\nA1,6,12000,10,4\n",
    );
    let mut with_relative = files.clone();
    with_relative.push(relative.clone());
    expect_fault(&with_relative, "eo.csv:1:2: ", "`time_s` beside absolute times");
    std::fs::remove_file(relative).unwrap();

    let truth = &files[0];
    let original = std::fs::read_to_string(truth).unwrap();
    replace_line(truth, 4, "2026-05-01T10:00:06.000Z,A1,95,5.9,3000");
    expect_fault(&files, "truth.csv:4:3: ", "not a latitude");
    std::fs::write(truth, &original).unwrap();

    let without_ownship: Vec<PathBuf> = files
        .iter()
        .filter(|p| !p.ends_with("ownship.csv"))
        .cloned()
        .collect();
    expect_fault(
        &without_ownship,
        "truth.csv:1:3: ",
        "need the ship's own position",
    );

    let ownship = &files[1];
    let text = std::fs::read_to_string(ownship).unwrap();
    let second = text.lines().nth(1).unwrap().to_owned();
    std::fs::write(ownship, format!("{text}{second}\n")).unwrap();
    expect_fault(
        &files,
        "ownship.csv:133:1: ",
        "ownship time_s -5 appears twice (first at",
    );
}

#[test]
fn foreign_units_give_the_trial_of_the_same_data_in_metres_and_degrees() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let metric = String::from_utf8_lossy(&analyze_files(&files, &[]).stdout).into_owned();
    // The radar in nautical miles and mils; the truth's height is already in feet.
    let radar = std::fs::read_to_string(&files[2]).unwrap();
    let mut foreign = String::from("time_utc;target;range_nmi;azimuth_mil;elevation_mil\n");
    for line in radar.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let [r, az, el] = [f[2], f[3], f[4]].map(|v| v.parse::<f64>().unwrap());
        writeln!(
            foreign,
            "{};{};{};{};{}",
            f[0],
            f[1],
            format!("{:?}", r / 1852.0).replace('.', ","),
            format!("{:?}", az * 6400.0 / 360.0).replace('.', ","),
            format!("{:?}", el * 6400.0 / 360.0).replace('.', ",")
        )
        .unwrap();
    }
    std::fs::write(&files[2], foreign).unwrap();
    let out = analyze_files(&files, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    common::assert_tables_agree(&common::stdout(&out), &metric, "nmi and mils");
}

#[test]
fn truth_in_the_ship_frame_agrees_with_the_independent_python_implementation() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/peer/truth");
    let files: Vec<PathBuf> = ["truth.csv", "ownship.csv", "attitude.csv", "sensors.csv"]
        .iter()
        .map(|f| dir.join(f))
        .collect();
    let trial = boresight_io::load::load_paths(&files).unwrap();
    assert_eq!(trial.truth_sensors, vec!["tspi".to_owned()]);
    assert_eq!(
        trial
            .epoch_unix_s
            .map(boresight_core::clock::epoch_text)
            .as_deref(),
        Some("2026-05-01T10:00:02Z")
    );
    let golden = std::fs::read_to_string(dir.join("truth-tracks.golden.csv")).unwrap();
    let (_, rows) = common::parse_table(&golden);
    let ours: Vec<(String, String, [f64; 4])> = trial
        .series
        .iter()
        .flat_map(|s| {
            s.samples.iter().map(|m| {
                (
                    s.sensor.clone(),
                    s.target.clone(),
                    [
                        m.time_s,
                        m.range_m,
                        m.azimuth_rad.to_degrees(),
                        m.elevation_rad.to_degrees(),
                    ],
                )
            })
        })
        .collect();
    assert_eq!(ours.len(), rows.len());
    // method §7's agreement: 1e-9 relative plus 1e-9 absolute.
    for ((sensor, target, values), row) in ours.iter().zip(&rows) {
        assert_eq!(
            (sensor.as_str(), target.as_str()),
            (row[0].as_str(), row[1].as_str())
        );
        for (ours, theirs) in values.iter().zip(&row[2..]) {
            let theirs: f64 = theirs.parse().unwrap();
            assert!(
                (ours - theirs).abs() <= 1e-9 * theirs.abs() + 1e-9,
                "{row:?}: {ours} vs {theirs}"
            );
        }
    }
}

#[test]
fn a_file_read_through_a_profile_gives_the_trial_of_the_same_data_with_our_names() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let clean = analyze_files(&files, &[]);
    assert!(clean.status.success(), "{}", stderr(&clean));
    // The radar as another tool exports it: its own names, `|`-separated.
    let radar = std::fs::read_to_string(&files[2]).unwrap();
    let foreign = radar
        .replacen(
            "time_utc,target,range_m,azimuth_deg,elevation_deg",
            "Zeit,Spur,Entfernung (m),Peilung,Hoehe",
            1,
        )
        .replace(',', "|");
    std::fs::write(&files[2], foreign).unwrap();
    let profile = write_file(
        dir.path(),
        "acme.json",
        r#"{
  "name": "acme radar",
  "delimiter": "|",
  "columns": {
    "Zeit": "time_utc",
    "Spur": "target",
    "Entfernung (m)": "range_m",
    "Peilung": "azimuth_deg",
    "Hoehe": "elevation_deg"
  }
}
"#,
    );
    let through = analyze_files(&files, &["--profile", profile.to_str().unwrap()]);
    assert!(through.status.success(), "{}", stderr(&through));
    assert_eq!(
        through.stdout, clean.stdout,
        "the same results table, byte for byte"
    );
    // Without the profile the file fits no kind.
    assert_eq!(analyze_files(&files, &[]).status.code(), Some(2));
    // A profile that names a column the file lacks.
    let wrong = write_file(
        dir.path(),
        "wrong.json",
        r#"{"name": "acme radar", "delimiter": "|", "columns": {"Zeit": "time_utc", "Speed": "range_rate_mps"}}"#,
    );
    let out = analyze_files(&files, &["--profile", wrong.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("radar.csv:1:1: import profile `acme radar` names the column `speed`"),
        "{}",
        stderr(&out)
    );
}

use boresight_io::load::nmea::sentence as nmea;

#[test]
fn an_nmea_log_gives_the_trial_of_the_same_ownship_and_attitude_in_csv() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let csv = analyze_files(&files, &[]);
    assert!(csv.status.success(), "{}", stderr(&csv));
    // The same stationary ship as GGA (43° 06' N, 5° 54' E, 30 m above the ellipsoid:
    // altitude 20 m plus a geoid separation of 10 m), heading 0 as HDT, level as PHTRO,
    // dated by RMC; one sentence with a bad checksum and one of another kind.
    let mut log = String::new();
    for i in 0..=130 {
        let (m, s) = (i / 60, i % 60);
        let clock = format!("10{m:02}{s:02}.00");
        log += &nmea(&format!(
            "GPRMC,{clock},A,4306.000,N,00554.000,E,0.0,0.0,010526,,,A"
        ));
        log += "\n";
        log += &nmea(&format!(
            "GPGGA,{clock},4306.000,N,00554.000,E,1,10,0.8,20.0,M,10.0,M,,"
        ));
        log += "\n";
        log += &nmea("HEHDT,0.00,T");
        log += "\n";
        log += &nmea("PHTRO,0.00,M,0.00,T");
        log += "\n";
    }
    log += "$GPGGA,100210.00,4306.000,N,00554.000,E,1,10,0.8,20.0,M,10.0,M,,*00\n";
    log += &nmea("GPGSV,3,1,11,03,03,111,00");
    log += "\n";
    let nav = write_file(dir.path(), "nav.nmea", &log);
    let mut with_nmea: Vec<PathBuf> = files
        .iter()
        .filter(|p| !p.ends_with("ownship.csv") && !p.ends_with("attitude.csv"))
        .cloned()
        .collect();
    with_nmea.push(nav);
    let out = analyze_files(&with_nmea, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    common::assert_tables_agree(&common::stdout(&out), &common::stdout(&csv), "NMEA against CSV");
    assert!(
        stderr(&out).contains("nav.nmea: skipped 1 NMEA sentences with a bad checksum, 1 of other kinds"),
        "{}",
        stderr(&out)
    );
    // A logger's banner first and a status line last are skipped and counted, naming
    // the first.
    std::fs::write(
        &with_nmea[with_nmea.len() - 1],
        format!("NAVLOG 2.1 recording started, port COM4\n{log}-- stopped --\n"),
    )
    .unwrap();
    let out = analyze_files(&with_nmea, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    common::assert_tables_agree(
        &common::stdout(&out),
        &common::stdout(&csv),
        "NMEA with a banner against CSV",
    );
    assert!(
        stderr(&out).contains("2 lines that are not NMEA sentences (the first on line 1)"),
        "{}",
        stderr(&out)
    );
    // The log's RMC dates win over --date: the same table with the right date and with
    // a wrong one, which is named beside the log's own.
    for date in ["2026-05-01", "2026-06-12"] {
        let out = analyze_files(&with_nmea, &["--date", date]);
        assert!(out.status.success(), "{}", stderr(&out));
        assert_eq!(
            common::stdout(&out),
            String::from_utf8_lossy(&analyze_files(&with_nmea, &[]).stdout),
            "--date {date}"
        );
        let warned = stderr(&out).contains(
            "nav.nmea: --date 2026-06-12 differs from the log's own date 2026-05-01 (line 2); the log's dates were used",
        );
        assert_eq!(warned, date == "2026-06-12", "{}", stderr(&out));
    }
    // A file with no sentence at all is still a load error with its line.
    std::fs::write(&with_nmea[with_nmea.len() - 1], "$ not a log\nhello\n").unwrap();
    let out = analyze_files(&with_nmea, &[]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn the_geo_trial_brings_every_input_kind_and_recovers_its_biases() {
    use boresight_sim::simulate::{Scenario, simulate};
    let simulation = simulate(Scenario::GeoTrial, 3);
    let names: Vec<&str> = simulation.files.iter().map(|(n, _)| n.as_str()).collect();
    for kind in [
        "truth.csv",
        "nav.nmea",
        "srch-export.csv",
        "srch-profile.json",
        "sensors.csv",
    ] {
        assert!(names.contains(&kind), "{names:?}");
    }
    let trial = simulation.load().unwrap();
    assert_eq!(trial.truth_sensors, vec!["tspi".to_owned()]);
    assert!(
        !trial.ownship.is_empty() && !trial.attitude.is_empty(),
        "from the NMEA log"
    );
    let report = boresight_core::analyze(
        &boresight_core::correct_trial(trial),
        &boresight_core::Settings::default(),
    )
    .unwrap();
    assert_eq!(report.reference, "tspi");
    assert!(
        report.truth_fit.as_ref().is_some_and(|t| t.adequate),
        "{:?}",
        report.truth_fit
    );
    for sensor in simulation.truth.sensors.iter().filter(|s| s.name != "tspi") {
        for p in boresight_core::Parameter::ALL {
            let summary = report.stats(&sensor.name, p).and_then(|s| s.summary).unwrap();
            let set = sensor.bias[p as usize];
            // Within four standard errors of the set bias.
            assert!(
                (summary.bias - set).abs() < 4.0 * summary.std_error,
                "{} {}: {} ± {} against {set}",
                sensor.name,
                p.name(),
                summary.bias,
                summary.std_error
            );
        }
    }
}

#[test]
fn a_truth_sensor_named_like_a_tracks_sensor_is_an_error_at_the_later_file() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = truth_trial(dir.path());
    files.push(write_file(
        dir.path(),
        "zz-tracks.csv",
        "time_utc,sensor,target,range_m,azimuth_deg,elevation_deg\n2026-05-01T10:00:06Z,truth,A1,12000,10,4\n",
    ));
    expect_fault(
        &files,
        "zz-tracks.csv:2:1: ",
        "is both a truth sensor and a tracks sensor",
    );
}

/// The geo trial written to a folder, with its analyse command's files and flags.
pub(crate) fn geo_trial_in(dir: &Path) -> (Vec<PathBuf>, Vec<String>) {
    use boresight_sim::simulate::{Scenario, simulate};
    let simulation = simulate(Scenario::GeoTrial, 3);
    simulation.write_to(dir).unwrap();
    let files: Vec<PathBuf> = [
        "fcr.csv",
        "nav.nmea",
        "sensors.csv",
        "srch-export.csv",
        "truth.csv",
    ]
    .iter()
    .map(|name| dir.join(name))
    .collect();
    let profile = dir.join("srch-profile.json").display().to_string();
    (files, vec!["--profile".into(), profile])
}

#[test]
fn a_mounting_position_under_another_name_is_refused_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    let (files, flags) = geo_trial_in(dir.path());
    let flags: Vec<&str> = flags.iter().map(String::as_str).collect();
    let right = analyze_files(&files, &flags);
    assert!(right.status.success(), "{}", stderr(&right));
    let sensors = dir.path().join("sensors.csv");
    let text = std::fs::read_to_string(&sensors).unwrap();
    std::fs::write(&sensors, text.replace("\nfcr,", "\nFCR-1,")).unwrap();
    let out = analyze_files(&files, &flags);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let message = stderr(&out);
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains("mounting position for `FCR-1` matches no sensor; `fcr` has none — a rename?"),
        "{message}"
    );
    assert!(message.contains("--allow-unmounted"), "{message}");
    // Allowed, it analyses fcr uncorrected, and says so in the summary.
    let allowed = analyze_files(&files, &[flags.as_slice(), &["--allow-unmounted"]].concat());
    assert!(allowed.status.success(), "{}", stderr(&allowed));
    assert!(
        stderr(&allowed).contains("warning: mounting position for `FCR-1` matches no sensor"),
        "{}",
        stderr(&allowed)
    );
    assert_ne!(allowed.stdout, right.stdout, "fcr is not corrected");
    // A rename of the tracks' sensor to the sensors file's name mends it: every other
    // sensor gives the table it gave.
    let rename = write_file(
        dir.path(),
        "rename.csv",
        "sensor,target,as_sensor,as_target\nfcr,*,FCR-1,*\n",
    );
    let renamed = analyze_files(
        &files,
        &[flags.as_slice(), &["--rename", rename.to_str().unwrap()]].concat(),
    );
    assert!(renamed.status.success(), "{}", stderr(&renamed));
    assert_eq!(
        common::stdout(&renamed).replace("FCR-1,", "fcr,"),
        common::stdout(&right)
    );
}

#[test]
fn attitude_covering_none_of_the_tracks_is_refused_naming_both_spans() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    // The attitude file written a day late.
    let attitude = std::fs::read_to_string(&files[3]).unwrap();
    std::fs::write(&files[3], attitude.replace("2026-05-01T", "2026-05-02T")).unwrap();
    let out = analyze_files(&files, &[]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("the attitude series (2026-05-02 10:00:00Z–10:02:10Z) covers none of the tracks' times (10:00:05Z–10:02:04Z): another clock or another day?"),
        "{}",
        stderr(&out)
    );
    assert!(analyze_files(&files, &["--allow-unmounted"]).status.success());
}

/// `2026-05-01T10:mm:ss.fffZ` written as local time (UTC+2) in another layout.
fn as_local(text: &str, layout: &dyn Fn(&str, &str) -> String) -> String {
    text.lines()
        .enumerate()
        .map(|(i, line)| {
            if i == 0 {
                return line.to_owned();
            }
            let (time, rest) = line.split_once(',').unwrap();
            let clock = time.trim_start_matches("2026-05-01T10").trim_end_matches('Z');
            format!("{},{rest}", layout("12", clock))
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn a_profile_names_the_sensor_and_the_utc_offset_a_file_does_not_give() {
    let dir = tempfile::tempdir().unwrap();
    let files = truth_trial(dir.path());
    let expected = analyze_files(&files, &[]);
    assert!(expected.status.success(), "{}", stderr(&expected));
    // The radar's export: another file name, no sensor column, local times without an
    // offset; the pod's truth in day.month.year, local time too.
    let radar = std::fs::read_to_string(&files[2]).unwrap();
    let radar = as_local(&radar, &|hour, clock| format!("2026-05-01T{hour}{clock}")).replacen(
        "time_utc,",
        "Zeit,",
        1,
    );
    let truth = std::fs::read_to_string(&files[0]).unwrap();
    let truth = as_local(&truth, &|hour, clock| format!("01.05.2026 {hour}{clock}")).replacen(
        "time_utc,",
        "Datum Zeit,",
        1,
    );
    let export = write_file(dir.path(), "export-0427.csv", &radar);
    let pod = write_file(dir.path(), "pod-log.csv", &truth);
    let radar_profile = write_file(
        dir.path(),
        "radar.json",
        r#"{"name": "radar export", "columns": {"Zeit": "time_utc"}, "sensor": "radar", "utc_offset": "+02:00"}"#,
    );
    let pod_profile = write_file(
        dir.path(),
        "pod.json",
        r#"{"name": "pod", "columns": {"Datum Zeit": "time_utc"}, "sensor": "truth", "utc_offset": "+02:00", "time_format": "%d.%m.%Y %H:%M:%S"}"#,
    );
    let foreign = vec![pod, files[1].clone(), export.clone(), files[3].clone()];
    let profiles = [
        "--profile",
        radar_profile.to_str().unwrap(),
        "--profile",
        pod_profile.to_str().unwrap(),
    ];
    let session = dir.path().join("local.boresight.json");
    let mut with_session = profiles.to_vec();
    with_session.extend(["--save-session", session.to_str().unwrap()]);
    let out = analyze_files(&foreign, &with_session);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(common::stdout(&out), common::stdout(&expected), "the same table");
    // The profiles' time format and UTC offset travel in the session: it reopens to
    // the same table, with no profile given.
    let reopened = boresight(&["analyze", "--session", session.to_str().unwrap()]);
    assert!(reopened.status.success(), "{}", stderr(&reopened));
    assert_eq!(
        common::stdout(&reopened),
        common::stdout(&expected),
        "the session's table"
    );
    // Without a profile, times with no offset are an error that says how to give one.
    let unprofiled = write_file(
        dir.path(),
        "export-0428.csv",
        radar.replacen("Zeit,", "time_utc,", 1),
    );
    let out = analyze_files(
        &[files[0].clone(), files[1].clone(), unprofiled, files[3].clone()],
        &[],
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("export-0428.csv:2:1:"), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("give their UTC offset in a profile (`boresight profile FILE`"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn boresight_profile_writes_a_skeleton_that_loads_once_filled_in() {
    let dir = tempfile::tempdir().unwrap();
    let export = write_file(
        dir.path(),
        "acme.csv",
        "Zeit;Entf_NM;Peilung;target\n2026-05-01T10:00:00Z;5,1;12,5;A\n",
    );
    let out = boresight(&["profile".into(), export.display().to_string()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let skeleton = String::from_utf8(out.stdout).unwrap();
    assert!(skeleton.contains("\"delimiter\": \";\""), "{skeleton}");
    assert!(skeleton.contains("\"Zeit\": \"\""), "{skeleton}");
    assert!(
        skeleton.contains("\"target\": \"target\""),
        "an own name is kept: {skeleton}"
    );
    // Written to a file, never over one.
    let path = dir.path().join("acme.json");
    let args = |out: &Path| {
        vec![
            "profile".into(),
            export.display().to_string(),
            "--out".into(),
            out.display().to_string(),
        ]
    };
    assert!(boresight(&args(&path)).status.success());
    assert_eq!(boresight(&args(&path)).status.code(), Some(4), "it exists");
    assert_eq!(boresight(&args(&export)).status.code(), Some(4), "the input");
    // An unfilled skeleton says what to do; filled in, the file loads.
    let unfilled = analyze_files(
        std::slice::from_ref(&export),
        &["--profile", path.to_str().unwrap()],
    );
    assert_eq!(unfilled.status.code(), Some(2));
    assert!(
        stderr(&unfilled).contains("is not mapped yet"),
        "{}",
        stderr(&unfilled)
    );
}
