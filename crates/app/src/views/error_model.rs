//! The "Error model" view (method §10): each term of one sensor with its interval and
//! verdict, the dropped terms and why, and the two plots that show the terms at work:
//! range residual against range (gain) and azimuth residual against the azimuth rate
//! (time bias), excluded outliers in another colour.

use egui::RichText;
use egui_plot::{Legend, Line, Plot, Points};

use crate::palette::{self, BIASED, UNDETERMINED};
use crate::settings::{AngleUnit, UiSettings};
use crate::views::common::{focus_sensor_ui, nice_grid, tick_label};
use boresight_core::Report;
use boresight_core::error_model::{ModelFit, RegressorRow, SensorErrorModel, Term, regressor_rows};

/// Points per plot: enough to show the trend, few enough for a fast frame.
const PLOT_POINTS: usize = 20_000;

/// Plain words for a dropped term.
#[must_use]
pub(crate) fn dropped_explanation(term: Term, why: &str) -> String {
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
            let colour = palette::verdict(estimate.verdict).unwrap_or(UNDETERMINED);
            ui.label(RichText::new(estimate.verdict.as_str()).color(colour).strong());
            ui.end_row();
        }
    });
}

/// (x, y) of the kept and of the excluded rows, each thinned to [`PLOT_POINTS`].
fn scatter(rows: &[RegressorRow], point: impl Fn(&RegressorRow) -> [f64; 2]) -> [Vec<[f64; 2]>; 2] {
    [false, true].map(|excluded| {
        let chosen: Vec<[f64; 2]> = rows
            .iter()
            .filter(|r| r.excluded == excluded)
            .map(&point)
            .collect();
        let step = chosen.len().div_ceil(PLOT_POINTS).max(1);
        chosen.into_iter().step_by(step).collect()
    })
}

struct RegressorPlot<'a> {
    id: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    /// The model's line: its name and (intercept, slope).
    line: Option<(String, [f64; 2])>,
}

fn regressor_plot_ui(
    ui: &mut egui::Ui,
    sensor: &str,
    points: [Vec<[f64; 2]>; 2],
    plot: RegressorPlot<'_>,
    width: f32,
) {
    let [kept, excluded] = points;
    let (lo, hi) = kept.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
        (a.min(p[0]), b.max(p[0]))
    });
    Plot::new(plot.id)
        .width(width)
        .height(280.0)
        .legend(Legend::default())
        .x_axis_label(plot.x_label)
        .y_axis_label(plot.y_label)
        .x_grid_spacer(nice_grid)
        .x_axis_formatter(tick_label)
        .show(ui, |plot_ui| {
            plot_ui.points(
                Points::new(format!("{sensor} residuals"), kept)
                    .color(palette::DATA)
                    .radius(1.5),
            );
            if !excluded.is_empty() {
                plot_ui.points(
                    Points::new("excluded (outliers)", excluded)
                        .color(palette::EXCLUDED)
                        .shape(egui_plot::MarkerShape::Cross)
                        .radius(4.0),
                );
            }
            if let Some((name, [intercept, slope])) = plot.line
                && lo.is_finite()
            {
                plot_ui.line(
                    Line::new(
                        name,
                        vec![[lo, intercept + slope * lo], [hi, intercept + slope * hi]],
                    )
                    .color(palette::ESTIMATE)
                    .width(2.0),
                );
            }
        });
}

fn estimate_of(fit: Option<&ModelFit>, term: Term) -> f64 {
    fit.and_then(|f| f.term(term)).map_or(0.0, |e| e.value)
}

/// The error-model view, over the models the session computed (`None` while they are).
pub(crate) fn error_model_ui(
    ui: &mut egui::Ui,
    report: &Report,
    models: Option<&[SensorErrorModel]>,
    settings: &mut UiSettings,
) {
    match &report.robust {
        Some(robust) => {
            let counts: Vec<String> = robust.excluded.iter().map(|(s, n)| format!("{s} {n}")).collect();
            ui.label(format!(
                "Outliers excluded (set in the side panel): {}",
                counts.join(", ")
            ));
        }
        None => {
            ui.label("Outliers are kept: turn on \"Exclude outliers\" in the side panel to leave them out.");
        }
    }
    let Some(models) = models else {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label("fitting the error model of every sensor…");
        });
        return;
    };
    let sensor = focus_sensor_ui(ui, report, settings);
    let Some(model) = models.iter().find(|m| m.sensor == sensor) else {
        ui.label("The reference sensor is the standard: its error model is the others'.");
        return;
    };
    ui.label(format!(
        "{}: {} measurements ({} with a range rate) in {} windows. Offsets, range gain, range-rate offset and time bias are estimated together; their uncertainty includes the reference fit's error.",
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
    for &p in &model.not_measured {
        let absent = match p {
            boresight_core::Parameter::Range => "range offset and range gain",
            boresight_core::Parameter::Azimuth => "azimuth offset",
            boresight_core::Parameter::Elevation => "elevation offset",
        };
        ui.colored_label(
            UNDETERMINED,
            format!(
                "No {absent}: {sensor} does not measure {}, so there are no {} equations to estimate them from.",
                p.name(),
                p.name()
            ),
        );
    }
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
    let rows = regressor_rows(report, &sensor);
    ui.horizontal(|ui| {
        // Range residual with the time-bias part taken out (−τ·ρ̂ in the model), against
        // range in km: what is left is offset + gain · range.
        let range_points = scatter(&rows, |r| {
            [r.range_m / 1000.0, r.range_residual_m + tau * r.rho_hat_mps]
        })
        .map(|points| points.into_iter().filter(|p| !p[1].is_nan()).collect::<Vec<_>>());
        if range_points[0].is_empty() && range_points[1].is_empty() {
            ui.label(format!("Range: not measured by {sensor}."));
        } else {
            regressor_plot_ui(
                ui,
                &sensor,
                range_points,
                RegressorPlot {
                    id: "error-range",
                    x_label: "range of the reference fit (km)",
                    y_label: "range residual + time bias × ρ (m)",
                    line: fit.term(Term::RangeOffset).map(|offset| {
                        (
                            "range offset + gain x range".to_owned(),
                            [offset.value, gain * 1e-6 * 1000.0],
                        )
                    }),
                },
                width,
            );
        }
        let azimuth_points = scatter(&rows, |r| [r.azimuth_rate_deg_s, r.azimuth_residual_deg])
            .map(|points| points.into_iter().filter(|p| !p[1].is_nan()).collect::<Vec<_>>());
        regressor_plot_ui(
            ui,
            &sensor,
            azimuth_points,
            RegressorPlot {
                id: "error-azimuth",
                x_label: "azimuth rate of the reference fit (deg/s)",
                y_label: "azimuth residual (deg)",
                line: fit.term(Term::AzimuthOffset).map(|offset| {
                    (
                        "azimuth offset - time bias x rate".to_owned(),
                        [offset.value, -tau],
                    )
                }),
            },
            width,
        );
    });
}

fn short(value: Option<f64>) -> String {
    value.map_or("-".into(), |v| format!("{v:.4}"))
}
