//! Helpers shared by the integration tests.
#![allow(dead_code)]

use boresight_core::{CorrectedTrial, Report, Settings, analyze, correct_trial};
use boresight_sim::simulate::{Scenario, simulate};

pub fn corrected(scenario: Scenario, seed: u64) -> CorrectedTrial {
    correct_trial(simulate(scenario, seed).load().expect("simulated files load"))
}

pub fn report(scenario: Scenario, seed: u64, order: usize, window_len: usize) -> Report {
    let settings = Settings {
        order,
        window_len,
        ..Settings::default()
    };
    analyze(&corrected(scenario, seed), &settings).expect("analysis runs")
}

/// A simulated trial's CSV files written into `dir`, as paths for a command line.
pub fn csv_files(scenario: Scenario, seed: u64, dir: &std::path::Path) -> Vec<String> {
    simulate(scenario, seed)
        .write_to(dir)
        .expect("simulated files write")
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .map(|p| p.display().to_string())
        .collect()
}

pub fn results_csv(report: &Report) -> String {
    let mut out = Vec::new();
    boresight_io::tables::export::write_results(report, &mut out).expect("write to memory");
    String::from_utf8(out).expect("utf-8")
}

/// Parses a CSV text (skipping `#` comment lines) into header + rows.
pub fn parse_table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let body = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .fold(String::new(), |mut acc, l| {
            acc.push_str(l);
            acc.push('\n');
            acc
        });
    let mut reader = csv::ReaderBuilder::new().from_reader(body.as_bytes());
    let header = reader
        .headers()
        .expect("header")
        .iter()
        .map(str::to_owned)
        .collect();
    let rows = reader
        .records()
        .map(|r| r.expect("record").iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

/// method §7 agreement: numbers within 1e-9 relative + 1e-9 absolute, the rest exact.
pub fn assert_tables_agree(ours: &str, theirs: &str, context: &str) {
    let (h1, r1) = parse_table(ours);
    let (h2, r2) = parse_table(theirs);
    assert_eq!(h1, h2, "{context}: headers");
    assert_eq!(r1.len(), r2.len(), "{context}: row count");
    for (a, b) in r1.iter().zip(&r2) {
        for ((column, x), y) in h1.iter().zip(a).zip(b) {
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => assert!(
                    (x - y).abs() <= 1e-9 * y.abs() + 1e-9,
                    "{context}: {} {} {column}: {x} vs {y}",
                    a[0],
                    a[1]
                ),
                _ => assert_eq!(x, y, "{context}: {} {} {column}", a[0], a[1]),
            }
        }
    }
}

/// The `boresight` binary, to be given arguments and run.
pub fn binary() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_boresight"))
}

/// Runs the `boresight` binary with these arguments and waits for it.
pub fn boresight<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> std::process::Output {
    binary().args(args).output().expect("binary runs")
}

/// [`boresight`] run in `dir`, for arguments with paths relative to it.
pub fn boresight_in<S: AsRef<std::ffi::OsStr>>(dir: &std::path::Path, args: &[S]) -> std::process::Output {
    binary()
        .current_dir(dir)
        .args(args)
        .output()
        .expect("binary runs")
}

/// `boresight analyze FILES… EXTRA…`.
pub fn analyze_files(files: &[std::path::PathBuf], extra: &[&str]) -> std::process::Output {
    let mut args: Vec<std::ffi::OsString> = vec!["analyze".into()];
    args.extend(files.iter().map(Into::into));
    args.extend(extra.iter().map(Into::into));
    boresight(&args)
}

/// A run's stderr as text.
pub fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A run's stdout as text.
pub fn stdout(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Writes `contents` to `dir/name` and returns the path.
pub fn write_file(dir: &std::path::Path, name: &str, contents: impl AsRef<[u8]>) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, contents).expect("test file writes");
    path
}

/// `boresight simulate ARGS… --out FOLDER` run in `dir`, and the files it wrote there
/// whose extension is one of `extensions`, as `FOLDER/NAME` (absolute if `folder` is),
/// sorted.
pub fn simulated_files(
    dir: &std::path::Path,
    folder: impl AsRef<std::path::Path>,
    args: &[&str],
    extensions: &[&str],
) -> Vec<String> {
    let folder = folder.as_ref();
    let mut all: Vec<&std::ffi::OsStr> = std::iter::once("simulate")
        .chain(args.iter().copied())
        .map(AsRef::as_ref)
        .collect();
    all.extend(["--out".as_ref(), folder.as_os_str()]);
    let out = boresight_in(dir, &all);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut files: Vec<String> = std::fs::read_dir(dir.join(folder))
        .expect("simulated folder")
        .map(|e| {
            e.expect("folder entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter(|name| {
            std::path::Path::new(name)
                .extension()
                .is_some_and(|e| extensions.iter().any(|x| e == *x))
        })
        .map(|name| folder.join(name).display().to_string())
        .collect();
    files.sort();
    files
}

/// A trial loaded from `(file name, text)` pairs, each file's stem its source name.
pub fn load_texts(files: &[(&str, impl AsRef<str>)]) -> boresight_core::trial::Trial {
    let mut loader = boresight_io::load::TrialLoader::default();
    for (name, text) in files {
        loader
            .add_bytes(name, name.trim_end_matches(".csv"), text.as_ref().as_bytes())
            .expect("test file loads");
    }
    loader.finish().expect("test trial finishes")
}
