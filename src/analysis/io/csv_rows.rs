//! Physical-line-aware CSV rows on top of the `csv` crate (SPEC §1 syntax rules).

use crate::analysis::error::LoadError;

/// One non-comment, non-blank record with its 1-based physical line.
#[derive(Debug)]
pub struct Row {
    pub line: u64,
    pub fields: Vec<String>,
}

/// Reads SPEC §1 CSV: `#` comments in the first column, blank lines skipped, a
/// UTF-8 byte-order mark ignored, LF or CRLF line ends, fields trimmed, RFC 4180
/// quoting within a line.
///
/// The `csv` crate's own line numbers drift when it skips comment lines, so comment
/// and blank lines are removed first and each kept line's physical number recorded;
/// since a record may not span lines, the k-th record is the k-th kept line.
pub struct CsvRows<'a> {
    file: &'a str,
    reader: csv::Reader<std::io::Cursor<Vec<u8>>>,
    physical_lines: Vec<u64>,
    next_record: usize,
    record: csv::ByteRecord,
}

const UTF8_BOM: &[u8] = b"\xEF\xBB\xBF";

impl<'a> CsvRows<'a> {
    pub fn new(file: &'a str, bytes: &[u8]) -> Self {
        let bytes = bytes.strip_prefix(UTF8_BOM).unwrap_or(bytes);
        let mut kept = Vec::with_capacity(bytes.len());
        let mut physical_lines = Vec::new();
        for (index, line) in bytes.split(|&b| b == b'\n').enumerate() {
            let line = line.strip_suffix(b"\r").unwrap_or(line);
            if line.first() == Some(&b'#') || line.trim_ascii().is_empty() {
                continue;
            }
            kept.extend_from_slice(line);
            kept.push(b'\n');
            physical_lines.push(index as u64 + 1);
        }
        let reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .terminator(csv::Terminator::Any(b'\n'))
            .from_reader(std::io::Cursor::new(kept));
        CsvRows {
            file,
            reader,
            physical_lines,
            next_record: 0,
            record: csv::ByteRecord::new(),
        }
    }

    /// The next row, or `None` at the end of the file.
    pub fn next_row(&mut self) -> Result<Option<Row>, LoadError> {
        let more = self
            .reader
            .read_byte_record(&mut self.record)
            .map_err(|e| LoadError::file(self.file, format!("cannot read CSV: {e}")))?;
        if !more {
            return Ok(None);
        }
        let line = self
            .physical_lines
            .get(self.next_record)
            .copied()
            .unwrap_or_else(|| self.physical_lines.last().copied().unwrap_or(1));
        self.next_record += 1;
        let mut fields = Vec::with_capacity(self.record.len());
        for (index, raw) in self.record.iter().enumerate() {
            let column = index + 1;
            let text = std::str::from_utf8(raw)
                .map_err(|_| LoadError::at(self.file, line, column, "field is not valid UTF-8"))?;
            if text.contains('\n') {
                return Err(LoadError::at(
                    self.file,
                    line,
                    column,
                    "quoted field is not closed on its line (a field may not span lines)",
                ));
            }
            fields.push(text.to_owned());
        }
        Ok(Some(Row { line, fields }))
    }
}

/// Parses a plain decimal (`-12.5`, `3e4`); `nan`, `inf`, hex, `1_000`, `1,5` are rejected.
#[must_use]
pub fn parse_plain_decimal(text: &str) -> Option<f64> {
    let bytes = text.as_bytes();
    let mut i = 0;
    if matches!(bytes.first(), Some(b'+' | b'-')) {
        i += 1;
    }
    let int_start = i;
    while i < bytes.len() && bytes[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - int_start;
    if i < bytes.len() && bytes[i] == b'.' {
        i += 1;
        let frac_start = i;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
        digits += i - frac_start;
    }
    if digits == 0 {
        return None;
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

/// Field access for one row with SPEC §1's error rules.
pub struct RowReader<'a> {
    pub file: &'a str,
    pub row: &'a Row,
    pub header: &'a [String],
}

impl RowReader<'_> {
    /// Errors when the row has more fields than the header, or fewer.
    pub fn check_width(&self) -> Result<(), LoadError> {
        let width = self.header.len();
        let got = self.row.fields.len();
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

    fn error(&self, index: usize, message: String) -> LoadError {
        LoadError::at(self.file, self.row.line, index + 1, message)
    }

    /// A required text field: must be non-empty.
    pub fn text(&self, index: usize) -> Result<&str, LoadError> {
        let value = self.row.fields[index].as_str();
        if value.is_empty() {
            return Err(self.error(index, format!("column `{}` is empty", self.header[index])));
        }
        Ok(value)
    }

    /// An optional number: `None` for an empty field.
    pub fn optional_number(&self, index: usize) -> Result<Option<f64>, LoadError> {
        let value = self.row.fields[index].as_str();
        if value.is_empty() {
            return Ok(None);
        }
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
        Ok(Some(parsed))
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
                self.header[index], self.row.fields[index]
            ),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            seen.push((row.line, row.fields));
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
        let mut rows = CsvRows::new("f.csv", b"a,\"b,c\" , d\n");
        let row = rows.next_row().unwrap().unwrap();
        assert_eq!(row.fields, vec!["a", "b,c", "d"]);
    }

    #[test]
    fn multi_line_quoted_field_is_an_error() {
        let mut rows = CsvRows::new("f.csv", b"a,b\n\"x\ny\",2\n");
        rows.next_row().unwrap();
        let err = rows.next_row().unwrap_err();
        assert_eq!(err.line(), Some(2));
    }
}
