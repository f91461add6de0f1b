//! `boresight analyze`: load, analyse, write the asked exports and the results table,
//! and print the summary.

use std::path::{Path, PathBuf};

use clap::Args;

use super::args::AnalysisArgs;
use super::exit::{CliError, EXIT_USAGE};
use super::summary::{self, summary};
use super::{export, export_table, refuse_overwrites, session};

use boresight_core::error_model::error_models;
use boresight_core::settings::Method;
use boresight_core::{CorrectedTrial, Report, analyze};
use boresight_io::load::profile::ImportProfile;
use boresight_io::output::input_guard::InputGuard;
use boresight_io::tables::export::write_results;
use boresight_io::tables::kind::TableKind;
use boresight_io::tables::{TableTag, export_file::trial_name_of};
use boresight_io::user_files::session::session_name;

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
    /// The ship was level and pointed north throughout: analyse an ownship that moves
    /// without an attitude file (otherwise exit 3, as every angle would be wrong).
    #[arg(long = "level-ship")]
    pub level_ship: bool,
    /// The session flags the user typed (filled in by [`super::parse_cli`]).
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
    /// repeat for several. It applies to each file whose header has one of its own
    /// columns, or that its `files` names; `FILE=PROFILE` binds it to FILE alone.
    #[arg(long = "profile", value_name = "[FILE=]PROFILE", value_parser = profile_arg)]
    pub profiles: Vec<ProfileArg>,
    /// The UTC date (YYYY-MM-DD) of times of day: ASTERIX recordings, and NMEA
    /// sentences when the log has no ZDA or RMC sentence (a log's own dates win).
    #[arg(long, value_parser = boresight_core::clock::parse_date_days)]
    pub date: Option<i64>,
    /// A CSV of renames `sensor,target,as_sensor,as_target` (target `*`: any), applied
    /// on load: a radar's `SAC-SIC` and track numbers become the trial's names.
    #[arg(long)]
    pub rename: Option<PathBuf>,
}

/// One `--profile`: the profile's file, and the one input file it is bound to.
#[derive(Debug, Clone)]
pub struct ProfileArg {
    pub file: Option<PathBuf>,
    pub profile: PathBuf,
}

/// `--profile PROFILE` or `--profile FILE=PROFILE`.
#[allow(clippy::unnecessary_wraps)] // clap's value parsers return a Result
fn profile_arg(text: &str) -> Result<ProfileArg, String> {
    let unbound = || ProfileArg {
        file: None,
        profile: text.into(),
    };
    if Path::new(text).is_file() {
        return Ok(unbound());
    }
    // File names may hold `=` too: the first split whose profile is a file, else the
    // first `=` (and the profile's read error names what was not found).
    let splits: Vec<(&str, &str)> = text
        .match_indices('=')
        .map(|(i, _)| (&text[..i], &text[i + 1..]))
        .filter(|(file, _)| !file.is_empty())
        .collect();
    let chosen = splits
        .iter()
        .find(|(_, profile)| Path::new(profile).is_file())
        .or(splits.first());
    Ok(chosen.map_or_else(unbound, |(file, profile)| ProfileArg {
        file: Some(file.into()),
        profile: profile.into(),
    }))
}

/// `profile` bound to the one file of `files` that `file` names (compared as the file
/// system resolves them): its `files` is that file as the load names it.
fn bind(mut profile: ImportProfile, file: &Path, files: &[PathBuf]) -> Result<ImportProfile, CliError> {
    let key = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let Some(input) = files.iter().find(|f| key(f) == key(file)) else {
        return Err(CliError {
            status: EXIT_USAGE,
            message: format!(
                "boresight: --profile {}={}: {} is not one of the files analysed; give it among them",
                file.display(),
                profile.origin.clone().unwrap_or_default(),
                file.display()
            ),
        });
    };
    profile.files = vec![input.display().to_string()];
    Ok(profile)
}

/// `--method paper|calibrated`.
fn method_named(name: &str) -> Result<Method, String> {
    Method::from_name(name).ok_or_else(|| format!("`{name}` is not a method: paper or calibrated"))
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
            .map(|p| ImportProfile::from_path(&p.profile))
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
    let mut plan = match &args.session {
        Some(path) => session::with_session(own, path, &args.typed)?,
        None => own,
    };
    // The profiles typed are the plan's (a session's give way to them): bind them to
    // their files among the plan's, which a session may have given.
    if args.session.is_none() || args.typed.iter().any(|t| t == "profiles") {
        let profiles = std::mem::take(&mut plan.profiles);
        plan.profiles = profiles
            .into_iter()
            .zip(&args.profiles)
            .map(|(profile, arg)| {
                if let Some(file) = &arg.file {
                    return bind(profile, file, &plan.files);
                }
                profile.check_applies().map_err(|e| CliError::load(&e))?;
                Ok(profile)
            })
            .collect::<Result<_, _>>()?;
    }
    Ok(plan)
}

pub(crate) fn run_analyze(args: &AnalyzeArgs) -> Result<(), CliError> {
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
        .map(boresight_io::user_files::limits::read_limits)
        .transpose()
        .map_err(|e| CliError::load(&e))?;
    let corrected = plan.load()?;
    CliError::refuse_mismatched(&corrected.trial, args.allow_unmounted, args.level_ship)?;
    // Shared with the order sweep of `--report`, which reuses it for its order.
    let report =
        std::sync::Arc::new(analyze(&corrected, &plan.settings).map_err(|e| CliError::analysis(&e))?);
    if let Some(path) = &args.save_session {
        let json = session::session_of(path, &plan)?.to_json();
        export(path, |out| out.write_all(json.as_bytes()))?;
    }
    // Every analysis runs the error model: its time bias is what tells a clock error
    // from a poor sensor (docs/method.md, "Plausibility checks"). The summary prints
    // its table only when asked.
    let all_models = error_models(&corrected, &report);
    let models = args.error_model.as_ref().map(|_| all_models.as_slice());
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
            export_table(path, &tag, |out| table.write(&report, &all_models, out))?;
        }
    }
    let acceptance = limits
        .as_ref()
        .map(|limits| boresight_core::acceptance::acceptance(&report, limits));
    if let (Some(path), Some(rows)) = (&args.acceptance, &acceptance) {
        export_table(path, &tag, |out| {
            boresight_io::tables::acceptance::write_acceptance(rows, out)
        })?;
    }
    let notices = boresight_core::notices::notices(&corrected, &report, limits.as_ref(), Some(&all_models));
    if let Some(path) = &args.report {
        let html = trial_report(&plan, &corrected, &report, &all_models, limits.as_ref())?;
        export(path, |out| out.write_all(html.as_bytes()))?;
    }
    if args.results.is_none() {
        export(Path::new("-"), |out| write_results(&report, out))?;
    }
    eprint!(
        "{}",
        summary(&corrected, &report, &notices, &plan.context(), models)
    );
    if let (Some(limits), Some(rows)) = (&limits, &acceptance) {
        let dropped = boresight_core::acceptance::not_assessed(&corrected.trial, &report, limits);
        eprint!(
            "{}",
            acceptance_summary(limits, rows, &dropped, &report.reference)
        );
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
    not_assessed: &[(String, String)],
    reference: &str,
) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "acceptance against {} (bias: 90 % interval inside ± the limit; precision: 95 % interval below it):",
        limits.file
    );
    if rows.is_empty() && not_assessed.is_empty() {
        let _ = writeln!(s, "  no sensor of the trial has a limit");
    }
    for line in summary::acceptance_lines(rows, reference) {
        let _ = writeln!(s, "  {line}");
    }
    for (sensor, why) in not_assessed {
        let _ = writeln!(s, "  {sensor}: not assessed: {why}");
    }
    s
}

/// Every file `analyze` reads: the trial's files, profiles, renames, limits and the
/// session.
fn analyze_inputs(args: &AnalyzeArgs, plan: &session::Plan) -> InputGuard {
    let profiles = args.profiles.iter().map(|p| &p.profile);
    let mut guard = InputGuard::of(plan.files.iter().chain(&args.files).chain(profiles));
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

/// The trial report of this analysis, with the order sweep and the command line.
fn trial_report(
    plan: &session::Plan,
    corrected: &CorrectedTrial,
    report: &std::sync::Arc<Report>,
    models: &[boresight_core::error_model::SensorErrorModel],
    limits: Option<&boresight_core::acceptance::Limits>,
) -> Result<String, CliError> {
    use boresight_io::report::html::{ReportInput, ReportRequest, build_report};
    let produced_by = std::iter::once("boresight".to_owned())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    build_report(
        ReportRequest {
            corrected,
            report,
            sweep: None,
            error_models: Some(models),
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
