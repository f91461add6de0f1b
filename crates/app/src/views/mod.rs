//! The central views, one module each, and the dispatch that draws the one chosen.
//!
//! A view draws what the analysis returns and computes no statistic. It may change the
//! settings it shows (the focused sensor, a parameter, the order picked in the sweep):
//! they are the view's own state, kept in `UiSettings`. Anything else it asks for (a
//! dialog, a copy, a save) it pushes as an [`Action`] for the workbench to carry out
//! after the frame.

mod common;
pub mod error_model;
pub mod import;
pub mod plots;
pub mod results;
pub mod sweep;

use std::sync::Arc;

use crate::action::Action;
use crate::controls::NO_MANUAL_WINDOW_YET;
use crate::palette;
use crate::settings::{PlanView, View};
use crate::workbench::Workbench;
use boresight_core::{CorrectedTrial, Report};

/// What the views keep between frames: the points each gathered for the report shown
/// (rebuilt off the UI thread when the report changes), and where plots were drawn.
#[derive(Default)]
pub struct ViewCaches {
    pub(crate) track_points: plots::TrackCache,
    pub(crate) residual_points: plots::ViewCache<plots::ViewKey, plots::ResidualPoints>,
    pub(crate) histogram_data: plots::ViewCache<plots::ViewKey, plots::HistogramData>,
    pub(crate) ks_data: plots::ViewCache<(String, Option<String>), plots::KsData>,
    pub(crate) plan_points: Option<plots::PlanPoints>,
    /// Where the track plot was last drawn: screen points to (time, value).
    pub track_transform: Option<egui_plot::PlotTransform>,
    /// Where the current view was drawn, for plot screenshots (points).
    pub(crate) view_rect: Option<egui::Rect>,
}

impl ViewCaches {
    /// Whether `view`'s points are still being gathered (it shows a spinner meanwhile).
    pub(crate) fn preparing(&self, view: View) -> bool {
        match view {
            View::Residuals => self.residual_points.is_building(),
            View::Histograms => self.histogram_data.is_building(),
            View::KsTest => self.ks_data.is_building(),
            View::Tracks => self.track_points.is_building(),
            _ => false,
        }
    }
}

impl Workbench {
    /// Draws the view the tabs chose.
    pub(crate) fn view_ui(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let Some(loaded) = &self.trial.loaded else {
            ui.label("No trial loaded.");
            return;
        };
        let corrected = Arc::clone(&loaded.corrected);
        let report = if self.awaiting_manual_window() {
            None
        } else {
            self.trial.report.clone()
        };
        match self.settings.view {
            View::Tracks => {
                self.views.track_transform = plots::tracks_ui(
                    ui,
                    &corrected,
                    report.as_deref(),
                    &mut self.settings,
                    &mut self.views.track_points,
                )
                .or(self.views.track_transform);
            }
            View::Plan => self.plan_view_ui(ui, &corrected),
            _ => match report {
                Some(report) => self.report_view_ui(ui, &corrected, &report, actions),
                None => {
                    ui.label(if self.awaiting_manual_window() {
                        NO_MANUAL_WINDOW_YET
                    } else {
                        "No results: see the message below."
                    });
                }
            },
        }
    }

    fn plan_view_ui(&mut self, ui: &mut egui::Ui, corrected: &Arc<CorrectedTrial>) {
        if let Some(plan) = self.trial.geographic_plan.clone() {
            ui.horizontal(|ui| {
                ui.radio_value(
                    &mut self.settings.plan_view,
                    PlanView::AroundShip,
                    "Around the ship",
                );
                ui.radio_value(
                    &mut self.settings.plan_view,
                    PlanView::Map,
                    "On the map (from the ownship)",
                );
            });
            if self.settings.plan_view == PlanView::Map {
                plots::geographic_plan_ui(ui, &plan, corrected, &self.settings);
                return;
            }
        }
        plots::plan_ui(ui, corrected, &self.settings, &mut self.views.plan_points);
    }

    /// The views of a report: results, residuals, histograms, K-S, sweep, error model.
    fn report_view_ui(
        &mut self,
        ui: &mut egui::Ui,
        corrected: &CorrectedTrial,
        report: &Arc<Report>,
        actions: &mut Vec<Action>,
    ) {
        for mismatch in &self.trial.mismatches {
            ui.colored_label(palette::BIASED, format!("Inputs do not fit together: {mismatch}"));
        }
        let notices = self.trial.notices(corrected, report);
        if self.settings.view != View::Results {
            results::warnings_ui(ui, &notices);
        }
        let views = &mut self.views;
        match self.settings.view {
            View::Results => {
                let limits = self.trial.limits.clone();
                results::results_ui(
                    ui,
                    report,
                    &notices,
                    &mut self.settings,
                    limits.as_deref(),
                    actions,
                );
            }
            View::Residuals => {
                plots::residuals_ui(ui, report, &mut self.settings, &mut views.residual_points);
            }
            View::Histograms => {
                plots::histograms_ui(ui, report, &mut self.settings, &mut views.histogram_data);
            }
            View::KsTest => plots::ks_ui(ui, report, &mut self.settings, &mut views.ks_data),
            View::OrderSweep => self.sweep_view_ui(ui),
            View::ErrorModel => self.error_model_view_ui(ui, report),
            View::Tracks | View::Plan => {}
        }
    }

    fn sweep_view_ui(&mut self, ui: &mut egui::Ui) {
        self.trial.ensure_sweep(&self.settings.analysis());
        if self.trial.sweeping() {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label("computing the order sweep…");
            });
        }
        if let Some(sweep) = &self.trial.sweep
            && let Some(order) = sweep::sweep_ui(ui, sweep, self.settings.angle_unit)
        {
            self.settings.choice.order = order;
        }
    }

    fn error_model_view_ui(&mut self, ui: &mut egui::Ui, report: &Arc<Report>) {
        self.trial.ensure_error_models();
        if let Some(why) = self.trial.error_models_failure(report) {
            ui.colored_label(palette::ERROR, format!("Error model: {why}"));
            return;
        }
        let models = self
            .trial
            .error_models
            .as_ref()
            .filter(|m| Arc::ptr_eq(&m.report, report))
            .map(|m| m.models.as_slice());
        error_model::error_model_ui(ui, report, models, &mut self.settings);
    }
}
