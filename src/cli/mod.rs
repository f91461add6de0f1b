//! The headless commands' arguments and dispatch (`parse_cli`, `run`), and the writing
//! every command shares: exports to a file or stdout, and the refusal to overwrite an
//! input. Each command is a file of its own; every failure becomes one [`CliError`],
//! printed once in [`run`].

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod analyze;
mod args;
mod batch;
mod bench;
mod convert;
mod exit;
mod profile;
mod session;
mod simulate;
mod summary;
mod validate;

pub use analyze::AnalyzeArgs;
pub use args::{AnalysisArgs, FitArgs};
pub use batch::EXIT_SOME_TRIALS_FAILED;
pub use convert::ConvertArgs;
pub use exit::{CliError, EXIT_ANALYSIS_ERROR, EXIT_LOAD_ERROR, EXIT_USAGE, EXIT_WRITE_ERROR};
pub use profile::ProfileArgs;
pub use simulate::SimulateArgs;
pub use summary::summary;

use boresight_io::output::input_guard::{InputGuard, same_output_twice};
use boresight_io::output::write_atomically;
use boresight_io::tables::{TableTag, export_file::write_table_export};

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
        Command::Analyze(args) => analyze::run_analyze(&args),
        Command::Simulate(args) => simulate::run_simulate(&args),
        Command::Convert(args) => convert::run_convert(&args),
        Command::Bench(args) => bench::run_bench(&args),
        Command::Batch(args) => batch::run_batch(&args),
        Command::Validate(args) => validate::run_validate(&args),
        Command::Profile(args) => profile::run_profile(&args),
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

/// Writes one export to `path`, or to stdout for `-` (a closed stdout ends the command
/// quietly: [`CliError::stdout`]).
pub(crate) fn export(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    if path == Path::new("-") {
        let stdout = std::io::stdout();
        let mut out = std::io::BufWriter::new(Watched {
            inner: stdout.lock(),
            reader_gone: false,
        });
        let written = write(&mut out).and_then(|()| out.flush());
        return written.map_err(|e| CliError::stdout(&e, out.get_ref().reader_gone));
    }
    write_atomically(path, |out| write(out)).map_err(|e| CliError::write(&path.display().to_string(), &e))
}

/// A writer that notes whether its reader went away (`BrokenPipe`): the writers on the
/// way to it (the CSV writer) wrap the error in their own, so the error alone cannot say.
struct Watched<W> {
    inner: W,
    reader_gone: bool,
}

impl<W: Write> Watched<W> {
    fn note<T>(&mut self, result: std::io::Result<T>) -> std::io::Result<T> {
        if let Err(e) = &result {
            self.reader_gone |= e.kind() == std::io::ErrorKind::BrokenPipe;
        }
        result
    }
}

impl<W: Write> Write for Watched<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let result = self.inner.write(buf);
        self.note(result)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let result = self.inner.flush();
        self.note(result)
    }
}

/// Prints `text` to stdout, as [`export`] writes to `-`.
pub(crate) fn print(text: &str) -> Result<(), CliError> {
    export(Path::new("-"), |out| out.write_all(text.as_bytes()))
}

/// Writes one table export: as [`export`], but Parquet when `path` ends in `.parquet`.
pub(crate) fn export_table(
    path: &Path,
    tag: &TableTag,
    write_csv: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    if path == Path::new("-") {
        return export(path, write_csv);
    }
    write_table_export(path, tag, write_csv).map_err(|e| CliError::write(&path.display().to_string(), &e))
}

/// Refuses, before anything is read or written, an output that would replace an input
/// or that a second output of the same run would replace (exit 4).
pub(crate) fn refuse_overwrites(guard: &InputGuard, outputs: &[&Path]) -> Result<(), CliError> {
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
