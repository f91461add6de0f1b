//! The tracks loader on arbitrary rows under a valid tracks header.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    boresight_fuzz::load_rows_under_header(b"sensor,target,time_s,range_m,azimuth_deg,elevation_deg,range_rate_mps\n", data);
});
