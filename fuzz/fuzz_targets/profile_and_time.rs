//! Import profiles and RFC 3339 times on arbitrary text: never a panic, and a time that
//! parses is one jiff also reads to the same nanosecond.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = boresight_io::load::profile::ImportProfile::from_text("fuzz.json", text);
        if let Ok(ns) = boresight_core::clock::parse_rfc3339_ns(text) {
            let again: jiff::Timestamp = text.parse().expect("jiff reads what passed the shape check");
            assert_eq!(i128::from(ns), again.as_nanosecond());
        }
    }
});
