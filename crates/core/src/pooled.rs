//! method §6 pooled over windows: each sensor's residuals gathered from every window
//! that covers it, its statistics against the reference's, and whether the reference
//! fit is sound.

use rayon::prelude::*;

use crate::quantity::{Parameter, RowKind};
use crate::rangerate::RateMode;
use crate::residuals::SensorResiduals;
use crate::stats::{Against, Moments, ParamStats, param_stats_of_values, param_stats_with_moments};
use crate::window_analysis::WindowAnalysis;

/// method §6 statistics of one sensor, for range, azimuth and elevation.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorStats {
    pub sensor: String,
    pub params: [ParamStats; 3],
    /// method §10.4: present when the sensor has at least one covered range rate.
    pub range_rate: Option<ParamStats>,
}

impl SensorStats {
    #[must_use]
    pub fn param(&self, parameter: Parameter) -> &ParamStats {
        &self.params[parameter as usize]
    }

    /// The parameters with residuals (method §12: the others have no row).
    #[must_use]
    pub fn parameters(&self) -> Vec<Parameter> {
        Parameter::ALL
            .into_iter()
            .filter(|&p| self.param(p).n > 0)
            .collect()
    }

    /// The sensor's results rows in the method's order: range, azimuth, elevation (those it
    /// has residuals of), then the range rate when it has one (§10.4).
    #[must_use]
    pub fn rows(&self) -> Vec<(RowKind, &ParamStats)> {
        // method §12: a parameter without residuals has no row.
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

/// Each named sensor's residual sets in `windows`, in the given order; the names no
/// window covers come back separately.
#[must_use]
pub(crate) fn sets_by_sensor<'a>(
    windows: &[&'a WindowAnalysis],
    sensors: &[&str],
) -> (Vec<SensorSets<'a>>, Vec<String>) {
    let mut covered = Vec::new();
    let mut uncovered = Vec::new();
    for &sensor in sensors {
        let sets: Vec<&SensorResiduals> = windows.iter().filter_map(|w| w.residuals_of(sensor)).collect();
        if sets.is_empty() {
            uncovered.push(sensor.to_owned());
        } else {
            covered.push(SensorSets {
                sensor: sensor.to_owned(),
                sets,
            });
        }
    }
    (covered, uncovered)
}

/// One sensor's residuals as they lie, one set per window: pooled statistics read
/// them in place rather than from a copy of every column.
#[derive(Debug, Clone)]
pub struct SensorSets<'a> {
    pub sensor: String,
    pub sets: Vec<&'a SensorResiduals>,
}

impl SensorSets<'_> {
    /// The measurements over all sets.
    fn measurements(&self) -> usize {
        self.sets.iter().map(|set| set.len()).sum()
    }

    /// The residuals of `parameter` that exist, window after window.
    pub fn values(&self, parameter: Parameter) -> impl Iterator<Item = f64> + Clone + '_ {
        self.sets
            .iter()
            .flat_map(move |set| set.column(parameter).iter().copied())
            .filter(|v| !v.is_nan())
    }

    /// The range-rate residuals that exist, window after window.
    pub fn range_rates(&self) -> impl Iterator<Item = f64> + Clone + '_ {
        self.sets
            .iter()
            .flat_map(|set| set.range_rate_mps.iter().copied())
            .filter(|v| !v.is_nan())
    }
}

/// Statistics for residual sets ordered reference first; the first is the reference.
/// `rates` says how range-rate rows are tested (method §10.4).
#[must_use]
pub(crate) fn stats_against_reference(residuals: &[SensorResiduals], rates: RateMode) -> Vec<SensorStats> {
    let sensors: Vec<SensorSets<'_>> = residuals
        .iter()
        .map(|r| SensorSets {
            sensor: r.sensor.clone(),
            sets: vec![r],
        })
        .collect();
    pooled_stats(&sensors, rates)
}

/// Each sensor's n, mean and standard deviation per parameter, in `sensors`' order:
/// the paper's statistics and the calibrated ones both start from these.
#[must_use]
pub(crate) fn pooled_moments(sensors: &[SensorSets<'_>]) -> Vec<[Option<Moments>; 3]> {
    let moments: Vec<Option<Moments>> = (0..sensors.len() * 3)
        .into_par_iter()
        .map(|task| Moments::of(sensors[task / 3].values(Parameter::ALL[task % 3])))
        .collect();
    moments.chunks_exact(3).map(|m| [m[0], m[1], m[2]]).collect()
}

/// method §6 statistics of each sensor over all its sets, reference first.
#[must_use]
pub(crate) fn pooled_stats(sensors: &[SensorSets<'_>], rates: RateMode) -> Vec<SensorStats> {
    pooled_stats_with(sensors, rates, &pooled_moments(sensors))
}

/// [`pooled_stats`] with the sensors' [`pooled_moments`] already at hand.
#[must_use]
pub(crate) fn pooled_stats_with(
    sensors: &[SensorSets<'_>],
    rates: RateMode,
    moments: &[[Option<Moments>; 3]],
) -> Vec<SensorStats> {
    let Some(reference) = sensors.first() else {
        return Vec::new();
    };
    // One task per (sensor, parameter): the reference's series dominate, so splitting
    // by sensor alone would leave one core with most of the sorting. Each task gathers
    // only its own column.
    let stats: Vec<ParamStats> = (0..sensors.len() * 3)
        .into_par_iter()
        .map(|task| {
            let (i, p) = (task / 3, Parameter::ALL[task % 3]);
            let against = if i == 0 {
                Against::Reference
            } else {
                Against::TwoSample(moments[0][p as usize])
            };
            param_stats_with_moments(
                sensors[i].values(p),
                sensors[i].measurements(),
                moments[i][p as usize],
                against,
            )
        })
        .collect();
    let reference_rates = Moments::of(reference.range_rates());
    sensors
        .iter()
        .zip(stats.chunks_exact(3))
        .enumerate()
        .map(|(i, (sets, chunk))| SensorStats {
            sensor: sets.sensor.clone(),
            params: [chunk[0].clone(), chunk[1].clone(), chunk[2].clone()],
            range_rate: range_rate_stats(sets, i == 0, reference_rates, rates),
        })
        .collect()
}

/// The values into one buffer of at most their sets' length (exactly, unless some
/// are missing): counting them first was a pass of its own.
fn gathered(values: impl Iterator<Item = f64>, at_most: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(at_most);
    out.extend(values);
    out
}

fn range_rate_stats(
    sets: &SensorSets<'_>,
    is_reference: bool,
    reference_rates: Option<Moments>,
    rates: RateMode,
) -> Option<ParamStats> {
    let measured = sets.sets.iter().map(|set| set.range_rate_mps.len()).sum();
    let values = gathered(sets.range_rates(), measured);
    if values.is_empty() {
        return None;
    }
    let against = if is_reference {
        Against::Reference
    } else if rates == RateMode::Fitted {
        Against::TwoSample(reference_rates)
    } else {
        Against::OneSample
    };
    Some(param_stats_of_values(values, against))
}

impl WindowAnalysis {
    /// method §6 statistics within this window, against the reference's residuals in it.
    /// Computed on demand: the pooled table does not need them, and they would cost a
    /// full re-analysis a third of its time.
    #[must_use]
    pub fn stats(&self) -> Vec<SensorStats> {
        stats_against_reference(&self.residuals, self.rate_mode)
    }
}

/// Whether the reference fit is sound (method §6), and if not, why.
#[derive(Debug, Clone, PartialEq)]
pub struct FitValidity {
    pub valid: bool,
    /// One line per failed test, e.g. "K-S fails for azimuth: D = 0.12 > 0.08".
    pub failures: Vec<String>,
}

impl FitValidity {
    /// method §6: the reference's residuals pass K-S and chi-square (where applicable)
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
