//! The pure analysis, start to end: corrected trial + settings → report. It chains
//! method §3 (reference and windows), §4–§5 (each window's fit and residuals), §10.9
//! (robust statistics) and §6–§9 (pooled statistics, in [`Report::pool`]).

use std::collections::HashMap;

use rayon::prelude::*;

use crate::checks::coverage_warning;
use crate::error::AnalysisError;
use crate::geometry::CorrectedTrial;
use crate::rangerate::rate_mode;
use crate::report::{AnalysedWindows, Report};
use crate::robust::{ReferenceRule, robust_windows};
use crate::settings::Settings;
use crate::window::{choose_reference, plan_windows};
use crate::window_analysis::{WindowAnalysis, analyze_window};

/// The whole analysis: windows, fits, residuals, pooled statistics, validity.
///
/// # Errors
/// See [`AnalysisError`]: unknown reference or target, bad settings, no usable
/// window, a manual window too small, a fit failure.
pub fn analyze(corrected: &CorrectedTrial, settings: &Settings) -> Result<Report, AnalysisError> {
    reanalyze(corrected, settings, None)
}

/// [`analyze`], reusing the windows of `previous` that are unchanged (same reference,
/// order, target and reference points), so editing one manual window fits only that
/// window; the pooled statistics are always recomputed.
///
/// # Errors
/// As [`analyze`].
pub fn reanalyze(
    corrected: &CorrectedTrial,
    settings: &Settings,
    previous: Option<&Report>,
) -> Result<Report, AnalysisError> {
    analyze_with(corrected, settings, previous, ReferenceRule::Studentized)
}

/// [`analyze`] with the robust statistics' first reference rule, for the validation
/// study's comparison of the two.
///
/// # Errors
/// As [`analyze`].
pub fn analyze_with_rule(
    corrected: &CorrectedTrial,
    settings: &Settings,
    rule: ReferenceRule,
) -> Result<Report, AnalysisError> {
    analyze_with(corrected, settings, None, rule)
}

fn analyze_with(
    corrected: &CorrectedTrial,
    settings: &Settings,
    previous: Option<&Report>,
    rule: ReferenceRule,
) -> Result<Report, AnalysisError> {
    let reference = choose_reference(corrected, settings)?;
    let plan = plan_windows(corrected, &reference, settings)?;
    let (rates, reference_missing_rates) = rate_mode(corrected, &reference, &plan.windows);
    // Robust statistics decide each window's points from all windows: nothing is reused.
    let reusable: HashMap<(&str, usize, usize), &WindowAnalysis> = previous
        .filter(|p| {
            p.reference == reference
                && p.settings.order == settings.order
                && p.rate_mode == rates
                && !settings.robust
                && !p.settings.robust
        })
        .map(|p| {
            p.windows
                .iter()
                .map(|w| ((w.window.target.as_str(), w.window.first, w.window.last), w))
                .collect()
        })
        .unwrap_or_default();
    let windows = plan
        .windows
        .par_iter()
        .map(|w| match reusable.get(&(w.target.as_str(), w.first, w.last)) {
            Some(old) => Ok(WindowAnalysis {
                window: w.clone(),
                ..(*old).clone()
            }),
            None => analyze_window(corrected, &reference, w, settings.order, rates),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (windows, robust) = if settings.robust {
        let (windows, summary) = robust_windows(corrected, &reference, settings.order, rates, windows, rule)?;
        (windows, Some(summary))
    } else {
        (windows, None)
    };
    let report = Report::pool(
        corrected,
        settings,
        AnalysedWindows {
            reference,
            windows,
            skipped: plan.skipped,
            rate_mode: rates,
            reference_missing_rates,
            robust,
        },
    );
    // Other sensors, none of them compared: there is no result, only the reference's fit.
    if corrected.sensors().len() > 1 && report.sensors.len() <= 1 {
        return Err(AnalysisError::NothingCompared {
            why: coverage_warning(&corrected.trial, &report).unwrap_or_default(),
        });
    }
    Ok(report)
}
