//! The headless commands: `analyze` and `simulate`. Thin callers of the logic layer.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

mod validate;

use crate::analysis::analyze::reanalyze;
use crate::analysis::error_model::error_models;
use crate::analysis::io::calibrated_table::write_calibrated;
use crate::analysis::io::error_model_table::write_error_model;
use crate::analysis::io::export::{
    write_atomically, write_fit, write_per_target, write_residuals, write_results, write_window_stats,
};
use crate::analysis::io::load_paths;
use crate::analysis::residuals::Parameter;
use crate::analysis::simulate::{Scenario, simulate};
use crate::analysis::window::ManualSpan;
use crate::analysis::{CorrectedTrial, Report, Settings, WindowMode, analyze, correct_trial};

/// Exit status for a file that cannot be loaded.
pub const EXIT_LOAD_ERROR: u8 = 2;
/// Exit status for an analysis that cannot run with these settings.
pub const EXIT_ANALYSIS_ERROR: u8 = 3;
/// Exit status for an output that cannot be written.
pub const EXIT_WRITE_ERROR: u8 = 4;

#[derive(Debug, Parser)]
#[command(
    name = "boresight",
    version,
    about = "Ship sensor bias and precision workbench. Without a command, opens the GUI."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Analyse tracks, sensors and attitude files; the results table goes to stdout.
    Analyze(AnalyzeArgs),
    /// Write a simulated trial (tracks, sensors, attitude, truth.json) into a folder.
    Simulate(SimulateArgs),
    /// Time loading, correction, analysis, one-window re-analysis and the order sweep.
    Bench(BenchArgs),
    /// Simulate many seeded trials with and without bias; report how often each mode's
    /// verdicts are wrong and its intervals cover the set bias.
    Validate(validate::ValidateArgs),
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Input CSV files, as for `analyze`.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Repetitions of each step; the table shows the fastest.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
}

#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// Input CSV files (tracks, sensors, attitude; the kind is read from the header).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Reference sensor (default: the one with the most measurements).
    #[arg(long)]
    pub reference: Option<String>,
    /// Polynomial order L of the reference fit.
    #[arg(long, default_value_t = 7)]
    pub order: usize,
    /// Tiled window length W (reference points).
    #[arg(long, default_value_t = 40)]
    pub window: usize,
    /// Manual window TARGET:T0:T1 (seconds); repeat for several. Replaces tiling.
    #[arg(long = "span", value_parser = parse_span)]
    pub spans: Vec<ManualSpan>,
    /// Write the results table here instead of stdout.
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Write the residuals export here.
    #[arg(long)]
    pub residuals: Option<PathBuf>,
    /// Write the fit export here.
    #[arg(long)]
    pub fit: Option<PathBuf>,
    /// Write per-window statistics here (`window,target,` + results columns).
    #[arg(long = "window-stats")]
    pub window_stats: Option<PathBuf>,
    /// Write statistics per target here (`target,` + results columns).
    #[arg(long = "per-target")]
    pub per_target: Option<PathBuf>,
    /// Write the calibrated table (SPEC §9) here.
    #[arg(long)]
    pub calibrated: Option<PathBuf>,
    /// Write the error-model table (SPEC §10: offsets, range gain, time bias) here.
    #[arg(long = "error-model")]
    pub error_model: Option<PathBuf>,
    /// Exclude outliers (SPEC §10.9: beyond 5 x 1.4826 x MAD) before every statistic.
    #[arg(long)]
    pub robust: bool,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// paper-set1, paper-set2, ship-trial, or large (with --rows).
    pub scenario: String,
    /// Measurements to write for `large`.
    #[arg(long, default_value_t = 1_000_000)]
    pub rows: u64,
    /// Output folder (created if needed).
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

fn parse_scenario(text: &str) -> Result<Scenario, String> {
    Scenario::from_name(text).ok_or_else(|| {
        let names: Vec<&str> = Scenario::ALL.iter().map(|s| s.name()).collect();
        format!("unknown scenario `{text}` (known: {})", names.join(", "))
    })
}

/// `TARGET:T0:T1`; the target may itself contain `:`.
fn parse_span(text: &str) -> Result<ManualSpan, String> {
    let mut parts = text.rsplitn(3, ':');
    let (Some(t1), Some(t0), Some(target)) = (parts.next(), parts.next(), parts.next()) else {
        return Err(format!("`{text}` is not TARGET:T0:T1"));
    };
    let number = |s: &str| {
        crate::analysis::io::parse_plain_decimal(s.trim())
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{s}` in `{text}` is not a number"))
    };
    if target.is_empty() {
        return Err(format!("`{text}` has no target"));
    }
    Ok(ManualSpan {
        target: target.to_owned(),
        t0: number(t0)?,
        t1: number(t1)?,
    })
}

/// Runs a parsed command and returns the process exit status.
#[must_use]
pub fn run(command: Command) -> ExitCode {
    match command {
        Command::Analyze(args) => run_analyze(&args),
        Command::Simulate(args) => run_simulate(&args),
        Command::Bench(args) => run_bench(&args),
        Command::Validate(args) => validate::run_validate(&args),
    }
}

/// The fastest of `repeat` runs of `f`, in seconds, and its last result.
fn fastest<T>(repeat: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut timed = || {
        let start = std::time::Instant::now();
        let value = f();
        (start.elapsed().as_secs_f64(), value)
    };
    let (mut best, mut last) = timed();
    for _ in 1..repeat {
        let (seconds, value) = timed();
        best = best.min(seconds);
        last = value;
    }
    (best, last)
}

fn run_bench(args: &BenchArgs) -> ExitCode {
    let bytes: u64 = args
        .files
        .iter()
        .map(|p| std::fs::metadata(p).map_or(0, |m| m.len()))
        .sum();
    let (load_s, loaded) = fastest(args.repeat, || load_paths(&args.files));
    let trial = match loaded {
        Ok(trial) => trial,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(EXIT_LOAD_ERROR);
        }
    };
    let rows: usize = trial.series.iter().map(|s| s.samples.len()).sum::<usize>() + trial.attitude.len();
    let (correct_s, corrected) = fastest(args.repeat, || correct_trial(trial.clone()));
    let settings = Settings::default();
    let (analyze_s, report) = fastest(args.repeat, || analyze(&corrected, &settings));
    let report = match report {
        Ok(r) => r,
        Err(e) => {
            eprintln!("boresight: analysis error: {e}");
            return ExitCode::from(EXIT_ANALYSIS_ERROR);
        }
    };
    let middle = &report.windows[report.windows.len() / 2];
    let (window_s, _) = fastest(args.repeat.max(20), || {
        crate::analysis::analyze::analyze_window(
            &corrected,
            &report.reference,
            &middle.window,
            settings.order,
            report.rate_mode,
        )
    });
    let (pool_s, _) = fastest(args.repeat, || {
        Report::from_windows(
            &corrected,
            &report.reference,
            &settings,
            report.windows.clone(),
            Vec::new(),
        )
    });
    let (order_s, _) = fastest(args.repeat, || {
        analyze(
            &corrected,
            &Settings {
                order: 5,
                ..settings.clone()
            },
        )
    });
    let (edit_s, manual_windows) = bench_manual_edit(&corrected, &report, args.repeat.max(20));
    let (model_s, _) = fastest(args.repeat, || error_models(&corrected, &report));
    let (sweep_s, _) = fastest(1, || {
        [3, 5, 7, 9].map(|order| {
            analyze(
                &corrected,
                &Settings {
                    order,
                    ..settings.clone()
                },
            )
            .is_ok()
        })
    });
    let mb = bytes as f64 / 1e6;
    println!("step,seconds,throughput");
    println!(
        "load ({mb:.1} MB, {rows} rows),{load_s:.4},{:.1} MB/s {:.2} M rows/s",
        mb / load_s,
        rows as f64 / load_s / 1e6
    );
    println!(
        "position correction,{correct_s:.4},{:.2} M rows/s",
        rows as f64 / correct_s / 1e6
    );
    println!(
        "tiled analysis ({} windows),{analyze_s:.4},",
        report.windows.len()
    );
    println!("change order 7 -> 5 (full re-analysis),{order_s:.4},");
    println!("re-analyse one window,{window_s:.6},");
    println!("re-pool all windows,{pool_s:.4},");
    println!("edit one of {manual_windows} manual windows (re-fit it and re-pool),{edit_s:.6},");
    println!("order sweep 3/5/7/9,{sweep_s:.4},");
    println!("error model of every sensor (SPEC §10),{model_s:.4},");
    ExitCode::SUCCESS
}

/// Times what the workbench does when the user drags one of a few hand-picked windows:
/// 20 manual spans spread over the trial, then one of them moved by a second.
fn bench_manual_edit(corrected: &CorrectedTrial, tiled: &Report, repeat: usize) -> (f64, usize) {
    let step = (tiled.windows.len() / 20).max(1);
    let spans: Vec<ManualSpan> = tiled
        .windows
        .iter()
        .step_by(step)
        .map(|w| ManualSpan {
            target: w.window.target.clone(),
            t0: w.window.t_start,
            t1: w.window.t_end,
        })
        .collect();
    let count = spans.len();
    let settings = Settings {
        windows: WindowMode::Manual(spans.clone()),
        ..tiled.settings.clone()
    };
    let Ok(before) = analyze(corrected, &settings) else {
        return (f64::NAN, count);
    };
    let mut edited = spans;
    edited[count / 2].t1 += 1.0;
    let after = Settings {
        windows: WindowMode::Manual(edited),
        ..settings
    };
    let (seconds, _) = fastest(repeat, || reanalyze(corrected, &after, Some(&before)));
    (seconds, count)
}

fn run_simulate(args: &SimulateArgs) -> ExitCode {
    let (written, what) = if args.scenario == "large" {
        let written = crate::analysis::simulate_large::write_large_trial(&args.out, args.rows, args.seed);
        (written, format!("large ({} rows)", args.rows))
    } else {
        let scenario = match parse_scenario(&args.scenario) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("boresight: {e}, or large");
                return ExitCode::from(2);
            }
        };
        (
            simulate(scenario, args.seed).write_to(&args.out),
            scenario.name().to_owned(),
        )
    };
    match written {
        Ok(paths) => {
            eprintln!(
                "boresight: wrote {} files of scenario {what} (seed {}) to {}",
                paths.len(),
                args.seed,
                args.out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("boresight: cannot write into {}: {e}", args.out.display());
            ExitCode::from(EXIT_WRITE_ERROR)
        }
    }
}

/// Writes one export of a report.
type WriteFn = fn(&Report, &mut dyn Write) -> std::io::Result<()>;

fn run_analyze(args: &AnalyzeArgs) -> ExitCode {
    let trial = match load_paths(&args.files) {
        Ok(trial) => trial,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(EXIT_LOAD_ERROR);
        }
    };
    let corrected = correct_trial(trial);
    let settings = Settings {
        reference: args.reference.clone(),
        order: args.order,
        window_len: args.window,
        windows: if args.spans.is_empty() {
            WindowMode::Tiled
        } else {
            WindowMode::Manual(args.spans.clone())
        },
        robust: args.robust,
    };
    let report = match analyze(&corrected, &settings) {
        Ok(report) => report,
        Err(e) => {
            eprintln!("boresight: analysis error: {e}");
            return ExitCode::from(EXIT_ANALYSIS_ERROR);
        }
    };
    let outputs: [(Option<&Path>, WriteFn); 6] = [
        (args.calibrated.as_deref(), |r, w| write_calibrated(r, w)),
        (args.per_target.as_deref(), |r, w| write_per_target(r, w)),
        (args.residuals.as_deref(), |r, w| write_residuals(r, w)),
        (args.fit.as_deref(), |r, w| write_fit(r, w)),
        (args.window_stats.as_deref(), |r, w| write_window_stats(r, w)),
        (args.results.as_deref(), |r, w| write_results(r, w)),
    ];
    for (path, write) in outputs {
        if let Some(path) = path
            && let Err(e) = write_atomically(path, |out| write(&report, out))
        {
            eprintln!("boresight: cannot write {}: {e}", path.display());
            return ExitCode::from(EXIT_WRITE_ERROR);
        }
    }
    if let Some(path) = &args.error_model {
        let models = error_models(&corrected, &report);
        if let Err(e) = write_atomically(path, |out| write_error_model(&models, out)) {
            eprintln!("boresight: cannot write {}: {e}", path.display());
            return ExitCode::from(EXIT_WRITE_ERROR);
        }
    }
    if args.results.is_none() {
        let stdout = std::io::stdout();
        if let Err(e) = write_results(&report, stdout.lock()) {
            eprintln!("boresight: cannot write the results to stdout: {e}");
            return ExitCode::from(EXIT_WRITE_ERROR);
        }
    }
    eprint!("{}", summary(&report));
    ExitCode::SUCCESS
}

/// The short human summary the CLI prints to stderr.
#[must_use]
pub fn summary(report: &Report) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let mode = match &report.settings.windows {
        WindowMode::Tiled => format!("tiled, W = {}", report.settings.window_len),
        WindowMode::Manual(spans) => format!("{} manual", spans.len()),
    };
    let _ = writeln!(
        s,
        "reference `{}`, order {}, windows {mode}",
        report.reference, report.settings.order
    );
    let _ = writeln!(
        s,
        "windows: {} used, {} skipped",
        report.windows.len(),
        report.skipped.len()
    );
    for skip in &report.skipped {
        let _ = writeln!(
            s,
            "  skipped: target `{}` {}..{} s: {}",
            skip.target, skip.t_start, skip.t_end, skip.reason
        );
    }
    if report.outside_attitude > 0 {
        let _ = writeln!(
            s,
            "warning: {} measurements lie outside the attitude series; the nearest attitude sample was used",
            report.outside_attitude
        );
    }
    if !report.uncovered.is_empty() {
        let _ = writeln!(
            s,
            "warning: no window covers any measurement of: {}",
            report.uncovered.join(", ")
        );
    }
    if report.validity.valid {
        let _ = writeln!(
            s,
            "reference fit: valid (K-S and chi-square pass for range, azimuth, elevation)"
        );
    } else {
        let _ = writeln!(
            s,
            "reference fit: NOT valid: {}; try another order or window length",
            report.validity.failures.join("; ")
        );
    }
    if report.calibrated_validity.valid {
        let _ = writeln!(
            s,
            "reference fit (calibrated): valid (Anderson-Darling passes for range, azimuth, elevation)"
        );
    } else {
        let _ = writeln!(
            s,
            "reference fit (calibrated): NOT valid: {}",
            report.calibrated_validity.failures.join("; ")
        );
    }
    for warning in &report.calibrated_validity.lack_of_fit {
        let _ = writeln!(s, "warning: {warning}");
    }
    for note in [report.range_rate_note(), report.robust_note()]
        .into_iter()
        .flatten()
    {
        let _ = writeln!(s, "{note}");
    }
    let _ = writeln!(s, "verdicts (paper / calibrated):");
    for sensor in report.sensors.iter().skip(1) {
        let calibrated = report.calibrated.iter().find(|c| c.sensor == sensor.sensor);
        let verdicts: Vec<String> = Parameter::ALL
            .iter()
            .map(|&p| {
                let paper = sensor.param(p);
                let cal = calibrated.map(|c| c.param(p));
                let cal_verdict = cal.map_or("-", |c| c.verdict.as_str());
                let detail = match (paper.summary, cal.and_then(|c| c.test)) {
                    (Some(sum), Some(test)) => format!(
                        "bias {:.4} {} ± {:.4} paper, ± {:.4} calibrated",
                        sum.bias,
                        p.unit(),
                        sum.ci95_high - sum.bias,
                        test.ci95_high - sum.bias,
                    ),
                    (Some(sum), None) => format!("bias {:.4} {}", sum.bias, p.unit()),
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
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_parse_with_colons_in_the_target() {
        let span = parse_span("air:1:10.5:20").unwrap();
        assert_eq!((span.target.as_str(), span.t0, span.t1), ("air:1", 10.5, 20.0));
        assert!(parse_span("10:20").is_err());
        assert!(parse_span("a:x:20").is_err());
        assert!(parse_span(":1:2").is_err());
    }
}
