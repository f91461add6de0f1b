//! One CAT048 record on arbitrary bytes: never a panic; a decoded record consumes at
//! least its field specification and no more than it was given.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok((_, len)) = boresight_io::asterix::cat048::decode_record(data) {
        assert!(len >= 1 && len <= data.len(), "consumed {len} of {}", data.len());
    }
});
