//! The attitude loader on arbitrary rows under a valid attitude header.
#![no_main]

use boresight::analysis::io::TrialLoader;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = b"time_s,heading_deg,pitch_deg,roll_deg\n".to_vec();
    bytes.extend_from_slice(data);
    let mut loader = TrialLoader::default();
    if let Err(e) = loader.add_bytes("fuzz.csv", "fuzz", &bytes).and_then(|()| loader.finish().map(|_| ())) {
        if let Some(line) = e.line() {
            let lines = bytes.split(|&b| b == b'\n').count() as u64;
            assert!(line >= 1 && line <= lines, "line {line} beyond the file: {e}");
        }
    }
});
