//! `boresight batch MANIFEST.csv --out DIR`: every trial of a manifest, in parallel,
//! written as Hive-style Parquet partitions (`DIR/<table>/trial=<id>/part-0.parquet`)
//! for DuckDB or Spark to aggregate, and `DIR/summary.csv` with one line per trial.
//! A failing trial is reported there and does not stop the others.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;

use super::exit::{CliError, EXIT_USAGE, EXIT_WRITE_ERROR};
use super::session::{Plan, with_session};
use boresight_core::error_model::error_models;
use boresight_core::settings::Method;
use boresight_core::settings::Settings;
use boresight_core::stats::Verdict;
use boresight_core::{Report, analyze};
use boresight_io::output::input_guard::InputGuard;
use boresight_io::output::write_atomically;
use boresight_io::tables::kind::TableKind;
use boresight_io::tables::model::write_table;
use boresight_io::tables::{TableTag, export_file::write_table_export};
use boresight_io::user_files::manifest::{ManifestTrial, read_manifest};

/// Exit status when some trials of a batch failed (the others were written).
pub const EXIT_SOME_TRIALS_FAILED: u8 = 5;

#[derive(Debug, Args)]
pub struct BatchArgs {
    /// The manifest: a CSV with the header `trial,files` and optionally
    /// `reference,order,window,session`; files `;`-separated, relative to it.
    pub manifest: PathBuf,
    /// The folder the partitions and `summary.csv` go into (created if needed).
    #[arg(long)]
    pub out: PathBuf,
    /// Trials analysed at once (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Write the summary here instead of `DIR/summary.csv` (one per task when many
    /// tasks share DIR).
    #[arg(long)]
    pub summary: Option<PathBuf>,
    /// Exclude outliers in every trial, as `analyze --robust`.
    #[arg(long)]
    pub robust: bool,
    /// Analyse trials whose inputs do not fit together, as `analyze --allow-unmounted`
    /// (otherwise such a trial fails).
    #[arg(long = "allow-unmounted")]
    pub allow_unmounted: bool,
    /// Analyse trials whose ship moves without an attitude file, as `analyze
    /// --level-ship`.
    #[arg(long = "level-ship")]
    pub level_ship: bool,
}

/// How one trial went, for the summary.
struct TrialOutcome {
    id: String,
    seconds: f64,
    result: Result<Analysed, CliError>,
}

struct Analysed {
    reference: String,
    windows: usize,
    /// (sensor, parameter, paper verdict, calibrated verdict) of every non-reference row.
    verdicts: Vec<(String, &'static str, Verdict, Verdict)>,
}

/// Runs the batch.
///
/// # Errors
/// A damaged manifest (exit 2), an output folder that cannot be made or a summary that
/// cannot be written (exit 4), or some trials failed (exit 5, after the others were
/// written).
pub fn run_batch(args: &BatchArgs) -> Result<(), CliError> {
    let trials = read_manifest(&args.manifest).map_err(|e| CliError::load(&e))?;
    let summary_path = args
        .summary
        .clone()
        .unwrap_or_else(|| args.out.join("summary.csv"));
    let mut guard = InputGuard::of(std::iter::once(&args.manifest));
    for trial in &trials {
        for path in trial.files.iter().chain(&trial.session) {
            guard.add(path);
        }
    }
    guard.check(&summary_path).map_err(|e| CliError {
        status: EXIT_WRITE_ERROR,
        message: format!("boresight: {e}"),
    })?;
    std::fs::create_dir_all(&args.out).map_err(|e| CliError::write(&args.out.display().to_string(), &e))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .map_err(|e| CliError {
            status: EXIT_USAGE,
            message: format!("boresight: cannot start {} workers: {e}", args.jobs.unwrap_or(0)),
        })?;
    let done = AtomicUsize::new(0);
    let outcomes: Vec<TrialOutcome> = pool.install(|| {
        trials
            .par_iter()
            .map(|trial| {
                let started = Instant::now();
                let result = run_trial(
                    trial,
                    &args.out,
                    args.robust,
                    (args.allow_unmounted, args.level_ship),
                );
                let outcome = TrialOutcome {
                    id: trial.id.clone(),
                    seconds: started.elapsed().as_secs_f64(),
                    result,
                };
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, trials.len(), &outcome);
                outcome
            })
            .collect()
    });
    write_atomically(&summary_path, |out| write_summary(&outcomes, out))
        .map_err(|e| CliError::write(&summary_path.display().to_string(), &e))?;
    let failed = outcomes.iter().filter(|o| o.result.is_err()).count();
    eprintln!(
        "boresight: {} of {} trials analysed into {}; summary in {}",
        outcomes.len() - failed,
        outcomes.len(),
        args.out.display(),
        summary_path.display()
    );
    if failed > 0 {
        return Err(CliError {
            status: EXIT_SOME_TRIALS_FAILED,
            message: format!(
                "boresight: {failed} of {} trials failed (see {})",
                outcomes.len(),
                summary_path.display()
            ),
        });
    }
    Ok(())
}

/// One line per finished trial; on a terminal it starts with a bar of the batch.
fn progress(finished: usize, total: usize, outcome: &TrialOutcome) {
    const WIDTH: usize = 24;
    let filled = finished * WIDTH / total.max(1);
    let bar = format!("[{}{}] ", "#".repeat(filled), "-".repeat(WIDTH - filled));
    let bar = if std::io::stderr().is_terminal() {
        bar.as_str()
    } else {
        ""
    };
    let what = match &outcome.result {
        Ok(_) => "done".to_owned(),
        Err(e) => format!("FAILED: {}", e.message),
    };
    eprintln!(
        "{bar}{finished}/{total} {} {what} ({:.1} s)",
        outcome.id, outcome.seconds
    );
}

/// The trial's plan: its files and manifest settings, over its session when it has one.
fn plan_of(trial: &ManifestTrial, robust: bool) -> Result<Plan, CliError> {
    let defaults = Settings::default();
    let own = Plan {
        files: trial.files.clone(),
        settings: Settings {
            reference: trial.reference.clone(),
            order: trial.order.unwrap_or(defaults.order),
            window_len: trial.window.unwrap_or(defaults.window_len),
            robust,
            ..defaults
        },
        method: Method::Calibrated,
        profiles: Vec::new(),
        date: None,
        rename: None,
        limits: None,
        trial: trial.id.clone(),
    };
    let Some(session) = &trial.session else {
        return Ok(own);
    };
    // The manifest's cells win over the session's values, as flags typed on `analyze` do.
    let typed: Vec<String> = [
        ("reference", trial.reference.is_some()),
        ("order", trial.order.is_some()),
        ("window", trial.window.is_some()),
        ("robust", robust),
    ]
    .iter()
    .filter(|(_, given)| *given)
    .map(|(id, _)| (*id).to_owned())
    .collect();
    with_session(own, session, &typed)
}

/// Analyses one trial and writes its partitions (replacing those of an earlier run).
fn run_trial(
    trial: &ManifestTrial,
    out: &Path,
    robust: bool,
    (allow_unmounted, level_ship): (bool, bool),
) -> Result<Analysed, CliError> {
    let partitions: Vec<PathBuf> = TableKind::ALL
        .iter()
        .map(|table| {
            out.join(table.partition_name())
                .join(format!("trial={}", trial.id))
        })
        .collect();
    let plan = plan_of(trial, robust);
    // The partitions are emptied first: none may hold a file this trial reads.
    let mut guard = InputGuard::of(trial.files.iter().chain(&trial.session));
    if let Ok(plan) = &plan {
        for path in plan.files.iter().chain(&plan.rename) {
            guard.add(path);
        }
    }
    for folder in &partitions {
        if let Some(input) = guard.first_inside(folder) {
            return Err(CliError {
                status: EXIT_WRITE_ERROR,
                message: format!(
                    "boresight: {} holds the input {}, and a batch empties it; move the input or choose another --out",
                    folder.display(),
                    input.display()
                ),
            });
        }
    }
    // A failed rerun must not leave the last run's tables to be read as this one's.
    for folder in &partitions {
        if folder.exists() {
            std::fs::remove_dir_all(folder)
                .map_err(|e| CliError::write(&folder.display().to_string(), &e))?;
        }
    }
    let plan = plan?;
    let corrected = plan.load()?;
    CliError::refuse_mismatched(&corrected.trial, allow_unmounted, level_ship)?;
    let report = analyze(&corrected, &plan.settings).map_err(|e| CliError::analysis(&e))?;
    let models = error_models(&corrected, &report);
    let tag = TableTag {
        trial: trial.id.clone(),
        epoch_unix_s: corrected.trial.epoch_unix_s,
    };
    for (table, folder) in TableKind::ALL.iter().zip(&partitions) {
        std::fs::create_dir_all(folder).map_err(|e| CliError::write(&folder.display().to_string(), &e))?;
        let path = folder.join("part-0.parquet");
        let written = write_table_export(&path, &tag, |w| table.write(&report, &models, w));
        written.map_err(|e| CliError::write(&path.display().to_string(), &e))?;
    }
    Ok(Analysed {
        reference: report.reference.clone(),
        windows: report.windows.len(),
        verdicts: verdicts(&report),
    })
}

/// Both methods' verdicts of every sensor but the reference, in table order.
fn verdicts(report: &Report) -> Vec<(String, &'static str, Verdict, Verdict)> {
    report
        .sensors
        .iter()
        .filter(|s| s.sensor != report.reference)
        .flat_map(|sensor| {
            let calibrated = report.calibrated.iter().find(|c| c.sensor == sensor.sensor);
            sensor.parameters().into_iter().map(move |p| {
                let paper = sensor.param(p).verdict;
                let cal = calibrated.map_or(Verdict::Undetermined, |c| c.param(p).verdict);
                (sensor.sensor.clone(), p.name(), paper, cal)
            })
        })
        .collect()
}

const SUMMARY_COLUMNS: [&str; 9] = [
    "trial",
    "status",
    "seconds",
    "reference",
    "windows",
    "biased",
    "biased_calibrated",
    "verdicts",
    "message",
];

/// `summary.csv`: one line per trial, in manifest order. `verdicts` lists
/// `sensor parameter paper/calibrated` for every row, `;`-separated; `biased` counts
/// the rows the paper's test finds biased, `biased_calibrated` the calibrated test's.
fn write_summary(outcomes: &[TrialOutcome], out: &mut dyn std::io::Write) -> std::io::Result<()> {
    let rows = outcomes.iter().map(|o| {
        let seconds = format!("{:.3}", o.seconds);
        match &o.result {
            Ok(a) => {
                let biased = |calibrated: bool| {
                    a.verdicts
                        .iter()
                        .filter(|(_, _, paper, cal)| {
                            *(if calibrated { cal } else { paper }) == Verdict::Biased
                        })
                        .count()
                        .to_string()
                };
                let listed: Vec<String> = a
                    .verdicts
                    .iter()
                    .map(|(s, p, paper, cal)| format!("{s} {p} {}/{}", paper.as_str(), cal.as_str()))
                    .collect();
                vec![
                    o.id.clone(),
                    "ok".into(),
                    seconds,
                    a.reference.clone(),
                    a.windows.to_string(),
                    biased(false),
                    biased(true),
                    listed.join("; "),
                    String::new(),
                ]
            }
            Err(e) => vec![
                o.id.clone(),
                "failed".into(),
                seconds,
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                e.message.clone(),
            ],
        }
    });
    write_table(out, &SUMMARY_COLUMNS, rows)
}
