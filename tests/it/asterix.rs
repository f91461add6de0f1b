//! ASTERIX CAT048 (method §13): the decoder against Boresight's own encoder, captures,
//! the clock, duplicates, damage, and a trial read from CAT048 against the same data
//! written as CSV.

use crate::common::{self, boresight};

use std::path::{Path, PathBuf};

use boresight_io::asterix::encode::{self, Extras};
use boresight_io::asterix::{AsterixClock, CAT048, Container, Plot, read_plots, recognise};
use boresight_sim::simulate::{Scenario, SimulationOptions, simulate_with};
use proptest::prelude::*;

/// 2026-05-01 in days since 1970.
const DATE: i64 = 20_574;

fn plot(track: u16, time_of_day: u32, rho: u16, theta: u16) -> Plot {
    Plot {
        sac: 25,
        sic: 201,
        track,
        time_of_day,
        rho,
        theta,
        offset: 0,
    }
}

fn raw_file(plots: &[Plot]) -> Vec<u8> {
    let records: Vec<Vec<u8>> = plots
        .iter()
        .enumerate()
        .map(|(i, p)| encode::record(p, Extras::cycling(i)))
        .collect();
    let mut out = encode::cat034_north_marker(25, 201, 0);
    for chunk in records.chunks(3) {
        out.extend(encode::block(CAT048, chunk));
    }
    out
}

fn without_offsets(plots: &[Plot]) -> Vec<Plot> {
    plots.iter().map(|p| Plot { offset: 0, ..*p }).collect()
}

proptest! {
    /// Whatever items a record carries beside the four, they are walked over: the
    /// decoder gives back exactly what the encoder wrote, raw and in a capture.
    #[test]
    fn the_decoder_reads_back_what_the_encoder_wrote(
        raw in proptest::collection::vec((0u16..4096, 0u32..86_400 * 128, any::<u16>(), any::<u16>()), 1..40)
    ) {
        let plots: Vec<Plot> = raw.iter().map(|&(t, tod, r, a)| plot(t, tod, r, a)).collect();
        let bytes = raw_file(&plots);
        prop_assert_eq!(recognise(&bytes), Some(Container::Raw));
        let (decoded, counts) = read_plots("p.ast", &bytes).unwrap();
        prop_assert_eq!(without_offsets(&decoded), plots.clone());
        prop_assert_eq!(counts.records, plots.len());
        prop_assert_eq!(counts.other_categories.get(&34), Some(&1));
        // One datagram per block, every third behind an 802.1Q tag.
        let mut blocks = Vec::new();
        let mut at = 0;
        while at < bytes.len() {
            let len = usize::from(u16::from_be_bytes([bytes[at + 1], bytes[at + 2]]));
            blocks.push(bytes[at..at + len].to_vec());
            at += len;
        }
        let capture = encode::pcap(&blocks);
        prop_assert_eq!(recognise(&capture), Some(Container::Pcap));
        let (from_capture, _) = read_plots("p.pcap", &capture).unwrap();
        prop_assert_eq!(without_offsets(&from_capture), plots);
        // Offsets point at each record's field specification in the file.
        for p in &from_capture {
            prop_assert!(capture[p.offset as usize] & 0x80 != 0, "FRN 1 set at @{}", p.offset);
        }
    }
}

#[test]
fn a_linux_cooked_capture_reads_like_an_ethernet_one() {
    let plots = [plot(7, 128, 100, 200), plot(8, 256, 300, 400)];
    let block = encode::block(CAT048, &plots.map(|p| encode::record(&p, Extras::default())));
    let ethernet = encode::pcap(std::slice::from_ref(&block));
    // Rewrite as LINKTYPE_LINUX_SLL (113): a 16-byte header with the protocol last.
    let mut cooked = ethernet[..24].to_vec();
    cooked[20..24].copy_from_slice(&113u32.to_le_bytes());
    let frame = &ethernet[40..];
    let mut sll = vec![0, 0, 0, 1, 0, 6, 2, 0, 0, 0, 0, 1, 0, 0, 0x08, 0x00];
    sll.extend(&frame[14..]);
    cooked.extend(&ethernet[24..32]);
    let len = u32::try_from(sll.len()).unwrap();
    cooked.extend(len.to_le_bytes());
    cooked.extend(len.to_le_bytes());
    cooked.extend(sll);
    let (decoded, _) = read_plots("c.pcap", &cooked).unwrap();
    assert_eq!(without_offsets(&decoded), plots.to_vec());
}

/// A capture holds other traffic too: datagrams to ports that never carry whole data
/// blocks are counted and left alone, while damage on the ASTERIX port is an error.
#[test]
fn other_udp_traffic_in_a_capture_is_counted_not_decoded() {
    let plots = [plot(7, 128, 100, 200), plot(8, 256, 300, 400)];
    let block = encode::block(CAT048, &plots.map(|p| encode::record(&p, Extras::default())));
    // A DNS answer whose first bytes happen to read as a block that fits.
    let dns = vec![0x30, 0x00, 0x08, 0x81, 0x80, 0x00, 0x01, 0x00, 0x01, 0x00, 0x00];
    let capture = encode::pcap_to_ports(&[(53, dns.clone()), (8600, block.clone()), (53, dns)]);
    let (decoded, counts) = read_plots("c.pcap", &capture).unwrap();
    assert_eq!(without_offsets(&decoded), plots.to_vec());
    assert_eq!(counts.other_packets, 2);
    assert!(
        counts.to_string().contains("2 packets without ASTERIX"),
        "{counts}"
    );
    let mut damaged = block.clone();
    damaged.truncate(block.len() - 3);
    let capture = encode::pcap_to_ports(&[(8600, block), (8600, damaged)]);
    let error = read_plots("c.pcap", &capture).unwrap_err().to_string();
    assert!(error.starts_with("c.pcap:@") && error.contains("LEN"), "{error}");
}

#[test]
fn times_are_exact_and_the_date_moves_on_after_midnight() {
    // 23:59:59.5, then 00:00:00.0078125 of the next day.
    let plots = [plot(1, 86_399 * 128 + 64, 10, 10), plot(1, 1, 11, 11)];
    let mut clock = AsterixClock::new(Some(DATE));
    let (rows, _) = clock.read("m.ast", &raw_file(&plots)).unwrap();
    let day_ns = DATE * 86_400 * 1_000_000_000;
    assert_eq!(rows[0].utc_ns, day_ns + 86_399_500_000_000);
    assert_eq!(rows[1].utc_ns, day_ns + 86_400_000_000_000 + 7_812_500);
    assert_eq!(
        (rows[0].sensor.as_str(), rows[0].target.as_str()),
        ("25-201", "1")
    );
    assert_eq!(rows[0].range_m, 10.0 * 1852.0 / 256.0);
    assert_eq!(rows[0].azimuth_deg, 10.0 * 360.0 / 65_536.0);
}

#[test]
fn repeats_are_kept_once_and_conflicting_repeats_name_both_records() {
    let a = plot(5, 1000, 10, 10);
    let mut bytes = raw_file(&[a]);
    bytes.extend(raw_file(&[a]));
    let (rows, counts) = AsterixClock::new(Some(DATE)).read("d.ast", &bytes).unwrap();
    assert_eq!(
        (rows.len(), counts.records, counts.duplicates, counts.kept),
        (1, 2, 1, 1)
    );
    let mut conflicting = raw_file(&[a]);
    conflicting.extend(raw_file(&[plot(5, 1000, 10, 11)]));
    let error = AsterixClock::new(Some(DATE))
        .read("d.ast", &conflicting)
        .unwrap_err()
        .to_string();
    let (first, second) = {
        let (plots, _) = read_plots("d.ast", &conflicting).unwrap();
        (plots[0].offset, plots[1].offset)
    };
    assert!(error.starts_with(&format!("d.ast:@{second}: ")), "{error}");
    assert!(error.contains(&format!("d.ast:@{first}")), "{error}");
}

#[test]
fn records_without_an_item_are_skipped_and_counted() {
    // A record of I048/010 and /140 only (no position, no track).
    let mut block = vec![CAT048, 0, 0, 0xC0, 25, 201, 0, 0, 128];
    block[2] = u8::try_from(block.len()).unwrap();
    let mut bytes = raw_file(&[plot(1, 0, 1, 1)]);
    bytes.extend(&block);
    let (plots, counts) = read_plots("s.ast", &bytes).unwrap();
    assert_eq!(plots.len(), 1);
    assert_eq!(counts.skipped.get("without I048/040"), Some(&1));
    assert!(
        counts.to_string().contains("1 skipped (1 without I048/040)"),
        "{counts}"
    );
}

#[test]
fn text_files_are_not_taken_for_asterix() {
    // "tim" reads as category 116, LEN 0x696D: it fits a large file, but the header is
    // text and the blocks do not chain to the end.
    let mut csv = b"time_s,range_m,azimuth_deg,elevation_deg\n".to_vec();
    while csv.len() < 40_000 {
        csv.extend(b"1,2,3,4\n");
    }
    assert_eq!(recognise(&csv), None);
    // Even when the blocks happen to chain exactly to the end of the file: a CSV
    // starting with `sen` of exactly 0x656E bytes is one "block" of category 115.
    let mut unlucky = b"sensor,target,time_s,azimuth_deg\n".to_vec();
    while unlucky.len() < 0x656E {
        unlucky.extend(b"a,1,2,3\n");
    }
    unlucky.truncate(0x656E);
    assert_eq!(recognise(&unlucky), None, "a CSV whose text chains like blocks");
    assert_eq!(recognise(b"$GPGGA,1,2,3*00\r\n"), None);
    assert_eq!(
        recognise(&[0xFF, 0xFE, 0x74, 0x00, 0x69, 0x00]),
        None,
        "UTF-16 BOM"
    );
}

/// The files of `dir` with extension `ext`, sorted.
fn paths(dir: &Path, ext: &str) -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .map(|p| p.display().to_string())
        .collect();
    out.sort();
    out
}

#[test]
fn a_cat048_radar_gives_the_results_of_the_same_data_written_as_csv() {
    let dir = tempfile::tempdir().unwrap();
    let options = SimulationOptions {
        asterix: true,
        ..SimulationOptions::default()
    };
    simulate_with(Scenario::ShipPartial, 3, options)
        .write_to(dir.path())
        .unwrap();
    let recording = dir.path().join("surv.ast").display().to_string();
    let rename = dir.path().join("surv-rename.txt").display().to_string();
    let converted = dir.path().join("converted");
    std::fs::create_dir(&converted).unwrap();
    let surv_csv = converted.join("surv.csv").display().to_string();
    let out = boresight(&[
        "convert",
        &recording,
        "--date",
        "2026-05-01",
        "--rename",
        &rename,
        "--out",
        &surv_csv,
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let text = std::fs::read_to_string(&surv_csv).unwrap();
    assert!(
        text.starts_with("time_utc,sensor,target,range_m,azimuth_deg\n"),
        "{text}"
    );
    assert!(common::stderr(&out).contains("duplicates"));
    let csvs = paths(dir.path(), "csv");
    let results_ast: PathBuf = dir.path().join("results-ast.out");
    let results_csv: PathBuf = dir.path().join("results-csv.out");
    let mut from_asterix: Vec<String> = csvs.clone();
    from_asterix.extend([
        recording.clone(),
        "--date".into(),
        "2026-05-01".into(),
        "--rename".into(),
        rename,
    ]);
    from_asterix.extend(["--results".into(), results_ast.display().to_string()]);
    let mut args = vec!["analyze".to_owned()];
    args.extend(from_asterix);
    let out = boresight(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let summary = common::stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{summary}");
    assert!(
        summary.contains("surv: elevation not measured (2-D)"),
        "{summary}"
    );
    let mut args = vec!["analyze".to_owned()];
    args.extend(csvs);
    args.extend([surv_csv, "--results".into(), results_csv.display().to_string()]);
    let out = boresight(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let (a, c) = (
        std::fs::read_to_string(results_ast).unwrap(),
        std::fs::read_to_string(results_csv).unwrap(),
    );
    assert!(a.contains("\nsurv,range,"), "{a}");
    assert_eq!(a, c, "byte for byte");
}

#[test]
fn damaged_or_undated_recordings_are_load_errors_with_the_byte_offset() {
    let dir = tempfile::tempdir().unwrap();
    let bytes = raw_file(&[plot(1, 0, 1, 1), plot(2, 0, 1, 1)]);
    let cut = dir.path().join("cut.ast");
    std::fs::write(&cut, &bytes[..bytes.len() - 2]).unwrap();
    let cut = cut.display().to_string();
    let out = boresight(&["convert", &cut, "--date", "2026-05-01", "--out", "-"]);
    let message = common::stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    // The north marker is 10 bytes; the CAT048 block that runs past the end follows.
    assert!(message.starts_with(&format!("{cut}:@10: ")), "{message}");
    let whole = dir.path().join("whole.ast");
    std::fs::write(&whole, &bytes).unwrap();
    let whole = whole.display().to_string();
    let out = boresight(&["analyze", &whole]);
    let message = common::stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{message}");
    assert!(message.contains("--date"), "{message}");
    // A file named as a recording that is not one says so, not "header fits no kind".
    let text = dir.path().join("notes.ast");
    std::fs::write(&text, b"0\x00\x10abc").unwrap();
    let out = boresight(&["analyze", &text.display().to_string(), "--date", "2026-05-01"]);
    let message = common::stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{message}");
    assert!(message.contains(":@0: is not an ASTERIX recording"), "{message}");
}

#[test]
fn a_conversion_that_keeps_no_plot_writes_nothing_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    // One record of I048/010 and /140 only: decoded, skipped, nothing to write.
    let mut block = vec![CAT048, 0, 0, 0xC0, 25, 201, 0, 0, 128];
    block[2] = u8::try_from(block.len()).unwrap();
    let file = dir.path().join("empty.ast");
    std::fs::write(&file, &block).unwrap();
    let out_path = dir.path().join("empty.csv");
    let out = boresight(&[
        "convert",
        &file.display().to_string(),
        "--date",
        "2026-05-01",
        "--out",
        &out_path.display().to_string(),
    ]);
    let message = common::stderr(&out);
    assert_eq!(out.status.code(), Some(3), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains("no CAT048 plot to convert, nothing written")
            && message.contains("1 without I048/040"),
        "{message}"
    );
    assert!(!out_path.exists());
}

#[test]
fn a_capture_is_dated_by_its_packets_and_a_date_that_disagrees_is_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    // Plots at 23:59:59.5 in packets stamped just after midnight, 2026-05-02: the day
    // that puts them nearest their stamps is 2026-05-01.
    let late = 86_399 * 128 + 64;
    let plots = [plot(7, late, 100, 200), plot(8, late, 300, 400)];
    let block = encode::block(CAT048, &plots.map(|p| encode::record(&p, Extras::default())));
    let midnight = u32::try_from((DATE + 1) * 86_400).unwrap();
    let capture = dir.path().join("radar.pcap");
    std::fs::write(&capture, encode::pcap_stamped(&[(8600, block)], midnight + 1)).unwrap();
    let capture = capture.display().to_string();
    let convert = |extra: &[&str]| {
        let out_path = dir.path().join(format!("out{}.csv", extra.len()));
        let mut args = vec!["convert", &capture, "--out"];
        let out_text = out_path.display().to_string();
        args.push(&out_text);
        args.extend(extra);
        let out = boresight(&args);
        assert!(out.status.success(), "{}", common::stderr(&out));
        (std::fs::read_to_string(out_path).unwrap(), common::stderr(&out))
    };
    let (rows, said) = convert(&[]);
    assert!(rows.contains("2026-05-01T23:59:59.5Z"), "{rows}");
    assert!(
        said.contains("dated 2026-05-01 by its packet time stamps"),
        "{said}"
    );
    let (rows, said) = convert(&["--date", "2026-05-03"]);
    assert!(
        rows.contains("2026-05-03T23:59:59.5Z"),
        "the date given is used: {rows}"
    );
    assert!(
        said.contains("warning: ")
            && said.contains("dated 2026-05-03 by --date, but its packets were captured on 2026-05-01"),
        "{said}"
    );
}
