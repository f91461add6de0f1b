//! method §13: one ASTERIX CAT048 record. The UAP (editions 1.15 and later) is a table of
//! each item's length rule, so every item is walked over by its own rule and only the
//! four Boresight uses are read.

/// How an item's length is found (ASTERIX part 1, §4.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Rule {
    /// Always this many octets.
    Fixed(usize),
    /// Octets until one whose last bit (FX) is 0.
    Extended,
    /// A repetition factor octet, then that many parts of this many octets.
    Repetitive(usize),
    /// A primary subfield (extended), then the subfields its bits announce, in order.
    Compound(&'static [Rule]),
    /// A length octet counting itself, then the rest (SP and RE items).
    Explicit,
}

/// One UAP entry: the item's name and its length rule.
#[derive(Debug, Clone, Copy)]
pub(crate) struct UapItem {
    pub name: &'static str,
    pub rule: Rule,
}

const fn item(name: &'static str, rule: Rule) -> UapItem {
    UapItem { name, rule }
}

/// I048/130 Radar Plot Characteristics: SRL, SRR, SAM, PRL, PAM, RPD, APD.
const PLOT_CHARACTERISTICS: &[Rule] = &[Rule::Fixed(1); 7];
/// I048/120 Radial Doppler Speed: CAL (2 octets), then raw speeds (REP × 6 octets).
const DOPPLER_SPEED: &[Rule] = &[Rule::Fixed(2), Rule::Repetitive(6)];

/// The CAT048 UAP, by field reference number (FRN 1 first).
pub(crate) const UAP: [UapItem; 28] = [
    item("I048/010", Rule::Fixed(2)),
    item("I048/140", Rule::Fixed(3)),
    item("I048/020", Rule::Extended),
    item("I048/040", Rule::Fixed(4)),
    item("I048/070", Rule::Fixed(2)),
    item("I048/090", Rule::Fixed(2)),
    item("I048/130", Rule::Compound(PLOT_CHARACTERISTICS)),
    item("I048/220", Rule::Fixed(3)),
    item("I048/240", Rule::Fixed(6)),
    item("I048/250", Rule::Repetitive(8)),
    item("I048/161", Rule::Fixed(2)),
    item("I048/042", Rule::Fixed(4)),
    item("I048/200", Rule::Fixed(4)),
    item("I048/170", Rule::Extended),
    item("I048/210", Rule::Fixed(4)),
    item("I048/030", Rule::Extended),
    item("I048/080", Rule::Fixed(2)),
    item("I048/100", Rule::Fixed(4)),
    item("I048/110", Rule::Fixed(2)),
    item("I048/120", Rule::Compound(DOPPLER_SPEED)),
    item("I048/230", Rule::Fixed(2)),
    item("I048/260", Rule::Fixed(7)),
    item("I048/055", Rule::Fixed(1)),
    item("I048/050", Rule::Fixed(2)),
    item("I048/065", Rule::Fixed(1)),
    item("I048/060", Rule::Fixed(2)),
    item("SP", Rule::Explicit),
    item("RE", Rule::Explicit),
];

/// FRNs of the items Boresight reads.
const FRN_SOURCE: usize = 1;
const FRN_TIME: usize = 2;
const FRN_POSITION: usize = 4;
const FRN_TRACK: usize = 11;

/// The items of one record Boresight uses, as raw integers (exact).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Record {
    /// I048/010: SAC, SIC.
    pub source: Option<(u8, u8)>,
    /// I048/140: time of day, 1/128 s.
    pub time_of_day: Option<u32>,
    /// I048/040: RHO (1/256 NM) and THETA (360°/2¹⁶).
    pub position: Option<(u16, u16)>,
    /// I048/161: track number (12 bits).
    pub track: Option<u16>,
}

impl Record {
    /// Why a record cannot be a measurement: the first item it lacks.
    #[must_use]
    pub fn missing(&self) -> Option<&'static str> {
        if self.source.is_none() {
            Some("I048/010")
        } else if self.time_of_day.is_none() {
            Some("I048/140")
        } else if self.position.is_none() {
            Some("I048/040")
        } else if self.track.is_none() {
            Some("I048/161")
        } else {
            None
        }
    }
}

/// What makes a record undecodable, with the offset in the record where it was seen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordError {
    pub at: usize,
    pub message: String,
}

fn short(at: usize, what: &str) -> RecordError {
    RecordError {
        at,
        message: format!("the record ends inside {what}"),
    }
}

/// The length of an extended field starting at `at`: octets up to one with FX = 0.
fn extended_len(bytes: &[u8], at: usize, what: &str) -> Result<usize, RecordError> {
    let mut len = 0;
    loop {
        let octet = *bytes.get(at + len).ok_or_else(|| short(at, what))?;
        len += 1;
        if octet & 1 == 0 {
            return Ok(len);
        }
    }
}

/// The length of one item (or subfield) starting at `at`, by its rule.
fn item_len(bytes: &[u8], at: usize, rule: Rule, what: &str) -> Result<usize, RecordError> {
    let len = match rule {
        Rule::Fixed(n) => n,
        Rule::Extended => extended_len(bytes, at, what)?,
        Rule::Repetitive(part) => 1 + usize::from(*bytes.get(at).ok_or_else(|| short(at, what))?) * part,
        Rule::Explicit => {
            let len = usize::from(*bytes.get(at).ok_or_else(|| short(at, what))?);
            if len == 0 {
                return Err(RecordError {
                    at,
                    message: format!("{what} gives its length as 0 (it counts its own length octet)"),
                });
            }
            len
        }
        Rule::Compound(subfields) => {
            let primary = extended_len(bytes, at, what)?;
            let mut len = primary;
            for (octet_index, &octet) in bytes[at..at + primary].iter().enumerate() {
                for bit in 0..7 {
                    if octet & (0x80 >> bit) == 0 {
                        continue;
                    }
                    let index = octet_index * 7 + bit;
                    let Some(&sub) = subfields.get(index) else {
                        return Err(RecordError {
                            at,
                            message: format!(
                                "{what} announces subfield {}, which it does not have",
                                index + 1
                            ),
                        });
                    };
                    len += item_len(bytes, at + len, sub, what)?;
                }
            }
            len
        }
    };
    if at + len > bytes.len() {
        return Err(short(at, what));
    }
    Ok(len)
}

/// Decodes the record at the start of `bytes` (the rest of its block); returns it and
/// its length.
///
/// # Errors
/// A field specification or item that runs past the block, an FRN beyond the UAP, or a malformed
/// explicit or compound item.
pub fn decode_record(bytes: &[u8]) -> Result<(Record, usize), RecordError> {
    let fspec_len = extended_len(bytes, 0, "the field specification")?;
    let mut record = Record::default();
    let mut at = fspec_len;
    for (octet_index, &octet) in bytes[..fspec_len].iter().enumerate() {
        for bit in 0..7 {
            if octet & (0x80 >> bit) == 0 {
                continue;
            }
            let frn = octet_index * 7 + bit + 1;
            let Some(uap) = UAP.get(frn - 1) else {
                return Err(RecordError {
                    at: octet_index,
                    message: format!(
                        "the field specification announces FRN {frn}; CAT048 has {}",
                        UAP.len()
                    ),
                });
            };
            let len = item_len(bytes, at, uap.rule, uap.name)?;
            let field = &bytes[at..at + len];
            match frn {
                FRN_SOURCE => record.source = Some((field[0], field[1])),
                FRN_TIME => {
                    record.time_of_day = Some(u32::from_be_bytes([0, field[0], field[1], field[2]]));
                }
                FRN_POSITION => {
                    record.position = Some((
                        u16::from_be_bytes([field[0], field[1]]),
                        u16::from_be_bytes([field[2], field[3]]),
                    ));
                }
                FRN_TRACK => record.track = Some(u16::from_be_bytes([field[0], field[1]]) & 0x0FFF),
                _ => {}
            }
            at += len;
        }
    }
    Ok((record, at))
}

#[cfg(test)]
mod tests {
    use super::*;

    // Worked by hand from the CAT048 specification (edition 1.31, §5.2 UAP and §4).

    #[test]
    fn a_record_of_the_four_items_with_a_two_octet_fspec() {
        // field-specification octet 1: FRN 1 (010), 2 (140), 4 (040), FX → 1101_0001 = 0xD1.
        // field-specification octet 2: FRN 11 (161) is bit 4 of octet 2 (FRN 8 = bit 8) → 0001_0000.
        let bytes = [
            0xD1, 0x10, // field specification
            0x19, 0xC9, // 010: SAC 25, SIC 201
            0x46, 0x50, 0x40, // 140: 0x465040 = 4 608 064 /128 s = 36 000.5 s (10:00:00.5)
            0x0A, 0x00, 0x40, 0x00, // 040: RHO 2560/256 = 10 NM, THETA 0x4000 → 90°
            0x0D, 0xEB, // 161: track 3563
        ];
        let (record, len) = decode_record(&bytes).unwrap();
        assert_eq!(len, bytes.len());
        assert_eq!(record.source, Some((25, 201)));
        assert_eq!(record.time_of_day, Some(4_608_064));
        assert_eq!(f64::from(record.time_of_day.unwrap()) / 128.0, 36_000.5);
        assert_eq!(record.position, Some((2560, 0x4000)));
        assert_eq!(record.track, Some(3563));
        assert_eq!(record.missing(), None);
    }

    #[test]
    fn an_extended_020_and_a_compound_130_are_skipped_by_their_own_lengths() {
        // field specification: FRN 1, 3 (020), 4, 7 (130), FX; octet 2: FRN 11; → 1011_0011, 0001_0000.
        let bytes = [
            0xB3, 0x10, // field specification
            0x01, 0x02, // 010: SAC 1, SIC 2
            0xA1, 0x40, // 020: TYP = single PSR, FX = 1; first extension, FX = 0
            0x12, 0x34, 0x56, 0x78, // 040
            // 130: primary 1010_0000: SRL and SAM (subfields 1 and 3), one octet each.
            0xA0, 0x05, 0xF0, //
            0x00, 0x07, // 161: track 7
        ];
        let (record, len) = decode_record(&bytes).unwrap();
        assert_eq!(len, bytes.len());
        assert_eq!(record.source, Some((1, 2)));
        assert_eq!(record.position, Some((0x1234, 0x5678)));
        assert_eq!(record.track, Some(7));
        assert_eq!(record.missing(), Some("I048/140"), "no time of day");
    }

    #[test]
    fn repetitive_explicit_and_compound_with_repetition_are_walked_over() {
        // field-specification octet 1: FRN 1 (010), FX; octet 2: FRN 10 (250), 11 (161), FX;
        // octet 3: FRN 20 (120), FX; octet 4: FRN 27 (SP), no FX.
        // octet 1: 1000_0001; octet 2: FRN 8 9 10 11 → bits 8..5: 0011_0001;
        // octet 3: FRN 15..21 → FRN 20 is bit 3: 0000_0101; octet 4: FRN 27 = bit 3: 0000_0100.
        let bytes = [
            0x81, 0x31, 0x05, 0x04, // field specification
            0x19, 0xC9, // 010
            0x02, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, // 250: REP 2 × 8
            0x0D, 0xEB, // 161
            0xC0, 0x00, 0x10, 0x01, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF, // 120: CAL + RDS (REP 1 × 6)
            0x03, 0x99, 0x98, // SP: length 3
        ];
        let (record, len) = decode_record(&bytes).unwrap();
        assert_eq!(len, bytes.len());
        assert_eq!(record.track, Some(3563));
        assert_eq!(record.source, Some((25, 201)));
    }

    #[test]
    fn damaged_records_are_errors_not_panics() {
        // An item that runs past the block.
        assert!(decode_record(&[0x80, 0x19]).is_err());
        // FX set on the last octet: the field specification never ends.
        assert!(decode_record(&[0x81]).is_err());
        // FRN 29 and beyond do not exist: octet 5's first bit.
        let error = decode_record(&[0x01, 0x01, 0x01, 0x01, 0x80]).unwrap_err();
        assert!(error.message.contains("FRN 29"), "{}", error.message);
        // An explicit item of length 0.
        assert!(decode_record(&[0x01, 0x01, 0x01, 0x04, 0x00]).is_err());
        // 130 announcing an eighth subfield (second primary octet).
        assert!(decode_record(&[0x02, 0x01, 0x80, 0x00]).is_err());
    }
}
