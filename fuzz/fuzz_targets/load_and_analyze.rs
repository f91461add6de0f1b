//! Arbitrary bytes through loading, correction and analysis. The input is split at
//! NUL bytes into up to three files; the first byte picks order and window length.
#![no_main]

use boresight::analysis::io::TrialLoader;
use boresight::analysis::io::export::{Cell, results_cells};
use boresight::analysis::residuals::Parameter;
use boresight::analysis::{Settings, analyze, correct_trial};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&knob, rest)) = data.split_first() else {
        return;
    };
    let mut loader = TrialLoader::default();
    for (i, part) in rest.split(|&b| b == 0).take(3).enumerate() {
        let name = format!("f{i}.csv");
        if loader.add_bytes(&name, &format!("f{i}"), part).is_err() {
            return;
        }
    }
    let Ok(trial) = loader.finish() else {
        return;
    };
    let corrected = correct_trial(trial);
    let settings = Settings {
        order: usize::from(knob % 8),
        window_len: usize::from(knob / 8 % 32) + 1,
        ..Settings::default()
    };
    if let Ok(report) = analyze(&corrected, &settings) {
        for sensor in &report.sensors {
            for p in Parameter::ALL {
                for cell in results_cells(&sensor.sensor, p, sensor.param(p)) {
                    if let Cell::Measure(v) | Cell::Number(v) = cell {
                        assert!(v.is_finite(), "{} {}: non-finite {v} in the table", sensor.sensor, p.name());
                    }
                }
            }
        }
    }
});
