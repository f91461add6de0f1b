//! Import profiles and RFC 3339 times on arbitrary text, and a file's preamble, encoding
//! and decimal-comma seconds read as a profile would: never a panic, and a time that
//! parses is one jiff also reads to the same nanosecond.
#![no_main]

use boresight_io::load::profile::{ImportProfile, Preview, TextLayout, detect_skip_lines};
use boresight_io::load::text_encoding::TextEncoding;
use boresight_io::time_style::TimeStyle;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    for encoding in [None, TextEncoding::named("windows-1252").ok(), TextEncoding::named("shift_jis").ok()] {
        let layout = TextLayout { encoding, ..TextLayout::default() };
        if let Ok(skip_lines) = detect_skip_lines("fuzz.csv", data, layout) {
            let _ = Preview::of("fuzz.csv", data, TextLayout { skip_lines, ..layout }, 4);
        }
    }
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = ImportProfile::from_text("fuzz.json", text);
        let _ = serde_json::from_str::<ImportProfile>(text);
        for format in ["%d.%m.%Y %H:%M:%S", "seconds_of_day"] {
            if let Ok(style) = TimeStyle::of_profile(Some(format), Some("UTC"), Some("2026-05-01")) {
                let _ = style.parse_ns_in(text, true);
            }
        }
        if let Ok(ns) = boresight_core::clock::parse_rfc3339_ns(text) {
            let again: jiff::Timestamp = text.parse().expect("jiff reads what passed the shape check");
            assert_eq!(i128::from(ns), again.as_nanosecond());
        }
    }
});
