//! Shared checks of the fuzz targets.

use boresight_io::load::TrialLoader;

/// Loads `header` followed by arbitrary `rows`; an error must name a line inside the input.
pub fn load_rows_under_header(header: &[u8], rows: &[u8]) {
    let mut bytes = header.to_vec();
    bytes.extend_from_slice(rows);
    let mut loader = TrialLoader::default();
    if let Err(e) = loader.add_bytes("fuzz.csv", "fuzz", &bytes).and_then(|()| loader.finish().map(|_| ())) {
        if let Some(line) = e.line() {
            let lines = bytes.split(|&b| b == b'\n').count() as u64;
            assert!(line >= 1 && line <= lines, "line {line} beyond the file: {e}");
        }
    }
}
