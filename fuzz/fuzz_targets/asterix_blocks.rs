//! The ASTERIX block reader (raw and pcap) and the clock on arbitrary bytes: never a
//! panic, plots inside the input, errors at an offset inside the input.
#![no_main]

use boresight_core::error::LoadError;
use boresight_io::asterix::{AsterixClock, read_plots};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    match read_plots("fuzz.ast", data) {
        Ok((plots, counts)) => {
            assert!(counts.records >= plots.len());
            for p in &plots {
                assert!((p.offset as usize) < data.len(), "plot at @{} beyond the input", p.offset);
            }
        }
        Err(LoadError::AtByte { offset, .. }) => assert!(offset as usize <= data.len()),
        Err(e) => panic!("not a byte-offset error: {e}"),
    }
    let _ = AsterixClock::new(Some(20_574)).read("fuzz.ast", data);
    // The whole loader, which recognises the file by its content.
    let mut loader = boresight_io::load::TrialLoader::default();
    loader.set_date(Some(20_574));
    if loader.add_bytes("fuzz.ast", "fuzz", data).is_ok() {
        let _ = loader.finish();
    }
});
