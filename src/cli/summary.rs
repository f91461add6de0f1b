//! The short human summary `analyze` prints to stderr: settings, windows, warnings,
//! fit validity by both methods, the verdicts side by side, and the error model.

use boresight_core::acceptance::{AcceptanceRow, Tolerance};
use boresight_core::clock::epoch_text;
use boresight_core::error_model::{SensorErrorModel, Term};
use boresight_core::load_context::LoadContext;
use boresight_core::notices::Notice;
use boresight_core::{CorrectedTrial, Report, WindowMode};

/// `value` with `digits` significant digits in plain notation (no exponent above 1e-4).
fn significant(value: f64, digits: i32) -> (String, usize) {
    if value == 0.0 || !value.is_finite() {
        return (format!("{value}"), 0);
    }
    let decimals = (digits - 1 - value.abs().log10().floor() as i32).clamp(0, 12) as usize;
    (format!("{value:.decimals$}"), decimals)
}

/// "bias -14.88 m, 95 % interval ± 0.54 m": the bias to the half-width's last digit.
fn bias_and_interval(bias: f64, half_widths: &[(&str, f64)], unit: &str) -> String {
    let shown: Vec<(String, usize)> = half_widths.iter().map(|(_, h)| significant(*h, 3)).collect();
    let decimals = shown.iter().map(|(_, d)| *d).max().unwrap_or(4);
    let intervals: Vec<String> = half_widths
        .iter()
        .zip(&shown)
        .map(|((label, _), (text, _))| format!("± {text} {unit}{label}"))
        .collect();
    format!(
        "bias {bias:.decimals$} {unit}, 95 % interval {}",
        intervals.join(", ")
    )
}

/// `value` to six significant digits at most, without trailing zeros: a limit as the
/// user would write it.
fn plain(value: f64) -> String {
    let (text, decimals) = significant(value, 6);
    if decimals == 0 {
        return text;
    }
    text.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// One line per sensor with limits: each parameter's bias and precision verdict with
/// the interval behind it. The `reference` is the standard the others are judged
/// against: a limit naming it has no verdict, and the line says why.
#[must_use]
pub fn acceptance_lines(rows: &[AcceptanceRow], reference: &str) -> Vec<String> {
    let no_verdict = |sensor: &str| {
        if sensor == reference {
            "not judged: it is the reference the others are measured against"
        } else {
            "no calibrated row"
        }
    };
    let mut lines: Vec<(String, Vec<String>)> = Vec::new();
    for row in rows {
        let unit = row.kind.unit();
        let interval = |(low, high): (f64, f64)| {
            let decimals = significant((high - low) / 2.0, 2).1;
            format!("{low:.decimals$} … {high:.decimals$} {unit}")
        };
        let mut parts = Vec::new();
        // A limit as it was written: ±0.5 mrad, not ±0.0286 deg.
        let written = |limit: f64| format!("{} {}", plain(limit / row.limit_scale), row.limit_unit);
        let against = |verdict: Tolerance| match verdict {
            Tolerance::NotShown => "not shown against",
            Tolerance::Within => "within",
            Tolerance::Exceeds => "exceeds",
        };
        match (row.bias_verdict, row.bias_90, row.bias_limit) {
            (Some(verdict), Some(ci), Some(limit)) => parts.push(format!(
                "bias {} ±{} (90 % interval {})",
                against(verdict),
                written(limit),
                interval(ci)
            )),
            (_, _, Some(limit)) => parts.push(format!(
                "bias: {} (limit ±{})",
                no_verdict(&row.sensor),
                written(limit)
            )),
            _ => {}
        }
        match (row.precision_verdict, row.precision_95, row.precision_limit) {
            (Some(verdict), Some(ci), Some(limit)) => parts.push(format!(
                "precision {} {} (95 % interval {}{})",
                against(verdict),
                written(limit),
                interval(ci),
                if row.correlated {
                    "; the errors look correlated, so this may be optimistic"
                } else {
                    ""
                }
            )),
            (_, _, Some(limit)) => {
                parts.push(format!(
                    "precision: {} (limit {})",
                    no_verdict(&row.sensor),
                    written(limit)
                ));
            }
            _ => {}
        }
        let text = format!("{} {}", row.kind.name(), parts.join(", "));
        match lines.iter_mut().find(|(sensor, _)| *sensor == row.sensor) {
            Some((_, texts)) => texts.push(text),
            None => lines.push((row.sensor.clone(), vec![text])),
        }
    }
    lines
        .into_iter()
        .map(|(sensor, texts)| format!("{sensor}: {}", texts.join("; ")))
        .collect()
}

/// The short human summary the CLI prints to stderr, with the analysis' `notices`;
/// `models` when the error model was asked for.
#[must_use]
pub fn summary(
    corrected: &CorrectedTrial,
    report: &Report,
    notices: &[Notice],
    context: &LoadContext,
    models: Option<&[SensorErrorModel]>,
) -> String {
    use std::fmt::Write as _;
    let trial = &corrected.trial;
    let mut s = String::new();
    for (label, value) in context.rows(trial) {
        let _ = writeln!(s, "{label}: {value}");
    }
    let mode = match &report.settings.windows {
        WindowMode::Tiled => format!("tiled, W = {}", report.settings.window_len),
        WindowMode::Manual(spans) => format!("{} manual", spans.len()),
    };
    if let Some(epoch) = trial.epoch_unix_s {
        let _ = writeln!(s, "epoch {}", epoch_text(epoch));
    }
    let truth = if trial.truth_sensors.contains(&report.reference) {
        " (truth)"
    } else {
        ""
    };
    let _ = writeln!(
        s,
        "reference `{}`{truth}, order {}, windows {mode}",
        report.reference, report.settings.order
    );
    let _ = writeln!(
        s,
        "windows: {} used, {} skipped",
        report.windows.len(),
        report.skipped.len()
    );
    // A notice about one sensor is printed under its verdicts instead.
    let covered = |n: &Notice| {
        n.sensor
            .as_ref()
            .is_some_and(|sensor| report.sensors.iter().skip(1).any(|s| s.sensor == *sensor))
    };
    for notice in notices.iter().filter(|n| !covered(n)) {
        let _ = writeln!(s, "{}{}", notice.severity.prefix(), notice.text);
    }
    let _ = writeln!(s, "verdicts (paper / calibrated):");
    for sensor in report.sensors.iter().skip(1) {
        let calibrated = report.calibrated_of(&sensor.sensor);
        let verdicts: Vec<String> = sensor
            .parameters()
            .into_iter()
            .map(|p| {
                let paper = sensor.param(p);
                let cal = calibrated.map(|c| c.param(p));
                let cal_verdict = cal.map_or("-", |c| c.verdict.as_str());
                let detail = match (paper.summary, cal.and_then(|c| c.test)) {
                    (Some(sum), Some(test)) => bias_and_interval(
                        sum.bias,
                        &[
                            (" (paper)", sum.ci95_high - sum.bias),
                            (" (calibrated)", test.ci95_high - sum.bias),
                        ],
                        p.unit(),
                    ),
                    (Some(sum), None) => {
                        bias_and_interval(sum.bias, &[(" (paper)", sum.ci95_high - sum.bias)], p.unit())
                    }
                    (None, _) => format!("n = {}", paper.n),
                };
                format!(
                    "{} {} / {cal_verdict} ({detail})",
                    p.name(),
                    paper.verdict.as_str()
                )
            })
            .collect();
        let _ = writeln!(s, "  {}: {}", sensor.sensor, verdicts.join(", "));
        for notice in notices
            .iter()
            .filter(|n| n.sensor.as_deref() == Some(sensor.sensor.as_str()))
        {
            let _ = writeln!(s, "    {}{}", notice.severity.prefix(), notice.text);
        }
    }
    if let Some(models) = models {
        error_model_lines(&mut s, models);
    }
    s
}

/// One line per sensor: each term with its interval and verdict, then the dropped ones.
fn error_model_lines(s: &mut String, models: &[SensorErrorModel]) {
    use std::fmt::Write as _;
    let _ = writeln!(
        s,
        "error model (offsets, range gain, range-rate offset, time bias):"
    );
    for model in models {
        let Some(fit) = &model.fit else {
            let _ = writeln!(
                s,
                "  {}: not estimated (it needs at least 4 measurements with some scatter)",
                model.sensor
            );
            continue;
        };
        let terms: Vec<String> = Term::ALL
            .iter()
            .filter_map(|&term| {
                let estimate = fit.term(term)?;
                let name = term.name().replace('_', " ");
                let unit = term.unit();
                Some(match estimate.test {
                    Some(test) => {
                        let (half, decimals) = significant(test.ci95_high - estimate.value, 3);
                        format!(
                            "{name} {:.decimals$} {unit} ± {half} {unit} (95 %): {}",
                            estimate.value,
                            estimate.verdict.as_str()
                        )
                    }
                    None => format!("{name} {} {unit} (no interval)", estimate.value),
                })
            })
            .collect();
        let _ = writeln!(s, "  {}: {}", model.sensor, terms.join("; "));
        for dropped in &fit.dropped {
            let _ = writeln!(
                s,
                "    {} not estimated: {} (fixed at 0)",
                dropped.term.name().replace('_', " "),
                dropped.why
            );
        }
    }
}
