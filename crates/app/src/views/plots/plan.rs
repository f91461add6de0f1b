//! The plan views: the trial around the ship, and on the map from the ownship.

use super::{
    CorrectedTrial, GeographicPlan, Legend, Line, Plot, PlotPoints, Points, SensorColours, UiSettings,
    cartesian_from_polar, palette,
};

/// Points drawn in the plan view, over all series.
pub(super) const PLAN_POINTS: usize = 60_000;

/// The geographic plan: the ship's own track and the measurements, east and north of
/// the first ship position, latitude and longitude on hover.
pub(crate) fn geographic_plan_ui(
    ui: &mut egui::Ui,
    plan: &std::sync::Arc<GeographicPlan>,
    corrected: &CorrectedTrial,
    settings: &UiSettings,
) {
    let filter = settings.target_filter.clone();
    let lookup = std::sync::Arc::clone(plan);
    Plot::new("geo-plan-plot")
        .data_aspect(1.0)
        .legend(Legend::default())
        .x_axis_label("east of the first ship position (m)")
        .y_axis_label("north (m)")
        .label_formatter(move |pos| {
            let p = match pos {
                egui_plot::HoverPosition::NearDataPoint { position, .. }
                | egui_plot::HoverPosition::Elsewhere { position } => position,
            };
            let (latitude, longitude) = lookup.latitude_longitude(p.x, p.y);
            Some(format!(
                "east {:.0} m, north {:.0} m\n{latitude:.6}°, {longitude:.6}°",
                p.x, p.y
            ))
        })
        .show(ui, |plot_ui| {
            let shown: Vec<&(String, String, Vec<[f64; 2]>)> = plan
                .series
                .iter()
                .filter(|(_, target, _)| filter.as_deref().is_none_or(|f| f == target))
                .collect();
            let total: usize = shown.iter().map(|(_, _, p)| p.len()).sum();
            let step = total.div_ceil(PLAN_POINTS).max(1);
            let colours = SensorColours::of(corrected);
            for (sensor, _, points) in shown {
                let thinned: Vec<[f64; 2]> = points.iter().step_by(step).copied().collect();
                plot_ui.points(
                    Points::new(sensor.clone(), PlotPoints::new(thinned))
                        .color(colours.colour(sensor))
                        .radius(1.5),
                );
            }
            plot_ui.line(
                Line::new("ship (GNSS antenna)", plan.ship.clone())
                    .color(palette::FIT)
                    .width(2.0),
            );
        });
}

/// The plan view's points, one set per sensor, built once per trial and target filter.
pub(crate) struct PlanPoints {
    pub(super) trial: std::sync::Weak<CorrectedTrial>,
    pub(super) filter: Option<String>,
    pub(super) per_sensor: Vec<(String, Vec<[f64; 2]>)>,
}

impl PlanPoints {
    fn build(corrected: &std::sync::Arc<CorrectedTrial>, filter: Option<String>) -> Self {
        let series: Vec<&boresight_core::trial::Series> = corrected
            .series()
            .iter()
            .filter(|s| filter.as_deref().is_none_or(|f| f == s.target))
            .collect();
        // A plan view needs the tracks' shapes, not every point: one stride over all
        // series keeps the frame fast however long the trial.
        let total: usize = series.iter().map(|s| s.samples.len()).sum();
        let step = total.div_ceil(PLAN_POINTS).max(1);
        let mut per_sensor: Vec<(String, Vec<[f64; 2]>)> = Vec::new();
        for series in series {
            let thinned = series
                .samples
                .iter()
                .step_by(step)
                .filter(|s| !(s.range_m.is_nan() || s.azimuth_rad.is_nan()))
                .map(|s| {
                    // A 2-D radar's plot: its slant range as the ground range.
                    let elevation = if s.elevation_rad.is_nan() {
                        0.0
                    } else {
                        s.elevation_rad
                    };
                    let q = cartesian_from_polar(s.range_m, s.azimuth_rad, elevation);
                    [q[0] / 1000.0, q[2] / 1000.0]
                });
            // Series come sorted by sensor: one set (and one plot item) per sensor.
            match per_sensor.last_mut() {
                Some((sensor, points)) if *sensor == series.sensor => points.extend(thinned),
                _ => per_sensor.push((series.sensor.clone(), thinned.collect())),
            }
        }
        PlanPoints {
            trial: std::sync::Arc::downgrade(corrected),
            filter,
            per_sensor,
        }
    }

    fn is_for(&self, corrected: &std::sync::Arc<CorrectedTrial>, filter: Option<&str>) -> bool {
        std::ptr::eq(self.trial.as_ptr(), std::sync::Arc::as_ptr(corrected))
            && self.filter.as_deref() == filter
    }
}

/// The corrected tracks from above, east and north around the ship.
pub(crate) fn plan_ui(
    ui: &mut egui::Ui,
    corrected: &std::sync::Arc<CorrectedTrial>,
    settings: &UiSettings,
    cache: &mut Option<PlanPoints>,
) {
    let filter = settings.target_filter.as_deref();
    if !cache.as_ref().is_some_and(|c| c.is_for(corrected, filter)) {
        *cache = Some(PlanPoints::build(corrected, filter.map(str::to_owned)));
    }
    let Some(cached) = cache.as_ref() else {
        return;
    };
    Plot::new("plan-plot")
        .data_aspect(1.0)
        .legend(Legend::default())
        .x_axis_label("east (km)")
        .y_axis_label("north (km)")
        .label_formatter(|pos| match pos {
            egui_plot::HoverPosition::NearDataPoint {
                plot_name, position, ..
            } => Some(format!(
                "{plot_name}\neast {:.3} km\nnorth {:.3} km",
                position.x, position.y
            )),
            egui_plot::HoverPosition::Elsewhere { position } => {
                Some(format!("east {:.2} km, north {:.2} km", position.x, position.y))
            }
        })
        .show(ui, |plot_ui| {
            let colours = SensorColours::of(corrected);
            for (sensor, points) in &cached.per_sensor {
                plot_ui.points(
                    Points::new(sensor.clone(), PlotPoints::new(points.clone()))
                        .color(colours.colour(sensor))
                        .radius(1.5),
                );
            }
            plot_ui.points(
                Points::new("ship", vec![[0.0, 0.0]])
                    .shape(egui_plot::MarkerShape::Diamond)
                    .radius(6.0)
                    .color(palette::FIT),
            );
        });
}
