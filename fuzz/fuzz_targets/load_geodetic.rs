//! Truth and ownship rows on the clock, under valid headers, with a sensors file.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let split = data.iter().position(|&b| b == 0).unwrap_or(data.len());
    let (truth, ownship) = data.split_at(split);
    let mut loader = boresight_io::load::TrialLoader::default();
    let mut truth_file = b"time_utc,sensor,target,lat_deg,lon_deg,alt_ft\n".to_vec();
    truth_file.extend_from_slice(truth);
    let mut ownship_file = b"time_unix_s,ship_lat_deg,ship_lon_deg,ship_alt_m\n".to_vec();
    ownship_file.extend_from_slice(ownship.get(1..).unwrap_or_default());
    let loaded = loader
        .add_bytes("truth.csv", "truth", &truth_file)
        .and_then(|()| loader.add_bytes("ownship.csv", "ownship", &ownship_file))
        .and_then(|()| loader.add_bytes("sensors.csv", "sensors", b"sensor,x_m,y_m,z_m\ngnss,1,20,-5\n"))
        .and_then(|()| loader.finish());
    if let Ok(trial) = loaded {
        for series in &trial.series {
            assert!(series.samples.iter().all(|s| s.range_m.is_finite() && s.range_m >= 0.0));
        }
    }
});
