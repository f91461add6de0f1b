//! Whether the reference fit can be trusted, said once: the CLI summary, the
//! workbench's banners and the trial report all show these notices and none derives
//! its own. A truth reference is judged by adequacy alone (its residuals are
//! quantisation, so the normality checks mean nothing); any other reference by both
//! methods' fit checks, with the calibrated mode's lack-of-fit warnings.

use crate::analysis::calibrated::AD_CRIT_01;
use crate::analysis::report::{Report, TRUTH_RMS_SHARE};

/// How a notice reads: the fit passes, fails, or something to weigh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitStatus {
    Good,
    Bad,
    Warning,
    Note,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FitNotice {
    pub status: FitStatus,
    pub text: String,
}

impl FitNotice {
    /// The notice as a sentence on its own (a banner): its first letter in capitals.
    #[must_use]
    pub fn sentence(&self) -> String {
        let mut chars = self.text.chars();
        chars
            .next()
            .map_or_else(String::new, |first| first.to_uppercase().chain(chars).collect())
    }
}

fn notice(status: FitStatus, text: String) -> FitNotice {
    FitNotice { status, text }
}

/// The reference fit's notices, in the order they are shown.
#[must_use]
pub fn fit_notices(report: &Report) -> Vec<FitNotice> {
    if let Some(truth_fit) = &report.truth_fit {
        let judged = if truth_fit.adequate {
            notice(
                FitStatus::Good,
                format!(
                    "reference fit (truth): adequate (its residual RMS is at most {TRUTH_RMS_SHARE} x every other sensor's precision, so it adds at most {:.0} % to their variance)",
                    100.0 * TRUTH_RMS_SHARE * TRUTH_RMS_SHARE
                ),
            )
        } else {
            notice(
                FitStatus::Bad,
                format!(
                    "reference fit (truth): inadequate: {}",
                    truth_fit.failures.join("; ")
                ),
            )
        };
        return vec![
            judged,
            notice(
                FitStatus::Note,
                "against a truth reference trust the calibrated verdicts: the paper's pooled t-test mixes the truth's tiny scatter into each sensor's and says \"biased\" too often".to_owned(),
            ),
        ];
    }
    let mut out = vec![
        if report.validity.valid {
            notice(
                FitStatus::Good,
                "reference fit: valid (K-S and chi-square pass for range, azimuth, elevation)".to_owned(),
            )
        } else {
            notice(
                FitStatus::Bad,
                format!(
                    "reference fit: NOT valid: {}; try another order or window length",
                    report.validity.failures.join("; ")
                ),
            )
        },
        if report.calibrated_validity.valid {
            notice(
                FitStatus::Good,
                format!(
                    "reference fit (calibrated): valid (Anderson-Darling passes at the 1 % level, statistic at most {AD_CRIT_01}, for range, azimuth, elevation)"
                ),
            )
        } else {
            notice(
                FitStatus::Bad,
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
            .map(|warning| notice(FitStatus::Warning, warning.clone())),
    );
    out
}

/// Whether no notice says the fit fails: the rule the order sweep marks each order by.
#[must_use]
pub fn fit_holds(report: &Report) -> bool {
    fit_notices(report).iter().all(|n| n.status != FitStatus::Bad)
}
