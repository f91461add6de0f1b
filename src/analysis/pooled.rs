//! SPEC §6 pooled over windows: each sensor's residuals gathered from every window
//! that covers it, its statistics against the reference's, and whether the reference
//! fit is sound.

use rayon::prelude::*;

use crate::analysis::quantity::{Parameter, RowKind};
use crate::analysis::rangerate::RateMode;
use crate::analysis::residuals::SensorResiduals;
use crate::analysis::stats::{Comparison, ParamStats, param_stats, param_stats_against};
use crate::analysis::window_analysis::WindowAnalysis;

/// SPEC §6 statistics of one sensor, for range, azimuth and elevation.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorStats {
    pub sensor: String,
    pub params: [ParamStats; 3],
    /// SPEC §10.4: present when the sensor has at least one covered range rate.
    pub range_rate: Option<ParamStats>,
}

impl SensorStats {
    #[must_use]
    pub fn param(&self, parameter: Parameter) -> &ParamStats {
        &self.params[parameter as usize]
    }

    /// The parameters with residuals (SPEC §12: the others have no row).
    #[must_use]
    pub fn parameters(&self) -> Vec<Parameter> {
        Parameter::ALL
            .into_iter()
            .filter(|&p| self.param(p).n > 0)
            .collect()
    }

    /// The sensor's results rows in SPEC order: range, azimuth, elevation (those it
    /// has residuals of), then the range rate when it has one (§10.4).
    #[must_use]
    pub fn rows(&self) -> Vec<(RowKind, &ParamStats)> {
        // SPEC §12: a parameter without residuals has no row.
        let mut rows: Vec<(RowKind, &ParamStats)> = Parameter::ALL
            .iter()
            .map(|&p| (RowKind::Position(p), self.param(p)))
            .filter(|(_, stats)| stats.n > 0)
            .collect();
        if let Some(rate) = &self.range_rate {
            rows.push((RowKind::RangeRate, rate));
        }
        rows
    }
}

/// Each named sensor's residuals pooled over `windows`, in the given order; the names
/// no window covers come back separately.
#[must_use]
pub fn pool_by_sensor(windows: &[&WindowAnalysis], sensors: &[&str]) -> (Vec<SensorResiduals>, Vec<String>) {
    let mut pooled = Vec::new();
    let mut uncovered = Vec::new();
    for &sensor in sensors {
        let parts: Vec<&SensorResiduals> = windows.iter().filter_map(|w| w.residuals_of(sensor)).collect();
        if parts.is_empty() {
            uncovered.push(sensor.to_owned());
        } else {
            pooled.push(SensorResiduals::pooled(sensor, parts));
        }
    }
    (pooled, uncovered)
}

/// Statistics for residual sets ordered reference first; the first is the reference.
/// `rates` says how range-rate rows are tested (SPEC §10.4).
#[must_use]
pub fn stats_against_reference(residuals: &[SensorResiduals], rates: RateMode) -> Vec<SensorStats> {
    let Some(reference) = residuals.first() else {
        return Vec::new();
    };
    // One task per (sensor, parameter): the reference's series dominate, so splitting
    // by sensor alone would leave one core with most of the sorting.
    let stats: Vec<ParamStats> = (0..residuals.len() * 3)
        .into_par_iter()
        .map(|task| {
            let (i, p) = (task / 3, Parameter::ALL[task % 3]);
            let reference_values = reference.values(p);
            let against = (i > 0).then_some(&*reference_values);
            param_stats(&residuals[i].values(p), against)
        })
        .collect();
    let reference_rates = reference.range_rates();
    residuals
        .iter()
        .zip(stats.chunks_exact(3))
        .enumerate()
        .map(|(i, (r, chunk))| SensorStats {
            sensor: r.sensor.clone(),
            params: [chunk[0].clone(), chunk[1].clone(), chunk[2].clone()],
            range_rate: range_rate_stats(r, i == 0, &reference_rates, rates),
        })
        .collect()
}

fn range_rate_stats(
    set: &SensorResiduals,
    is_reference: bool,
    reference_rates: &[f64],
    rates: RateMode,
) -> Option<ParamStats> {
    let values = set.range_rates();
    if values.is_empty() {
        return None;
    }
    let against = if is_reference {
        Comparison::Reference
    } else if rates == RateMode::Fitted {
        Comparison::TwoSample(reference_rates)
    } else {
        Comparison::OneSample
    };
    Some(param_stats_against(&values, against))
}

impl WindowAnalysis {
    /// SPEC §6 statistics within this window, against the reference's residuals in it.
    /// Computed on demand: the pooled table does not need them, and they would cost a
    /// full re-analysis a third of its time.
    #[must_use]
    pub fn stats(&self) -> Vec<SensorStats> {
        stats_against_reference(&self.residuals, self.rate_mode)
    }
}

/// Whether the reference fit is sound (SPEC §6), and if not, why.
#[derive(Debug, Clone, PartialEq)]
pub struct FitValidity {
    pub valid: bool,
    /// One line per failed test, e.g. "K-S fails for azimuth: D = 0.12 > 0.08".
    pub failures: Vec<String>,
}

impl FitValidity {
    /// SPEC §6: the reference's residuals pass K-S and chi-square (where applicable)
    /// for range, azimuth and elevation; not valid without reference residuals.
    #[must_use]
    pub fn of_reference(reference: Option<&SensorStats>) -> Self {
        let Some(reference) = reference else {
            return FitValidity {
                valid: false,
                failures: vec!["no reference residuals".into()],
            };
        };
        let mut failures = Vec::new();
        for p in Parameter::ALL {
            let stats = reference.param(p);
            if let Some(ks) = stats.ks.filter(|k| !k.pass) {
                failures.push(format!(
                    "K-S fails for {}: D = {:.4} > {:.4}",
                    p.name(),
                    ks.d,
                    ks.threshold
                ));
            }
            if let Some(chi2) = stats.chi2.filter(|c| !c.pass) {
                failures.push(format!(
                    "chi-square fails for {}: {:.2} >= {:.2} ({} dof)",
                    p.name(),
                    chi2.statistic,
                    chi2.threshold,
                    chi2.dof
                ));
            }
        }
        FitValidity {
            valid: failures.is_empty(),
            failures,
        }
    }
}
