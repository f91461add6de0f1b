//! The headless commands: `analyze`, `simulate`, `convert`, `bench` and `validate`. Thin callers
//! of the logic layer; every failure becomes one [`CliError`], printed once in [`run`].

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use args::parse_scenario;

mod args;
mod batch;
mod bench;
mod exit;
mod session;
mod summary;
mod validate;

pub use args::{AnalysisArgs, FitArgs};
pub use batch::EXIT_SOME_TRIALS_FAILED;
pub use exit::{CliError, EXIT_ANALYSIS_ERROR, EXIT_LOAD_ERROR, EXIT_USAGE, EXIT_WRITE_ERROR};
pub use summary::summary;

use boresight_core::error_model::error_models;
use boresight_core::settings::Method;
use boresight_core::{CorrectedTrial, Report, analyze};
use boresight_io::asterix::AsterixClock;
use boresight_io::export::write_converted;
use boresight_io::export::{write_atomically, write_results};
use boresight_io::input_guard::{InputGuard, same_output_twice};
use boresight_io::profile::ImportProfile;
use boresight_io::session_file::session_name;
use boresight_io::table_export::{TableTag, trial_name_of, write_table_export};
use boresight_io::table_kind::TableKind;
use boresight_sim::simulate::{
    ASTERIX_EPOCH_S, ASTERIX_RENAME_FILE, Scenario, SimulationOptions, simulate_with,
};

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
    Analyze(Box<AnalyzeArgs>),
    /// Write a simulated trial (tracks, sensors, attitude, truth.json) into a folder.
    Simulate(SimulateArgs),
    /// Convert ASTERIX CAT048 recordings into a tracks CSV of range and azimuth.
    Convert(ConvertArgs),
    /// Time loading, correction, analysis, one-window re-analysis and the order sweep.
    Bench(bench::BenchArgs),
    /// Analyse every trial of a manifest in parallel into Hive-style Parquet partitions
    /// (`DIR/results/trial=<id>/part-0.parquet`, …) and `DIR/summary.csv`.
    Batch(batch::BatchArgs),
    /// Simulate many seeded trials with and without bias; report how often each mode's
    /// verdicts are wrong and its intervals cover the set bias.
    Validate(validate::ValidateArgs),
    /// Write an import profile to fill in for a file whose columns Boresight does not
    /// know: its header's columns, its delimiter, and the sensor, target and time
    /// fields a file cannot say. Then load the file with `analyze --profile`.
    Profile(ProfileArgs),
}

#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// The file to describe (its header is read).
    pub file: PathBuf,
    /// Write the profile here (default: stdout). An existing file is never replaced.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// Input CSV files (tracks, sensors, attitude; the kind is read from the header).
    /// With --session: files that replace the session's inputs (re-pointing them).
    #[arg(required_unless_present = "session")]
    pub files: Vec<PathBuf>,
    /// Analyse as a saved session (`.boresight.json`) says: its inputs, every setting,
    /// its manual windows, profiles, renames and date. Flags typed here win over it.
    #[arg(long)]
    pub session: Option<PathBuf>,
    /// Save this analysis as a session file, its inputs relative to it.
    #[arg(long = "save-session")]
    pub save_session: Option<PathBuf>,
    /// The trial's name in the summary, the report's title and Parquet exports (default: the session's name, else the
    /// folder of the first input file).
    #[arg(long)]
    pub trial: Option<String>,
    /// Analyse although the inputs do not fit together: a mounting position under a
    /// name no sensor has while a sensor has none, or attitude or ownship covering
    /// none of the tracks' times (otherwise exit 3). They stay warnings in the summary.
    #[arg(long = "allow-unmounted")]
    pub allow_unmounted: bool,
    /// The session flags the user typed (filled in by [`parse_cli`]).
    #[arg(skip)]
    pub typed: Vec<String>,
    #[command(flatten)]
    pub analysis: AnalysisArgs,
    /// Write the results table here instead of stdout. Every FILE may be `-` for stdout;
    /// a table export whose FILE ends in `.parquet` is written as Parquet.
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
    /// Write the calibrated table (the reference fit's error in every interval) here.
    #[arg(long)]
    pub calibrated: Option<PathBuf>,
    /// Write the error-model table (offsets, range gain, range-rate offset, time bias) here.
    #[arg(long = "error-model")]
    pub error_model: Option<PathBuf>,
    /// Limits for acceptance against tolerances: a CSV
    /// `sensor,parameter,unit,bias_limit,precision_limit` (`*` for every sensor but the
    /// reference). The summary then says, per sensor, whether each bias and precision
    /// is within its limit, exceeds it, or the trial cannot show either.
    #[arg(long)]
    pub limits: Option<PathBuf>,
    /// Write the acceptance table here (it needs --limits, or a session with limits).
    #[arg(long)]
    pub acceptance: Option<PathBuf>,
    /// Write the trial report here: one self-contained HTML file (verdicts, both
    /// methods' tables, plots, settings, warnings, provenance). It runs the order sweep.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// The method whose table leads the report (the other is folded).
    #[arg(long, value_parser = method_named, default_value = "calibrated")]
    pub method: Method,
    /// An import profile (JSON) mapping a file's own column names to Boresight's;
    /// repeat for several. It applies to each file whose header has one of its columns.
    #[arg(long = "profile")]
    pub profiles: Vec<PathBuf>,
    /// The UTC date (YYYY-MM-DD) of times of day: ASTERIX recordings, and NMEA
    /// sentences when the log has no ZDA or RMC sentence (a log's own dates win).
    #[arg(long, value_parser = boresight_core::clock::parse_date_days)]
    pub date: Option<i64>,
    /// A CSV of renames `sensor,target,as_sensor,as_target` (target `*`: any), applied
    /// on load: a radar's `SAC-SIC` and track numbers become the trial's names.
    #[arg(long)]
    pub rename: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// ASTERIX recordings (raw blocks or pcap captures), in time order.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// The UTC date (YYYY-MM-DD) of the first record's time of day.
    #[arg(long, value_parser = boresight_core::clock::parse_date_days)]
    pub date: i64,
    /// The tracks CSV to write (`time_utc,sensor,target,range_m,azimuth_deg`).
    #[arg(long)]
    pub out: PathBuf,
    /// Renames as for `analyze --rename`.
    #[arg(long)]
    pub rename: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario (`large`: a big trial for benchmarks, with --rows).
    #[arg(value_parser = args::simulate_scenario_names())]
    pub scenario: String,
    /// Measurements to write for `large`.
    #[arg(long, default_value_t = 1_000_000)]
    pub rows: u64,
    /// Output folder (created if needed).
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// ship-partial: write the 2-D radar as an ASTERIX CAT048 recording (`surv.ast`)
    /// with a rename file for its names; the other files get clock times.
    #[arg(long)]
    pub asterix: bool,
}

/// Parses the command line, noting which of `analyze`'s flags were typed (so that a
/// session's values give way only to those).
///
/// # Errors
/// Clap's usage error, or its `--help` and `--version` output.
pub fn parse_cli() -> Result<Cli, clap::Error> {
    use clap::{CommandFactory as _, FromArgMatches as _};
    let matches = Cli::command().try_get_matches()?;
    let mut cli = Cli::from_arg_matches(&matches)?;
    if let (Some(Command::Analyze(args)), Some(analyze)) =
        (&mut cli.command, matches.subcommand_matches("analyze"))
    {
        args.typed = session::typed_flags(analyze);
    }
    Ok(cli)
}

/// Runs a parsed command and returns the process exit status.
#[must_use]
pub fn run(command: Command) -> ExitCode {
    let outcome = match command {
        Command::Analyze(args) => run_analyze(&args),
        Command::Simulate(args) => run_simulate(&args),
        Command::Convert(args) => run_convert(&args),
        Command::Bench(args) => bench::run_bench(&args),
        Command::Batch(args) => batch::run_batch(&args),
        Command::Validate(args) => validate::run_validate(&args),
        Command::Profile(args) => run_profile(&args),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) if error.is_quiet_end() => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("{}", error.message);
            ExitCode::from(error.status)
        }
    }
}

/// `--method paper|calibrated`.
fn method_named(name: &str) -> Result<Method, String> {
    Method::from_name(name).ok_or_else(|| format!("`{name}` is not a method: paper or calibrated"))
}

/// method §13: ASTERIX files to one tracks CSV, rows in file order, duplicates removed.
fn run_convert(args: &ConvertArgs) -> Result<(), CliError> {
    let mut guard = InputGuard::of(&args.files);
    if let Some(rename) = &args.rename {
        guard.add(rename);
    }
    refuse_overwrites(&guard, &[args.out.as_path()])?;
    let renames = session::read_renames(args.rename.as_deref())?;
    let mut clock = AsterixClock::new(args.date);
    let mut rows = Vec::new();
    let mut reports = Vec::new();
    for path in &args.files {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| {
            CliError::load(&boresight_core::error::LoadError::file(
                &name,
                format!("cannot read file: {e}"),
            ))
        })?;
        if boresight_io::asterix::recognise_named(&name, &bytes).is_none() {
            return Err(CliError::load(&boresight_core::error::LoadError::AtByte {
                file: name,
                offset: 0,
                message: boresight_io::asterix::why_not_asterix(&bytes),
            }));
        }
        let (file_rows, counts) = clock.read(&name, &bytes).map_err(|e| CliError::load(&e))?;
        rows.extend(file_rows);
        reports.push(counts);
    }
    if let Some(renames) = &renames {
        for row in &mut rows {
            renames.rename(&mut row.sensor, &mut row.target);
        }
    }
    export(&args.out, |out| write_converted(&rows, out))?;
    for counts in &reports {
        eprintln!("{counts}");
    }
    eprintln!("boresight: wrote {} rows to {}", rows.len(), args.out.display());
    Ok(())
}

/// A skeleton import profile for one file, to stdout or a new file.
fn run_profile(args: &ProfileArgs) -> Result<(), CliError> {
    use boresight_core::error::LoadError;
    use boresight_io::profile::{Preview, skeleton_profile};
    let name = args.file.display().to_string();
    let bytes = std::fs::read(&args.file)
        .map_err(|e| CliError::load(&LoadError::file(&name, format!("cannot read file: {e}"))))?;
    let preview = Preview::of(&name, &bytes, None, 0).map_err(|e| CliError::load(&e))?;
    if preview.header.is_empty() {
        return Err(CliError::load(&LoadError::at(
            &name,
            1,
            1,
            "file is empty (no header row)",
        )));
    }
    let stem = args
        .file
        .file_stem()
        .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned());
    let text = skeleton_profile(&stem, &preview);
    let Some(out) = &args.out else {
        return print(&text);
    };
    refuse_overwrites(&InputGuard::of([&args.file]), &[out.as_path()])?;
    if out.exists() {
        return Err(CliError {
            status: EXIT_WRITE_ERROR,
            message: format!(
                "boresight: {} exists and is not replaced; choose another path, or delete it first",
                out.display()
            ),
        });
    }
    export(out, |w| w.write_all(text.as_bytes()))?;
    eprintln!(
        "boresight: wrote {}; fill in its columns, then: boresight analyze … --profile {}",
        out.display(),
        out.display()
    );
    Ok(())
}

fn run_simulate(args: &SimulateArgs) -> Result<(), CliError> {
    let (written, what) = if args.scenario == "large" {
        let written = boresight_sim::simulate_large::write_large_trial(&args.out, args.rows, args.seed);
        (written, format!("large ({} rows)", args.rows))
    } else {
        let scenario = parse_scenario(&args.scenario).map_err(|e| CliError {
            status: EXIT_LOAD_ERROR,
            message: format!("boresight: {e}, or large"),
        })?;
        if args.asterix && scenario != Scenario::ShipPartial {
            return Err(CliError {
                status: EXIT_USAGE,
                message: "boresight: --asterix goes with the ship-partial scenario only".into(),
            });
        }
        let options = SimulationOptions {
            asterix: args.asterix,
            ..SimulationOptions::default()
        };
        (
            simulate_with(scenario, args.seed, options).write_to(&args.out),
            scenario.name().to_owned(),
        )
    };
    let paths = written.map_err(|e| CliError::write(&format!("into {}", args.out.display()), &e))?;
    eprintln!(
        "boresight: wrote {} files of scenario {what} (seed {}) to {}",
        paths.len(),
        args.seed,
        args.out.display()
    );
    if args.asterix {
        let dir = args.out.display();
        eprintln!(
            "boresight: analyse it with: boresight analyze {dir}/*.csv {dir}/surv.ast --date {} --rename {dir}/{ASTERIX_RENAME_FILE}",
            boresight_core::clock::epoch_text(ASTERIX_EPOCH_S)
                .get(..10)
                .unwrap_or("")
        );
    }
    if args.scenario == Scenario::GeoTrial.name() {
        let dir = args.out.display();
        eprintln!(
            "boresight: analyse it with: boresight analyze {dir}/*.csv {dir}/nav.nmea --profile {dir}/srch-profile.json"
        );
    }
    Ok(())
}

/// Writes one export to `path`, or to stdout for `-` (a closed stdout ends the command
/// quietly: [`CliError::stdout`]).
pub(crate) fn export(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    if path == Path::new("-") {
        let stdout = std::io::stdout();
        let mut out = std::io::BufWriter::new(stdout.lock());
        return write(&mut out)
            .and_then(|()| out.flush())
            .map_err(|e| CliError::stdout(&e));
    }
    write_atomically(path, |out| write(out)).map_err(|e| CliError::write(&path.display().to_string(), &e))
}

/// Prints `text` to stdout, as [`export`] writes to `-`.
pub(crate) fn print(text: &str) -> Result<(), CliError> {
    export(Path::new("-"), |out| out.write_all(text.as_bytes()))
}

/// Writes one table export: as [`export`], but Parquet when `path` ends in `.parquet`.
fn export_table(
    path: &Path,
    tag: &TableTag,
    write_csv: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    if path == Path::new("-") {
        return export(path, write_csv);
    }
    write_table_export(path, tag, write_csv).map_err(|e| CliError::write(&path.display().to_string(), &e))
}

/// What `analyze` runs on: its own flags, or a session's values where it has one.
fn plan_of(args: &AnalyzeArgs) -> Result<session::Plan, CliError> {
    let own = session::Plan {
        files: args.files.clone(),
        settings: args.analysis.settings(),
        method: args.method,
        profiles: args
            .profiles
            .iter()
            .map(|p| ImportProfile::from_path(p))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| CliError::load(&e))?,
        date: args.date,
        rename: args.rename.clone(),
        limits: args.limits.clone(),
        trial: args.trial.clone().unwrap_or_else(|| match &args.session {
            Some(session) => session_name(session),
            None => trial_name_of(args.files.first().map(PathBuf::as_path)),
        }),
    };
    match &args.session {
        Some(path) => session::with_session(own, path, &args.typed),
        None => Ok(own),
    }
}

fn run_analyze(args: &AnalyzeArgs) -> Result<(), CliError> {
    let plan = plan_of(args)?;
    refuse_overwrites(&analyze_inputs(args, &plan), &analyze_outputs(args))?;
    if args.acceptance.is_some() && plan.limits.is_none() {
        return Err(CliError {
            status: EXIT_USAGE,
            message: "boresight: --acceptance needs the limits to judge against: give --limits FILE".into(),
        });
    }
    let limits = plan
        .limits
        .as_deref()
        .map(boresight_io::limits::read_limits)
        .transpose()
        .map_err(|e| CliError::load(&e))?;
    let corrected = plan.load()?;
    CliError::refuse_mismatched(&corrected.trial, args.allow_unmounted)?;
    // Shared with the order sweep of `--report`, which reuses it for its order.
    let report =
        std::sync::Arc::new(analyze(&corrected, &plan.settings).map_err(|e| CliError::analysis(&e))?);
    if let Some(path) = &args.save_session {
        let json = session::session_of(path, &plan)?.to_json();
        export(path, |out| out.write_all(json.as_bytes()))?;
    }
    let models = args
        .error_model
        .as_ref()
        .map(|_| error_models(&corrected, &report));
    let outputs = [
        (args.calibrated.as_deref(), TableKind::Calibrated),
        (args.per_target.as_deref(), TableKind::PerTarget),
        (args.residuals.as_deref(), TableKind::Residuals),
        (args.fit.as_deref(), TableKind::Fit),
        (args.window_stats.as_deref(), TableKind::WindowStats),
        (args.results.as_deref(), TableKind::Results),
        (args.error_model.as_deref(), TableKind::ErrorModel),
    ];
    let tag = TableTag {
        trial: plan.trial.clone(),
        epoch_unix_s: corrected.trial.epoch_unix_s,
    };
    for (path, table) in outputs {
        if let Some(path) = path {
            let models = models.as_deref().unwrap_or_default();
            export_table(path, &tag, |out| table.write(&report, models, out))?;
        }
    }
    let acceptance = limits
        .as_ref()
        .map(|limits| boresight_core::acceptance::acceptance(&report, limits));
    if let (Some(path), Some(rows)) = (&args.acceptance, &acceptance) {
        export_table(path, &tag, |out| {
            boresight_io::acceptance_table::write_acceptance(rows, out)
        })?;
    }
    let notices = boresight_core::notices::notices(&corrected, &report, limits.as_ref());
    if let Some(path) = &args.report {
        let html = trial_report(&plan, &corrected, &report, models.as_deref(), limits.as_ref())?;
        export(path, |out| out.write_all(html.as_bytes()))?;
    }
    if args.results.is_none() {
        export(Path::new("-"), |out| write_results(&report, out))?;
    }
    eprint!(
        "{}",
        summary(&corrected, &report, &notices, &plan.context(), models.as_deref())
    );
    if let (Some(limits), Some(rows)) = (&limits, &acceptance) {
        eprint!("{}", acceptance_summary(limits, rows, &report.reference));
    }
    // The process ends next and hands its memory back at once; freeing a day's trial
    // and report block by block first took 0.18 s of a 10 s run at 17 M rows.
    std::mem::forget(report);
    std::mem::forget(corrected);
    Ok(())
}

/// The summary's acceptance lines, one per sensor (limits for sensors the trial lacks
/// are among the notices).
fn acceptance_summary(
    limits: &boresight_core::acceptance::Limits,
    rows: &[boresight_core::acceptance::AcceptanceRow],
    reference: &str,
) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "acceptance against {} (bias: 90 % interval inside ± the limit; precision: 95 % interval below it):",
        limits.file
    );
    if rows.is_empty() {
        let _ = writeln!(s, "  no sensor of the trial has a limit");
    }
    for line in summary::acceptance_lines(rows, reference) {
        let _ = writeln!(s, "  {line}");
    }
    s
}

/// Every file `analyze` reads: the trial's files, profiles, renames, limits and the
/// session.
fn analyze_inputs(args: &AnalyzeArgs, plan: &session::Plan) -> InputGuard {
    let mut guard = InputGuard::of(plan.files.iter().chain(&args.files).chain(&args.profiles));
    for path in plan
        .rename
        .iter()
        .chain(&args.rename)
        .chain(&args.session)
        .chain(&args.limits)
    {
        guard.add(path);
    }
    guard
}

/// Every file `analyze` was asked to write.
fn analyze_outputs(args: &AnalyzeArgs) -> Vec<&Path> {
    [
        &args.save_session,
        &args.calibrated,
        &args.per_target,
        &args.residuals,
        &args.fit,
        &args.window_stats,
        &args.results,
        &args.error_model,
        &args.acceptance,
        &args.report,
    ]
    .into_iter()
    .filter_map(|p| p.as_deref())
    .collect()
}

/// Refuses, before anything is read or written, an output that would replace an input
/// or that a second output of the same run would replace (exit 4).
fn refuse_overwrites(guard: &InputGuard, outputs: &[&Path]) -> Result<(), CliError> {
    let refuse = |message: String| CliError {
        status: EXIT_WRITE_ERROR,
        message: format!("boresight: {message}"),
    };
    for output in outputs {
        guard.check(output).map_err(|e| refuse(e.to_string()))?;
    }
    match same_output_twice(outputs) {
        Some((first, second)) => Err(refuse(format!(
            "{} and {} name the same file; give each output its own path",
            first.display(),
            second.display()
        ))),
        None => Ok(()),
    }
}

/// The trial report of this analysis, with the order sweep and the command line.
fn trial_report(
    plan: &session::Plan,
    corrected: &CorrectedTrial,
    report: &std::sync::Arc<Report>,
    models: Option<&[boresight_core::error_model::SensorErrorModel]>,
    limits: Option<&boresight_core::acceptance::Limits>,
) -> Result<String, CliError> {
    use boresight_io::report_html::{ReportInput, ReportRequest, build_report};
    let produced_by = std::iter::once("boresight".to_owned())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    build_report(
        ReportRequest {
            corrected,
            report,
            sweep: None,
            error_models: models,
            first: plan.method,
            limits,
            produced_by,
            context: plan.context(),
            inputs: plan.files.iter().map(|path| ReportInput::File(path)).collect(),
        },
        |_| {},
    )
    .map_err(|e| CliError::write("the report's input files", &e))
}
