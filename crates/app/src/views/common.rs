//! What every view shares: axes with readable 1-2-5 ticks, the sensor colours and the
//! focused-sensor picker. The plot views' own shared parts are in `plots/common.rs`.

use egui::Color32;
use egui_plot::{GridInput, GridMark};

use crate::settings::UiSettings;
use boresight_core::{CorrectedTrial, Report};

/// Grid lines at 1-2-5 steps, the labelled ones at least 62 points apart (egui_plot
/// hides x labels closer than 60), so that a narrow plot still gets several readable
/// tick labels: egui_plot's default base-10 steps leave one label, "0", on a histogram
/// a third of the window wide.
#[must_use]
#[allow(clippy::needless_pass_by_value)] // egui_plot's grid spacers take GridInput by value
pub(crate) fn nice_grid(input: GridInput) -> Vec<GridMark> {
    // base_step_size is the data span of egui_plot's smallest grid spacing (8 points).
    let per_point = input.base_step_size / 8.0;
    let labelled = nice_step_at_least(LABEL_SPACING_POINTS * per_point);
    let steps = [labelled / 10.0, labelled / 2.0, labelled];
    let (lo, hi) = input.bounds;
    let mut marks = Vec::new();
    if !(lo.is_finite() && hi.is_finite() && labelled > 0.0) || (hi - lo) / steps[0] > 10_000.0 {
        return marks;
    }
    let first = (lo / steps[0]).ceil() as i64;
    let last = (hi / steps[0]).floor() as i64;
    for k in first..=last {
        let value = k as f64 * steps[0];
        // The largest step this value is a multiple of sets its line's weight.
        let step_size = if k % 10 == 0 {
            labelled
        } else if k % 5 == 0 {
            steps[1]
        } else {
            steps[0]
        };
        marks.push(GridMark { value, step_size });
    }
    marks
}

const LABEL_SPACING_POINTS: f64 = 62.0;

/// A tick label with as many decimals as its step needs (0.05 → 2, 2.5 → 1, 20 → 0):
/// egui_plot's default rounds the step's logarithm and so prints 0.05 steps as
/// "0.0, 0.1, 0.1".
#[must_use]
pub(crate) fn tick_label(mark: GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let decimals = (0..=9)
        .find(|&d| {
            let scaled = mark.step_size * 10f64.powi(d);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(9) as usize;
    // -0.0 would print as "-0".
    let value = if mark.value.abs() < mark.step_size * 1e-9 {
        0.0
    } else {
        mark.value
    };
    format!("{value:.decimals$}")
}

/// The smallest of 1, 2, 5 × 10^k that is at least `minimum`.
fn nice_step_at_least(minimum: f64) -> f64 {
    if !(minimum > 0.0) || !minimum.is_finite() {
        return 0.0;
    }
    let decade = 10f64.powf(minimum.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|step| *step >= minimum)
        .unwrap_or(10.0 * decade)
}

/// The sensors' colours as egui colours: the rule is io's, shared with the report
/// ([`boresight_io::palette::SensorColours`]).
pub(crate) struct SensorColours<'a>(boresight_io::palette::SensorColours<'a>);

impl<'a> SensorColours<'a> {
    #[must_use]
    pub fn of(corrected: &'a CorrectedTrial) -> Self {
        Self::for_names(corrected.trial.sensors())
    }

    /// The colours of these sensor names (all of a trial's, in name order).
    #[must_use]
    pub fn for_names(names: Vec<&'a str>) -> Self {
        SensorColours(boresight_io::palette::SensorColours::for_names(names))
    }

    #[must_use]
    pub fn colour(&self, sensor: &str) -> Color32 {
        let [r, g, b] = self.0.of(sensor);
        Color32::from_rgb(r, g, b)
    }
}

/// Picks the sensor the residual views show.
pub(crate) fn focus_sensor_ui(ui: &mut egui::Ui, report: &Report, settings: &mut UiSettings) -> String {
    let names: Vec<String> = report.sensors.iter().map(|s| s.sensor.clone()).collect();
    let current = settings
        .focus_sensor
        .clone()
        .filter(|s| names.contains(s))
        .or_else(|| names.get(1).or(names.first()).cloned())
        .unwrap_or_default();
    let mut chosen = current.clone();
    egui::ComboBox::from_label("Sensor")
        .selected_text(&chosen)
        .show_ui(ui, |ui| {
            for name in &names {
                ui.selectable_value(&mut chosen, name.clone(), name);
            }
        });
    settings.focus_sensor = Some(chosen.clone());
    chosen
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The labelled marks of a plot `width_points` wide over `bounds`.
    fn labelled(bounds: (f64, f64), width_points: f64) -> Vec<f64> {
        let base_step_size = (bounds.1 - bounds.0) / width_points * 8.0;
        let marks = nice_grid(GridInput {
            bounds,
            base_step_size,
        });
        let largest = marks.iter().map(|m| m.step_size).fold(0.0, f64::max);
        marks
            .into_iter()
            .filter(|m| m.step_size == largest)
            .map(|m| m.value)
            .collect()
    }

    #[test]
    fn narrow_plots_get_several_tick_labels_far_enough_apart_to_show() {
        // The K-S plot (z from -4 to 4) and a range histogram a third of the window wide:
        // egui_plot's base-10 spacer labelled only 0 on both.
        for (bounds, width) in [
            ((-4.2, 4.2), 290.0),
            ((-41.0, 9.0), 290.0),
            ((-0.03, 0.19), 290.0),
        ] {
            let labels = labelled(bounds, width);
            assert!(labels.len() >= 3, "{bounds:?}: {labels:?}");
            let spacing = (labels[1] - labels[0]) / (bounds.1 - bounds.0) * width;
            assert!(spacing >= LABEL_SPACING_POINTS, "{bounds:?}: {spacing}");
        }
        assert_eq!(labelled((-4.0, 4.0), 290.0), vec![-4.0, -2.0, 0.0, 2.0, 4.0]);
    }

    #[test]
    fn nice_steps_are_one_two_or_five_times_a_power_of_ten() {
        assert_eq!(nice_step_at_least(0.7), 1.0);
        assert_eq!(nice_step_at_least(1.3), 2.0);
        assert_eq!(nice_step_at_least(3.0), 5.0);
        assert_eq!(nice_step_at_least(6.0), 10.0);
        assert!((nice_step_at_least(0.023) - 0.05).abs() < 1e-15);
        assert_eq!(nice_step_at_least(0.0), 0.0);
    }

    #[test]
    fn tick_labels_have_the_decimals_their_step_needs() {
        let label = |value: f64, step_size: f64| tick_label(GridMark { value, step_size }, &(0.0..=1.0));
        assert_eq!(label(0.15, 0.05), "0.15");
        assert_eq!(label(0.1, 0.05), "0.10");
        assert_eq!(label(7.5, 2.5), "7.5");
        assert_eq!(label(-40.0, 20.0), "-40");
        assert_eq!(label(-1e-17, 0.2), "0.0");
    }
}
