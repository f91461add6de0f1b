//! The report of one analysis: windows, pooled statistics, fit validity (SPEC §6–§7).

use crate::analysis::analyze::{
    SensorStats, Settings, WindowAnalysis, reference_first, stats_against_reference,
};
use crate::analysis::geometry::CorrectedTrial;
use crate::analysis::residuals::{Parameter, SensorResiduals};
use crate::analysis::stats::ParamStats;
use crate::analysis::window::SkippedWindow;

/// Each named sensor's residuals pooled over `windows`, in the given order; the names
/// no window covers come back separately.
fn pool_by_sensor(windows: &[&WindowAnalysis], sensors: &[&str]) -> (Vec<SensorResiduals>, Vec<String>) {
    let mut pooled = Vec::new();
    let mut uncovered = Vec::new();
    for &sensor in sensors {
        let parts: Vec<&SensorResiduals> = windows
            .iter()
            .flat_map(|w| w.residuals.iter().filter(|r| r.sensor == sensor))
            .collect();
        if parts.is_empty() {
            uncovered.push(sensor.to_owned());
        } else {
            pooled.push(SensorResiduals::pooled(sensor, parts));
        }
    }
    (pooled, uncovered)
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
    /// for range, azimuth and elevation.
    #[must_use]
    pub fn of_reference(reference: &SensorStats) -> Self {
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

/// Everything one analysis produced.
#[derive(Debug, Clone)]
pub struct Report {
    pub reference: String,
    pub settings: Settings,
    pub windows: Vec<WindowAnalysis>,
    pub skipped: Vec<SkippedWindow>,
    /// Pooled over all windows; reference first, then name order; covered sensors only.
    pub sensors: Vec<SensorStats>,
    /// Sensors whose measurements no window covers (no results row).
    pub uncovered: Vec<String>,
    /// Measurements corrected with the nearest attitude sample (outside its span).
    pub outside_attitude: usize,
    pub validity: FitValidity,
}

impl Report {
    /// Pools per-window results into the report (SPEC §6 pooled over all windows).
    #[must_use]
    pub fn from_windows(
        corrected: &CorrectedTrial,
        reference: &str,
        settings: &Settings,
        windows: Vec<WindowAnalysis>,
        skipped: Vec<SkippedWindow>,
    ) -> Self {
        let all_sensors = corrected.trial.sensors();
        let all_windows: Vec<&WindowAnalysis> = windows.iter().collect();
        let (pooled, uncovered) = pool_by_sensor(&all_windows, &reference_first(reference, &all_sensors));
        let sensors = stats_against_reference(&pooled);
        let validity = sensors.first().map_or(
            FitValidity {
                valid: false,
                failures: vec!["no reference residuals".into()],
            },
            FitValidity::of_reference,
        );
        Report {
            reference: reference.to_owned(),
            settings: settings.clone(),
            windows,
            skipped,
            sensors,
            uncovered,
            outside_attitude: corrected.outside_attitude,
            validity,
        }
    }

    /// Statistics pooled per target (like the paper's Tables 1–2), targets in byte order.
    #[must_use]
    pub fn by_target(&self) -> Vec<(String, Vec<SensorStats>)> {
        // Every sensor covered for a target is among the pooled sensors, in their order.
        let names: Vec<&str> = self.sensors.iter().map(|s| s.sensor.as_str()).collect();
        let mut targets: Vec<&str> = self.windows.iter().map(|w| w.window.target.as_str()).collect();
        targets.dedup(); // windows are ordered by target
        targets
            .into_iter()
            .map(|target| {
                let windows: Vec<&WindowAnalysis> = self
                    .windows
                    .iter()
                    .filter(|w| w.window.target == target)
                    .collect();
                let (pooled, _) = pool_by_sensor(&windows, &names);
                (target.to_owned(), stats_against_reference(&pooled))
            })
            .collect()
    }

    /// The pooled statistics of one sensor and parameter.
    #[must_use]
    pub fn stats(&self, sensor: &str, parameter: Parameter) -> Option<&ParamStats> {
        self.sensors
            .iter()
            .find(|s| s.sensor == sensor)
            .map(|s| s.param(parameter))
    }
}
