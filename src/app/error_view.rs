//! The "Error model" view (SPEC §10): each term of one sensor with its interval and
//! verdict, the dropped terms and why, and the two plots that show the terms at work:
//! range residual against range (gain) and azimuth residual against the azimuth rate
//! (time bias), excluded outliers in another colour.

use std::sync::{Arc, Weak};

use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, Points};

use super::plots::focus_sensor_ui;
use super::results_view::{BIASED, UNDETERMINED, verdict_colour};
use super::settings::{AngleUnit, UiSettings};
use crate::analysis::error_model::{ModelFit, SensorErrorModel, Term, error_models};
use crate::analysis::rangerate::FitState;
use crate::analysis::residuals::SensorResiduals;
use crate::analysis::{CorrectedTrial, Report};

/// Points per plot: enough to show the trend, few enough for a fast frame.
const PLOT_POINTS: usize = 20_000;
const EXCLUDED_COLOUR: Color32 = Color32::from_rgb(230, 120, 20);

/// Below this many measurements the models are computed within the frame.
const INLINE_MEASUREMENTS: usize = 200_000;

/// The error models of one report, computed once when the view first needs them (off
/// the UI thread for a large trial: about a second per million measurements).
pub struct ErrorModels {
    report: Weak<Report>,
    state: ModelsState,
}

enum ModelsState {
    Ready(Vec<SensorErrorModel>),
    Pending(std::sync::mpsc::Receiver<Vec<SensorErrorModel>>),
}

impl ErrorModels {
    fn is_for(&self, report: &Arc<Report>) -> bool {
        std::ptr::eq(self.report.as_ptr(), Arc::as_ptr(report))
    }

    fn start(corrected: &Arc<CorrectedTrial>, report: &Arc<Report>) -> Self {
        let size = corrected.measurement_count();
        let state = if size <= INLINE_MEASUREMENTS {
            ModelsState::Ready(error_models(corrected, report))
        } else {
            let (sender, receiver) = std::sync::mpsc::channel();
            let (corrected, job) = (Arc::clone(corrected), Arc::clone(report));
            std::thread::spawn(move || {
                let _ = sender.send(error_models(&corrected, &job));
            });
            ModelsState::Pending(receiver)
        };
        ErrorModels {
            report: Arc::downgrade(report),
            state,
        }
    }

    /// The models once computed.
    fn ready(&mut self) -> Option<&[SensorErrorModel]> {
        if let ModelsState::Pending(receiver) = &self.state
            && let Ok(models) = receiver.try_recv()
        {
            self.state = ModelsState::Ready(models);
        }
        match &self.state {
            ModelsState::Ready(models) => Some(models),
            ModelsState::Pending(_) => None,
        }
    }
}

/// Plain words for a dropped term.
#[must_use]
pub fn dropped_explanation(term: Term, why: &str) -> String {
    let effect = match term {
        Term::TimeBias => {
            "the rates hardly change over these windows, so a clock offset looks like constant offsets; it is fixed at 0 and the offsets now contain its effect (-time bias x the mean rate)"
        }
        _ => {
            "the ranges hardly vary, so a gain looks like a range offset; it is fixed at 0 and the range offset now contains its effect (gain x the mean range)"
        }
    };
    format!("{} dropped: {why}: {effect}.", term.name().replace('_', " "))
}

fn term_value(term: Term, value: f64, unit: AngleUnit) -> (f64, &'static str) {
    match term {
        Term::AzimuthOffset | Term::ElevationOffset => (unit.from_degrees(value), unit.label()),
        _ => (value, term.unit()),
    }
}

fn terms_ui(ui: &mut egui::Ui, fit: &ModelFit, unit: AngleUnit) {
    egui::Grid::new("error-model-terms").striped(true).show(ui, |ui| {
        for header in ["term", "estimate", "std error", "95 % interval", "dof", "verdict"] {
            ui.strong(header);
        }
        ui.end_row();
        for term in Term::ALL {
            let Some(estimate) = fit.term(term) else {
                continue;
            };
            let (value, unit_label) = term_value(term, estimate.value, unit);
            ui.label(term.name().replace('_', " "));
            ui.label(format!("{value:.5} {unit_label}"));
            if let Some(test) = estimate.test {
                let shown = |v: f64| term_value(term, v, unit).0;
                ui.label(format!("{:.5}", shown(test.std_error)));
                ui.label(format!(
                    "[{:.5}, {:.5}]",
                    shown(test.ci95_low),
                    shown(test.ci95_high)
                ));
                ui.label(format!("{:.1}", test.dof));
            } else {
                for _ in 0..3 {
                    ui.label("-");
                }
            }
            let verdict = estimate.verdict.as_str();
            let colour = verdict_colour(verdict).unwrap_or(UNDETERMINED);
            ui.label(RichText::new(verdict).color(colour).strong());
            ui.end_row();
        }
    });
}

/// x (regressor) and y (residual) pairs of one sensor's residual sets, thinned.
fn scatter(
    report: &Report,
    sensor: &str,
    sets: impl Fn(&crate::analysis::analyze::WindowAnalysis) -> Vec<&SensorResiduals>,
    point: impl Fn(&FitState, &SensorResiduals, usize) -> [f64; 2],
) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for w in &report.windows {
        for set in sets(w).into_iter().filter(|s| s.sensor == sensor) {
            for i in 0..set.len() {
                let state = FitState::of(&w.fit, set.time_s[i]);
                out.push(point(&state, set, i));
            }
        }
    }
    let step = out.len().div_ceil(PLOT_POINTS).max(1);
    out.into_iter().step_by(step).collect()
}

#[allow(clippy::too_many_arguments)]
fn regressor_plot(
    ui: &mut egui::Ui,
    report: &Report,
    sensor: &str,
    id: &str,
    x_label: &str,
    y_label: &str,
    point: impl Fn(&FitState, &SensorResiduals, usize) -> [f64; 2] + Copy,
    line: Option<(String, [f64; 2])>,
    width: f32,
) {
    let kept = scatter(report, sensor, |w| w.residuals.iter().collect(), point);
    let excluded = scatter(report, sensor, |w| w.excluded.iter().collect(), point);
    let (lo, hi) = kept.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
        (a.min(p[0]), b.max(p[0]))
    });
    Plot::new(id)
        .width(width)
        .height(280.0)
        .legend(Legend::default())
        .x_axis_label(x_label)
        .y_axis_label(y_label)
        .show(ui, |plot_ui| {
            plot_ui.points(Points::new(format!("{sensor} residuals"), kept).radius(1.5));
            if !excluded.is_empty() {
                plot_ui.points(
                    Points::new("excluded (outliers)", excluded)
                        .color(EXCLUDED_COLOUR)
                        .radius(2.5),
                );
            }
            if let Some((name, [intercept, slope])) = line
                && lo.is_finite()
            {
                plot_ui.line(
                    Line::new(
                        name,
                        vec![[lo, intercept + slope * lo], [hi, intercept + slope * hi]],
                    )
                    .color(Color32::RED)
                    .width(2.0),
                );
            }
        });
}

fn estimate_of(fit: Option<&ModelFit>, term: Term) -> f64 {
    fit.and_then(|f| f.term(term)).map_or(0.0, |e| e.value)
}

/// The error-model view.
pub fn error_model_ui(
    ui: &mut egui::Ui,
    corrected: &Arc<CorrectedTrial>,
    report: &Arc<Report>,
    settings: &mut UiSettings,
    cache: &mut Option<ErrorModels>,
) {
    if !cache.as_ref().is_some_and(|c| c.is_for(report)) {
        *cache = Some(ErrorModels::start(corrected, report));
    }
    let Some(models) = cache.as_mut().and_then(ErrorModels::ready) else {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label("fitting the error model of every sensor…");
        });
        ui.ctx()
            .request_repaint_after(std::time::Duration::from_millis(50));
        return;
    };
    ui.horizontal(|ui| {
        ui.checkbox(&mut settings.robust, "Exclude outliers (SPEC 10.9)")
            .on_hover_text("Measurements beyond 5 x 1.4826 x MAD of their sensor's residuals leave every statistic; the reference's leave its fits");
        if let Some(robust) = &report.robust {
            let counts: Vec<String> = robust.excluded.iter().map(|(s, n)| format!("{s} {n}")).collect();
            ui.label(format!("excluded: {}", counts.join(", ")));
        }
    });
    let sensor = focus_sensor_ui(ui, report, settings);
    let Some(model) = models.iter().find(|m| m.sensor == sensor) else {
        ui.label("The reference sensor is the standard: its error model is the others'.");
        return;
    };
    ui.label(format!(
        "{}: {} measurements ({} with a range rate) in {} windows. Offsets, range gain, range-rate offset and time bias are estimated together; their uncertainty includes the reference fit's error (SPEC 10).",
        model.sensor, model.n, model.n_range_rate, model.windows
    ));
    let Some(fit) = &model.fit else {
        ui.colored_label(
            BIASED,
            "Not estimated: it needs at least 4 measurements with some scatter in range, azimuth and elevation.",
        );
        return;
    };
    terms_ui(ui, fit, settings.angle_unit);
    for dropped in &fit.dropped {
        ui.colored_label(UNDETERMINED, dropped_explanation(dropped.term, &dropped.why));
    }
    if fit.dropped.iter().any(|d| d.term == Term::TimeBias) && model.windows <= 1 {
        ui.colored_label(
            BIASED,
            "One window cannot separate a time bias from the offsets: add windows where the target turns, climbs or passes close, so that its rates change.",
        );
    }
    if let Some(iota) = fit.time_bias_ident.filter(|i| (1.0..3.0).contains(i)) {
        ui.label(format!(
            "Time bias identifiability is {iota:.2} (1 is the limit): the reference fit's noise in the rates may pull the estimate towards 0 by up to {:.0} %.",
            100.0 / (10.0 * iota)
        ));
    }
    ui.label(format!(
        "Residual scatter after the model: range {} m, azimuth {} deg, elevation {} deg{}",
        short(fit.sigma[0]),
        short(fit.sigma[1]),
        short(fit.sigma[2]),
        fit.sigma[3].map_or(String::new(), |s| format!(", range rate {s:.4} m/s"))
    ));
    let width = (ui.available_width() / 2.0 - 10.0).max(200.0);
    let tau = estimate_of(Some(fit), Term::TimeBias);
    let gain = estimate_of(Some(fit), Term::RangeGain);
    ui.horizontal(|ui| {
        let range_line = fit.term(Term::RangeOffset).map(|offset| {
            (
                "range offset + gain x range".to_owned(),
                [offset.value, gain * 1e-6 * 1000.0],
            )
        });
        // Range residual with the time-bias part taken out, against range in km.
        regressor_plot(
            ui,
            report,
            &sensor,
            "error-range",
            "range (km)",
            "range residual + time bias x range rate (m)",
            |state, set, i| [state.range_m / 1000.0, set.range_m[i] + tau * state.range_rate],
            range_line,
            width,
        );
        let azimuth_line = fit.term(Term::AzimuthOffset).map(|offset| {
            (
                "azimuth offset - time bias x rate".to_owned(),
                [offset.value, -tau],
            )
        });
        regressor_plot(
            ui,
            report,
            &sensor,
            "error-azimuth",
            "azimuth rate of the reference fit (deg/s)",
            "azimuth residual (deg)",
            |state, set, i| [state.azimuth_rate.to_degrees(), set.azimuth_deg[i]],
            azimuth_line,
            width,
        );
    });
}

fn short(value: Option<f64>) -> String {
    value.map_or("-".into(), |v| format!("{v:.4}"))
}
