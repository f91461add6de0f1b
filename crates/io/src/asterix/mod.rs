//! method §13: EUROCONTROL ASTERIX CAT048 recordings, raw or in a pcap capture, read as
//! tracks of range and azimuth (method §12). The decoder is Boresight's own and
//! table-driven (`cat048::UAP`): it walks over every item by its own length rule.
//! `convert.rs` writes the tracks CSV `boresight convert` makes of them.

pub mod cat048;
pub mod convert;
pub mod encode;
pub mod pcap;

use std::collections::HashMap;

use boresight_core::clock::NS_PER_S;
use boresight_core::error::LoadError;

/// CAT048: monoradar target reports.
pub const CAT048: u8 = 48;
/// 1 NM in metres; RHO counts 1/256 NM.
const METRES_PER_RHO: f64 = 1852.0 / 256.0;
/// THETA counts 360°/2¹⁶.
const DEGREES_PER_THETA: f64 = 360.0 / 65_536.0;
/// Time of day counts 1/128 s: 7 812 500 ns exactly.
const NS_PER_TICK: i64 = 7_812_500;
const TICKS_PER_DAY: u32 = 86_400 * 128;
const NS_PER_DAY: i64 = 86_400 * NS_PER_S;

/// How a file holds its blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Container {
    /// Data blocks one after another.
    Raw,
    /// A pcap capture whose UDP payloads carry the blocks.
    Pcap,
}

/// method §13: a file is ASTERIX by its content: the pcap magic, else a first data block
/// (its category not 0, which none has) whose LEN fits the file. A text file can look
/// like that (`sen` reads as category 115 with LEN 25 966), so the first four bytes
/// (category, LEN and the first field-specification octet, whose first item bit is set in practice)
/// must not all be text either.
#[must_use]
pub fn recognise(bytes: &[u8]) -> Option<Container> {
    if pcap::is_pcap(bytes) {
        return Some(Container::Pcap);
    }
    let is_text = |b: &u8| matches!(b, b'\t' | b'\n' | b'\r' | 0x20..=0x7E);
    (first_block_fits(bytes) && !bytes.iter().take(4).all(is_text)).then_some(Container::Raw)
}

/// [`recognise`], and a file named like a recording (`.ast`, `.pcap`, …) whose first
/// block fits is one even when its first bytes look like text.
#[must_use]
pub fn recognise_named(name: &str, bytes: &[u8]) -> Option<Container> {
    recognise(bytes)
        .or_else(|| (named_like_asterix(name) && first_block_fits(bytes)).then_some(Container::Raw))
}

fn first_block_fits(bytes: &[u8]) -> bool {
    let byte_order_marks: [&[u8]; 3] = [&[0xEF, 0xBB, 0xBF], &[0xFF, 0xFE], &[0xFE, 0xFF]];
    if bytes.len() < 3 || bytes[0] == 0 || byte_order_marks.iter().any(|m| bytes.starts_with(m)) {
        return false;
    }
    let len = usize::from(u16::from_be_bytes([bytes[1], bytes[2]]));
    len >= 3 && len <= bytes.len()
}

/// Why bytes that were expected to be ASTERIX (by the file's name) are not, for the
/// error message.
#[must_use]
pub fn why_not_asterix(bytes: &[u8]) -> String {
    if bytes.starts_with(&[0x0A, 0x0D, 0x0D, 0x0A]) {
        return "is a pcapng capture; save it as a classic pcap (editcap -F pcap IN OUT) and load that"
            .into();
    }
    match bytes {
        [] => "is empty".into(),
        [_] | [_, _] => format!("has {} bytes, too few for a data block", bytes.len()),
        [category, high, low, ..] => {
            let len = u16::from_be_bytes([*high, *low]);
            format!(
                "is not an ASTERIX recording: its first data block (category {category}) gives LEN {len}, but the file has {} bytes",
                bytes.len()
            )
        }
    }
}

/// File names that promise an ASTERIX recording, so a damaged one is reported as such.
#[must_use]
pub(crate) fn named_like_asterix(name: &str) -> bool {
    std::path::Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| {
            ["ast", "asterix", "pcap", "cap", "pcapng"].contains(&e.to_ascii_lowercase().as_str())
        })
}

/// One CAT048 record with everything Boresight uses, as exact raw integers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Plot {
    pub sac: u8,
    pub sic: u8,
    pub track: u16,
    /// 1/128 s since midnight.
    pub time_of_day: u32,
    /// 1/256 NM.
    pub rho: u16,
    /// 360°/2¹⁶.
    pub theta: u16,
    /// The record's byte offset in the file.
    pub offset: u64,
}

impl Plot {
    /// `SAC-SIC` in decimal (method §13).
    #[must_use]
    pub fn sensor(&self) -> String {
        format!("{}-{}", self.sac, self.sic)
    }

    #[must_use]
    pub fn range_m(&self) -> f64 {
        f64::from(self.rho) * METRES_PER_RHO
    }

    #[must_use]
    pub fn azimuth_deg(&self) -> f64 {
        f64::from(self.theta) * DEGREES_PER_THETA
    }
}

// What one file held is defined with the trial, which keeps one per ASTERIX input.
pub use boresight_core::trial::FileCounts;

/// A measurement from a CAT048 file, on the clock: the tracks row it stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackRow {
    pub sensor: String,
    pub target: String,
    /// Nanoseconds since 1970, UTC (exact: a whole number of 1/128 s).
    pub utc_ns: i64,
    pub range_m: f64,
    pub azimuth_deg: f64,
    /// The record's byte offset in its file.
    pub offset: u64,
}

fn at_byte(file: &str, offset: u64, message: impl Into<String>) -> LoadError {
    LoadError::AtByte {
        file: file.to_owned(),
        offset,
        message: message.into(),
    }
}

/// Data blocks to decode: their byte offset in the file, the bytes, and the capture
/// time stamp of the packet that carried them (none in a raw recording).
type Payload<'a> = (u64, &'a [u8], Option<i64>);

/// Every CAT048 record of a file with the four items, in file order; the counts of the
/// rest. Duplicates are not removed here.
///
/// # Errors
/// A damaged capture, a block whose LEN runs past its end, or an undecodable record
/// (`FILE:@OFFSET` of the block).
pub fn read_plots(file: &str, bytes: &[u8]) -> Result<(Vec<Plot>, FileCounts), LoadError> {
    let mut counts = FileCounts {
        file: file.to_owned(),
        ..FileCounts::default()
    };
    let payloads: Vec<Payload<'_>> = match recognise_named(file, bytes) {
        Some(Container::Pcap) => {
            let capture = pcap::udp_payloads(bytes).map_err(|e| at_byte(file, e.offset, e.message))?;
            let (asterix, other) = asterix_datagrams(&capture.udp);
            if asterix.is_empty() && !capture.udp.is_empty() {
                return Err(at_byte(
                    file,
                    capture.udp[0].offset,
                    "no UDP datagram of the capture holds whole ASTERIX data blocks",
                ));
            }
            counts.other_packets = capture.other_packets + other;
            asterix
        }
        _ => vec![(0, bytes, None)],
    };
    let mut plots = Vec::new();
    for (base, payload, captured_unix_s) in payloads {
        let mut at = 0;
        while at < payload.len() {
            let offset = base + at as u64;
            let Some(header) = payload.get(at..at + 3) else {
                return Err(at_byte(
                    file,
                    offset,
                    format!(
                        "a data block starts here but only {} bytes are left",
                        payload.len() - at
                    ),
                ));
            };
            let category = header[0];
            let len = usize::from(u16::from_be_bytes([header[1], header[2]]));
            if len < 3 || at + len > payload.len() {
                return Err(at_byte(
                    file,
                    offset,
                    format!(
                        "data block of category {category} gives LEN {len}, but {} bytes are left",
                        payload.len() - at
                    ),
                ));
            }
            let block = &payload[at + 3..at + len];
            if category == CAT048 {
                let before = plots.len();
                read_block(file, offset, block, &mut plots, &mut counts)?;
                // The capture's date: the day that puts the first plot's time of day
                // nearest its packet's time stamp (a packet stamped just after midnight
                // may carry a plot of 23:59:59).
                if let (None, Some(captured), Some(first)) =
                    (counts.capture_date_days, captured_unix_s, plots.get(before))
                {
                    let time_of_day_s = i64::from(first.time_of_day) / 128;
                    counts.capture_date_days = Some((captured - time_of_day_s + 43_200).div_euclid(86_400));
                }
            } else {
                *counts.other_categories.entry(category).or_default() += 1;
            }
            at += len;
        }
    }
    Ok((plots, counts))
}

/// The datagrams sent to ports that carry ASTERIX: a port does when one of its
/// datagrams is whole data blocks, chained exactly to its end. A capture also holds
/// other traffic (DNS, NTP, …), which is counted, not decoded; a damaged datagram on an
/// ASTERIX port is still decoded, so its damage is reported. Returns them and how many
/// others there were.
fn asterix_datagrams<'a>(datagrams: &[pcap::Datagram<'a>]) -> (Vec<Payload<'a>>, usize) {
    let chains = |payload: &[u8]| {
        let mut at = 0;
        while at + 3 <= payload.len() {
            let len = usize::from(u16::from_be_bytes([payload[at + 1], payload[at + 2]]));
            if payload[at] == 0 || len < 3 {
                return false;
            }
            at += len;
        }
        at == payload.len() && !payload.is_empty()
    };
    let ports: std::collections::BTreeSet<u16> = datagrams
        .iter()
        .filter(|d| chains(d.payload))
        .map(|d| d.destination_port)
        .collect();
    let (asterix, other): (Vec<&pcap::Datagram<'a>>, Vec<&pcap::Datagram<'a>>) = datagrams
        .iter()
        .partition(|d| ports.contains(&d.destination_port));
    (
        asterix
            .into_iter()
            .map(|d| (d.offset, d.payload, Some(d.captured_unix_s)))
            .collect(),
        other.len(),
    )
}

fn read_block(
    file: &str,
    block_offset: u64,
    block: &[u8],
    plots: &mut Vec<Plot>,
    counts: &mut FileCounts,
) -> Result<(), LoadError> {
    let mut at = 0;
    while at < block.len() {
        let record_offset = block_offset + 3 + at as u64;
        let (record, len) = cat048::decode_record(&block[at..]).map_err(|e| {
            at_byte(
                file,
                block_offset,
                format!(
                    "CAT048 record at @{} cannot be decoded: {} (at @{})",
                    record_offset,
                    e.message,
                    record_offset + e.at as u64
                ),
            )
        })?;
        counts.records += 1;
        at += len;
        if let Some(missing) = record.missing() {
            *counts.skipped.entry(format!("without {missing}")).or_default() += 1;
            continue;
        }
        let (Some((sac, sic)), Some(time_of_day), Some((rho, theta)), Some(track)) =
            (record.source, record.time_of_day, record.position, record.track)
        else {
            continue;
        };
        if time_of_day >= TICKS_PER_DAY {
            *counts
                .skipped
                .entry("with a time of day past 24 h".into())
                .or_default() += 1;
            continue;
        }
        plots.push(Plot {
            sac,
            sic,
            track,
            time_of_day,
            rho,
            theta,
            offset: record_offset,
        });
    }
    Ok(())
}

/// The position and place of the first record of a (sensor, track, time).
#[derive(Debug)]
struct FirstRecord {
    rho: u16,
    theta: u16,
    file: String,
    offset: u64,
}

/// Puts CAT048 plots on the clock and removes repeats, over all the files of a load in
/// the order given (method §13): each sensor's date starts at `date` and moves on a day
/// when its time of day falls by more than 12 h. Without a date given, the first pcap
/// capture's packet time stamps date it.
#[derive(Debug)]
pub struct AsterixClock {
    date_days: Option<i64>,
    /// Per sensor: the last time of day and the days added so far.
    last: HashMap<(u8, u8), (u32, i64)>,
    /// The first record of each (sensor, track, time).
    seen: HashMap<((u8, u8), u16, i64), FirstRecord>,
}

impl AsterixClock {
    #[must_use]
    pub fn new(date_days: Option<i64>) -> Self {
        AsterixClock {
            date_days,
            last: HashMap::new(),
            seen: HashMap::new(),
        }
    }

    /// One file's measurements, on the clock, duplicates removed and counted.
    ///
    /// # Errors
    /// As [`read_plots`], and a record repeating another's sensor, track and time with
    /// another position (both byte offsets named).
    ///
    /// Without a date, a raw recording (no packet time stamps) is an error that asks
    /// for one.
    pub fn read(&mut self, file: &str, bytes: &[u8]) -> Result<(Vec<TrackRow>, FileCounts), LoadError> {
        let (plots, mut counts) = read_plots(file, bytes)?;
        let Some(date_days) = self.date_days.or(counts.capture_date_days) else {
            return Err(LoadError::file(
                file,
                "is an ASTERIX recording, whose times are times of day, without packet time stamps to date them: give their UTC date (--date YYYY-MM-DD, or the workbench's date field)",
            ));
        };
        counts.dated_by_capture = self.date_days.is_none();
        self.date_days = Some(date_days);
        counts.dated_days = Some(date_days);
        let mut rows = Vec::with_capacity(plots.len());
        for plot in plots {
            let sensor = (plot.sac, plot.sic);
            let day = match self.last.get(&sensor) {
                Some(&(previous, day)) if previous > plot.time_of_day + 12 * 3600 * 128 => day + 1,
                Some(&(_, day)) => day,
                None => 0,
            };
            self.last.insert(sensor, (plot.time_of_day, day));
            let utc_ns = (date_days + day) * NS_PER_DAY + i64::from(plot.time_of_day) * NS_PER_TICK;
            let key = (sensor, plot.track, utc_ns);
            if let Some(first) = self.seen.get(&key) {
                if (first.rho, first.theta) == (plot.rho, plot.theta) {
                    counts.duplicates += 1;
                    continue;
                }
                return Err(at_byte(
                    file,
                    plot.offset,
                    format!(
                        "record of sensor {}, track {} at {} repeats the one at {}:@{} with another position (RHO {} vs {}, THETA {} vs {})",
                        plot.sensor(),
                        plot.track,
                        boresight_core::clock::utc_text(utc_ns),
                        first.file,
                        first.offset,
                        plot.rho,
                        first.rho,
                        plot.theta,
                        first.theta
                    ),
                ));
            }
            let first = FirstRecord {
                rho: plot.rho,
                theta: plot.theta,
                file: file.to_owned(),
                offset: plot.offset,
            };
            self.seen.insert(key, first);
            counts.kept += 1;
            rows.push(TrackRow {
                sensor: plot.sensor(),
                target: plot.track.to_string(),
                utc_ns,
                range_m: plot.range_m(),
                azimuth_deg: plot.azimuth_deg(),
                offset: plot.offset,
            });
        }
        Ok((rows, counts))
    }
}
