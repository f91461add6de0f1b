//! Parquet exports: every table Boresight writes as CSV can be written as Parquet, with
//! typed columns (numbers as doubles, counts as integers, checks as booleans, names and
//! verdicts as strings; an empty cell is null) and two columns first: `trial` and
//! `epoch` (method §11.1's epoch as a UTC timestamp, null without clock time). The CSV
//! writer's text is converted as it streams, one row group at a time, so the values
//! are the CSV's to the bit and a large residual export is never held whole.

use std::io::Write;
use std::sync::Arc;

use super::TableTag;

use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;

/// Rows per row group: large enough for good compression and few groups, small
/// enough that a group's columns stay a few tens of megabytes.
const ROW_GROUP_ROWS: usize = 1 << 20;

/// A column's Parquet type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ColumnKind {
    Double,
    Integer,
    Boolean,
    Text,
}

/// The type of a column of Boresight's tables, from its name; `first` is its value in
/// the first row (`excluded` is a flag in the residual export and a count in the
/// error-model table).
#[must_use]
pub(crate) fn column_kind(name: &str, first: &str) -> ColumnKind {
    match name {
        "sensor" | "target" | "parameter" | "unit" | "verdict" | "verdict_cal" | "dropped"
        | "dropped_why" => ColumnKind::Text,
        "excluded" if first == "true" || first == "false" => ColumnKind::Boolean,
        "n" | "n_range_rate" | "windows" | "window" | "excluded" | "chi2_dof" | "lof_dof" => {
            ColumnKind::Integer
        }
        _ if name.ends_with("_verdict") => ColumnKind::Text,
        _ if name.ends_with("_pass") => ColumnKind::Boolean,
        _ => ColumnKind::Double,
    }
}

enum Values {
    Double(Vec<f64>),
    Integer(Vec<i64>),
    Boolean(Vec<bool>),
    Text(Vec<ByteArray>),
}

/// One column's values of the row group being filled, and its definition levels
/// (1 present, 0 null).
struct Column {
    name: String,
    values: Values,
    defined: Vec<i16>,
}

impl Column {
    fn new(name: &str, kind: ColumnKind) -> Self {
        let values = match kind {
            ColumnKind::Double => Values::Double(Vec::new()),
            ColumnKind::Integer => Values::Integer(Vec::new()),
            ColumnKind::Boolean => Values::Boolean(Vec::new()),
            ColumnKind::Text => Values::Text(Vec::new()),
        };
        Column {
            name: name.to_owned(),
            values,
            defined: Vec::new(),
        }
    }

    fn schema_line(&self) -> String {
        let physical = match self.values {
            Values::Double(_) => "DOUBLE",
            Values::Integer(_) => "INT64",
            Values::Boolean(_) => "BOOLEAN",
            Values::Text(_) => "BYTE_ARRAY",
        };
        let logical = if matches!(self.values, Values::Text(_)) {
            " (STRING)"
        } else {
            ""
        };
        format!("OPTIONAL {physical} {}{logical};", self.name)
    }

    fn push(&mut self, cell: &[u8], row: u64) -> std::io::Result<()> {
        if cell.is_empty() {
            self.defined.push(0);
            return Ok(());
        }
        let bad = || {
            std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!(
                    "row {row}: `{}` in column `{}` is not of its type",
                    String::from_utf8_lossy(cell),
                    self.name
                ),
            )
        };
        let text = std::str::from_utf8(cell).map_err(|_| bad())?;
        match &mut self.values {
            Values::Double(v) => v.push(text.parse().map_err(|_| bad())?),
            Values::Integer(v) => v.push(text.parse().map_err(|_| bad())?),
            Values::Boolean(v) => v.push(match text {
                "true" => true,
                "false" => false,
                _ => return Err(bad()),
            }),
            Values::Text(v) => v.push(ByteArray::from(cell.to_vec())),
        }
        self.defined.push(1);
        Ok(())
    }

    fn clear(&mut self) {
        self.defined.clear();
        match &mut self.values {
            Values::Double(v) => v.clear(),
            Values::Integer(v) => v.clear(),
            Values::Boolean(v) => v.clear(),
            Values::Text(v) => v.clear(),
        }
    }
}

#[allow(clippy::needless_pass_by_value)] // the signature map_err wants
fn parquet_error(e: parquet::errors::ParquetError) -> std::io::Error {
    std::io::Error::other(format!("Parquet: {e}"))
}

/// Takes a CSV table as it is written and writes it to `out` as Parquet.
struct CsvToParquet<W: Write + Send> {
    out: Option<W>,
    tag: TableTag,
    /// Bytes of a record not yet ended (it starts at a record's start).
    pending: Vec<u8>,
    header: Option<Vec<String>>,
    columns: Vec<Column>,
    rows_in_group: usize,
    rows: u64,
    writer: Option<SerializedFileWriter<W>>,
}

impl<W: Write + Send> CsvToParquet<W> {
    fn new(out: W, tag: TableTag) -> Self {
        CsvToParquet {
            out: Some(out),
            tag,
            pending: Vec::new(),
            header: None,
            columns: Vec::new(),
            rows_in_group: 0,
            rows: 0,
            writer: None,
        }
    }

    /// Parses the complete records at the front of `pending`.
    fn take_records(&mut self) -> std::io::Result<()> {
        // A newline inside a quoted field does not end its record.
        let (mut end, mut in_quotes) = (0, false);
        for (i, &b) in self.pending.iter().enumerate() {
            match b {
                b'"' => in_quotes = !in_quotes,
                b'\n' if !in_quotes => end = i + 1,
                _ => {}
            }
        }
        if end == 0 {
            return Ok(());
        }
        let complete: Vec<u8> = self.pending.drain(..end).collect();
        self.parse(&complete)
    }

    fn parse(&mut self, records: &[u8]) -> std::io::Result<()> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(records);
        let mut record = csv::ByteRecord::new();
        while reader
            .read_byte_record(&mut record)
            .map_err(std::io::Error::other)?
        {
            if self.header.is_none() {
                self.header = Some(
                    record
                        .iter()
                        .map(|f| String::from_utf8_lossy(f).into_owned())
                        .collect(),
                );
                continue;
            }
            if self.columns.is_empty() {
                self.start_columns(Some(&record));
            }
            if record.len() != self.columns.len() {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!(
                        "row {} has {} fields for {} columns",
                        self.rows + 1,
                        record.len(),
                        self.columns.len()
                    ),
                ));
            }
            self.rows += 1;
            for (column, cell) in self.columns.iter_mut().zip(record.iter()) {
                column.push(cell, self.rows)?;
            }
            self.rows_in_group += 1;
            if self.rows_in_group == ROW_GROUP_ROWS {
                self.flush_group()?;
            }
        }
        Ok(())
    }

    /// The columns, typed from the header and the first row (`None`: no rows).
    fn start_columns(&mut self, first: Option<&csv::ByteRecord>) {
        let header = self.header.clone().unwrap_or_default();
        self.columns = header
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let value = first.and_then(|r| r.get(i)).unwrap_or_default();
                Column::new(name, column_kind(name, std::str::from_utf8(value).unwrap_or("")))
            })
            .collect();
    }

    fn file_writer(&mut self) -> std::io::Result<&mut SerializedFileWriter<W>> {
        if self.writer.is_none() {
            let fields: String = self.columns.iter().map(|c| c.schema_line() + "\n").collect();
            let message = format!(
                "message boresight {{\nREQUIRED BYTE_ARRAY trial (STRING);\nOPTIONAL INT64 epoch (TIMESTAMP(MILLIS,true));\n{fields}}}"
            );
            let schema = Arc::new(parse_message_type(&message).map_err(parquet_error)?);
            let properties = WriterProperties::builder()
                .set_compression(parquet::basic::Compression::SNAPPY)
                .set_created_by(format!("Boresight {}", env!("CARGO_PKG_VERSION")))
                .build();
            let out = self
                .out
                .take()
                .ok_or_else(|| std::io::Error::other("Parquet writer reused"))?;
            let writer =
                SerializedFileWriter::new(out, schema, Arc::new(properties)).map_err(parquet_error)?;
            self.writer = Some(writer);
        }
        self.writer
            .as_mut()
            .ok_or_else(|| std::io::Error::other("no Parquet writer"))
    }

    fn flush_group(&mut self) -> std::io::Result<()> {
        let rows = self.rows_in_group;
        let trial = vec![ByteArray::from(self.tag.trial.as_str()); rows];
        let epoch: Vec<i64> = self
            .tag
            .epoch_unix_s
            .map(|s| vec![s * 1000; rows])
            .unwrap_or_default();
        let epoch_defined = vec![i16::from(self.tag.epoch_unix_s.is_some()); rows];
        // The schema comes from the columns: the writer exists before they are lent out.
        self.file_writer()?;
        let mut columns = std::mem::take(&mut self.columns);
        let outcome = (|| {
            let writer = self.file_writer()?;
            let mut group = writer.next_row_group().map_err(parquet_error)?;
            let mut index = 0;
            while let Some(mut column) = group.next_column().map_err(parquet_error)? {
                let written = match index {
                    0 => column.typed::<ByteArrayType>().write_batch(&trial, None, None),
                    1 => column
                        .typed::<Int64Type>()
                        .write_batch(&epoch, Some(&epoch_defined), None),
                    i => {
                        let data = &columns[i - 2];
                        let defined = Some(data.defined.as_slice());
                        match &data.values {
                            Values::Double(v) => column.typed::<DoubleType>().write_batch(v, defined, None),
                            Values::Integer(v) => column.typed::<Int64Type>().write_batch(v, defined, None),
                            Values::Boolean(v) => column.typed::<BoolType>().write_batch(v, defined, None),
                            Values::Text(v) => column.typed::<ByteArrayType>().write_batch(v, defined, None),
                        }
                    }
                };
                written.map_err(parquet_error)?;
                column.close().map_err(parquet_error)?;
                index += 1;
            }
            group.close().map_err(parquet_error)?;
            Ok(())
        })();
        for column in &mut columns {
            column.clear();
        }
        self.columns = columns;
        self.rows_in_group = 0;
        outcome
    }

    fn finish(mut self) -> std::io::Result<()> {
        if !self.pending.is_empty() {
            let rest = std::mem::take(&mut self.pending);
            self.parse(&rest)?;
        }
        if self.columns.is_empty() {
            self.start_columns(None);
        }
        if self.rows_in_group > 0 || self.rows == 0 {
            self.flush_group()?;
        }
        let writer = self
            .writer
            .take()
            .ok_or_else(|| std::io::Error::other("no Parquet writer"))?;
        let mut out = writer.into_inner().map_err(parquet_error)?;
        out.flush()
    }
}

impl<W: Write + Send> Write for CsvToParquet<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.pending.extend_from_slice(buf);
        if buf.contains(&b'\n') {
            self.take_records()?;
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Writes, as Parquet into `out`, the CSV table `write_csv` writes.
///
/// # Errors
/// Writing fails, or the table has a value not of its column's type.
pub(crate) fn write_parquet<W: Write + Send>(
    out: W,
    tag: &TableTag,
    write_csv: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let mut sink = CsvToParquet::new(out, tag.clone());
    write_csv(&mut sink)?;
    sink.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    fn reader_of(bytes: &[u8]) -> SerializedFileReader<std::fs::File> {
        let mut file = tempfile::tempfile().unwrap();
        file.write_all(bytes).unwrap();
        SerializedFileReader::new(file).unwrap()
    }

    fn rows_of(bytes: &[u8]) -> Vec<Vec<(String, Field)>> {
        let reader = reader_of(bytes);
        reader
            .get_row_iter(None)
            .unwrap()
            .map(|row| {
                row.unwrap()
                    .get_column_iter()
                    .map(|(n, f)| (n.clone(), f.clone()))
                    .collect()
            })
            .collect()
    }

    #[test]
    fn cells_are_typed_quoted_names_kept_and_empty_cells_null() {
        let csv = "sensor,n,bias,ks_pass,verdict\n\"a,b\",3,0.1,true,biased\nc,,1e-300,false,\n";
        let mut out = Vec::new();
        let tag = TableTag {
            trial: "t1".into(),
            epoch_unix_s: Some(1_700_000_000),
        };
        // Written in pieces that cut records and a quoted field apart.
        write_parquet(&mut out, &tag, |w| {
            for piece in csv.as_bytes().chunks(5) {
                w.write_all(piece)?;
            }
            Ok(())
        })
        .unwrap();
        let rows = rows_of(&out);
        assert_eq!(rows.len(), 2);
        let names: Vec<&str> = rows[0].iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            ["trial", "epoch", "sensor", "n", "bias", "ks_pass", "verdict"]
        );
        assert_eq!(rows[0][0].1, Field::Str("t1".into()));
        assert_eq!(rows[0][1].1, Field::TimestampMillis(1_700_000_000_000));
        assert_eq!(rows[0][2].1, Field::Str("a,b".into()));
        assert_eq!(rows[0][3].1, Field::Long(3));
        assert_eq!(rows[0][4].1, Field::Double(0.1));
        assert_eq!(rows[0][5].1, Field::Bool(true));
        assert_eq!(rows[1][3].1, Field::Null);
        assert_eq!(rows[1][4].1, Field::Double(1e-300));
        assert_eq!(rows[1][6].1, Field::Null);
    }

    #[test]
    fn a_table_without_rows_still_has_its_columns() {
        let mut out = Vec::new();
        let tag = TableTag {
            trial: "t".into(),
            epoch_unix_s: None,
        };
        write_parquet(&mut out, &tag, |w| w.write_all(b"sensor,n\n")).unwrap();
        let reader = reader_of(&out);
        assert_eq!(reader.metadata().file_metadata().schema_descr().num_columns(), 4);
        assert_eq!(reader.metadata().file_metadata().num_rows(), 0);
    }

    #[test]
    fn a_value_not_of_its_column_type_is_an_error_not_a_silent_null() {
        let tag = TableTag {
            trial: "t".into(),
            epoch_unix_s: None,
        };
        let err = write_parquet(Vec::new(), &tag, |w| w.write_all(b"n,bias\nx,1\n")).unwrap_err();
        assert!(err.to_string().contains("column `n`"), "{err}");
    }
}
