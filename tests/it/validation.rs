//! A small seeded validation study: the calibrated mode's verdicts and intervals are
//! calibrated (method §9), within tolerances from the binomial standard error.

use std::sync::atomic::{AtomicUsize, Ordering};

use boresight_core::Settings;
use boresight_sim::simulate::Scenario;
use boresight_sim::validate::{Rate, validate};

const SEEDS: usize = 40;

/// Intervals of one trial share the reference fit's error, so they are not independent;
/// four binomial standard errors leave room for that correlation.
const Z: f64 = 4.0;

fn binomial_se(p: f64, cases: usize) -> f64 {
    (p * (1.0 - p) / cases as f64).sqrt()
}

fn pooled(rates: impl Iterator<Item = Rate>) -> Rate {
    rates.fold(Rate { hits: 0, cases: 0 }, |a, r| Rate {
        hits: a.hits + r.hits,
        cases: a.cases + r.cases,
    })
}

#[test]
fn calibrated_mode_is_calibrated_on_the_ship_trial() {
    let progress = AtomicUsize::new(0);
    let figures = validate(Scenario::ShipTrial, SEEDS, &Settings::default(), &progress).unwrap();
    assert_eq!(progress.load(Ordering::Relaxed), 2 * SEEDS);
    // At most 1 % false "biased" per no-bias trial (issue 6), within the binomial SE.
    let false_trials = figures.false_biased_per_trial.calibrated;
    assert_eq!(false_trials.cases, SEEDS);
    assert!(
        false_trials.fraction() <= 0.01 + Z * binomial_se(0.01, SEEDS),
        "calibrated false biased per trial: {false_trials:?}"
    );
    // 95 % intervals cover the set bias 95 % of the time.
    let coverage = pooled(figures.parameters.iter().map(|p| p.coverage.calibrated));
    assert_eq!(coverage.cases, 2 * SEEDS * 6);
    assert!(
        (coverage.fraction() - 0.95).abs() <= Z * binomial_se(0.95, coverage.cases),
        "calibrated coverage {coverage:?}"
    );
    // The ship trial's biases are many standard errors large: the calibrated test finds them.
    for p in &figures.parameters {
        let power = p.power.unwrap().calibrated;
        assert_eq!(power.hits, power.cases, "{} {}", p.sensor, p.parameter.name());
    }
    // The paper's test ignores the shared fit error: it over-rejects here (measured
    // 46 % of 2000 trials), far above the calibrated rate.
    let paper = figures.false_biased_per_trial.paper;
    assert!(
        paper.fraction() >= 0.46 - Z * binomial_se(0.46, SEEDS),
        "paper false biased per trial: {paper:?}"
    );
}

#[test]
fn error_model_terms_are_calibrated_on_the_ship_rates_scenario() {
    use boresight_core::error_model::Term;
    let progress = AtomicUsize::new(0);
    let figures = validate(Scenario::ShipRates, SEEDS, &Settings::default(), &progress).unwrap();
    let extended = [Term::TimeBias, Term::RangeGain, Term::RangeRateOffset];
    let terms: Vec<_> = figures
        .terms
        .iter()
        .filter(|t| extended.contains(&t.term))
        .collect();
    // eo: τ and ζ; srch: τ, ζ and the range-rate offset (eo has no Doppler).
    assert_eq!(terms.iter().filter(|t| t.estimated.hits > 0).count(), 5);
    let coverage = pooled(terms.iter().map(|t| t.coverage));
    assert!(
        (coverage.fraction() - 0.95).abs() <= Z * binomial_se(0.95, coverage.cases),
        "time bias, gain and range-rate coverage {coverage:?}"
    );
    let false_trials = figures.extended_false_per_trial;
    assert!(
        false_trials.fraction() <= 0.01 + Z * binomial_se(0.01, SEEDS),
        "false biased per trial {false_trials:?}"
    );
    // The set values are recovered: the biased trials' mean within 4 of its SEs.
    for t in terms.iter().filter(|t| t.set != 0.0) {
        let (mean, se) = t.recovered.unwrap();
        assert!(
            (mean - t.set).abs() <= Z * se,
            "{} {}: {mean} ± {se} vs {}",
            t.sensor,
            t.term.name(),
            t.set
        );
    }
}

/// method §12: the partial sensors' calibrated intervals cover and their verdicts hold
/// like the complete ones', per parameter; the 2-D radar's elevation has no figures.
#[test]
fn partial_sensors_are_calibrated_per_parameter() {
    let progress = AtomicUsize::new(0);
    let figures = validate(Scenario::ShipPartial, SEEDS, &Settings::default(), &progress).unwrap();
    let measured: Vec<_> = figures
        .parameters
        .iter()
        .filter(|p| !p.never_measured())
        .collect();
    let unmeasured: Vec<String> = figures
        .parameters
        .iter()
        .filter(|p| p.never_measured())
        .map(|p| format!("{} {}", p.sensor, p.parameter.name()))
        .collect();
    assert_eq!(unmeasured, ["surv elevation"]);
    for p in &measured {
        // Each (sensor, parameter) alone: 80 intervals.
        let coverage = p.coverage.calibrated;
        assert_eq!(coverage.cases, 2 * SEEDS, "{} {}", p.sensor, p.parameter.name());
        assert!(
            (coverage.fraction() - 0.95).abs() <= Z * binomial_se(0.95, coverage.cases),
            "{} {} coverage {coverage:?}",
            p.sensor,
            p.parameter.name()
        );
        let false_biased = p.false_biased.calibrated;
        assert!(
            false_biased.fraction() <= 0.01 + Z * binomial_se(0.01, false_biased.cases),
            "{} {} false biased {false_biased:?}",
            p.sensor,
            p.parameter.name()
        );
    }
}
