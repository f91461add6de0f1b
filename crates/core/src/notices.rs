//! Everything the user must be told about a result, said once: the CLI summary, the
//! workbench's banners and the trial report all render [`notices`] and none derives its
//! own. Input that does not fit together, load and check warnings, skipped windows,
//! whether the reference fit holds, and the method's notes, each with its severity.
//!
//! Whether the fit holds is one rule (`fit_notices`): a truth reference is judged by
//! adequacy alone (its residuals are quantisation, so the normality checks mean
//! nothing); any other reference by both methods' fit checks, with the calibrated
//! mode's lack-of-fit warnings.

use crate::acceptance::Limits;
use crate::calibrated::AD_CRIT_01;
use crate::checks::{TrialWarning, coverage_warning, trial_warnings};
use crate::error_model::SensorErrorModel;
use crate::geometry::CorrectedTrial;
use crate::left_out::{LeftOut, left_out};
use crate::plausibility::{implausible_results, near_zenith, near_zenith_text};
use crate::report::{Report, TRUTH_RMS_SHARE};

/// How a notice reads: the fit passes, fails, a warning to weigh, or a note.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Good,
    Bad,
    Warning,
    Note,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Notice {
    pub severity: Severity,
    pub text: String,
    /// The sensor it is about, when it is one sensor's (shown beside its verdicts too).
    pub sensor: Option<String>,
}

impl Notice {
    /// The notice as a sentence on its own (a banner): its first letter in capitals.
    #[must_use]
    pub fn sentence(&self) -> String {
        let mut chars = self.text.chars();
        chars
            .next()
            .map_or_else(String::new, |first| first.to_uppercase().chain(chars).collect())
    }
}

fn notice(severity: Severity, text: String) -> Notice {
    Notice {
        severity,
        text,
        sensor: None,
    }
}

/// How many skipped windows a notice names before it counts the rest.
const SKIPPED_NAMED: usize = 5;

/// The reference fit's notices, in the order they are shown.
#[must_use]
pub(crate) fn fit_notices(report: &Report) -> Vec<Notice> {
    if let Some(truth_fit) = &report.truth_fit {
        let judged = if truth_fit.adequate {
            notice(
                Severity::Good,
                format!(
                    "reference fit (truth): adequate (its residual RMS is at most {TRUTH_RMS_SHARE} x every other sensor's precision, so it adds at most {:.0} % to their variance)",
                    100.0 * TRUTH_RMS_SHARE * TRUTH_RMS_SHARE
                ),
            )
        } else {
            notice(
                Severity::Bad,
                format!(
                    "reference fit (truth): inadequate: {}",
                    truth_fit.failures.join("; ")
                ),
            )
        };
        return vec![
            judged,
            notice(
                Severity::Note,
                "against a truth reference trust the calibrated verdicts: the paper's pooled t-test mixes the truth's tiny scatter into each sensor's and says \"biased\" too often".to_owned(),
            ),
        ];
    }
    let mut out = vec![
        if report.validity.valid {
            notice(
                Severity::Good,
                "reference fit: valid (K-S and chi-square pass for range, azimuth, elevation)".to_owned(),
            )
        } else {
            notice(
                Severity::Bad,
                format!(
                    "reference fit: NOT valid: {}; try another order or window length",
                    report.validity.failures.join("; ")
                ),
            )
        },
        if report.calibrated_validity.valid {
            notice(
                Severity::Good,
                format!(
                    "reference fit (calibrated): valid (Anderson-Darling passes at the 1 % level, statistic at most {AD_CRIT_01}, for range, azimuth, elevation)"
                ),
            )
        } else {
            notice(
                Severity::Bad,
                format!(
                    "reference fit (calibrated): NOT valid: {}",
                    report.calibrated_validity.failures.join("; ")
                ),
            )
        },
    ];
    out.extend(
        report
            .calibrated_validity
            .lack_of_fit
            .iter()
            .map(|warning| notice(Severity::Warning, warning.clone())),
    );
    out
}

/// Whether no notice says the fit fails: the rule the order sweep marks each order by.
#[must_use]
pub fn fit_holds(report: &Report) -> bool {
    fit_notices(report).iter().all(|n| n.severity != Severity::Bad)
}

/// Every notice of `report` on `corrected`, in the order they are shown: the trial's
/// own ([`trial_notices`]), then the result's ([`result_notices`]).
#[must_use]
pub fn notices(
    corrected: &CorrectedTrial,
    report: &Report,
    limits: Option<&Limits>,
    models: Option<&[SensorErrorModel]>,
) -> Vec<Notice> {
    let mut out = trial_notices(corrected);
    out.extend(result_notices(corrected, report, limits, models));
    out
}

/// What a loaded trial says whatever is analysed on it: inputs that do not fit
/// together, load and check warnings, ASTERIX counts and partial sensors. The workbench
/// finds these once per load (the merged-track check reads every row).
#[must_use]
pub fn trial_notices(corrected: &CorrectedTrial) -> Vec<Notice> {
    trial_notices_with(corrected, &trial_warnings(corrected))
}

/// [`trial_notices`] with the trial's warnings already found.
#[must_use]
pub fn trial_notices_with(corrected: &CorrectedTrial, warnings: &[TrialWarning]) -> Vec<Notice> {
    let trial = &corrected.trial;
    let mut out: Vec<Notice> = warnings
        .iter()
        // Mismatched inputs are a warning once allowed (the CLI refuses them otherwise;
        // the workbench also shows them in red above every view).
        .map(|warning| notice(Severity::Warning, warning.to_string()))
        .collect();
    out.extend(
        trial
            .asterix
            .iter()
            .map(|counts| notice(Severity::Note, counts.to_string())),
    );
    out.extend(
        trial
            .coverage_lines()
            .into_iter()
            .map(|line| notice(Severity::Note, format!("partial sensor {line}"))),
    );
    out
}

/// What one analysis adds: implausible results (the time-bias checks only with the
/// sensors' error `models`), uncovered sensors, skipped windows, the reference fit, the
/// method's notes, and limits for sensors the trial lacks.
#[must_use]
pub fn result_notices(
    corrected: &CorrectedTrial,
    report: &Report,
    limits: Option<&Limits>,
    models: Option<&[SensorErrorModel]>,
) -> Vec<Notice> {
    let trial = &corrected.trial;
    let truth = trial.truth_sensors.contains(&report.reference);
    let mut out: Vec<Notice> = implausible_results(report, models.unwrap_or_default(), truth)
        .into_iter()
        .map(|implausible| Notice {
            severity: Severity::Warning,
            text: implausible.to_string(),
            sensor: implausible.sensor().map(str::to_owned),
        })
        .collect();
    out.extend(near_zenith_text(&near_zenith(corrected, report)).map(|text| notice(Severity::Warning, text)));
    out.extend(coverage_warning(trial, report).map(|text| notice(Severity::Warning, text)));
    out.extend(skipped_notice(report));
    out.extend(left_out_notice(&left_out(corrected, report)));
    out.extend(fit_notices(report));
    out.extend(
        [report.range_rate_note(), report.robust_note()]
            .into_iter()
            .flatten()
            .map(|text| notice(Severity::Note, text)),
    );
    if let Some(limits) = limits {
        let missing = limits.sensors_not_in(&trial.sensors());
        if !missing.is_empty() {
            out.push(notice(
                Severity::Warning,
                format!(
                    "{} has limits for sensors not in the trial: {}",
                    limits.file,
                    missing.join(", ")
                ),
            ));
        }
    }
    out
}

/// The measurements no window covers, one clause per sensor, by why: one line
/// however many sensors lose some.
fn left_out_notice(counts: &[LeftOut]) -> Option<Notice> {
    if counts.is_empty() {
        return None;
    }
    let sensors: Vec<String> = counts
        .iter()
        .map(|count| {
            let reasons: Vec<String> = [
                (count.between_windows, "between consecutive windows"),
                (count.in_skipped, "in skipped windows"),
                (
                    count.outside_reference,
                    "outside the reference's windows of their target",
                ),
            ]
            .into_iter()
            .filter(|(n, _)| *n > 0)
            .map(|(n, why)| format!("{n} {why}"))
            .collect();
            format!(
                "`{}` {} of {} ({:.1} %: {})",
                count.sensor,
                count.total(),
                count.measurements,
                100.0 * count.total() as f64 / count.measurements.max(1) as f64,
                reasons.join(", ")
            )
        })
        .collect();
    Some(notice(
        Severity::Note,
        format!(
            "measurements in no window (a window covers its first to its last reference point): {}",
            sensors.join("; ")
        ),
    ))
}

/// The windows left out of the analysis, the first few by name.
fn skipped_notice(report: &Report) -> Option<Notice> {
    let skipped = &report.skipped;
    if skipped.is_empty() {
        return None;
    }
    let named: Vec<String> = skipped
        .iter()
        .take(SKIPPED_NAMED)
        .map(|s| {
            format!(
                "target `{}` {:.3}–{:.3} s ({} points): {}",
                s.target, s.t_start, s.t_end, s.points, s.reason
            )
        })
        .collect();
    let rest = skipped.len().saturating_sub(SKIPPED_NAMED);
    let more = if rest > 0 {
        format!("; and {rest} more (the report's settings list every one)")
    } else {
        String::new()
    };
    Some(notice(
        Severity::Warning,
        format!(
            "{} window{} skipped: {}{more}",
            skipped.len(),
            if skipped.len() == 1 { "" } else { "s" },
            named.join("; ")
        ),
    ))
}

impl Severity {
    /// What a line of plain text starts with (the CLI summary): passes and failures
    /// speak for themselves.
    #[must_use]
    pub fn prefix(self) -> &'static str {
        match self {
            Severity::Good | Severity::Bad => "",
            Severity::Warning => "warning: ",
            Severity::Note => "note: ",
        }
    }
}
