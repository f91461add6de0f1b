//! The attitude loader on arbitrary rows under a valid attitude header.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    boresight_fuzz::load_rows_under_header(b"time_s,heading_deg,pitch_deg,roll_deg\n", data);
});
