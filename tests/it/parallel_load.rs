//! Large files are parsed in parallel parts; the trial, and the first error, must be
//! exactly those of the streaming reader.

use std::fmt::Write as _;

use boresight_core::{LoadError, Trial};
use boresight_io::load::TrialLoader;

/// About 6 MB of tracks with comments, blank lines, CRLF ends and quoted targets
/// scattered through it, so part boundaries fall everywhere.
fn big_tracks() -> String {
    let mut text = String::from(
        "# recorded on the trial\nsensor,target,time_s,range_m,azimuth_deg,elevation_deg,range_rate_mps\n",
    );
    for i in 0..120_000u32 {
        let sensor = ["fcr", "eo", "srch"][(i % 3) as usize];
        let target = if i % 7 == 0 { "\"T,1\"" } else { "T2" };
        let end = if i % 11 == 0 { "\r\n" } else { "\n" };
        let rate = if i % 5 == 0 {
            String::new()
        } else {
            format!("{:.3}", f64::from(i % 97) - 48.0)
        };
        write!(
            text,
            "{sensor},{target},{}.25,{}.5,{:.4},{:.4},{rate}{end}",
            i,
            10_000 + i % 5000,
            f64::from(i % 3600) / 10.0,
            f64::from(i % 900) / 100.0
        )
        .unwrap();
        if i % 10_007 == 0 {
            text.push_str("# a comment line\n\n");
        }
    }
    text
}

fn streamed(text: &str) -> Result<Trial, LoadError> {
    let mut loader = TrialLoader::default();
    loader.add_reader(
        "big.csv",
        "big",
        std::io::BufReader::with_capacity(4096, text.as_bytes()),
    )?;
    loader.finish()
}

/// The error text; a trial that loads is a failure (without printing all its rows).
fn error_of(loaded: Result<Trial, LoadError>) -> String {
    match loaded {
        Ok(_) => panic!("expected a load error"),
        Err(e) => e.to_string(),
    }
}

fn in_parts(text: &str) -> Result<Trial, LoadError> {
    let mut loader = TrialLoader::default();
    loader.add_bytes("big.csv", "big", text.as_bytes())?;
    loader.finish()
}

/// `text` written to a file and loaded from its path, `block` bytes read at a time.
/// Errors come back as text, the file named "big.csv" as the streamed reader names it.
fn in_blocks(text: &str, block: usize) -> Result<Trial, String> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.csv");
    std::fs::write(&path, text).unwrap();
    let mut loader = TrialLoader::default();
    loader.reading_blocks_of(block);
    let renamed = |e: LoadError| e.to_string().replace(&path.display().to_string(), "big.csv");
    loader.add_path(&path).map_err(renamed)?;
    loader.finish().map_err(renamed)
}

#[test]
fn a_large_file_read_in_blocks_gives_the_streamed_trial_and_errors() {
    let text = big_tracks();
    let streamed_trial = streamed(&text).unwrap();
    let mut blocked = in_blocks(&text, 1 << 20).unwrap();
    // The files are named by their paths.
    blocked.files = streamed_trial.files.clone();
    assert!(blocked == streamed_trial, "the trials differ");
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut spoiled = String::new();
    for (i, line) in lines.iter().enumerate() {
        spoiled.push_str(if i == 70_000 { "fcr,T2,oops,1,2,3,\n" } else { line });
    }
    let error = in_blocks(&spoiled, 1 << 20).map(|_| ()).unwrap_err();
    assert_eq!(error, error_of(streamed(&spoiled)));
    assert!(error.starts_with("big.csv:70001:"), "{error}");
    // Blocks shorter than some lines, and a last line without a line end.
    let small: String = lines[..300].concat().trim_end().to_owned();
    let mut blocked = in_blocks(&small, 100).unwrap();
    let streamed_small = streamed(&small).unwrap();
    blocked.files = streamed_small.files.clone();
    assert!(blocked == streamed_small, "the small trials differ");
    let is_row = |l: &&&str| {
        ["fcr,", "eo,", "srch,"]
            .iter()
            .any(|sensor| l.starts_with(sensor))
    };
    let rows = lines[..300].iter().filter(is_row).count();
    assert_eq!(
        blocked.series.iter().map(|s| s.samples.len()).sum::<usize>(),
        rows
    );
}

#[test]
fn a_large_file_parsed_in_parts_gives_the_streamed_trial() {
    let text = big_tracks();
    assert!(
        text.len() > 5 << 20,
        "large enough for the parallel path: {}",
        text.len()
    );
    let (a, b) = (streamed(&text).unwrap(), in_parts(&text).unwrap());
    assert!(a == b, "the trials differ");
    assert_eq!(a.series.iter().map(|s| s.samples.len()).sum::<usize>(), 120_000);
}

#[test]
fn the_first_error_of_a_large_file_is_the_streamed_one() {
    let text = big_tracks();
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    // Two bad rows far apart: the earlier one must be reported, whatever part it is in.
    for (first, second) in [(1_000, 90_000), (60_000, 60_001), (119_000, 119_500)] {
        let mut spoiled = String::new();
        for (i, line) in lines.iter().enumerate() {
            if i == first {
                spoiled.push_str("fcr,T2,oops,1,2,3,\n");
            } else if i == second {
                spoiled.push_str("fcr,T2,1e999,1,2,3,\n");
            } else {
                spoiled.push_str(line);
            }
        }
        let a = error_of(streamed(&spoiled));
        let b = error_of(in_parts(&spoiled));
        assert_eq!(a, b);
        assert!(a.starts_with(&format!("big.csv:{}:", first + 1)), "{a}");
    }
    // A duplicate across parts names both places the same way.
    let mut duplicated = text.clone();
    duplicated.push_str("fcr,\"T,1\",0.25,1,2,3,\n");
    let error = error_of(streamed(&duplicated));
    assert!(error.contains("appears twice"), "{error}");
    assert_eq!(error, error_of(in_parts(&duplicated)));
}
