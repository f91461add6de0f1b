//! Where a table export goes: CSV, or Parquet when the path ends in `.parquet` (with the
//! `parquet` feature), and the trial name and epoch a Parquet export carries.

use std::io::Write;

use super::TableTag;
use crate::output::write_atomically;

/// Whether `path` asks for Parquet (it ends in `.parquet`, in any case).
#[must_use]
pub(crate) fn is_parquet_path(path: &std::path::Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"))
}

/// Writes one table export to `path` (atomically): Parquet when the path ends in
/// `.parquet`, else the CSV `write_csv` writes.
///
/// # Errors
/// As [`write_atomically`], and the Parquet writer;
/// a build without the `parquet` feature refuses a `.parquet` path.
pub fn write_table_export(
    path: &std::path::Path,
    tag: &TableTag,
    write_csv: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    if is_parquet_path(path) {
        parquet_into(path, tag, write_csv)
    } else {
        write_atomically(path, |out| write_csv(out))
    }
}

/// The name a trial goes by when none is given: the folder of its first input file.
#[must_use]
pub fn trial_name_of(first_input: Option<&std::path::Path>) -> String {
    first_input
        .and_then(|p| std::path::absolute(p).ok())
        .and_then(|p| {
            p.parent()
                .and_then(|f| f.file_name())
                .map(|n| n.to_string_lossy().into_owned())
        })
        .unwrap_or_else(|| "trial".to_owned())
}

#[cfg(feature = "parquet")]
fn parquet_into(
    path: &std::path::Path,
    tag: &TableTag,
    write_csv: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    write_atomically(path, |out| super::parquet::write_parquet(out, tag, write_csv))
}

#[cfg(not(feature = "parquet"))]
fn parquet_into(
    path: &std::path::Path,
    _tag: &TableTag,
    _write_csv: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    Err(std::io::Error::other(format!(
        "{}: this build writes no Parquet (the `parquet` feature is off)",
        path.display()
    )))
}
