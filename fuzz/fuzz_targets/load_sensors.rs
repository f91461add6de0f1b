//! The sensors loader on arbitrary rows under a valid sensors header.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    boresight_fuzz::load_rows_under_header(b"sensor,x_m,y_m,z_m\n", data);
});
