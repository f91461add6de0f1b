//! method §10: the error model on hand-made geometries and on the seeded ship-rates
//! scenario, and the §10.8 check that it reduces to method §9 when τ and ζ are dropped.

use std::fmt::Write as _;

use boresight_core::Parameter;
use boresight_core::calibrated::CalibratedSensor;
use boresight_core::error_model::{SensorErrorModel, Term, error_models};
use boresight_core::stats::Verdict;
use boresight_core::{CorrectedTrial, Report, Settings, analyze, correct_trial};
use boresight_io::load::TrialLoader;
use boresight_sim::simulate::{Scenario, simulate};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// A two-sensor trial of one target moving as `position` says, seen from the ship's
/// reference point (no lever arms): `ref` at 10 Hz, `s` at 5 Hz, `s` delayed by
/// `time_bias_s` and with the given offsets.
fn trial(
    position: impl Fn(f64) -> [f64; 3],
    duration_s: f64,
    time_bias_s: f64,
    offsets: [f64; 3],
) -> CorrectedTrial {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut text = String::from("sensor,target,time_s,range_m,azimuth_deg,elevation_deg\n");
    for (sensor, rate, noise, delay, bias) in [
        ("ref", 10.0, [3.0, 0.02, 0.02], 0.0, [0.0; 3]),
        ("s", 5.0, [6.0, 0.04, 0.04], time_bias_s, offsets),
    ] {
        for i in 0..=((duration_s * rate) as usize) {
            let t = i as f64 / rate;
            let (range, az, el) = boresight_core::geometry::polar_from_cartesian(position(t - delay));
            let mut n = || -> f64 { StandardNormal.sample(&mut rng) };
            writeln!(
                text,
                "{sensor},T,{t:?},{:?},{:?},{:?}",
                range + bias[0] + noise[0] * n(),
                (az.to_degrees() + bias[1] + noise[1] * n()).rem_euclid(360.0),
                el.to_degrees() + bias[2] + noise[2] * n()
            )
            .unwrap();
        }
    }
    let mut loader = TrialLoader::default();
    loader.add_bytes("tracks.csv", "tracks", text.as_bytes()).unwrap();
    correct_trial(loader.finish().unwrap())
}

fn model_of(corrected: &CorrectedTrial, settings: &Settings) -> (Report, SensorErrorModel) {
    let report = analyze(corrected, settings).unwrap();
    let model = error_models(corrected, &report).remove(0);
    (report, model)
}

fn dropped(model: &SensorErrorModel) -> Vec<(Term, String)> {
    model
        .fit
        .as_ref()
        .unwrap()
        .dropped
        .iter()
        .map(|d| (d.term, d.why.clone()))
        .collect()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn a_constant_range_orbit_drops_both_terms_and_reduces_to_the_calibrated_mode() {
    // Level orbit about the ship at 6 km and 1 km altitude: range, elevation and the
    // azimuth rate are all constant, so ζ is collinear with b_r and τ with b_θ.
    let orbit = |t: f64| {
        let angle = 0.3 + 0.01 * t;
        [6000.0 * angle.sin(), 1000.0, 6000.0 * angle.cos()]
    };
    let corrected = trial(orbit, 200.0, 0.0, [10.0, 0.1, -0.05]);
    let (report, model) = model_of(&corrected, &Settings::default());
    let dropped = dropped(&model);
    let terms: Vec<Term> = dropped.iter().map(|(t, _)| *t).collect();
    assert_eq!(terms.len(), 2, "{dropped:?}");
    assert!(terms.contains(&Term::TimeBias) && terms.contains(&Term::RangeGain));
    let time_bias = dropped.iter().find(|(t, _)| *t == Term::TimeBias).unwrap();
    assert!(
        time_bias.1.starts_with("rates nearly constant ("),
        "{time_bias:?}"
    );
    let gain = dropped.iter().find(|(t, _)| *t == Term::RangeGain).unwrap();
    assert!(gain.1.starts_with("range spread too small ("), "{gain:?}");
    // method §10.8's check: the offsets are the §6 biases, SE and ν are §9's.
    let fit = model.fit.as_ref().unwrap();
    let calibrated: &CalibratedSensor = report.calibrated.iter().find(|c| c.sensor == "s").unwrap();
    for (term, p) in [
        (Term::RangeOffset, Parameter::Range),
        (Term::AzimuthOffset, Parameter::Azimuth),
        (Term::ElevationOffset, Parameter::Elevation),
    ] {
        let estimate = fit.term(term).unwrap();
        let test = estimate.test.unwrap();
        let expected = calibrated.param(p).test.unwrap();
        let bias = report.stats("s", p).unwrap().summary.unwrap().bias;
        assert!(
            close(estimate.value, bias, 1e-10),
            "{term:?}: {} vs {bias}",
            estimate.value
        );
        assert!(close(test.std_error, expected.std_error, 1e-10), "{term:?} SE");
        assert!(
            close(test.dof, expected.dof, 1e-9),
            "{term:?} dof {} vs {}",
            test.dof,
            expected.dof
        );
        assert_eq!(estimate.verdict, calibrated.param(p).verdict);
    }
    assert!(fit.term(Term::TimeBias).is_none() && fit.term(Term::RangeGain).is_none());
    assert!(
        fit.term(Term::RangeRateOffset).is_none(),
        "no range rates: the term is absent"
    );
}

#[test]
fn a_straight_crossing_separates_time_bias_from_the_offsets() {
    // A target crossing at 4 km, 200 m/s: its azimuth rate changes through the window.
    let crossing = |t: f64| [-8000.0 + 200.0 * t, 300.0, 4000.0];
    let corrected = trial(crossing, 80.0, 0.2, [0.0; 3]);
    let settings = Settings {
        window_len: 400,
        ..Settings::default()
    };
    let (_, model) = model_of(&corrected, &settings);
    let fit = model.fit.as_ref().unwrap();
    assert!(
        fit.dropped.iter().all(|d| d.term != Term::TimeBias),
        "{:?}",
        fit.dropped
    );
    let tau = fit.term(Term::TimeBias).unwrap();
    let test = tau.test.unwrap();
    assert!(
        test.ci95_low <= 0.2 && 0.2 <= test.ci95_high,
        "τ = {} ± {}",
        tau.value,
        test.std_error
    );
    assert_eq!(tau.verdict, Verdict::Biased);
    assert!(fit.time_bias_ident.unwrap() >= 1.0);
}

#[test]
fn one_short_window_of_a_distant_straight_track_cannot_separate_time_bias() {
    // 4 s of a target 30 km away at 100 m/s: the rates hardly change within the window.
    let distant = |t: f64| [-200.0 + 100.0 * t, 2000.0, 30_000.0];
    let corrected = trial(distant, 4.0, 0.0, [0.0; 3]);
    let (_, model) = model_of(&corrected, &Settings::default());
    let dropped = dropped(&model);
    assert!(
        dropped
            .iter()
            .any(|(t, why)| *t == Term::TimeBias && why.starts_with("rates nearly constant")),
        "{dropped:?}"
    );
    assert!(dropped.iter().any(|(t, _)| *t == Term::RangeGain), "{dropped:?}");
}

#[test]
fn the_ship_rates_scenario_recovers_the_set_terms_within_their_intervals() {
    let simulation = simulate(Scenario::ShipRates, 1);
    let corrected = correct_trial(simulation.load().unwrap());
    let report = analyze(&corrected, &Settings::default()).unwrap();
    for model in error_models(&corrected, &report) {
        let truth = simulation
            .truth
            .sensors
            .iter()
            .find(|s| s.name == model.sensor)
            .unwrap();
        let fit = model.fit.as_ref().unwrap();
        for (term, set) in [
            (Term::RangeOffset, truth.bias[0]),
            (Term::AzimuthOffset, truth.bias[1]),
            (Term::ElevationOffset, truth.bias[2]),
            (Term::TimeBias, truth.time_bias_s),
            (Term::RangeGain, truth.range_gain_ppm),
        ] {
            let estimate = fit.term(term).unwrap();
            let test = estimate.test.unwrap();
            // 3.3 SE: every one of these ten intervals (at 99.9 %) covers the set value.
            assert!(
                (estimate.value - set).abs() <= 3.3 * test.std_error,
                "{} {}: {} ± {} vs set {set}",
                model.sensor,
                term.name(),
                estimate.value,
                test.std_error
            );
        }
        if truth.range_rate_noise_mps.is_some() {
            let rate = fit.term(Term::RangeRateOffset).unwrap();
            assert!((rate.value - truth.range_rate_bias_mps).abs() <= 3.3 * rate.test.unwrap().std_error);
        } else {
            assert!(fit.term(Term::RangeRateOffset).is_none());
            assert_eq!(model.n_range_rate, 0);
        }
    }
}

#[test]
fn an_order_zero_fit_has_no_rates_so_the_time_bias_is_dropped_without_nan() {
    // Found by fuzzing: with L = 0 every rate regressor is 0 and N_KK is singular.
    let corrected = correct_trial(simulate(Scenario::ShipTrial, 2).load().unwrap());
    let settings = Settings {
        order: 0,
        window_len: 5,
        ..Settings::default()
    };
    let (_, model) = model_of(&corrected, &settings);
    let fit = model.fit.as_ref().unwrap();
    assert_eq!(fit.time_bias_ident, Some(0.0));
    assert_eq!(fit.dropped[0].term, Term::TimeBias);
    assert!(fit.range_gain_ident.is_some_and(f64::is_finite));
    let mut out = Vec::new();
    boresight_io::tables::error_model::write_error_model(&[model], &mut out).unwrap();
    assert!(!String::from_utf8(out).unwrap().contains("NaN"));
}
