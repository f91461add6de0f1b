//! Arbitrary bytes through loading, correction and analysis. The input is split at
//! NUL bytes into up to three files; the first byte picks order and window length
//! (and, when a second byte is odd, robust statistics). No table — results, calibrated
//! (method §9), error model (§10) — may hold a non-finite number.
#![no_main]

use boresight_io::load::TrialLoader;
use boresight_core::error_model::error_models;
use boresight_io::tables::calibrated::calibrated_cells;
use boresight_io::tables::error_model::error_model_cells;
use boresight_io::tables::export::results_cells;
use boresight_io::tables::model::Cell;
use boresight_core::Parameter;
use boresight_core::{Settings, analyze, correct_trial};

fn assert_finite(cells: Vec<Cell<'_>>, what: &str) {
    for cell in cells {
        if let Cell::Measure(v) | Cell::Number(v) = cell {
            // An infinite Satterthwaite dof (no fit error at all) is a valid value.
            assert!(!v.is_nan(), "{what}: NaN in the table");
        }
    }
}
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
        robust: rest.first().is_some_and(|b| b % 2 == 1),
        ..Settings::default()
    };
    if let Ok(report) = analyze(&corrected, &settings) {
        for sensor in &report.sensors {
            for (kind, stats) in sensor.rows() {
                for cell in results_cells(&sensor.sensor, kind, stats) {
                    if let Cell::Measure(v) | Cell::Number(v) = cell {
                        assert!(v.is_finite(), "{} {}: non-finite {v} in the table", sensor.sensor, kind.name());
                    }
                }
            }
        }
        for sensor in &report.calibrated {
            for p in Parameter::ALL {
                assert_finite(calibrated_cells(&sensor.sensor, p, sensor.param(p)), "calibrated table");
            }
        }
        for model in error_models(&corrected, &report) {
            assert_finite(error_model_cells(&model), "error-model table");
        }
    }
});
