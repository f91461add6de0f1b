//! The outlier study of `boresight validate --outliers`: seeded `ship-outliers` trials
//! (gross errors planted in every sensor, the reference too, two of them on window end
//! points), analysed with robust statistics under one reference rule. Per rule: how
//! many planted errors are excluded (recall; in the reference; on window end points),
//! how many clean measurements are excluded, how many windows are dropped, how many
//! trials exclude exactly the planted set, and how often the 95 % intervals cover the
//! set bias.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::simulate::{Scenario, simulate};
use crate::validate::{ModeRates, Rate, ValidationError};
use boresight_core::Parameter;
use boresight_core::analyze::analyze_with_rule;
use boresight_core::geometry::correct_trial;
use boresight_core::robust::ReferenceRule;
use boresight_core::settings::Settings;

/// The figures of one reference rule.
#[derive(Debug, Clone, PartialEq)]
pub struct OutlierFigures {
    pub rule: ReferenceRule,
    pub trials: usize,
    /// The reference the analyses used.
    pub reference: String,
    /// Planted errors in a used window that were excluded, out of those.
    pub recall: Rate,
    /// Planted errors in the reference that were excluded, out of those.
    pub reference_recall: Rate,
    /// Planted errors on a window's first or last reference point that were excluded,
    /// out of those: where the fit leans hardest towards an error.
    pub end_point_recall: Rate,
    /// Windows dropped for keeping fewer than L + 2 points, over every trial.
    pub dropped_windows: usize,
    /// Clean covered measurements excluded, out of every clean covered one.
    pub false_exclusions: Rate,
    /// Trials whose excluded measurements are exactly the planted ones covered.
    pub exact: Rate,
    /// 95 % intervals (every sensor but the reference, every parameter) that cover
    /// the set bias relative to the reference's.
    pub coverage: ModeRates,
}

/// Runs `seeds` trials (seeds 1..=N) under `rule`; `progress` counts finished trials.
///
/// # Errors
/// A simulated trial that does not load or analyse.
pub fn outlier_study(
    seeds: usize,
    settings: &Settings,
    rule: ReferenceRule,
    progress: &AtomicUsize,
) -> Result<OutlierFigures, ValidationError> {
    struct Trial {
        reference: String,
        planted: Vec<bool>,
        reference_planted: Vec<bool>,
        end_points: Vec<bool>,
        dropped: usize,
        clean: (usize, usize),
        exact: bool,
        paper: Vec<bool>,
        calibrated: Vec<bool>,
    }
    let settings = Settings {
        robust: true,
        ..settings.clone()
    };
    let trials: Vec<Trial> = (1..=seeds as u64)
        .into_par_iter()
        .map(|seed| {
            let simulation = simulate(Scenario::ShipOutliers, seed);
            let corrected = correct_trial(simulation.load()?);
            let report = analyze_with_rule(&corrected, &settings, rule).map_err(|error| {
                ValidationError::Analysis {
                    scenario: Scenario::ShipOutliers.name(),
                    seed,
                    error,
                }
            })?;
            let summary = report.robust.clone().unwrap_or_default();
            let in_a_window = |target: &str, t: f64| {
                report
                    .windows
                    .iter()
                    .any(|w| w.window.target == target && w.window.t_start <= t && t <= w.window.t_end)
            };
            let on_a_window_end = |target: &str, t: f64| {
                report
                    .windows
                    .iter()
                    .any(|w| w.window.target == target && (w.window.t_start == t || w.window.t_end == t))
            };
            let planted: Vec<_> = simulation
                .truth
                .gross_errors
                .iter()
                .filter(|g| in_a_window(&g.target, g.time_s))
                .collect();
            let excluded = |sensor: &str, target: &str, t: f64| {
                summary
                    .exclusions
                    .iter()
                    .any(|e| e.sensor == sensor && e.target == target && e.time_s == t)
            };
            let is_planted = |sensor: &str, target: &str, t: f64| {
                planted
                    .iter()
                    .any(|g| g.sensor == sensor && g.target == target && g.time_s == t)
            };
            let clean_excluded = summary
                .exclusions
                .iter()
                .filter(|e| !is_planted(&e.sensor, &e.target, e.time_s))
                .count();
            let covered: usize = report
                .windows
                .iter()
                .map(|w| {
                    w.residuals
                        .iter()
                        .chain(&w.excluded)
                        .map(boresight_core::residuals::SensorResiduals::len)
                        .sum::<usize>()
                })
                .sum();
            let truth = &simulation.truth.sensors;
            let reference_bias = truth
                .iter()
                .find(|s| s.name == report.reference)
                .map_or([0.0; 3], |s| s.bias);
            let (mut paper, mut calibrated) = (Vec::new(), Vec::new());
            for sensor in truth.iter().filter(|s| s.name != report.reference) {
                for p in Parameter::ALL {
                    let set = sensor.bias[p as usize] - reference_bias[p as usize];
                    if let Some(summary) = report.stats(&sensor.name, p).and_then(|s| s.summary) {
                        paper.push(summary.ci95_low <= set && set <= summary.ci95_high);
                    }
                    if let Some(test) = report
                        .calibrated
                        .iter()
                        .find(|c| c.sensor == sensor.name)
                        .and_then(|c| c.param(p).test)
                    {
                        calibrated.push(test.ci95_low <= set && set <= test.ci95_high);
                    }
                }
            }
            progress.fetch_add(1, Ordering::Relaxed);
            Ok(Trial {
                planted: planted
                    .iter()
                    .map(|g| excluded(&g.sensor, &g.target, g.time_s))
                    .collect(),
                reference_planted: planted
                    .iter()
                    .filter(|g| g.sensor == report.reference)
                    .map(|g| excluded(&g.sensor, &g.target, g.time_s))
                    .collect(),
                end_points: planted
                    .iter()
                    .filter(|g| g.sensor == report.reference && on_a_window_end(&g.target, g.time_s))
                    .map(|g| excluded(&g.sensor, &g.target, g.time_s))
                    .collect(),
                dropped: summary.dropped_windows.len(),
                clean: (clean_excluded, covered - planted.len()),
                exact: clean_excluded == 0
                    && planted.iter().all(|g| excluded(&g.sensor, &g.target, g.time_s)),
                reference: report.reference.clone(),
                paper,
                calibrated,
            })
        })
        .collect::<Result<_, ValidationError>>()?;
    let (clean_hits, clean_cases) = trials
        .iter()
        .fold((0, 0), |(h, c), t| (h + t.clean.0, c + t.clean.1));
    Ok(OutlierFigures {
        rule,
        trials: trials.len(),
        reference: trials.first().map(|t| t.reference.clone()).unwrap_or_default(),
        recall: Rate::count(trials.iter().flat_map(|t| t.planted.iter().copied())),
        reference_recall: Rate::count(trials.iter().flat_map(|t| t.reference_planted.iter().copied())),
        end_point_recall: Rate::count(trials.iter().flat_map(|t| t.end_points.iter().copied())),
        dropped_windows: trials.iter().map(|t| t.dropped).sum(),
        false_exclusions: Rate {
            hits: clean_hits,
            cases: clean_cases,
        },
        exact: Rate::count(trials.iter().map(|t| t.exact)),
        coverage: ModeRates {
            paper: Rate::count(trials.iter().flat_map(|t| t.paper.iter().copied())),
            calibrated: Rate::count(trials.iter().flat_map(|t| t.calibrated.iter().copied())),
        },
    })
}
