//! The K-S view: each parameter's empirical CDF against the normal, with D marked.

use super::{
    Legend, Line, Parameter, Plot, PlotPoint, Points, Report, Text, UiSettings, ViewCache, focus_sensor_ui,
    gathering_ui, ks_gap, ks_test, nice_grid, normal_cdf, normalised_sorted, palette, summarize, tick_label,
};

/// One parameter's K-S plot: the test, where D lies, and the empirical CDF's steps
/// (thinned to what a plot can show).
pub(super) struct KsPlot {
    pub(super) test: boresight_core::stats::KsTest,
    pub(super) gap: boresight_core::stats::KsGap,
    pub(super) steps: Vec<[f64; 2]>,
}

/// What the K-S view shows per parameter, built once per report, sensor and target
/// filter: normalising and sorting a million residuals takes longer than a frame.
pub(crate) struct KsData {
    pub(super) per_parameter: [Result<KsPlot, String>; 3],
}

/// Steps of the empirical CDF drawn at most; the plot is a few hundred pixels wide.
pub(super) const KS_STEPS: usize = 4000;

impl KsData {
    fn build(report: &std::sync::Arc<Report>, key: &(String, Option<String>)) -> Self {
        let residuals = report.pooled_residuals(&key.0, key.1.as_deref());
        let per_parameter = Parameter::ALL.map(|p| {
            if !residuals.is_empty() && residuals.count(p) == 0 {
                return Err(format!("{}: not measured by {}", p.name(), residuals.sensor));
            }
            let values = residuals.values(p);
            let not_applicable = || format!("{}: not applicable (n < 2 or σ = 0)", p.name());
            let summary = summarize(&values)
                .filter(|s| s.precision > 0.0)
                .ok_or_else(not_applicable)?;
            let z = normalised_sorted(&values, &summary);
            let (test, gap) = (ks_test(&z), ks_gap(&z).ok_or_else(not_applicable)?);
            let n = z.len() as f64;
            let stride = z.len().div_ceil(KS_STEPS).max(1);
            let mut steps = Vec::with_capacity(2 * KS_STEPS + 2);
            let last = z.len() - 1;
            for i in (0..z.len()).step_by(stride).chain(std::iter::once(last)) {
                steps.push([z[i], i as f64 / n]);
                steps.push([z[i], (i as f64 + 1.0) / n]);
            }
            Ok(KsPlot { test, gap, steps })
        });
        KsData { per_parameter }
    }
}

/// Empirical CDF of the normalised residuals against Φ, with D marked where it lies.
pub(crate) fn ks_ui(
    ui: &mut egui::Ui,
    report: &std::sync::Arc<Report>,
    settings: &mut UiSettings,
    cache: &mut ViewCache<(String, Option<String>), KsData>,
) {
    let sensor = focus_sensor_ui(ui, report, settings);
    let key = (sensor, settings.target_filter.clone());
    let ctx = ui.ctx().clone();
    let Some(cached) = cache.get(&ctx, report, &key, KsData::build) else {
        gathering_ui(ui, "normalised residuals");
        return;
    };
    let width = (ui.available_width() / 3.0 - 8.0).max(120.0);
    let height = (ui.available_height() - 30.0).max(150.0);
    ui.horizontal(|ui| {
        for p in Parameter::ALL {
            let plot = match &cached.per_parameter[p as usize] {
                Ok(plot) => plot,
                Err(line) => {
                    ui.label(line);
                    continue;
                }
            };
            let (test, gap) = (plot.test, plot.gap);
            // The axis spans ±4 σ and the central 99.8 % of the residuals (a few at
            // 200 σ would squeeze the curve into a step), and always D.
            let (z_lo, z_hi) = ks_axis(&plot.steps, gap.z);
            let theory: Vec<[f64; 2]> = (0..=240)
                .map(|k| {
                    let z = z_lo + (z_hi - z_lo) * f64::from(k) / 240.0;
                    [z, normal_cdf(z)]
                })
                .collect();
            let steps: Vec<[f64; 2]> = plot
                .steps
                .iter()
                .filter(|q| q[0] >= z_lo && q[0] <= z_hi)
                .copied()
                .collect();
            ui.vertical(|ui| {
                let verdict = if test.pass { "pass" } else { "FAIL" };
                ui.label(format!(
                    "{}: D = {:.4}, threshold 1.36/√(n−1) = {:.4}: {verdict}",
                    p.name(),
                    test.d,
                    test.threshold
                ));
                Plot::new(("ks", p.name()))
                    .width(width)
                    .height(height)
                    .x_axis_label("normalised residual z (σ)")
                    .y_axis_label("cumulative probability")
                    .x_grid_spacer(nice_grid)
                    .x_axis_formatter(tick_label)
                    .legend(Legend::default().position(egui_plot::Corner::LeftTop))
                    .show(ui, |plot_ui| {
                        // The band the empirical CDF must stay inside to pass: Φ ± threshold.
                        let zs: Vec<f64> = theory.iter().map(|q| q[0]).collect();
                        let upper: Vec<f64> =
                            theory.iter().map(|q| (q[1] + test.threshold).min(1.0)).collect();
                        let lower: Vec<f64> =
                            theory.iter().map(|q| (q[1] - test.threshold).max(0.0)).collect();
                        plot_ui.add(
                            egui_plot::FilledArea::new(
                                format!("Φ ± threshold {:.4}", test.threshold),
                                &zs,
                                &lower,
                                &upper,
                            )
                            .fill_color(palette::THEORY.gamma_multiply(0.35))
                            .allow_hover(false),
                        );
                        plot_ui.line(Line::new("Φ(z)", theory.clone()).color(palette::THEORY));
                        plot_ui.line(Line::new("empirical CDF", steps).color(palette::DATA));
                        let d_colour = if test.pass {
                            palette::ESTIMATE
                        } else {
                            palette::ERROR
                        };
                        let ends = vec![[gap.z, gap.edf], [gap.z, gap.cdf]];
                        let d_name = format!("D = {:.4}", gap.d);
                        plot_ui.line(Line::new(d_name.clone(), ends.clone()).color(d_colour).width(4.0));
                        plot_ui.points(Points::new(d_name, ends).color(d_colour).radius(5.0).filled(true));
                        plot_ui.text(
                            Text::new(
                                "",
                                PlotPoint::new(gap.z, gap.edf.max(gap.cdf)),
                                egui::RichText::new(format!("  D = {:.4}", gap.d)).strong(),
                            )
                            .color(d_colour)
                            .anchor(egui::Align2::LEFT_BOTTOM),
                        );
                    });
            });
        }
    });
}

/// The z span of the K-S plot: ±4 σ widened to the 0.1 % and 99.9 % points of the
/// empirical CDF `steps` ([z, F] in z order) and to where D lies.
pub(super) fn ks_axis(steps: &[[f64; 2]], d_at: f64) -> (f64, f64) {
    let at = |f: f64| steps.iter().find(|q| q[1] >= f).map(|q| q[0]);
    let lo = at(0.001).unwrap_or(-4.0).min(-4.0).min(d_at);
    let hi = at(0.999).unwrap_or(4.0).max(4.0).max(d_at);
    (lo, hi)
}
