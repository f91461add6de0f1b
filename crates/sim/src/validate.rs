//! The validation study: many seeded simulated trials, with and without bias, and how
//! often each mode's verdicts and intervals are right. This is how a user convinces
//! themselves that the verdicts can be trusted.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::simulate::{Scenario, SensorTruth, SimulationOptions, Truth, simulate_with};
use boresight_core::error_model::{SensorErrorModel, Term, error_models};
use boresight_core::plausibility::plausibility_warnings;
use boresight_core::quantity::Parameter;
use boresight_core::stats::{Verdict, mean_and_sd};
use boresight_core::{AnalysisError, LoadError, Report, Settings, analyze, correct_trial};

/// What one interval or verdict said about one (sensor, parameter) of one trial.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Outcome {
    biased: bool,
    covers: bool,
}

/// Both modes' outcomes for one (sensor, parameter).
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairedOutcome {
    paper: Option<Outcome>,
    calibrated: Option<Outcome>,
}

/// What the error model (method §10) said about one term of one sensor in one trial.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TermOutcome {
    biased: bool,
    covers: bool,
    estimate: f64,
}

/// One simulated trial's results, sensors other than the reference in truth order.
#[derive(Debug, Clone)]
struct TrialOutcome {
    reference: String,
    outcomes: Vec<[PairedOutcome; 3]>,
    /// Per sensor (as `outcomes`) and term; `None` for a dropped or absent term.
    terms: Vec<[Option<TermOutcome>; 6]>,
    paper_valid: bool,
    calibrated_valid: bool,
    /// Some plausibility check warned (none of its mistakes is in a simulated trial).
    implausible: bool,
}

/// A proportion with the number of cases it is out of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rate {
    pub hits: usize,
    pub cases: usize,
}

impl Rate {
    #[must_use]
    pub fn fraction(self) -> f64 {
        if self.cases == 0 {
            f64::NAN
        } else {
            self.hits as f64 / self.cases as f64
        }
    }

    /// The binomial standard error of the fraction.
    #[must_use]
    pub fn std_error(self) -> f64 {
        let p = self.fraction();
        (p * (1.0 - p) / self.cases as f64).sqrt()
    }

    pub(crate) fn count(outcomes: impl Iterator<Item = bool>) -> Self {
        let mut rate = Rate { hits: 0, cases: 0 };
        for hit in outcomes {
            rate.cases += 1;
            rate.hits += usize::from(hit);
        }
        rate
    }
}

/// A figure of the study in the paper's mode and the calibrated one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeRates {
    pub paper: Rate,
    pub calibrated: Rate,
}

/// Coverage and power of one (sensor, parameter).
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterFigures {
    pub sensor: String,
    pub parameter: Parameter,
    /// The bias the biased trials set.
    pub set_bias: f64,
    /// The 95 % interval covers the set bias, over all trials (with and without bias).
    pub coverage: ModeRates,
    /// Verdict `biased` in the trials without bias.
    pub false_biased: ModeRates,
    /// Verdict `biased` in the biased trials; `None` when the scenario sets no bias here.
    pub power: Option<ModeRates>,
}

impl ParameterFigures {
    /// No trial gave this parameter a result: the sensor does not measure it (method §12).
    #[must_use]
    pub fn never_measured(&self) -> bool {
        self.coverage.paper.cases == 0 && self.coverage.calibrated.cases == 0
    }
}

/// Coverage, power and recovery of one error-model term of one sensor (method §10).
#[derive(Debug, Clone, PartialEq)]
pub struct TermFigures {
    pub sensor: String,
    pub term: Term,
    /// The value the biased trials set (0 in the no-bias trials).
    pub set: f64,
    /// Trials (of all) in which the term was estimated rather than dropped or absent.
    pub estimated: Rate,
    /// The 95 % interval covers the set value, over the trials that estimated it.
    pub coverage: Rate,
    /// `biased` in the no-bias trials.
    pub false_biased: Rate,
    /// `biased` in the biased trials, when the scenario sets this term.
    pub power: Option<Rate>,
    /// Mean estimate over the biased trials, and its standard error.
    pub recovered: Option<(f64, f64)>,
}

/// The figures of one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioFigures {
    pub scenario: Scenario,
    pub seeds: usize,
    /// No-bias trials with at least one `biased` verdict.
    pub false_biased_per_trial: ModeRates,
    /// `biased` verdicts among all (sensor, parameter) tests of the no-bias trials.
    pub false_biased_per_test: ModeRates,
    /// No-bias trials whose reference fit was reported not valid.
    pub fit_invalid: ModeRates,
    pub parameters: Vec<ParameterFigures>,
    /// No-bias trials in which some error-model term of some sensor is `biased`.
    pub error_model_false_per_trial: Rate,
    /// The same for the terms beyond the paper: time bias, range gain, range-rate offset.
    pub extended_false_per_trial: Rate,
    /// Trials without biases, then with the scenario's, on which a plausibility check
    /// warned. A simulated trial has none of the mistakes they look for, except the
    /// time biases `ship-rates` sets and the gross errors `ship-outliers` plants.
    pub implausible_per_trial: (Rate, Rate),
    pub terms: Vec<TermFigures>,
}

/// Why the study could not run.
#[derive(Debug, thiserror::Error)]
pub enum ValidationError {
    #[error("a simulated trial did not load (a simulator bug): {0}")]
    Load(#[from] LoadError),
    #[error("scenario {scenario} seed {seed}: {error}")]
    Analysis {
        scenario: &'static str,
        seed: u64,
        error: AnalysisError,
    },
}

/// Runs `seeds` trials without bias (seeds 1..=N) and `seeds` with the scenario's
/// biases (seeds N+1..=2N); `progress` counts finished trials (out of 2N).
///
/// # Errors
/// A simulated trial that does not load or analyse.
pub fn validate(
    scenario: Scenario,
    seeds: usize,
    settings: &Settings,
    progress: &AtomicUsize,
) -> Result<ScenarioFigures, ValidationError> {
    let truth = simulate_with(scenario, 1, SimulationOptions::default()).truth;
    // Different seeds for the biased trials: with the same noise their intervals would
    // repeat the unbiased trials' exactly, shifted by the bias.
    let run = |biases: bool| -> Result<Vec<TrialOutcome>, ValidationError> {
        let first = if biases { seeds as u64 + 1 } else { 1 };
        (first..first + seeds as u64)
            .into_par_iter()
            .map(|seed| {
                let simulation = simulate_with(
                    scenario,
                    seed,
                    SimulationOptions {
                        biases,
                        ..SimulationOptions::default()
                    },
                );
                let corrected = correct_trial(simulation.load()?);
                let report = analyze(&corrected, settings).map_err(|error| ValidationError::Analysis {
                    scenario: scenario.name(),
                    seed,
                    error,
                })?;
                let models = error_models(&corrected, &report);
                progress.fetch_add(1, Ordering::Relaxed);
                Ok(TrialOutcome {
                    implausible: !plausibility_warnings(&corrected, &report, &models).is_empty(),
                    ..trial_outcome(&report, &models, &simulation.truth)
                })
            })
            .collect()
    };
    let unbiased = run(false)?;
    let biased = run(true)?;
    let any_biased = |t: &TrialOutcome, mode: fn(&PairedOutcome) -> Option<Outcome>| {
        t.outcomes
            .iter()
            .flatten()
            .any(|o| mode(o).is_some_and(|o| o.biased))
    };
    let per_test = |mode: fn(&PairedOutcome) -> Option<Outcome>| {
        Rate::count(
            unbiased
                .iter()
                .flat_map(|t| t.outcomes.iter().flatten())
                .map(|o| mode(o).is_some_and(|o| o.biased)),
        )
    };
    let paper = |o: &PairedOutcome| o.paper;
    let calibrated = |o: &PairedOutcome| o.calibrated;
    // The sensors other than the reference the analysis chose, in truth order.
    let reference = unbiased.first().map(|t| t.reference.clone()).unwrap_or_default();
    let others: Vec<_> = truth.sensors.iter().filter(|s| s.name != reference).collect();
    let both: Vec<TrialOutcome> = unbiased.iter().chain(&biased).cloned().collect();
    let mut parameters = Vec::new();
    for (i, sensor) in others.iter().enumerate() {
        for p in Parameter::ALL {
            let outcomes = |trials: &[TrialOutcome],
                            mode: fn(&PairedOutcome) -> Option<Outcome>,
                            f: fn(Outcome) -> bool| {
                Rate::count(
                    trials
                        .iter()
                        .filter_map(|t| mode(&t.outcomes[i][p as usize]))
                        .map(f),
                )
            };
            let set_bias = sensor.bias[p as usize];
            parameters.push(ParameterFigures {
                sensor: sensor.name.clone(),
                parameter: p,
                set_bias,
                coverage: ModeRates {
                    paper: outcomes(&both, paper, |o| o.covers),
                    calibrated: outcomes(&both, calibrated, |o| o.covers),
                },
                false_biased: ModeRates {
                    paper: outcomes(&unbiased, paper, |o| o.biased),
                    calibrated: outcomes(&unbiased, calibrated, |o| o.biased),
                },
                power: (set_bias != 0.0).then(|| ModeRates {
                    paper: outcomes(&biased, paper, |o| o.biased),
                    calibrated: outcomes(&biased, calibrated, |o| o.biased),
                }),
            });
        }
    }
    let mut terms = Vec::new();
    for (i, sensor) in others.iter().enumerate() {
        for term in Term::ALL {
            let j = term as usize;
            let set = set_value(sensor, term);
            let of = |trials: &[TrialOutcome]| -> Vec<TermOutcome> {
                trials.iter().filter_map(|t| t.terms[i][j]).collect()
            };
            let (none, some) = (of(&unbiased), of(&biased));
            let estimates: Vec<f64> = some.iter().map(|o| o.estimate).collect();
            terms.push(TermFigures {
                sensor: sensor.name.clone(),
                term,
                set,
                estimated: Rate {
                    hits: none.len() + some.len(),
                    cases: 2 * seeds,
                },
                coverage: Rate::count(none.iter().chain(&some).map(|o| o.covers)),
                false_biased: Rate::count(none.iter().map(|o| o.biased)),
                power: (set != 0.0).then(|| Rate::count(some.iter().map(|o| o.biased))),
                recovered: (set != 0.0)
                    .then(|| mean_and_sd(&estimates).map(|(m, sd)| (m, sd / (estimates.len() as f64).sqrt())))
                    .flatten(),
            });
        }
    }
    let extended = [
        Term::TimeBias as usize,
        Term::RangeGain as usize,
        Term::RangeRateOffset as usize,
    ];
    Ok(ScenarioFigures {
        implausible_per_trial: (
            Rate::count(unbiased.iter().map(|t| t.implausible)),
            Rate::count(biased.iter().map(|t| t.implausible)),
        ),
        extended_false_per_trial: Rate::count(unbiased.iter().map(|t| {
            t.terms
                .iter()
                .any(|terms| extended.iter().any(|&j| terms[j].is_some_and(|o| o.biased)))
        })),
        error_model_false_per_trial: Rate::count(
            unbiased
                .iter()
                .map(|t| t.terms.iter().flatten().any(|o| o.is_some_and(|o| o.biased))),
        ),
        terms,
        scenario,
        seeds,
        false_biased_per_trial: ModeRates {
            paper: Rate::count(unbiased.iter().map(|t| any_biased(t, paper))),
            calibrated: Rate::count(unbiased.iter().map(|t| any_biased(t, calibrated))),
        },
        false_biased_per_test: ModeRates {
            paper: per_test(paper),
            calibrated: per_test(calibrated),
        },
        fit_invalid: ModeRates {
            paper: Rate::count(unbiased.iter().map(|t| !t.paper_valid)),
            calibrated: Rate::count(unbiased.iter().map(|t| !t.calibrated_valid)),
        },
        parameters,
    })
}

/// The value a scenario sets for one term of one sensor.
fn set_value(sensor: &SensorTruth, term: Term) -> f64 {
    match term {
        Term::RangeOffset => sensor.bias[0],
        Term::RangeGain => sensor.range_gain_ppm,
        Term::AzimuthOffset => sensor.bias[1],
        Term::ElevationOffset => sensor.bias[2],
        Term::RangeRateOffset => sensor.range_rate_bias_mps,
        Term::TimeBias => sensor.time_bias_s,
    }
}

fn term_outcomes(model: Option<&SensorErrorModel>, sensor: &SensorTruth) -> [Option<TermOutcome>; 6] {
    Term::ALL.map(|term| {
        let estimate = model?.fit.as_ref()?.term(term)?;
        let test = estimate.test?;
        let set = set_value(sensor, term);
        Some(TermOutcome {
            biased: estimate.verdict == Verdict::Biased,
            covers: test.ci95_low <= set && set <= test.ci95_high,
            estimate: estimate.value,
        })
    })
}

fn trial_outcome(report: &Report, models: &[SensorErrorModel], truth: &Truth) -> TrialOutcome {
    let terms = truth
        .sensors
        .iter()
        .filter(|s| s.name != report.reference)
        .map(|sensor| term_outcomes(models.iter().find(|m| m.sensor == sensor.name), sensor))
        .collect();
    let outcomes = truth
        .sensors
        .iter()
        .filter(|s| s.name != report.reference)
        .map(|sensor| {
            Parameter::ALL.map(|p| {
                let set = sensor.bias[p as usize];
                let paper = report.stats(&sensor.name, p).and_then(|stats| {
                    let summary = stats.summary?;
                    Some(Outcome {
                        biased: stats.verdict == Verdict::Biased,
                        covers: summary.ci95_low <= set && set <= summary.ci95_high,
                    })
                });
                let calibrated = report
                    .calibrated
                    .iter()
                    .find(|c| c.sensor == sensor.name)
                    .and_then(|c| {
                        let row = c.param(p);
                        let test = row.test?;
                        Some(Outcome {
                            biased: row.verdict == Verdict::Biased,
                            covers: test.ci95_low <= set && set <= test.ci95_high,
                        })
                    });
                PairedOutcome { paper, calibrated }
            })
        })
        .collect();
    TrialOutcome {
        reference: report.reference.clone(),
        outcomes,
        terms,
        // A truth reference is judged by adequacy in both modes (method §11.3).
        paper_valid: report
            .truth_fit
            .as_ref()
            .map_or(report.validity.valid, |t| t.adequate),
        calibrated_valid: report
            .truth_fit
            .as_ref()
            .map_or(report.calibrated_validity.valid, |t| t.adequate),
        implausible: false,
    }
}
