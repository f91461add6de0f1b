//! What the plot views share: their parameter and axis labels, hover texts, the points
//! robust statistics left out, and the view cache that gathers a view's points off the UI
//! thread. What every view shares (ticks, sensor colours) is in `views/common.rs`.

pub(super) use egui_plot::{
    Bar, BarChart, HLine, Legend, Line, Plot, PlotPoint, PlotPoints, Points, Polygon, Text, VLine,
};

pub(super) use crate::decimate::Decimated;
pub(super) use crate::density;
pub(super) use crate::job::{INLINE_MEASUREMENTS, Job, drop_off_thread};
pub(super) use crate::palette;
pub(super) use crate::settings::{AngleUnit, UiSettings};
pub(super) use crate::window_pick;
pub(super) use boresight_core::geodesy::GeographicPlan;
pub(super) use boresight_core::geometry::{cartesian_from_polar, wrap_to_tau};
pub(super) use boresight_core::report::WindowBias;
pub(super) use boresight_core::residuals::SensorResiduals;
pub(super) use boresight_core::stats::distributions::normal_cdf;
pub(super) use boresight_core::stats::{Histogram, ks_gap, ks_test, normalised_sorted, summarize};
pub(super) use boresight_core::window_analysis::WindowAnalysis;
pub(super) use boresight_core::{CorrectedTrial, Parameter, Report};

pub(super) fn parameter_of(index: usize) -> Parameter {
    Parameter::ALL[index.min(2)]
}

/// A measured or fitted value as plotted: m, or angles in the chosen unit.
pub(super) fn shown(p: Parameter, value_si: f64, unit: AngleUnit) -> f64 {
    match p {
        Parameter::Range => value_si,
        Parameter::Azimuth | Parameter::Elevation => unit.from_degrees(value_si.to_degrees()),
    }
}

pub(super) fn axis_label(p: Parameter, unit: AngleUnit) -> String {
    match p {
        Parameter::Range => "range (m)".into(),
        Parameter::Azimuth => format!("azimuth ({})", unit.label()),
        Parameter::Elevation => format!("elevation ({})", unit.label()),
    }
}

/// The x span and pixel columns to decimate to: the plot's bounds, or the points'
/// extent before the plot has bounds.
pub(super) fn view_of(plot_ui: &egui_plot::PlotUi<'_>, points: &[[f64; 2]]) -> (f64, f64, usize) {
    let bounds = plot_ui.plot_bounds();
    let columns = plot_ui.response().rect.width().max(1.0) as usize;
    let (lo, hi) = (bounds.min()[0], bounds.max()[0]);
    if lo.is_finite() && hi.is_finite() && hi > lo {
        (lo, hi, columns)
    } else {
        (
            points.first().map_or(0.0, |p| p[0]),
            points.last().map_or(1.0, |p| p[0]),
            columns,
        )
    }
}

pub(super) fn track_value(p: Parameter, s: &boresight_core::trial::Sample, unit: AngleUnit) -> f64 {
    match p {
        Parameter::Range => s.range_m,
        Parameter::Azimuth => shown(p, wrap_to_tau(s.azimuth_rad), unit),
        Parameter::Elevation => shown(p, s.elevation_rad, unit),
    }
}

/// The target of the measurement of `sensor` at (t, y), for the hover label.
pub(super) fn target_at(
    corrected: &CorrectedTrial,
    sensor: &str,
    t: f64,
    y: f64,
    p: Parameter,
    unit: AngleUnit,
) -> Option<String> {
    corrected
        .series()
        .iter()
        .filter(|s| s.sensor == sensor)
        .filter_map(|s| {
            let i = s.samples.partition_point(|m| m.time_s < t);
            let m = s.samples.get(i).filter(|m| m.time_s == t)?;
            Some(((track_value(p, m, unit) - y).abs(), s.target.clone()))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, target)| target)
}

/// Excluded measurements where a view draws them, each with why it was excluded.
pub(super) type ExcludedPoints = Vec<([f64; 2], String)>;

/// The legend entry of the measurements robust statistics excluded.
pub(super) const EXCLUDED_POINTS: &str = "excluded (outliers)";

/// Why an excluded measurement was excluded: its score and the parameter that gave it.
pub(super) fn exclusion_text(e: &boresight_core::robust::Exclusion) -> String {
    format!(
        "excluded: {} {}, window {}, t = {:.3} s\nscore {:.2} in {} (above 1: more than 5 x 1.4826 x MAD from the median)",
        e.sensor, e.target, e.window, e.time_s, e.score, e.parameter
    )
}

/// The reason of the excluded point nearest (t, y) among `points`.
pub(super) fn why_excluded(points: &[([f64; 2], String)], t: f64, y: f64) -> String {
    points
        .iter()
        .min_by(|a, b| {
            let d = |p: &[f64; 2]| ((p[0] - t).abs(), (p[1] - y).abs());
            d(&a.0).partial_cmp(&d(&b.0)).unwrap_or(std::cmp::Ordering::Equal)
        })
        .map_or_else(String::new, |(_, why)| why.clone())
}

/// The measurements robust statistics excluded, where the track view draws them, with
/// why each was excluded (the shown target only, when one is chosen).
pub(super) fn excluded_track_points(
    corrected: &CorrectedTrial,
    report: Option<&Report>,
    settings: &UiSettings,
    p: Parameter,
    unit: AngleUnit,
) -> ExcludedPoints {
    let Some(robust) = report.and_then(|r| r.robust.as_ref()) else {
        return Vec::new();
    };
    robust
        .exclusions
        .iter()
        .filter(|e| settings.target_filter.as_deref().is_none_or(|t| t == e.target))
        .filter_map(|e| {
            let series = corrected.series_of(&e.sensor, &e.target)?;
            let i = series.samples.partition_point(|m| m.time_s < e.time_s);
            let m = series.samples.get(i).filter(|m| m.time_s == e.time_s)?;
            let y = track_value(p, m, unit);
            (!y.is_nan()).then(|| ([e.time_s, y], exclusion_text(e)))
        })
        .collect()
}

/// The settings the residual and histogram views are built for: sensor, target
/// filter, angle unit.
pub(crate) type ViewKey = (String, Option<String>, AngleUnit);

/// What a report view shows, built once per report and view settings, and its
/// build for a new report or setting while it runs: pooling, sorting and each
/// window's interval take a tenth of a second at a million rows and seconds at ten
/// million, which the UI thread must not wait for.
pub(crate) struct ViewCache<K, T> {
    /// The report the data is for (held weakly: its address is not reused while this
    /// lives), the view settings, the data.
    shown: Option<(std::sync::Weak<Report>, K, T)>,
    building: Option<Job<(usize, K), T>>,
    /// Reports with at most this many residuals are built inline, within the frame.
    inline_up_to: usize,
}

impl<K, T> Default for ViewCache<K, T> {
    fn default() -> Self {
        ViewCache {
            shown: None,
            building: None,
            inline_up_to: INLINE_MEASUREMENTS,
        }
    }
}

impl<K: PartialEq + Clone + Send + 'static, T: Send + 'static> ViewCache<K, T> {
    /// True while data for a new report or setting is built on a thread.
    #[must_use]
    pub fn is_building(&self) -> bool {
        self.building.as_ref().is_some_and(Job::is_running)
    }

    /// The data for `report` and `key` once built by `build`; starts the build when it
    /// is not under way, inline for a small report.
    pub(super) fn get(
        &mut self,
        ctx: &egui::Context,
        report: &std::sync::Arc<Report>,
        key: &K,
        build: fn(&std::sync::Arc<Report>, &K) -> T,
    ) -> Option<&mut T> {
        let is_current = |shown: &(std::sync::Weak<Report>, K, T)| {
            std::ptr::eq(shown.0.as_ptr(), std::sync::Arc::as_ptr(report)) && shown.1 == *key
        };
        if !self.shown.as_ref().is_some_and(is_current) {
            let job_key = (std::sync::Arc::as_ptr(report) as usize, key.clone());
            if !self.building.as_ref().is_some_and(|job| job.is_for(&job_key)) {
                let residuals: usize = report
                    .windows
                    .iter()
                    .flat_map(|w| &w.residuals)
                    .map(SensorResiduals::len)
                    .sum();
                // Not shown while the build runs: its memory goes back at once.
                if let Some(old) = self.shown.take() {
                    drop_off_thread(old);
                }
                let job_report = std::sync::Arc::clone(report);
                let view_key = key.clone();
                self.building = Some(Job::start(
                    job_key,
                    residuals <= self.inline_up_to,
                    Some(ctx),
                    move || build(&job_report, &view_key),
                ));
            }
            if let Some(((_, built_key), Some(data))) = Job::take_ended(&mut self.building) {
                self.shown = Some((std::sync::Arc::downgrade(report), built_key, data));
            }
        }
        self.shown
            .as_mut()
            .filter(|shown| is_current(shown))
            .map(|(_, _, data)| data)
    }
}

/// A spinner in place of a view whose data is being gathered.
pub(super) fn gathering_ui(ui: &mut egui::Ui, what: &str) {
    ui.horizontal(|ui| {
        ui.spinner();
        ui.label(format!("gathering the {what}…"));
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::views::plots::ResidualPoints;

    #[test]
    fn a_large_reports_view_data_is_built_off_the_ui_thread_and_then_shown() {
        use boresight_sim::simulate::{Scenario, simulate};
        let corrected = boresight_core::correct_trial(simulate(Scenario::ShipTrial, 1).load().unwrap());
        let report = std::sync::Arc::new(
            boresight_core::analyze(&corrected, &boresight_core::Settings::default()).unwrap(),
        );
        let ctx = egui::Context::default();
        let key: ViewKey = ("eo".to_owned(), None, AngleUnit::Degrees);
        // Every report counts as large here, so the build goes to a thread.
        let mut cache: ViewCache<ViewKey, ResidualPoints> = ViewCache {
            inline_up_to: 0,
            ..ViewCache::default()
        };
        let wait_for = |cache: &mut ViewCache<ViewKey, ResidualPoints>, key: &ViewKey| {
            assert!(
                cache.get(&ctx, &report, key, ResidualPoints::build).is_none(),
                "not waited for"
            );
            assert!(cache.is_building());
            for _ in 0..2000 {
                if let Some(points) = cache.get(&ctx, &report, key, ResidualPoints::build) {
                    return points.per_parameter.clone();
                }
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
            panic!("not built within 10 s");
        };
        let shown = wait_for(&mut cache, &key);
        assert!(!cache.is_building());
        assert_eq!(shown, ResidualPoints::build(&report, &key).per_parameter);
        // Another sensor starts another build, and eo's points are not shown for it.
        let other: ViewKey = ("srch".to_owned(), None, AngleUnit::Degrees);
        let other_shown = wait_for(&mut cache, &other);
        assert_eq!(other_shown, ResidualPoints::build(&report, &other).per_parameter);
        assert_ne!(other_shown, shown);
    }

    #[test]
    fn hovering_an_excluded_point_names_its_score_and_parameter() {
        let exclusion = |t: f64, score: f64, parameter| boresight_core::robust::Exclusion {
            sensor: "eo".into(),
            target: "T1".into(),
            window: 3,
            time_s: t,
            score,
            parameter,
        };
        let points: ExcludedPoints = vec![
            ([10.0, 5.0], exclusion_text(&exclusion(10.0, 4.25, "range"))),
            ([11.0, -3.0], exclusion_text(&exclusion(11.0, 1.5, "azimuth"))),
        ];
        let why = why_excluded(&points, 10.9, -2.0);
        assert!(
            why.contains("score 1.50 in azimuth") && why.contains("t = 11.000 s"),
            "{why}"
        );
        assert!(why_excluded(&points, 9.0, 5.0).contains("score 4.25 in range"));
    }
}
