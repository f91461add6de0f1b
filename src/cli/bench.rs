//! `boresight bench`: times each analysis step on the given files (the fastest of
//! several runs), the workbench's interactive edits among them. Never a timed test.

use std::fmt::Write as _;

use clap::Args;

use super::args::AnalysisArgs;
use super::exit::CliError;
use boresight_core::error_model::error_models;
use boresight_core::report::AnalysedWindows;
use boresight_core::settings::SWEEP_ORDERS;
use boresight_core::sweep::{compute_sweep, sweep_over};
use boresight_core::window_analysis::analyze_window;
use boresight_core::{
    CorrectedTrial, ManualSpan, Report, Settings, WindowMode, analyze, correct_trial, reanalyze,
};
use boresight_io::load::load_paths;

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Input CSV files, as for `analyze`.
    #[arg(required = true)]
    pub files: Vec<std::path::PathBuf>,
    #[command(flatten)]
    pub analysis: AnalysisArgs,
    /// Repetitions of each step; the table shows the fastest.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
}

/// The fastest of `repeat` runs of `f`, in seconds, and its last result.
fn fastest<T>(repeat: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    fastest_on(repeat, || (), |()| f())
}

/// [`fastest`] of `f` on a fresh `input()` each run, made outside the timing (a copy
/// of a large trial takes as long as some of the steps).
fn fastest_on<I, T>(repeat: usize, mut input: impl FnMut() -> I, mut f: impl FnMut(I) -> T) -> (f64, T) {
    let mut timed = || {
        let input = input();
        let start = std::time::Instant::now();
        let value = f(input);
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

pub fn run_bench(args: &BenchArgs) -> Result<(), CliError> {
    let bytes: u64 = args
        .files
        .iter()
        .map(|p| std::fs::metadata(p).map_or(0, |m| m.len()))
        .sum();
    let (load_s, loaded) = fastest(args.repeat, || load_paths(&args.files));
    let trial = loaded.map_err(|e| CliError::load(&e))?;
    let rows: usize = trial.series.iter().map(|s| s.samples.len()).sum::<usize>() + trial.attitude.len();
    let (correct_s, corrected) = fastest_on(args.repeat, || trial.clone(), correct_trial);
    let settings = args.analysis.settings();
    let (analyze_s, report) = fastest(args.repeat, || analyze(&corrected, &settings));
    // Shared, as in the workbench, with the order sweep below.
    let report = std::sync::Arc::new(report.map_err(|e| CliError::analysis(&e))?);
    let middle = &report.windows[report.windows.len() / 2];
    let (window_s, _) = fastest(args.repeat.max(20), || {
        analyze_window(
            &corrected,
            &report.reference,
            &middle.window,
            settings.order,
            report.rate_mode,
        )
    });
    let (pool_s, _) = fastest_on(
        args.repeat,
        || AnalysedWindows {
            reference: report.reference.clone(),
            windows: report.windows.clone(),
            skipped: report.skipped.clone(),
            rate_mode: report.rate_mode,
            reference_missing_rates: report.reference_missing_rates,
            robust: report.robust.clone(),
        },
        |analysed| Report::pool(&corrected, &settings, analysed),
    );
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
    // As the workbench computes it: the report on screen is the current order's column.
    let (sweep_s, _) = fastest(1, || {
        sweep_over(&corrected, &settings, [3, 5, 7, 9], Some(&report))
            .columns
            .len()
    });
    let (full_sweep_s, _) = fastest(1, || {
        compute_sweep(&corrected, &settings, Some(&report)).columns.len()
    });
    let mb = bytes as f64 / 1e6;
    let mut table = String::new();
    let _ = writeln!(table, "step,seconds,throughput");
    let _ = writeln!(
        table,
        "load ({mb:.1} MB, {rows} rows),{load_s:.4},{:.1} MB/s {:.2} M rows/s",
        mb / load_s,
        rows as f64 / load_s / 1e6
    );
    let _ = writeln!(
        table,
        "position correction,{correct_s:.4},{:.2} M rows/s",
        rows as f64 / correct_s / 1e6
    );
    let _ = writeln!(
        table,
        "tiled analysis ({} windows),{analyze_s:.4},",
        report.windows.len()
    );
    let _ = writeln!(table, "change order 7 -> 5 (full re-analysis),{order_s:.4},");
    let _ = writeln!(table, "re-analyse one window,{window_s:.6},");
    let _ = writeln!(table, "re-pool all windows,{pool_s:.4},");
    let _ = writeln!(
        table,
        "edit one of {manual_windows} manual windows (re-fit it and re-pool),{edit_s:.6},"
    );
    let _ = writeln!(
        table,
        "order sweep 3/5/7/9 (the current order's report reused),{sweep_s:.4},"
    );
    let _ = writeln!(
        table,
        "the workbench's order sweep {}..={},{full_sweep_s:.4},",
        SWEEP_ORDERS.start(),
        SWEEP_ORDERS.end()
    );
    let _ = writeln!(table, "error model of every sensor,{model_s:.4},");
    super::print(&table)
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
