//! Physical-line-aware CSV rows on top of the `csv` crate (method §1 syntax rules).

use crate::time_style::TimeStyle;
use boresight_core::error::LoadError;

/// One non-comment, non-blank record with its 1-based physical line. The fields
/// live in one reused buffer: no allocation per field or per row.
#[derive(Debug, Default)]
pub struct Row {
    pub line: u64,
    /// Numbers may use a decimal comma: the file is `;`- or tab-separated (method §11.4).
    pub decimal_comma: bool,
    text: String,
    /// Field `i` (trimmed) is `text[starts[i]..ends[i]]`.
    starts: Vec<usize>,
    ends: Vec<usize>,
}

impl Row {
    /// Number of fields.
    #[must_use]
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// Field `index` (trimmed, unquoted).
    #[must_use]
    pub fn field(&self, index: usize) -> &str {
        &self.text[self.starts[index]..self.ends[index]]
    }

    /// Fills the row from a line without quotes split at its delimiters: `None` (and
    /// the row unfinished) at the first quote, for the full parser to redo; false
    /// with more than `max_fields` fields.
    fn split_unquoted(&mut self, line: u64, text: &str, delimiter: u8, max_fields: usize) -> Option<bool> {
        self.line = line;
        self.text.clear();
        self.starts.clear();
        self.ends.clear();
        let bytes = text.as_bytes();
        // A SIMD search for a quote, then one copy of the line and each field's trimmed
        // range: splitting byte by byte and copying field by field was a tenth of a
        // whole analysis.
        if memchr::memchr(b'"', bytes).is_some() {
            return None;
        }
        self.text.push_str(text);
        let mut start = 0;
        let mut fits = true;
        let mut field_ending_at = |end: usize| {
            if self.ends.len() == max_fields {
                fits = false;
                return;
            }
            let (mut first, mut last) = (start, end);
            while first < last && bytes[first].is_ascii_whitespace() {
                first += 1;
            }
            while last > first && bytes[last - 1].is_ascii_whitespace() {
                last -= 1;
            }
            self.starts.push(first);
            self.ends.push(last);
            start = end + 1;
        };
        each_position_of(delimiter, bytes, &mut field_ending_at);
        field_ending_at(bytes.len());
        Some(fits)
    }

    /// Every field empty (a line of only delimiters and spaces).
    fn is_all_empty(&self) -> bool {
        self.starts.iter().zip(&self.ends).all(|(s, e)| s == e)
    }

    /// All fields, for the header.
    #[must_use]
    pub fn fields(&self) -> Vec<&str> {
        (0..self.len()).map(|i| self.field(i)).collect()
    }
}

/// The error of a file that cannot be read (its bytes, not their contents).
pub(super) fn cannot_read(name: &str, error: &std::io::Error) -> LoadError {
    LoadError::file(name, format!("cannot read file: {error}"))
}

/// Calls `found` with each position of `byte` in `bytes`, in order. Eight bytes at a
/// time: fields are a few bytes long, so a search call per field costs more than it
/// skips, and a byte-by-byte scan was a quarter of a load's instructions.
fn each_position_of(byte: u8, bytes: &[u8], found: &mut impl FnMut(usize)) {
    const LOW7: u64 = 0x7F7F_7F7F_7F7F_7F7F;
    let splat = u64::from_ne_bytes([byte; 8]);
    let mut words = bytes.chunks_exact(8);
    let mut offset = 0;
    for word in &mut words {
        let x = u64::from_le_bytes(word.try_into().unwrap_or_default()) ^ splat;
        // The high bit of each byte of `x` that is zero, exactly (no borrow between
        // bytes, unlike the subtraction trick).
        let mut zeros = !(((x & LOW7) + LOW7) | x | LOW7);
        while zeros != 0 {
            found(offset + (zeros.trailing_zeros() / 8) as usize);
            zeros &= zeros - 1;
        }
        offset += 8;
    }
    for (i, &b) in words.remainder().iter().enumerate() {
        if b == byte {
            found(offset + i);
        }
    }
}

/// The longest physical line accepted, in bytes; longer is an error, not a memory blow-up.
pub(crate) const MAX_LINE_BYTES: usize = 1 << 20;
/// The largest magnitude of any number in a file (after unit conversion for ranges):
/// squares and sums of such values stay finite, so no statistic can overflow.
pub(crate) const MAX_MAGNITUDE: f64 = 1e15;
/// The most fields accepted on one line.
pub(crate) const MAX_COLUMNS: usize = 1024;

/// Reads method §1 CSV line by line from any buffered reader: `#` comments in the first
/// column, blank lines and lines of only empty fields skipped, a UTF-8 byte-order mark
/// ignored, LF or CRLF line ends, fields trimmed, RFC 4180 quoting within a line (a
/// quote must close on its own line). The delimiter is `,` unless the first row has
/// none and has `;` or else a tab (method §11.4). Memory is bounded by the longest line,
/// not the file size.
pub(crate) struct CsvRows<'a, R> {
    file: &'a str,
    input: R,
    line_number: u64,
    line: Vec<u8>,
    /// `None` until the first row decides it.
    delimiter: Option<u8>,
    parser: csv_core::Reader,
    output: Vec<u8>,
    ends: Vec<usize>,
    row: Row,
    /// Lines of only empty fields skipped (a spreadsheet leaves them at the end).
    empty_rows: usize,
    /// A profile's delimiter, taken when the first row contains it.
    preferred: Option<u8>,
    /// A profile's `skip_lines`: physical lines read past unparsed before the header.
    skip_lines: u64,
}

const UTF8_BOM: &[u8] = b"\xEF\xBB\xBF";

impl<'a, R: std::io::BufRead> CsvRows<'a, R> {
    pub fn new(file: &'a str, input: R) -> Self {
        Self::undecided(file, input, 1)
    }

    /// Rows of a part of a file whose first line is line `first_line` of the file and
    /// whose delimiter its header decided.
    pub fn starting_at_line(file: &'a str, input: R, first_line: u64, delimiter: u8) -> Self {
        let mut rows = Self::undecided(file, input, first_line);
        rows.set_delimiter(delimiter);
        rows
    }

    fn undecided(file: &'a str, input: R, first_line: u64) -> Self {
        CsvRows {
            file,
            input,
            line_number: first_line - 1,
            line: Vec::new(),
            delimiter: None,
            parser: csv_core::Reader::new(),
            output: Vec::new(),
            ends: vec![0; MAX_COLUMNS + 1],
            row: Row::default(),
            empty_rows: 0,
            preferred: None,
            skip_lines: 0,
        }
    }

    /// Reads the first `lines` physical lines past without parsing them: a vendor's
    /// preamble before the header may be anything. They still count as lines.
    #[must_use]
    pub fn skipping(mut self, lines: u64) -> Self {
        self.skip_lines = lines;
        self
    }

    /// Takes `delimiter` (a profile's) for a file whose first row contains it.
    #[must_use]
    pub fn preferring(mut self, delimiter: Option<u8>) -> Self {
        self.preferred = delimiter;
        self
    }

    fn set_delimiter(&mut self, delimiter: u8) {
        self.delimiter = Some(delimiter);
        self.parser = csv_core::ReaderBuilder::new().delimiter(delimiter).build();
        self.row.decimal_comma = delimiter != b',';
    }

    /// The delimiter in use (`,` before the first row).
    pub fn delimiter(&self) -> u8 {
        self.delimiter.unwrap_or(b',')
    }

    /// Lines of only empty fields skipped so far.
    pub fn empty_rows(&self) -> usize {
        self.empty_rows
    }

    /// Reads one physical line into `self.line` (without its end); false at the end.
    fn read_line(&mut self) -> Result<bool, LoadError> {
        self.line.clear();
        loop {
            let available = self.input.fill_buf().map_err(|e| cannot_read(self.file, &e))?;
            if available.is_empty() {
                return Ok(!self.line.is_empty());
            }
            let (chunk, found_end) = match memchr::memchr(b'\n', available) {
                Some(i) => (&available[..i], true),
                None => (available, false),
            };
            if self.line.len() + chunk.len() > MAX_LINE_BYTES {
                // The column where the limit was crossed: fields begun before that byte.
                let room = MAX_LINE_BYTES.saturating_sub(self.line.len()).min(chunk.len());
                let delimiter = self.delimiter.unwrap_or(b',');
                // Once per failed file: no crate needed for it.
                #[allow(clippy::naive_bytecount)]
                let count = |bytes: &[u8]| bytes.iter().filter(|&&b| b == delimiter).count();
                let column = count(&self.line) + count(&chunk[..room]) + 1;
                return Err(LoadError::at(
                    self.file,
                    self.line_number + 1,
                    column,
                    format!(
                        "line is longer than {MAX_LINE_BYTES} bytes (the limit is reached in field {column})"
                    ),
                ));
            }
            self.line.extend_from_slice(chunk);
            let used = chunk.len() + usize::from(found_end);
            self.input.consume(used);
            if found_end {
                return Ok(true);
            }
        }
    }

    /// The next row, or `None` at the end of the file.
    pub fn next_row(&mut self) -> Result<Option<&Row>, LoadError> {
        loop {
            if !self.read_line()? {
                return Ok(None);
            }
            self.line_number += 1;
            if self.line_number <= self.skip_lines {
                continue;
            }
            if self.line.last() == Some(&b'\r') {
                self.line.pop();
            }
            if self.line_number == 1 && self.line.starts_with(UTF8_BOM) {
                self.line.drain(..UTF8_BOM.len());
            }
            if self.line.first() == Some(&b'#') || self.line.trim_ascii().is_empty() {
                continue;
            }
            if self.delimiter.is_none() {
                let has = |b: u8| self.line.contains(&b);
                let delimiter = if let Some(preferred) = self.preferred.filter(|&d| has(d)) {
                    preferred
                } else if has(b',') {
                    b','
                } else if has(b';') {
                    b';'
                } else if has(b'\t') {
                    b'\t'
                } else {
                    b','
                };
                self.set_delimiter(delimiter);
            }
            self.parse_line()?;
            if self.row.is_all_empty() {
                self.empty_rows += 1;
                continue;
            }
            return Ok(Some(&self.row));
        }
    }

    fn parse_line(&mut self) -> Result<(), LoadError> {
        // Most lines have no quotes and are plain UTF-8: split them directly.
        let delimiter = self.delimiter();
        if let Ok(text) = std::str::from_utf8(&self.line) {
            match self
                .row
                .split_unquoted(self.line_number, text, delimiter, self.ends.len())
            {
                Some(true) => return Ok(()),
                Some(false) => return Err(too_many_fields(self.file, self.line_number)),
                None => {}
            }
        }
        let line = self.line_number;
        // The terminator completes the record; without it csv_core waits for more input.
        self.line.push(b'\n');
        self.output.resize(self.line.len(), 0);
        self.parser.reset();
        let (result, _, _, field_count) =
            self.parser
                .read_record(&self.line, &mut self.output, &mut self.ends);
        match result {
            csv_core::ReadRecordResult::Record => {}
            csv_core::ReadRecordResult::OutputEndsFull => return Err(too_many_fields(self.file, line)),
            _ => {
                // The fields before the open quote are complete; the open one is next.
                return Err(LoadError::at(
                    self.file,
                    line,
                    field_count + 1,
                    "quoted field is not closed on its line (a field may not span lines)",
                ));
            }
        }
        self.row.line = line;
        self.row.text.clear();
        self.row.starts.clear();
        self.row.ends.clear();
        let mut start = 0;
        for (index, &end) in self.ends[..field_count].iter().enumerate() {
            let raw = self.output[start..end].trim_ascii();
            start = end;
            let text =
                std::str::from_utf8(raw).map_err(|_| LoadError::at(self.file, line, index + 1, NOT_UTF8))?;
            self.row.starts.push(self.row.text.len());
            self.row.text.push_str(text);
            self.row.ends.push(self.row.text.len());
        }
        Ok(())
    }
}

/// A field that is not UTF-8 is most often a Windows export: say how to read it.
pub(crate) const NOT_UTF8: &str = "field is not valid UTF-8; a file in another encoding (Windows-1252, Latin-1, ...) loads through an import profile that names it in `encoding`";

fn too_many_fields(file: &str, line: u64) -> LoadError {
    LoadError::at(
        file,
        line,
        MAX_COLUMNS + 1,
        format!("line has more than {MAX_COLUMNS} fields"),
    )
}

/// The bytes of a file as the CSV reader takes them: UTF-16 (with its byte-order mark,
/// a spreadsheet's "Unicode text") decoded to UTF-8, and CR-only line ends (a
/// spreadsheet's "CSV (Macintosh)") turned into LF (method §11.4). Line numbers stay
/// those of the file.
pub(crate) fn spreadsheet_bytes<'a>(
    name: &str,
    bytes: &'a [u8],
) -> Result<std::borrow::Cow<'a, [u8]>, LoadError> {
    use std::borrow::Cow;
    let utf16 = match bytes {
        [0xFF, 0xFE, rest @ ..] => Some((rest, u16::from_le_bytes as fn([u8; 2]) -> u16)),
        [0xFE, 0xFF, rest @ ..] => Some((rest, u16::from_be_bytes as fn([u8; 2]) -> u16)),
        _ => None,
    };
    let bytes: Cow<'a, [u8]> = match utf16 {
        Some((rest, unit)) => {
            let units = rest.chunks(2).map(|pair| match pair {
                [a, b] => unit([*a, *b]),
                // An odd last byte cannot be UTF-16: the decoder reports it below.
                _ => 0xD800,
            });
            let mut text = String::with_capacity(rest.len() / 2);
            let mut line = 1;
            for decoded in char::decode_utf16(units) {
                match decoded {
                    Ok(c) => {
                        line += u64::from(c == '\n');
                        text.push(c);
                    }
                    Err(_) => {
                        return Err(LoadError::at(
                            name,
                            line,
                            1,
                            "starts with a UTF-16 byte-order mark but is not valid UTF-16",
                        ));
                    }
                }
            }
            Cow::Owned(text.into_bytes())
        }
        None => Cow::Borrowed(bytes),
    };
    if bytes.contains(&b'\r') && !bytes.contains(&b'\n') {
        return Ok(Cow::Owned(
            bytes
                .iter()
                .map(|&b| if b == b'\r' { b'\n' } else { b })
                .collect(),
        ));
    }
    Ok(bytes)
}

/// Parses a plain decimal (`-12.5`, `3e4`); `nan`, `inf`, hex, `1_000`, `1,5` are rejected.
#[must_use]
pub fn parse_plain_decimal(text: &str) -> Option<f64> {
    let bytes = text.as_bytes();
    let mut i = 0;
    let negative = bytes.first() == Some(&b'-');
    if matches!(bytes.first(), Some(b'+' | b'-')) {
        i += 1;
    }
    // The digits as one integer while it stays exact, for the fast path below.
    let mut mantissa: u64 = 0;
    let mut push = |digit: u8| mantissa = mantissa.wrapping_mul(10).wrapping_add(u64::from(digit - b'0'));
    let int_start = i;
    while i < bytes.len() && bytes[i].is_ascii_digit() {
        push(bytes[i]);
        i += 1;
    }
    let mut digits = i - int_start;
    let mut fraction_digits = 0;
    if i < bytes.len() && bytes[i] == b'.' {
        i += 1;
        let frac_start = i;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            push(bytes[i]);
            i += 1;
        }
        fraction_digits = i - frac_start;
        digits += fraction_digits;
    }
    if digits == 0 {
        return None;
    }
    if i == bytes.len() && digits <= EXACT_DIGITS {
        // Clinger's fast path: the integer and the power of ten are both exact in f64,
        // so the one division is correctly rounded, the same value `parse` gives.
        let magnitude = mantissa as f64 / POWERS_OF_TEN[fraction_digits];
        return Some(if negative { -magnitude } else { magnitude });
    }
    if i < bytes.len() && matches!(bytes[i], b'e' | b'E') {
        i += 1;
        if matches!(bytes.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        let exp_start = i;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
        if i == exp_start {
            return None;
        }
    }
    if i != bytes.len() {
        return None;
    }
    text.parse().ok()
}

/// Decimal digits that always fit an f64's 53-bit significand exactly.
const EXACT_DIGITS: usize = 15;
/// 10^k for k ≤ 15, each exact in f64.
const POWERS_OF_TEN: [f64; EXACT_DIGITS + 1] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
];

/// Field access for one row with method §1's error rules.
pub(crate) struct RowReader<'a> {
    pub file: &'a str,
    pub row: &'a Row,
    pub header: &'a [String],
}

impl RowReader<'_> {
    /// Errors when the row has more fields than the header, or fewer.
    pub fn check_width(&self) -> Result<(), LoadError> {
        let width = self.header.len();
        let got = self.row.len();
        if got > width {
            return Err(LoadError::at(
                self.file,
                self.row.line,
                width + 1,
                format!("row has more fields ({got}) than the header ({width})"),
            ));
        }
        if got < width {
            return Err(LoadError::at(
                self.file,
                self.row.line,
                got + 1,
                format!(
                    "row ends after {got} fields; column `{}` is missing (the header has {width})",
                    self.header[got]
                ),
            ));
        }
        Ok(())
    }

    /// An error at this row's field `index` (0-based).
    pub fn error(&self, index: usize, message: String) -> LoadError {
        LoadError::at(self.file, self.row.line, index + 1, message)
    }

    /// A required text field: must be non-empty.
    pub fn text(&self, index: usize) -> Result<&str, LoadError> {
        let value = self.row.field(index);
        if value.is_empty() {
            return Err(self.error(index, format!("column `{}` is empty", self.header[index])));
        }
        Ok(value)
    }

    /// An optional number: `None` for an empty field.
    pub fn optional_number(&self, index: usize) -> Result<Option<f64>, LoadError> {
        let value = self.row.field(index);
        if value.is_empty() {
            return Ok(None);
        }
        let with_point;
        let value = if self.row.decimal_comma && value.contains(',') {
            if value.contains('.') {
                return Err(self.error(
                    index,
                    format!(
                        "column `{}`: `{value}` has both `,` and `.`; in a `;`- or tab-separated file `,` is the decimal mark",
                        self.header[index]
                    ),
                ));
            }
            with_point = value.replace(',', ".");
            with_point.as_str()
        } else {
            value
        };
        let parsed = parse_plain_decimal(value).ok_or_else(|| {
            self.error(
                index,
                format!("column `{}`: `{value}` is not a number", self.header[index]),
            )
        })?;
        if !parsed.is_finite() {
            return Err(self.error(
                index,
                format!(
                    "column `{}`: `{value}` is not a finite number",
                    self.header[index]
                ),
            ));
        }
        if parsed.abs() > MAX_MAGNITUDE {
            return Err(self.error(
                index,
                format!(
                    "column `{}`: `{value}` is beyond ±1e15, too large to be a measurement",
                    self.header[index]
                ),
            ));
        }
        Ok(Some(parsed))
    }

    /// A required clock time in nanoseconds since 1970-01-01T00:00:00Z: RFC 3339 with
    /// its offset, or as an import profile's `style` says.
    pub fn utc_nanoseconds(&self, index: usize, style: TimeStyle) -> Result<i64, LoadError> {
        let value = self.row.field(index);
        if value.is_empty() {
            return Err(self.error(index, format!("column `{}` is empty", self.header[index])));
        }
        style.parse_ns_in(value, self.row.decimal_comma).map_err(|why| {
            let hint = if style.is_plain() && why.contains("offset") {
                "; for times written without one, give their UTC offset in a profile (`boresight profile FILE`, then `--profile`)"
            } else {
                ""
            };
            self.error(
                index,
                format!(
                    "column `{}`: `{value}` is not {}: {why}{hint}",
                    self.header[index],
                    if style.is_plain() { "an RFC 3339 time" } else { "a time as the profile says" }
                ),
            )
        })
    }

    /// A required finite number.
    pub fn number(&self, index: usize) -> Result<f64, LoadError> {
        self.optional_number(index)?
            .ok_or_else(|| self.error(index, format!("column `{}` is empty", self.header[index])))
    }

    /// An error about the value in one column.
    pub fn invalid(&self, index: usize, what: &str) -> LoadError {
        self.error(
            index,
            format!(
                "column `{}`: `{}` {what}",
                self.header[index],
                self.row.field(index)
            ),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fast_path_gives_the_bits_the_standard_parser_gives() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200_000 {
            let width = rng.random_range(1..=17);
            let digits: u64 = rng.random_range(0..10u64.pow(width));
            let text = digits.to_string();
            let point = rng.random_range(0..=text.len());
            let sign = ["", "-", "+"][rng.random_range(0..3)];
            let text = format!("{sign}{}.{}", &text[..point], &text[point..]);
            let expected: f64 = text.parse().unwrap();
            let parsed = parse_plain_decimal(&text).unwrap();
            assert_eq!(parsed.to_bits(), expected.to_bits(), "{text}");
        }
        assert_eq!(
            parse_plain_decimal("-0.0").map(f64::to_bits),
            Some((-0.0f64).to_bits())
        );
    }

    #[test]
    fn plain_decimals_accepted_and_others_rejected() {
        for (text, value) in [
            ("-12.5", -12.5),
            ("3e4", 3e4),
            ("+1", 1.0),
            (".5", 0.5),
            ("5.", 5.0),
            ("1E-3", 1e-3),
        ] {
            assert_eq!(parse_plain_decimal(text), Some(value), "{text}");
        }
        for text in [
            "nan", "inf", "-inf", "0x10", "1_000", "1,5", "", "-", ".", "1e", "e5", "1.2.3", "1e+",
        ] {
            assert_eq!(parse_plain_decimal(text), None, "{text}");
        }
    }

    #[test]
    fn physical_lines_count_comments_blank_lines_and_bom() {
        let text = "\u{feff}# comment\n\ntime_s,x\r\n# another\n1,2\n\n  \n3,4\n";
        let mut rows = CsvRows::new("f.csv", text.as_bytes());
        let mut seen = Vec::new();
        while let Some(row) = rows.next_row().unwrap() {
            seen.push((
                row.line,
                row.fields().iter().map(|f| (*f).to_owned()).collect::<Vec<_>>(),
            ));
        }
        assert_eq!(
            seen,
            vec![
                (3, vec!["time_s".to_owned(), "x".to_owned()]),
                (5, vec!["1".to_owned(), "2".to_owned()]),
                (8, vec!["3".to_owned(), "4".to_owned()]),
            ]
        );
    }

    #[test]
    fn quoted_fields_are_unquoted_and_trimmed() {
        let mut rows = CsvRows::new("f.csv", &b"a,\"b,c\" , d\n"[..]);
        let row = rows.next_row().unwrap().unwrap();
        assert_eq!(row.fields(), vec!["a", "b,c", "d"]);
    }

    #[test]
    fn semicolon_and_tab_files_are_split_by_their_delimiter_and_all_empty_rows_skipped() {
        // A line of tabs is blank already (whitespace), so it is not counted.
        for (text, delimiter, empty_rows) in [
            ("time_s;range_m\n1;2,5\n;\n", b';', 1),
            ("time_s\trange_m\n1\t2,5\n\t\n", b'\t', 0),
            ("time_s,range_m\n1,2.5\n,\n", b',', 1),
        ] {
            let mut rows = CsvRows::new("f.csv", text.as_bytes());
            assert_eq!(
                rows.next_row().unwrap().unwrap().fields(),
                vec!["time_s", "range_m"]
            );
            assert_eq!(rows.delimiter(), delimiter);
            let row = rows.next_row().unwrap().unwrap();
            assert_eq!(row.decimal_comma, delimiter != b',');
            assert_eq!(row.line, 2);
            assert!(rows.next_row().unwrap().is_none(), "the empty row is skipped");
            assert_eq!(rows.empty_rows(), empty_rows);
        }
    }

    #[test]
    fn every_position_of_a_byte_is_found_in_order() {
        let text = b";a;;bc;;;defghijk;lmnopqrstu;;v;;;;;;;;;;w\xFF;;\x3B";
        for len in 0..=text.len() {
            let bytes = &text[..len];
            let mut found = Vec::new();
            each_position_of(b';', bytes, &mut |i| found.push(i));
            let expected: Vec<usize> = (0..len).filter(|&i| bytes[i] == b';').collect();
            assert_eq!(found, expected, "{len}");
        }
        // Bytes one above or below the one sought, beside it, are not it.
        let mut found = Vec::new();
        each_position_of(b',', b"+,-,+,-,+,-,+,-,", &mut |i| found.push(i));
        assert_eq!(found, vec![1, 3, 5, 7, 9, 11, 13, 15]);
    }

    #[test]
    fn multi_line_quoted_field_is_an_error() {
        let mut rows = CsvRows::new("f.csv", &b"a,b\n\"x\ny\",2\n"[..]);
        rows.next_row().unwrap();
        let err = rows.next_row().unwrap_err();
        assert_eq!(err.line(), Some(2));
    }
}
